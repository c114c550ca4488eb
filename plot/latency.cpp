#include "plot/latency.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plot/csv.hpp"

namespace twr::plot {

LatencySamples read_latency(const std::string& path) {
  std::ifstream in = open_input(path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file, expected a monitor CSV");
  const std::vector<std::string_view> header = split_fields(line);
  const std::vector<std::string_view> expected = split_fields(kMonitorCsvHeader);
  const bool is_monitor = header.size() >= expected.size() &&
                          std::equal(expected.begin(), expected.end(), header.begin());
  if (!is_monitor) {
    throw std::runtime_error(path + ":1: not a monitor latency CSV: expected a header beginning '" +
                             std::string(kMonitorCsvHeader) + "', found '" + join_fields(header) +
                             "'");
  }
  constexpr std::size_t kKind = 0, kStamp = 5, kAnswersStamp = 6, kRecv = 7;
  constexpr long long kNone = -1;
  LatencySamples out;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string_view> f = row_fields(line, header.size(), path, line_no);
    // An empty stamp, or one <= 0 (a writer's unset field), is none.
    auto stamp = [&](std::size_t c) {
      const long long v = integer_field(f[c], expected[c], path, line_no, kNone);
      return v > 0 ? v : kNone;
    };
    const long long recv = stamp(kRecv);
    const long long sent = stamp(kStamp);
    // Differences in integer ns first: the stamps themselves need more than a double's
    // 53 bits of precision after ~104 days of uptime.
    auto us = [](long long later, long long earlier) {
      return static_cast<double>(later - earlier) / 1e3;
    };
    if (f[kKind] == "state") {
      if (recv != kNone && sent != kNone) out.state_hop.push_back(us(recv, sent));
    } else if (f[kKind] == "cmd") {
      if (recv != kNone && sent != kNone) out.cmd_hop.push_back(us(recv, sent));
      const long long answers = stamp(kAnswersStamp);
      if (recv != kNone && answers != kNone) out.loop.push_back(us(recv, answers));
    } else {
      throw std::runtime_error(path + ":" + std::to_string(line_no) +
                               ": column 'kind' must be state or cmd (got '" +
                               std::string(f[kKind]) + "')");
    }
  }
  if (out.state_hop.empty() && out.cmd_hop.empty()) {
    throw std::runtime_error(path + ": no row with both stamp_ns and recv_ns: no latency to plot");
  }
  return out;
}

Percentiles percentiles(std::vector<double> samples) {
  Percentiles p;
  p.n = samples.size();
  if (samples.empty()) return p;
  std::sort(samples.begin(), samples.end());
  auto rank = [&](double pct) {
    const auto k = static_cast<std::size_t>(std::ceil(pct * static_cast<double>(p.n) / 100.0));
    return samples[std::clamp<std::size_t>(k, 1, p.n) - 1];
  };
  p.p50 = rank(50.0);
  p.p99 = rank(99.0);
  p.max = samples.back();
  return p;
}

}  // namespace twr::plot
