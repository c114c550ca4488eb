// twr_test_cmd_writer: an intruder for the security tests. Writes a velocity command
// for robot --id every 10 ms for --duration seconds, whatever it receives, each
// answering --state-seq (a marker the world's recording would show if the world
// applied one), with the DDS flags of every process (--secure, --identity, ...).
// --forge-from N makes the k-th command carry seq and state_seq N + k.
// --kind state|status|roster|world writes one of those samples instead (to show an identity
// may not); --read reads robot --id's commands instead of writing them.
// Exit codes: 0 wrote (or read) for the whole duration; 1 error (e.g. the writer or
// reader was denied).
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <thread>

#include "cli/dds_flags.hpp"
#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"

namespace {

// Writes one `T` on `topic` every 10 ms until `end`; prints the readers matched.
template <typename T>
void write_for(const twr::comm::Participant& participant, const std::string& topic,
               const char* profile, T sample, std::chrono::steady_clock::time_point end) {
  twr::comm::Writer<T> writer(participant, topic, profile);
  std::printf("twr_test_cmd_writer: writing %s\n", topic.c_str());
  std::fflush(stdout);
  while (std::chrono::steady_clock::now() < end) {
    writer.write(sample);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("twr_test_cmd_writer: done, %d readers matched\n", writer.matched());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr_test_cmd_writer: writes commands for one robot, answering nothing"};
  twr::cli::DdsFlags dds;
  std::uint32_t id = 1;
  double duration = 5.0;
  std::uint64_t state_seq = 0;
  double u = 1.0, r = 2.0;
  app.add_option("--id", id, "robot whose commands to write")->required();
  app.add_option("--duration", duration, "write for this long [s]")->capture_default_str();
  app.add_option("--state-seq", state_seq, "state seq every command claims to answer");
  std::optional<std::uint64_t> forge_from;
  app.add_option("--forge-from", forge_from,
                 "the k-th command carries seq and state_seq N + k (a writer far ahead of the robot's)");
  app.add_option("--u", u, "forward speed [m/s]")->capture_default_str();
  app.add_option("--r", r, "yaw rate [rad/s]")->capture_default_str();
  std::string kind = "cmd";
  app.add_option("--kind", kind,
                 "what to write: cmd, state, status (robot --id's), roster or world (its status)")
      ->check(CLI::IsMember({"cmd", "state", "status", "roster", "world"}))
      ->capture_default_str();
  bool read = false;
  app.add_flag("--read", read, "read robot --id's commands instead of writing");
  twr::cli::add_dds_flags(app, dds);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const std::string name = "follower-" + std::to_string(id);
    twr::comm::Participant participant(dds.domain, "twr-test-" + name,
                                       twr::cli::transport(dds, name));
    const std::chrono::steady_clock::time_point end =
        std::chrono::steady_clock::now() +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(duration));
    if (read) {
      std::atomic<long> samples{0};
      twr::comm::Reader<twr::VelocityCommand> reader(
          participant, twr::comm::cmd_topic(id), twr::comm::kCmdProfile, {},
          [&samples](const twr::VelocityCommand&) { ++samples; });
      std::printf("twr_test_cmd_writer: reading %s\n", twr::comm::cmd_topic(id).c_str());
      std::fflush(stdout);
      while (std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      std::printf("twr_test_cmd_writer: done, %d writers matched, %ld samples read\n",
                  reader.matched(), samples.load());
      return 0;
    }
    if (kind == "state") {
      twr::RobotState st;
      st.id(id);
      write_for(participant, twr::comm::state_topic(id), twr::comm::kStateProfile, st, end);
      return 0;
    }
    if (kind == "status") {
      twr::TrackerStatus st;
      st.id(id);
      write_for(participant, twr::comm::status_topic(id), twr::comm::kStatusProfile, st, end);
      return 0;
    }
    if (kind == "world") {
      write_for(participant, twr::comm::world_status_topic(), twr::comm::kStatusProfile,
                twr::WorldStatus{}, end);
      return 0;
    }
    if (kind == "roster") {
      write_for(participant, twr::comm::roster_topic(), twr::comm::kRosterProfile, twr::Roster{},
                end);
      return 0;
    }
    twr::comm::Writer<twr::VelocityCommand> writer(participant, twr::comm::cmd_topic(id),
                                                   twr::comm::kCmdProfile);
    std::printf("twr_test_cmd_writer: writing %s\n", twr::comm::cmd_topic(id).c_str());
    std::fflush(stdout);
    twr::VelocityCommand c;
    c.id(id);
    c.state_seq(state_seq);
    c.u(u);
    c.r(r);
    for (std::uint64_t seq = 0; std::chrono::steady_clock::now() < end; ++seq) {
      c.seq(forge_from ? *forge_from + seq : seq);
      if (forge_from) c.state_seq(*forge_from + seq);
      c.stamp_ns(twr::comm::monotonic_ns());
      c.state_stamp_ns(c.stamp_ns());
      writer.write(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::printf("twr_test_cmd_writer: done, %d readers matched\n", writer.matched());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr_test_cmd_writer: error: %s\n", e.what());
    return 1;
  }
}
