// An on-path attacker forging robot 1's commands: twr-forger (forger_main.cpp) captures
// the convoy's UDP datagrams on lo and sends each one carrying a user sample back to its
// port, replayed and forged (writer sequence number + 2^32, the command's seq and
// state_seq with bit 40 flipped). Without security the forged commands reach the world,
// whose rules refuse them (its status, twr/world/status, counts them among robot 1's
// dropped commands: what shows that the check on its recording, no step answered by a
// command >= 2^40, could fail); with --secure every forged and replayed datagram fails the
// AES-GCM MACs: the world's final status counts no dropped command and its recording of
// robot 1 holds genuine commands only. Root only (a raw AF_PACKET socket): skipped with the
// reason otherwise.

#include <linux/if_ether.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <functional>
#include <regex>
#include <string>
#include <thread>

#include "convoy_fixture.hpp"
#include "status_watch.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

constexpr long long kForgedBit = 1LL << 40;  // what the forger flips in state_seq

struct Forged {
  long replayed = -1, plain = -1, protected_ = -1;
};

Forged parse_forger(const std::string& log) {
  Forged f;
  std::smatch m;
  if (std::regex_search(log, m, std::regex("replayed ([0-9]+)"))) f.replayed = std::stol(m[1]);
  if (std::regex_search(log, m, std::regex("forged plain ([0-9]+)"))) f.plain = std::stol(m[1]);
  if (std::regex_search(log, m, std::regex("forged protected ([0-9]+)")))
    f.protected_ = std::stol(m[1]);
  return f;
}

// The world's final status: robot 1's dropped commands and the drops over every robot.
struct WorldDrops {
  std::uint64_t robot1 = 0;
  twr::SampleDrops all;
};

class Forge : public ConvoyTest {
 protected:
  static constexpr std::uint64_t kFinalStep = 600;  // --rate 100 --duration 6

  // World (100 Hz, 6 s), leader and follower 1 over UDP on 127.0.0.1 with `dds(name)`
  // appended, and twr-forger on the domain from before the world starts to its end. The
  // world's recording and the forger's counts; the world's final status in drops_.
  std::pair<Record, Forged> run(const std::string& label, const comm::Security& security,
                                const std::function<std::vector<std::string>(std::string)>& dds) {
    const int fd = ::socket(AF_PACKET, SOCK_DGRAM, 0);
    if (fd < 0) {
      skipped_ = skip_note(std::string("a raw AF_PACKET socket on lo needs CAP_NET_RAW (root): ") +
                           std::strerror(errno));
      return {};
    }
    ::close(fd);
    const auto dir = test_dir(label);
    ProcessGroup g(dir);
    g.start("forger", with_domain({TWR_FORGER_BIN, "--robot", "1", "--duration", "30"}));
    // The forger captures from its first line on.
    for (auto end = std::chrono::steady_clock::now() + 20s;
         g.log("forger").find("capturing") == std::string::npos;) {
      if (std::chrono::steady_clock::now() > end || g.wait_for("forger", 10ms)) {
        ADD_FAILURE() << "the forger did not start capturing: " << g.report();
        return {};
      }
    }
    // What the world counts, read from its status topic (as the monitor would, with the
    // monitor's identity under --secure).
    comm::Transport transport = comm::Transport::udp_loopback();
    transport.security = security;
    WorldStatusWatch world_status(transport);
    const auto with = [&](std::vector<std::string> argv, const std::string& name) {
      argv.insert(argv.end(), {"--transport", "udp-loopback"});
      const auto extra = dds(name);
      argv.insert(argv.end(), extra.begin(), extra.end());
      return with_domain(argv);
    };
    g.start("world",
            with({TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line", "--followers", "1",
                  "--rate", "100", "--duration", "6", "--record", (dir / "live.csv").string()},
                 "world"));
    g.start("leader", with({TWR_LEADER_BIN, "--profile", "circle", "--radius", "3"}, "leader"));
    g.start("follower-1", with({TWR_FOLLOWER_BIN, "--id", "1"}, "follower-1"));
    EXPECT_TRUE(g.wait_for("world", 90s)) << g.report();
    EXPECT_EQ(g.exit_code("world"), 0) << g.report();
    g.signal("forger", SIGTERM);  // it has seen the whole run
    EXPECT_TRUE(g.wait_all(30s)) << g.report();
    std::printf("%s", g.log("forger").c_str());
    // The world writes its final status (the final step, the final drop counts) when the
    // run ends and waits for it to be acknowledged: it is here or on its way.
    const auto final_status = world_status.wait_for_step(kFinalStep, 10s);
    if (!final_status) {
      ADD_FAILURE() << "no world status of step " << kFinalStep << " (" << world_status.received()
                    << " statuses received, the latest of step "
                    << (world_status.latest() ? world_status.latest()->seq() : 0) << ")\n"
                    << g.report();
      return {};
    }
    // Commands the world received but refused (a forged state_seq answers no state it
    // published): the forgeries that reached the world's application.
    const auto robot1 = WorldStatusWatch::robot_drops(*final_status, 1);
    EXPECT_TRUE(robot1.has_value()) << "the world's status lists no robot 1";
    drops_ = {robot1.value_or(0), final_status->cmd_drops()};
    std::printf("world status at step %llu: robot 1's commands dropped %llu; all commands: %s\n",
                static_cast<unsigned long long>(final_status->seq()),
                static_cast<unsigned long long>(drops_.robot1),
                WorldStatusWatch::drops_text(drops_.all).c_str());
    return {parse_record(read_file(dir / "live.csv")), parse_forger(g.log("forger"))};
  }

