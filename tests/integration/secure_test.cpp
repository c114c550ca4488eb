// DDS Security end to end (scripts/make-pki, --secure): each process's bundle holds its
// own credentials only, a secure convoy converges from bundles, and processes without
// credentials, with another robot's identity or with a certificate of another CA
// receive nothing and move no robot. The PKIs are made by the ctest fixture
// "secure.pki" (tests/integration/CMakeLists.txt) in the build tree.

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

// What the intruders' commands claim to answer: a state seq no run reaches, so a
// recording that shows it as answered_seq means the world applied an intruder's command.
constexpr const char* kMarkerSeq = "777777777";
constexpr long long kMarker = 777777777;

class Secure : public ConvoyTest {
 protected:
  // Measured here: about one run in two of the three-follower convoy ends with port files
  // of this domain's participants (fastrtps_port<user port>, without their _el and sem
  // files) re-created after every process exited cleanly. Remove those when unused (and
  // say so); every other file is checked as in every convoy test.
  void TearDown() override {
    const int base = 7400 + 250 * std::stoi(test_domain());  // Fast DDS's port map
    const std::set<std::string> used = launch::shm_in_use();
    for (const std::string& e : launch::fastdds_shm_entries()) {
      std::smatch m;
      if (shm_before_.count(e) || used.count(e) ||
          !std::regex_match(e, m, std::regex("fastrtps_port([0-9]+)"))) {
        continue;
      }
      const int port = std::stoi(m[1]);
      if (port >= base && port < base + 250 &&
          std::filesystem::remove(std::filesystem::path("/dev/shm") / e)) {
        std::printf("removed the unused port file %s of this test's domain\n", e.c_str());
      }
    }
    ConvoyTest::TearDown();
  }

  static std::vector<std::string> secure(std::vector<std::string> argv,
                                         const std::string& pki = TWR_TEST_PKI) {
    argv.insert(argv.end(), {"--secure", pki});
    return argv;
  }

  // The bundle of identity `name` in the test PKI.
  static std::string bundle(const std::string& name) {
    return (std::filesystem::path(TWR_TEST_PKI) / "bundles" / name).string();
  }

  // World (real time, 100 Hz, line start, `followers` robots behind the leader), leader on
  // a circle and followers 1..followers, every one given only its own bundle.
  static void start_secure_convoy(ProcessGroup& g, const std::filesystem::path& record,
                                  int followers, double duration_s) {
    g.start("world", with_domain(secure(
                         {TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line", "--followers",
                          std::to_string(followers), "--rate", "100", "--duration",
                          std::to_string(duration_s), "--record", record.string()},
                         bundle("world"))));
    g.start("leader", with_domain(secure({TWR_LEADER_BIN, "--profile", "circle", "--radius", "3"},
                                         bundle("leader"))));
    for (int i = 1; i <= followers; ++i) {
      const std::string name = "follower-" + std::to_string(i);
      g.start(name,
              with_domain(secure({TWR_FOLLOWER_BIN, "--id", std::to_string(i)}, bundle(name))));
    }
  }

  // An intruder writing robot `id`'s commands for `seconds`, with extra DDS flags.
  static std::vector<std::string> intruder(int id, double seconds, std::vector<std::string> dds) {
    std::vector<std::string> argv{
        TWR_TEST_CMD_WRITER_BIN, "--id",        std::to_string(id), "--duration",
        std::to_string(seconds), "--state-seq", kMarkerSeq};
    argv.insert(argv.end(), dds.begin(), dds.end());
    return with_domain(argv);
  }

  // A headless monitor for `seconds`, writing its JSON report to `json`.
  static std::vector<std::string> monitor(const std::filesystem::path& json, double seconds,
                                          std::vector<std::string> dds) {
    std::vector<std::string> argv{TWR_MONITOR_BIN,         "--headless", "--duration",
                                  std::to_string(seconds), "--json",     json.string()};
    argv.insert(argv.end(), dds.begin(), dds.end());
    return with_domain(argv);
  }

