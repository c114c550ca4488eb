#include "bench/twr_bench/common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli/shutdown.hpp"
#include "comm/profiles.hpp"
#include "launch/programs.hpp"

namespace twr::bench {

void Binaries::find() {
  sim = launch::find_program("twr-sim", TWR_SIM_BIN);
  leader = launch::find_program("twr-leader", TWR_LEADER_BIN);
  follower = launch::find_program("twr-follower", TWR_FOLLOWER_BIN);
  monitor = launch::find_program("twr-monitor", TWR_MONITOR_BIN);
}

void check_interrupt() {
  if (cli::shutdown_requested()) throw Interrupted();
}

void Context::after_run(const std::vector<Child*>& children, bool ended_by_collision) const {
  bool bad = false;
  for (Child* c : children) {
    if (c->signalled() || (c->status() && *c->status() != 0)) bad = true;
  }
  if (bad) {
    dirty = true;
    // A collision is a result (the robots exit 2 when the world aborts), not a failure.
    if (!ended_by_collision) failed = true;
  }
  // Even clean exits can leave a fastrtps_port* file behind (seen once in 20 runs).
  const int removed = remove_orphaned_shm(shm_before);
  if (removed > 0) {
    progress("removed " + std::to_string(removed) + " orphaned Fast DDS file(s) a child left in /dev/shm");
  }
}

void progress(const std::string& text) {
  std::fprintf(stderr, "twr-bench: %s\n", text.c_str());
  std::fflush(stderr);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  rank = std::clamp<std::size_t>(rank, 1, v.size());
  return v[rank - 1];
}

void Table::print() const {
  std::vector<std::size_t> width(header_.size(), 3);
  for (std::size_t i = 0; i < header_.size(); ++i) width[i] = std::max(width[i], header_[i].size());
  for (const auto& r : rows_) {
    for (std::size_t i = 0; i < r.size() && i < width.size(); ++i) width[i] = std::max(width[i], r[i].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string c = i < cells.size() ? cells[i] : "";
      out += " " + c + std::string(width[i] - c.size(), ' ') + " |";
    }
    std::printf("%s\n", out.c_str());
  };
  line(header_);
  std::string sep = "|";
  for (std::size_t w : width) sep += std::string(w + 2, '-') + "|";
  std::printf("%s\n", sep.c_str());
  for (const auto& r : rows_) line(r);
  std::printf("\n");
  std::fflush(stdout);
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double load_average() {
  std::ifstream in("/proc/loadavg");
  double l = 0.0;
  in >> l;
  return l;
}

std::vector<int> parse_int_list(const std::string& text) {
  std::vector<int> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(item, &used);
      if (used != item.size() || v <= 0) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw std::invalid_argument("expected a list of positive integers like 1,4,16 (got '" + text + "')");
    }
  }
  if (out.empty()) throw std::invalid_argument("empty list '" + text + "'");
  return out;
}

std::vector<double> parse_number_list(const std::string& flag, const std::string& text, double lo, double hi) {
  std::vector<double> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    double v = 0;
    std::size_t used = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(v >= lo && v < hi)) {
      throw std::invalid_argument(flag + ": expected numbers in [" + fmt(lo) + ", " + fmt(hi) +
                                  ") separated by commas (got '" + item + "' in '" + text + "')");
    }
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument(flag + ": empty list '" + text + "'");
  return out;
}

std::string qos_without_data_sharing(const std::string& dir,
                                     const std::vector<std::string>& profiles) {
  std::string xml = read_text(comm::profiles_path().string());
  std::string name = "qos";
  for (const std::string& profile : profiles) {
    name += "-" + profile;
    for (const char* kind : {"data_writer", "data_reader"}) {
      const std::string open = std::string("<") + kind + " profile_name=\"" + profile + "\">";
      const std::size_t at = xml.find(open);
      const std::size_t qos = at == std::string::npos ? at : xml.find("<qos>", at);
      if (qos == std::string::npos) {
        throw std::runtime_error("no <qos> of " + std::string(kind) + " profile '" + profile +
                                 "' in " + comm::profiles_path().string());
      }
      xml.insert(qos + 5, "<data_sharing><kind>OFF</kind></data_sharing>");
    }
  }
  const std::string path = dir + "/" + name + "-no-data-sharing.xml";
  std::ofstream(path) << xml;
  return path;
}

ScopedEnv::ScopedEnv(std::string name, const std::string& value) : name_(std::move(name)) {
  if (value.empty()) return;
  if (const char* v = std::getenv(name_.c_str())) {
    had_ = true;
    old_ = v;
  }
  set_ = true;
  setenv(name_.c_str(), value.c_str(), 1);
}

ScopedEnv::~ScopedEnv() {
  if (!set_) return;
  if (had_)
    setenv(name_.c_str(), old_.c_str(), 1);
  else
    unsetenv(name_.c_str());
}

}  // namespace twr::bench