  // The steps at which robot 1 applied a forged command.
  static std::size_t forged_steps(const Record& rec) {
    std::size_t n = 0;
    for (const Sample& s : rec.robots.at(1)) n += s.answered_seq >= kForgedBit;
    return n;
  }

  std::string skipped_;
  WorldDrops drops_;
};

TEST_F(Forge, WithoutSecurityForgedCommandsReachTheWorldWhoseRulesRefuseThem) {
  const auto [rec, f] = run("forge_plain", comm::Security{},
                            [](const std::string&) { return std::vector<std::string>{}; });
  if (!skipped_.empty()) GTEST_SKIP() << skipped_;
  ASSERT_GT(f.plain, 0) << "the forger found no plain command of robot 1 to forge";
  ASSERT_EQ(rec.robots.count(1), 1u);
  const std::size_t n = forged_steps(rec);
  std::printf(
      "plain: %ld forged commands sent, the world received and refused %llu, robot 1 applied a "
      "forged one at %zu of %zu steps\n",
      f.plain, static_cast<unsigned long long>(drops_.robot1), n, rec.robots.at(1).size());
  // Without security the forgeries reach the world's application; only its acceptance rule
  // (no answer to a state it has not published) keeps them from the wheels.
  EXPECT_GT(drops_.robot1, 0u)
      << "no forged command of robot 1 reached the world: the check below could not fail";
  EXPECT_LE(drops_.robot1, static_cast<std::uint64_t>(f.plain))
      << "more of robot 1's commands dropped than were forged: genuine ones among them";
  EXPECT_GE(drops_.all.total(), drops_.robot1);
  EXPECT_EQ(n, 0u) << "the world applied a forged command of robot 1";
}

TEST_F(Forge, WithSecurityForgedAndReplayedDatagramsAreRefused) {
  const auto [rec, f] =
      run("forge_secure", comm::Security{TWR_TEST_PKI, "monitor"}, [](const std::string& name) {
        return std::vector<std::string>{
            "--secure", (std::filesystem::path(TWR_TEST_PKI) / "bundles" / name).string()};
      });
  if (!skipped_.empty()) GTEST_SKIP() << skipped_;
  // Robot 1's commands went over the wire (about 600), all of them protected.
  EXPECT_GT(f.protected_, 300) << "too few protected datagrams were forged";
  EXPECT_GE(f.replayed, f.protected_);
  EXPECT_EQ(f.plain, 0) << "a plain command of robot 1 was on the wire under --secure";
  ASSERT_EQ(rec.robots.count(1), 1u);
  const auto& r = rec.robots.at(1);
  ASSERT_GT(r.size(), 500u);
  const std::size_t n = forged_steps(rec);
  std::printf(
      "secure: %ld protected datagrams forged, robot 1 applied a forged command at %zu of %zu "
      "steps\n",
      f.protected_, n, r.size());
  EXPECT_EQ(n, 0u) << "the world applied a forged command of robot 1";
  // Under security none even reached the world's application.
  EXPECT_EQ(drops_.robot1, 0u) << "forged commands of robot 1 reached the world under --secure";
  EXPECT_EQ(drops_.all.total(), 0u)
      << "commands reached the world and were dropped under --secure: "
      << WorldStatusWatch::drops_text(drops_.all);
  // Robot 1 ran on its follower's genuine commands: each applied command answers a step
  // the world had published by then, and the robot moved. (How closely it tracks under a
  // loaded machine is the real-time tests' matter: here its commands can come late.)
  for (const Sample& s : r) {
    const long long k = std::llround(s.t * 100.0);
    ASSERT_LE(s.answered_seq, k) << "at t = " << s.t << ": a command answering a future step";
  }
  EXPECT_GT(std::hypot(r.back().x - r.front().x, r.back().y - r.front().y), 1.0);
}

}  // namespace
}  // namespace twr::test