  // Robot `id` followed its target to the end and never applied an intruder's command.
  static void expect_tracked_unharmed(const Record& rec, int id) {
    SCOPED_TRACE("robot " + std::to_string(id));
    const auto& r = rec.robots.at(id);
    ASSERT_GT(r.size(), 100u);
    for (const Sample& s : r) ASSERT_NE(s.answered_seq, kMarker) << "at t = " << s.t;
    // A circle of radius 3 at 1 m/s: the robot has moved and tracks within 10 cm.
    EXPECT_GT(std::hypot(r.back().x - r.front().x, r.back().y - r.front().y), 1.0);
    EXPECT_LT(std::hypot(r.back().x_e, r.back().y_e), 0.1);
  }

  // Every state count in a monitor's JSON report (it lists only robots it heard of).
  static long long states_seen(const std::filesystem::path& json) {
    const nlohmann::json j = nlohmann::json::parse(read_file(json));
    long long n = 0;
    for (const auto& r : j.value("robots", nlohmann::json::array())) n += r.value("states", 0LL);
    return n;
  }
};

// scripts/make-pki (run by the fixture under ctest's umask): the CA's key stays in ca/;
// each bundle holds exactly its identity's certificate and key, its signed permissions,
// the signed governance and the CA's certificate, readable by the owner only.
TEST(SecureBundles, EachBundleHoldsExactlyItsOwnCredentialsWithPrivateKeys) {
  namespace fs = std::filesystem;
  const fs::path pki = TWR_TEST_PKI;
  const auto mode = [](const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
    return st.st_mode & 0777;
  };
  const std::string ca_key = read_file(pki / "ca" / "key.pem");
  const std::string ca_cert = read_file(pki / "ca" / "cert.pem");
  ASSERT_NE(ca_key.find("PRIVATE KEY"), std::string::npos);
  EXPECT_EQ(mode(pki / "ca" / "key.pem"), 0600u);
  EXPECT_EQ(mode(pki / "ca"), 0700u);
  const std::set<std::string> names{"world",      "leader",     "follower-1",
                                    "follower-2", "follower-3", "monitor"};
  std::set<std::string> found;
  for (const auto& e : fs::directory_iterator(pki / "bundles")) found.insert(e.path().filename());
  EXPECT_EQ(found, names);
  const std::set<std::string> files{"ca.pem", "cert.pem", "key.pem", "permissions.p7s",
                                    "governance.p7s"};
  std::map<std::string, std::string> keys;  // identity -> its key
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const fs::path b = pki / "bundles" / name;
    EXPECT_EQ(mode(b), 0700u);
    std::set<std::string> held;
    for (const auto& e : fs::directory_iterator(b)) {
      held.insert(e.path().filename());
      const std::string text = read_file(e.path());
      EXPECT_EQ(mode(e.path()) & 077, 0u) << e.path() << " is readable by group or others";
      EXPECT_NE(text, ca_key) << e.path() << " is the CA's key";
      if (e.path().filename() != "key.pem") {
        EXPECT_EQ(text.find("PRIVATE KEY"), std::string::npos) << e.path() << " holds a key";
      }
    }
    EXPECT_EQ(held, files);
    EXPECT_EQ(mode(b / "key.pem"), 0600u);
    EXPECT_EQ(read_file(b / "ca.pem"), ca_cert);
    EXPECT_EQ(read_file(b / "governance.p7s"),
              read_file(pki / "bundles" / "world" / "governance.p7s"));
    // The permissions are this identity's: they grant CN=twr-<name>.
    EXPECT_NE(
        read_file(b / "permissions.p7s").find("<subject_name>CN=twr-" + name + "</subject_name>"),
        std::string::npos);
    keys[name] = read_file(b / "key.pem");
    ASSERT_NE(keys[name].find("PRIVATE KEY"), std::string::npos);
  }
  // No bundle holds another identity's key.
  for (const auto& [a, ka] : keys) {
    for (const auto& [b, kb] : keys) {
      if (a != b) {
        EXPECT_NE(ka, kb) << a << " and " << b << " hold one key";
      }
    }
  }
}

