// twr-replay: publishes an MCAP recording (twr-monitor --mcap, a convoy's recording.mcap)
// onto a DDS domain at its recorded pace, or --rate times faster, so that twr-monitor,
// twr-plot's inputs and any DDS tool can watch a past run (docs/recording.md).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <thread>

#include "cli/dds_flags.hpp"
#include "cli/exit_codes.hpp"
#include "cli/shutdown.hpp"
#include "cli/version.hpp"
#include "comm/cdr.hpp"
#include "comm/clock.hpp"
#include "comm/topics.hpp"
#include "comm/version.hpp"
#include "comm/writer.hpp"
#include "mcap/mcap.hpp"
#include "recording/replay.hpp"

namespace {

// Maps a recorded stamp to the replay's clock; empty: stamps as recorded.
using Restamp = std::function<std::int64_t(std::int64_t)>;
// Publishes one recorded message with its stamps mapped by `restamp`.
using Publish = std::function<bool(std::span<const std::uint8_t>, const Restamp& restamp)>;

struct Output {
  Publish publish;
  std::function<int()> matched;
  std::function<bool(std::chrono::milliseconds)> acknowledged;
};

template <class T>
Output make_output(const twr::comm::Participant& p, const std::string& topic, const char* profile) {
  auto writer = std::make_shared<twr::comm::Writer<T>>(p, topic, profile);
  auto sample = std::make_shared<T>();
  Output o;
  o.matched = [writer] { return writer->matched(); };
  o.acknowledged = [writer](std::chrono::milliseconds t) {
    return writer->wait_for_acknowledgments(t);
  };
  o.publish = [writer, sample](std::span<const std::uint8_t> bytes, const Restamp& restamp) {
    if (!twr::comm::deserialize(bytes, *sample)) return false;
    if (restamp) {
      if constexpr (requires { sample->stamp_ns(); }) sample->stamp_ns(restamp(sample->stamp_ns()));
      if constexpr (requires { sample->state_stamp_ns(); }) {
        sample->state_stamp_ns(restamp(sample->state_stamp_ns()));
      }
    }
    return writer->write(*sample);
  };
  return o;
}

// The writer of a recorded channel, from its schema's type name and its topic.
std::optional<Output> output_for(const twr::comm::Participant& p, const std::string& type,
                                 const std::string& topic) {
  namespace c = twr::comm;
  const bool status = topic == c::world_status_topic() || topic.ends_with("/status");
  if (type == "twr::RobotState") return make_output<twr::RobotState>(p, topic, c::kStateProfile);
  if (type == "twr::VelocityCommand") {
    return make_output<twr::VelocityCommand>(p, topic, c::kCmdProfile);
  }
  if (type == "twr::TrackerStatus" && status) {
    return make_output<twr::TrackerStatus>(p, topic, c::kStatusProfile);
  }
  if (type == "twr::WorldStatus" && status) {
    return make_output<twr::WorldStatus>(p, topic, c::kStatusProfile);
  }
  if (type == "twr::StateBatch") return make_output<twr::StateBatch>(p, topic, c::kStateProfile);
  if (type == "twr::Roster") return make_output<twr::Roster>(p, topic, c::kRosterProfile);
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "twr-replay: publish an MCAP recording (twr-monitor --mcap) onto a DDS domain at its "
      "recorded pace (or --rate times faster)"};
  twr::cli::add_version_flag(app, "twr-replay", twr::comm::fastdds_version());
  twr::cli::DdsFlags dds;
  std::string path, rate_text = "1";
  std::vector<std::string> topics;
  double wait_s = 5.0;
  bool keep_stamps = false;
  app.add_option("file", path, "the recording (.mcap)")->required();
  app.add_option("--rate", rate_text, "play this many times faster than recorded (0.01..1000)")
      ->capture_default_str();
  app.add_option("--topics", topics,
                 "play only these topics (names or patterns, '*' within one level: "
                 "twr/roster,twr/*/state); default: every topic")
      ->delimiter(',');
  app.add_option("--wait-readers", wait_s,
                 "before playing, wait up to this long for a reader on every topic [s]")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  app.add_flag("--keep-stamps", keep_stamps,
               "publish the stamps as recorded (default: mapped to the replay's clock as the "
               "log times are, so a sample is as old when published as when recorded, / --rate)");
  twr::cli::add_dds_flags(app, dds);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::parse_exit(app, e);
  }
  double rate = 0;
  try {
    std::size_t used = 0;
    rate = std::stod(rate_text, &used);
    if (used != rate_text.size() || !(rate >= 0.01 && rate <= 1000)) throw std::out_of_range("");
  } catch (const std::exception&) {
    std::fprintf(stderr, "twr-replay: error: --rate must be a number in [0.01, 1000] (got '%s')\n",
                 rate_text.c_str());
    return twr::cli::kExitConfig;
  }
  if (!std::filesystem::is_regular_file(path)) {
    std::fprintf(stderr, "twr-replay: error: file: '%s' does not exist or is not a file\n",
                 path.c_str());
    return twr::cli::kExitConfig;
  }
  try {
    twr::cli::install_shutdown_handlers();
    const twr::mcap::File file = twr::mcap::read_file(path);
    if (!file.cut.empty())
      std::fprintf(stderr, "twr-replay: %s: cut short: %s\n", path.c_str(), file.cut.c_str());
    for (const std::string& s : file.skipped)
      std::fprintf(stderr, "twr-replay: %s: skipped %s\n", path.c_str(), s.c_str());
    const std::set<std::uint16_t> selected = twr::recording::select_channels(file.channels, topics);
    twr::comm::Participant participant(dds.domain, "twr-replay",
                                       twr::cli::transport(dds, "monitor"));
    std::map<std::uint16_t, Output> outputs;
    for (std::uint16_t id : selected) {
      const twr::mcap::Channel& ch = file.channels.at(id);
      const auto schema = file.schemas.find(ch.schema_id);
      const std::string type = schema == file.schemas.end() ? "" : schema->second.name;
      std::optional<Output> out;
      if (ch.message_encoding == "cdr") out = output_for(participant, type, ch.topic);
      if (!out) {
        std::fprintf(stderr,
                     "twr-replay: skipping '%s' (type '%s', encoding '%s'): not a twr topic\n",
                     ch.topic.c_str(), type.c_str(), ch.message_encoding.c_str());
        continue;
      }
      outputs.emplace(id, std::move(*out));
    }
    std::vector<const twr::mcap::Message*> plan;
    for (const auto& m : file.messages) {
      if (outputs.contains(m.channel_id)) plan.push_back(&m);
    }
    std::stable_sort(plan.begin(), plan.end(),
                     [](auto* a, auto* b) { return a->log_time < b->log_time; });
    if (plan.empty()) throw std::invalid_argument(path + ": no message on the topics to play");
    // The first roster goes out before the wait: a monitor subscribes to a robot's topics
    // once it is in the roster (the roster is transient-local).
    std::size_t primed = plan.size();
    for (std::size_t i = 0; i < plan.size(); ++i) {
      if (file.channels.at(plan[i]->channel_id).topic == twr::comm::roster_topic()) {
        outputs.at(plan[i]->channel_id).publish(plan[i]->data, Restamp{});
        primed = i;
        break;
      }
    }
    const auto wait_until = std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(wait_s));
    while (std::chrono::steady_clock::now() < wait_until && !twr::cli::shutdown_requested()) {
      bool all = true;
      for (const auto& [id, o] : outputs) all = all && o.matched() > 0;
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::printf("twr-replay: %zu messages on %zu topics, %.1f s recorded, at %gx\n", plan.size(),
                outputs.size(),
                static_cast<double>(plan.back()->log_time - plan.front()->log_time) * 1e-9, rate);
    std::fflush(stdout);
    const std::uint64_t t0 = plan.front()->log_time;
    const std::int64_t start = twr::comm::monotonic_ns();
    // A stamp goes through the replay's clock as the log times do (a pure function of the
    // stamp: a sample sent twice stays the same sample); it stays before its publish time.
    Restamp restamp;
    if (!keep_stamps) {
      restamp = [&](std::int64_t stamp) {
        return twr::recording::restamp_ns(start, t0, stamp, rate);
      };
    }
    std::size_t sent = 0, failed = 0;
    for (std::size_t i = 0; i < plan.size() && !twr::cli::shutdown_requested(); ++i) {
      if (i == primed) continue;
      const twr::mcap::Message& m = *plan[i];
      const std::int64_t due = twr::recording::due_ns(start, t0, m.log_time, rate);
      // In slices of 50 ms at most: sleep_for resumes after the signal handler's EINTR, and
      // a message logged years after the first would hold a Ctrl-C off for years.
      for (std::int64_t now = twr::comm::monotonic_ns();
           due > now && !twr::cli::shutdown_requested(); now = twr::comm::monotonic_ns()) {
        std::this_thread::sleep_for(
            std::chrono::nanoseconds(std::min<std::int64_t>(due - now, 50'000'000)));
      }
      if (twr::cli::shutdown_requested()) break;
      if (outputs.at(m.channel_id).publish(m.data, restamp)) {
        ++sent;
      } else {
        ++failed;
      }
    }
    // Reliable topics (roster, statuses): matched readers get the last samples.
    for (const auto& [id, o] : outputs) o.acknowledged(std::chrono::milliseconds(1000));
    std::printf("twr-replay: published %zu messages%s\n", sent + (primed < plan.size() ? 1 : 0),
                failed ? (", " + std::to_string(failed) + " not decoded or refused").c_str() : "");
    return 0;
  } catch (const twr::cli::BadFlag& e) {
    std::fprintf(stderr, "twr-replay: error: %s\n", e.what());
    return twr::cli::kExitConfig;
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-replay", e);
  }
}