TEST_F(Secure, LaunchedConvoyRunsAndConverges) {
  const auto dir = test_dir("secure_launch");
  const auto yaml = dir / "convoy.yaml";
  // Follower 2 re-targets on a lost target: the PKI made from the launch file grants it
  // the chain ahead (robot 1's and the leader's states), and the launcher checks that.
  const auto pki = dir / "pki";
  std::ofstream(yaml) << "security: pki\n"
                      << "world: {mode: lockstep, dt: 0.005, duration_s: 10, scenario: line}\n"
                         "leader: {profile: circle, radius: 3, speed: 1}\n"
                         "followers: {controller: 2c, gap_s: 1, d0: 0.5, list: [{id: 1}, "
                         "{id: 2, args: [--on-target-lost, retarget]}]}\n";
  ASSERT_EQ(std::system(("TWR_CONVOY='" + std::string(TWR_CONVOY_BIN) + "' '" +
                         std::string(TWR_MAKE_PKI) + "' --launch '" + yaml.string() + "' '" +
                         pki.string() + "' > '" + (dir / "make-pki.log").string() + "' 2>&1")
                            .c_str()),
            0)
      << read_file(dir / "make-pki.log");
  const std::string f2 = read_file(pki / "bundles" / "follower-2" / "permissions.p7s");
  EXPECT_NE(f2.find("<topic>twr/1/state</topic><topic>twr/0/state</topic>"), std::string::npos)
      << f2;
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain(), "--out-dir",
                     (dir / "out").string()});
  ASSERT_TRUE(g.wait_all(100s)) << g.report();
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  // Every child was given its own bundle, and only that (the first line of its log is
  // its command).
  for (const std::string name : {"world", "leader", "follower-1", "follower-2", "monitor"}) {
    SCOPED_TRACE(name);
    const std::string log = read_file(dir / "out" / "logs" / (name + ".log"));
    const std::string command = log.substr(0, log.find('\n'));
    std::istringstream words(command);
    std::vector<std::string> argv{std::istream_iterator<std::string>(words), {}};
    EXPECT_EQ(std::count(argv.begin(), argv.end(), "--secure"), 1) << command;
    const auto flag = std::find(argv.begin(), argv.end(), "--secure");
    ASSERT_TRUE(flag != argv.end() && flag + 1 != argv.end()) << command;
    EXPECT_EQ(flag[1], (pki / "bundles" / name).string()) << command;
    EXPECT_EQ(command.find((pki / "ca").string()), std::string::npos) << command;
  }
  const std::string world_log = read_file(dir / "out" / "logs" / "world.log");
  EXPECT_NE(world_log.find("every endpoint matched"), std::string::npos) << world_log;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(j["steps"], 2001);
  ASSERT_EQ(j["robots"].size(), 3u);
  for (const auto& r : j["robots"]) {
    if (r["target"] == -1) continue;
    SCOPED_TRACE(r.dump());
    EXPECT_FALSE(r["converged_at_s"].is_null());
    EXPECT_LT(r["max_error_after_m"].get<double>(), 0.05);
    EXPECT_GT(r["states_received"].get<int>(), 1000);  // the secure monitor reads them
  }
}

TEST_F(Secure, AProcessWithoutCredentialsReceivesNothingAndMovesNoRobot) {
  const auto dir = test_dir("secure_nocreds");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_secure_convoy(g, record, 1, 6.0);
  g.start("monitor", monitor(dir / "monitor.json", 8.0, {}));
  g.start("intruder", intruder(1, 8.0, {}));
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("intruder"), 0) << g.report();
  EXPECT_NE(g.log("intruder").find("done, 0 readers matched"), std::string::npos)
      << g.log("intruder");
  EXPECT_EQ(states_seen(dir / "monitor.json"), 0) << read_file(dir / "monitor.json");
  expect_tracked_unharmed(parse_record(read_file(record)), 1);
}

TEST_F(Secure, Robot2sIdentityCannotWriteRobot3sCommands) {
  const auto dir = test_dir("secure_impostor");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_secure_convoy(g, record, 3, 6.0);
  g.start("impostor", intruder(3, 8.0, secure({"--identity", "follower-2"})));
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  // Access control refuses the writer when it is created.
  EXPECT_EQ(g.exit_code("impostor"), 1) << g.report();
  EXPECT_NE(g.log("impostor").find("create_datawriter failed for topic 'twr/3/cmd'"),
            std::string::npos)
      << g.log("impostor");
  expect_tracked_unharmed(parse_record(read_file(record)), 3);
}

TEST_F(Secure, ACertificateFromAnotherCaIsRejected) {
  const auto dir = test_dir("secure_other_ca");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_secure_convoy(g, record, 1, 6.0);
  g.start("monitor", monitor(dir / "monitor.json", 8.0, secure({}, TWR_TEST_PKI_OTHER)));
  g.start("intruder", intruder(1, 8.0, secure({}, TWR_TEST_PKI_OTHER)));
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("intruder"), 0) << g.report();
  EXPECT_NE(g.log("intruder").find("done, 0 readers matched"), std::string::npos)
      << g.log("intruder");
  EXPECT_EQ(states_seen(dir / "monitor.json"), 0) << read_file(dir / "monitor.json");
  expect_tracked_unharmed(parse_record(read_file(record)), 1);
}

// Read access control: robot 2's identity may not read robot 3's commands (the reader is
// refused when it is created), while the world's identity may.
TEST_F(Secure, AFollowersIdentityCannotReadAnotherRobotsCommands) {
  const auto dir = test_dir("secure_read_other_cmd");
  ProcessGroup g(dir);
  const auto reader = [&](const std::string& identity) {
    auto argv = intruder(3, 0.5, secure({"--read", "--identity", identity}));
    return argv;
  };
  g.start("follower-2-reads", reader("follower-2"));
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
  EXPECT_EQ(g.exit_code("follower-2-reads"), 1) << g.report();
  EXPECT_NE(g.log("follower-2-reads").find("create_datareader failed for topic 'twr/3/cmd'"),
            std::string::npos)
      << g.log("follower-2-reads");
  g.start("world-reads", reader("world"));  // the same reader where it is granted
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
  EXPECT_EQ(g.exit_code("world-reads"), 0) << g.report();
  EXPECT_NE(g.log("world-reads").find("done, 0 writers matched"), std::string::npos)
      << g.log("world-reads");
}

// The governance: besides states and commands, the roster (RUN_ABORTED in one sample stops
// every robot) and the statuses (a robot's, the world's) carry a MAC per receiver, so a
// reader holding a topic's key (the monitor reads them all) cannot forge them; every other
// topic is encrypted and authenticated with the common key.
TEST(SecureBundles, TheRosterAndTheStatusesAreOriginAuthenticated) {
  const std::string g =
      read_file(std::filesystem::path(TWR_TEST_PKI) / "bundles" / "world" / "governance.p7s");
  const auto rule_of = [&](const std::string& expression) {
    const auto at = g.find("<topic_expression>" + expression + "</topic_expression>");
    if (at == std::string::npos) return std::string();
    const auto end = g.find("</topic_rule>", at);
    return g.substr(at, end - at);
  };
  for (const char* expression : {"twr/*/cmd", "twr/*/state", "twr/roster", "twr/*/status"}) {
    SCOPED_TRACE(expression);
    const std::string rule = rule_of(expression);
    ASSERT_FALSE(rule.empty()) << "no rule for " << expression << " in\n" << g;
    EXPECT_NE(rule.find("<metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION<"),
              std::string::npos)
        << rule;
    EXPECT_NE(rule.find("<data_protection_kind>ENCRYPT<"), std::string::npos) << rule;
    // Before the catch-all: the first rule that matches a topic applies.
    EXPECT_LT(g.find("<topic_expression>" + std::string(expression) + "<"),
              g.find("<topic_expression>*</topic_expression>"));
  }
}

// Write access control: the monitor's identity may write no topic at all (commands,
// states, statuses, the roster, the world's status), a follower's neither the roster nor
// the world's status, while the identities that own them may.
TEST_F(Secure, TheMonitorsIdentityCannotWriteAnything) {
  const auto dir = test_dir("secure_monitor_writes");
  ProcessGroup g(dir);
  // A follower's identity may not write the roster either: one sample stops every robot.
  struct Refused {
    std::string identity, kind, topic;
  };
  const std::vector<Refused> refused{{"monitor", "cmd", "twr/1/cmd"},
                                     {"monitor", "state", "twr/1/state"},
                                     {"monitor", "status", "twr/1/status"},
                                     {"monitor", "roster", "twr/roster"},
                                     {"monitor", "world", "twr/world/status"},
                                     {"follower-2", "roster", "twr/roster"},
                                     {"follower-2", "world", "twr/world/status"}};
  for (const Refused& r : refused) {
    SCOPED_TRACE(r.identity + " " + r.kind);
    const std::string name = r.identity + "-writes-" + r.kind;
    g.start(name, intruder(1, 0.3, secure({"--kind", r.kind, "--identity", r.identity})));
    ASSERT_TRUE(g.wait_all(30s)) << g.report();
    EXPECT_EQ(g.exit_code(name), 1) << g.report();
    EXPECT_NE(g.log(name).find("create_datawriter failed for topic '" + r.topic + "'"),
              std::string::npos)
        << g.log(name);
  }
  // The owners can: follower-1 its status, the world the states, the roster and its status.
  for (const auto& [kind, identity] : std::vector<std::pair<std::string, std::string>>{
           {"status", "follower-1"}, {"state", "world"}, {"roster", "world"}, {"world", "world"}}) {
    SCOPED_TRACE(kind);
    const std::string name = identity + "-writes-" + kind;
    g.start(name, intruder(1, 0.3, secure({"--kind", kind, "--identity", identity})));
    ASSERT_TRUE(g.wait_all(30s)) << g.report();
    EXPECT_EQ(g.exit_code(name), 0) << g.report();
  }
}

// make-pki grants follower i the state of robot i - 1 only: a follower told to track
// another robot is refused its reader and exits 1; with a PKI made for that target
// (make-pki --targets 3:1) the same follower gets its reader (and then waits for a
// world, which this test does not start).
TEST_F(Secure, AFollowerTrackingARobotThePkiDoesNotGrantExitsOne) {
  const auto dir = test_dir("secure_ungranted_target");
  const auto pki = dir / "pki";
  ASSERT_EQ(std::system(("'" + std::string(TWR_MAKE_PKI) + "' --targets 3:1 '" + pki.string() +
                         "' 3 > '" + (dir / "make-pki.log").string() + "' 2>&1")
                            .c_str()),
            0)
      << read_file(dir / "make-pki.log");
  ProcessGroup g(dir);
  const auto follower = [&](const std::filesystem::path& bundle) {
    return with_domain({TWR_FOLLOWER_BIN, "--id", "3", "--target", "1", "--start-timeout", "1",
                        "--secure", bundle.string()});
  };
  g.start("default-pki", follower(std::filesystem::path(TWR_TEST_PKI) / "bundles" / "follower-3"));
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
  EXPECT_EQ(g.exit_code("default-pki"), 1) << g.report();
  EXPECT_NE(g.log("default-pki").find("create_datareader failed for topic 'twr/1/state'"),
            std::string::npos)
      << g.log("default-pki");
  g.start("targets-pki", follower(pki / "bundles" / "follower-3"));
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
  EXPECT_EQ(g.log("targets-pki").find("create_datareader failed"), std::string::npos)
      << g.log("targets-pki");
  EXPECT_NE(g.log("targets-pki").find("no state from the world"), std::string::npos)
      << g.log("targets-pki");
}

// The launcher refuses a secure convoy whose PKI does not grant a follower the states it
// tracks (its target's; with re-targeting the chain ahead), naming each, with exit code
// 2 before any child starts.
TEST_F(Secure, TheLauncherRefusesTargetsThePkiDoesNotGrant) {
  const auto dir = test_dir("secure_launch_ungranted");
  const auto yaml = dir / "convoy.yaml";
  std::ofstream(yaml) << "security: " << TWR_TEST_PKI << "\n"
                      << "world: {mode: lockstep, dt: 0.005, duration_s: 1, scenario: line}\n"
                         "followers: {list: [{id: 1}, {id: 2, args: [--on-target-lost, "
                         "retarget]}, {id: 3, target: 1}, {id: 4}]}\n";
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain(), "--out-dir",
                     (dir / "out").string()});
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 2) << g.report();
  const std::string log = g.log("convoy");
  for (const char* gap : {"follower-2 may not read twr/0/state",
                          "follower-3 may not read twr/1/state", "follower-4 has no bundle"}) {
    EXPECT_NE(log.find(gap), std::string::npos) << gap << "\n" << log;
  }
  EXPECT_EQ(log.find("follower-1 may not"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "logs")) << "the launcher started children";
}

// Re-targeting under security (the fault test's convoy: follower 2 is killed at about
// t = 3 s, the world removes robot 2 and the roster gives robot 3 robot 1 to track), each
// process with its bundle of `pki`. Returns when every process has ended.
class SecureRetarget : public Secure {
 protected:
  // The SIGKILLed follower leaves its shared-memory files: remove those nothing uses, as
  // the launcher does after a killed child (and the fault tests).
  void TearDown() override {
    launch::remove_orphaned_segments(shm_before_);
    Secure::TearDown();
  }

  void run(ProcessGroup& g, const std::filesystem::path& pki, const std::filesystem::path& record) {
    const auto own = [&](std::vector<std::string> argv, const std::string& name) {
      // Over UDP (kUdp): follower 2 is SIGKILLed while the others run.
      argv.insert(argv.end(), {"--secure", (pki / "bundles" / name).string()});
      return with_domain(joined(argv, kUdp));
    };
    g.start("world", own({TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line", "--followers",
                          "3", "--rate", "100", "--duration", "10", "--line-spacing", "1",
                          "--remove-after", "1", "--record", record.string()},
                         "world"));
    g.start("leader", own({TWR_LEADER_BIN, "--profile", "circle", "--radius", "4"}, "leader"));
    for (int i = 1; i <= 3; ++i) {
      const std::string name = "follower-" + std::to_string(i);
      std::vector<std::string> f{TWR_FOLLOWER_BIN, "--id", std::to_string(i), "--d0", "1"};
      if (i == 3) f.insert(f.end(), {"--on-target-lost", "retarget"});
      g.start(name, own(f, name));
    }
    ASSERT_TRUE(wait_for_recorded_time(record, 3.0, 60s)) << g.report();
    g.signal("follower-2", SIGKILL);
    ASSERT_TRUE(g.wait_all(60s)) << g.report();
    ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  }
};

// make-pki's default grants follower 3 robot 2's state only: told to track robot 1, its
// new reader is refused and it exits 1.
TEST_F(SecureRetarget, WithoutTheChainGrantedTheFollowerIsRefusedItsNewTargetAndExitsOne) {
  const auto dir = test_dir("secure_retarget_denied");
  ProcessGroup g(dir);
  run(g, TWR_TEST_PKI, dir / "live.csv");
  EXPECT_EQ(g.exit_code("follower-3"), 1) << g.report();
  const std::string log = g.log("follower-3");
  EXPECT_NE(log.find("target 2 left the world: now tracking 1"), std::string::npos) << log;
  EXPECT_NE(log.find("create_datareader failed for topic 'twr/1/state'"), std::string::npos) << log;
}

// With make-pki --retarget 3 follower 3 may read the chain ahead (robots 2, 1, 0): it
// re-targets and tracks robot 1 to the end.
TEST_F(SecureRetarget, WithTheChainGrantedTheFollowerTracksItsNewTarget) {
  const auto dir = test_dir("secure_retarget_granted");
  const auto pki = dir / "pki";
  ASSERT_EQ(std::system(("'" + std::string(TWR_MAKE_PKI) + "' --retarget 3 '" + pki.string() +
                         "' 3 > '" + (dir / "make-pki.log").string() + "' 2>&1")
                            .c_str()),
            0)
      << read_file(dir / "make-pki.log");
  ProcessGroup g(dir);
  const auto record = dir / "live.csv";
  run(g, pki, record);
  EXPECT_EQ(g.exit_code("follower-3"), 0) << g.report();
  EXPECT_NE(g.log("follower-3").find("target 2 left the world: now tracking 1"), std::string::npos)
      << g.log("follower-3");
  const Record rec = parse_record(read_file(record));
  const auto& r3 = rec.robots.at(3);
  ASSERT_GT(r3.size(), 100u);
  EXPECT_GT(std::abs(r3.back().u), 0.5);  // moving on behind robot 1
}

}  // namespace
}  // namespace twr::test
