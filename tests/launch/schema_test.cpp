// The launch schema's table (launch/schema.cpp): every row documented, defaulted within
// its range and enforced at its ends; docs/launch.md's copy of the table; and each child's
// argv builder read back by the child's own parser setup.
#include "launch/schema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "launch/launch_config.hpp"
#include "monitor/monitor_flags.hpp"
#include "robot/robot_flags.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/sim_flags.hpp"
#include "tests/launch/temp_file.hpp"

namespace twr::launch {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool numeric(const SchemaKey& k) { return k.type == KeyType::kInt || k.type == KeyType::kNumber; }
bool bounded(double v) { return v > -1e308 && v < 1e308 && v != std::numeric_limits<int>::max(); }

/// A launch file that sets the key `path` to `value` (flow style), and the field's name
/// as messages give it: "followers.list[].rate_hz" -> "followers.list[0].rate_hz".
std::pair<std::string, std::string> file_setting(std::string_view path, const std::string& value) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  std::string text = parts.back() + ": " + value;
  for (std::size_t i = parts.size() - 1; i-- > 0;) {
    if (parts[i].ends_with("[]")) {
      // An entry of a list: it needs an id (unless the key is the id).
      text = parts[i].substr(0, parts[i].size() - 2) + ": [{" +
             (parts.back() == "id" ? "" : "id: 1, ") + text + "}]";
    } else {
      text = parts[i] + ": {" + text + "}";
    }
  }
  std::string field(path);
  if (const std::size_t at = field.find("[]"); at != std::string::npos) field.replace(at, 2, "[0]");
  return {text + "\n", field};
}

std::string text_of(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// --- The table -------------------------------------------------------------------------

TEST(LaunchSchema, EveryKeyHasHelpAndADefaultInItsRange) {
  ASSERT_GE(schema_keys().size(), 40u);
  for (const SchemaKey& k : schema_keys()) {
    SCOPED_TRACE(std::string(k.path));
    EXPECT_FALSE(k.help.empty());
    const std::string def = default_text(k);
    EXPECT_FALSE(def.empty());
    if (!numeric(k)) continue;
    double v = 0;
    LaunchConfig defaults;
    if (k.int_field) {
      v = k.int_field(defaults);
    } else if (k.number_field) {
      v = k.number_field(defaults);
    } else if (std::from_chars(def.data(), def.data() + def.size(), v).ec != std::errc{}) {
      continue;  // "required", "id - 1", "every state": no number
    }
    EXPECT_TRUE(in_range(k, v)) << "default " << def << " outside " << range_text(k);
  }
}

TEST(LaunchSchema, PathsAreUniqueAndEachMapIsARow) {
  std::set<std::string_view> seen;
  for (const SchemaKey& k : schema_keys()) {
    EXPECT_TRUE(seen.insert(k.path).second) << k.path;
    const std::size_t dot = k.path.rfind('.');
    if (dot == std::string_view::npos) continue;
    std::string_view map = k.path.substr(0, dot);
    if (map.ends_with("[]")) map.remove_suffix(2);
    EXPECT_TRUE(seen.count(map)) << k.path << ": its map " << map << " has no row before it";
  }
  EXPECT_EQ(keys_of("world"),
            (std::vector<std::string_view>{"mode", "rate_hz", "dt", "duration_s", "scenario",
                                           "line_spacing_m", "state_batch", "args", "restart", "runner"}));
}

TEST(LaunchSchema, AValueJustOutsideARangeIsRefusedNamingTheKey) {
  int probed = 0;
  for (const SchemaKey& k : schema_keys()) {
    if (!numeric(k) || k.nonzero) continue;
    std::vector<std::pair<double, bool>> values;  // value, accepted
    if (bounded(k.lo))
      values.insert(values.end(),
                    {{k.lo_open ? k.lo : k.lo - 1, false}, {k.lo_open ? k.lo + 1 : k.lo, true}});
    if (bounded(k.hi))
      values.insert(values.end(),
                    {{k.hi_open ? k.hi : k.hi + 1, false}, {k.hi_open ? k.hi - 1 : k.hi, true}});
    for (const auto& [v, accepted] : values) {
      const auto [text, field] = file_setting(k.path, text_of(v));
      SCOPED_TRACE(text);
      const std::string path = write_temp("range.yaml", text);
      if (accepted) {
        EXPECT_NO_THROW(read_launch_file(path));
        continue;
      }
      ++probed;
      try {
        read_launch_file(path);
        ADD_FAILURE() << "accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr(field + " must be " + expected_text(k) + " (got " +
                                        text_of(v) + ")"));
      }
    }
  }
  EXPECT_GE(probed, 15);
}

TEST(LaunchSchema, ValidateChecksTheSameRanges) {
  LaunchConfig c;
  c.rate_hz = sim::kMaxRateHz + 1;  // twr-sim's own --rate bound
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = LaunchConfig{};
  c.domain = cli::kMaxDomain + 1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = LaunchConfig{};
  c.impairment.loss_pct = 100;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

TEST(LaunchSchema, TheDocsCarryTheTable) {
  const std::string doc = read_all(fs::path(TWR_DOCS_DIR) / "launch.md");
  const std::string begin = "<!-- twr-convoy schema: begin -->\n",
                    end = "<!-- twr-convoy schema: end -->";
  const std::size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << "docs/launch.md has no " << begin;
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), schema_markdown())
      << "docs/launch.md's schema block differs from `twr-convoy schema`; paste its output between "
         "the markers";
}

// --- Each child's argv, read back by the child's own parser ------------------------------

template <class Flags>
Flags parse(void (*add)(CLI::App&, Flags&), const std::vector<std::string>& args) {
  CLI::App app;
  Flags f;
  add(app, f);
  std::vector<const char*> argv{"child"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return f;
}

cli::DdsFlags some_dds() {
  const fs::path pki = fs::path(::testing::TempDir()) / "schema_bundle";
  fs::create_directories(pki);
  std::ofstream(pki / "cert.pem") << "x";
  cli::DdsFlags d;
  d.domain = 149;
  d.transport = "udp-loopback";
  d.max_peers = 60;
  d.discovery_server = "127.0.0.1:11811";
  d.secure = pki.string();
  return d;
}

TEST(ChildArgs, TheWorldsFlagsReadBackAsTheOptions) {
  sim::SimOptions realtime;
  realtime.rate = 1000.0 / 3.0;  // no short decimal form
  realtime.scenario = "line";
  realtime.followers = 7;
  realtime.robots_file = write_temp("robots.yaml", "robots: []\n");
  realtime.duration = 12.5;
  realtime.monitors = 1;
  realtime.record = "out/world.csv";
  realtime.dds = some_dds();
  realtime.start_timeout = 150.0;  // a large convoy's (launch/discovery.hpp)
  realtime.silence_timeout = 25.0;
  realtime.state_batch = true;
  EXPECT_EQ(sim::sim_options_of(parse(sim::add_sim_flags, sim::sim_args(realtime))), realtime);
  sim::SimOptions lockstep;
  lockstep.lockstep = true;
  lockstep.dt = 0.002;
  lockstep.followers = 3;
  EXPECT_EQ(sim::sim_options_of(parse(sim::add_sim_flags, sim::sim_args(lockstep))), lockstep);
}

TEST(ChildArgs, TheLeadersFlagsReadBackAsTheOptions) {
  robot::LeaderOptions o{
      "waypoints", 0.8,           -2.5, write_temp("points.yaml", "points: [[1, 0]]\n"),
      some_dds(),  {150.0, 25.0}, true};
  EXPECT_EQ(robot::leader_options_of(parse(robot::add_leader_flags, robot::leader_args(o))), o);
  const robot::LeaderOptions plain;
  EXPECT_EQ(robot::leader_options_of(parse(robot::add_leader_flags, robot::leader_args(plain))),
            plain);
}

TEST(ChildArgs, AFollowersFlagsReadBackAsTheOptions) {
  robot::FollowerOptions o;
  o.id = 4;
  o.target = 2;
  o.controller = "3b";
  o.gap_s = 0.8;
  o.d0 = 0.3;
  o.rate = 50;
  o.impairment = {0.05, 0.01, 12.5, 7, true};
  o.dds = some_dds();
  o.wait = {150.0, 25.0};
  o.state_batch = true;
  EXPECT_EQ(robot::follower_options_of(parse(robot::add_follower_flags, robot::follower_args(o))),
            o);
  robot::FollowerOptions plain;  // no target, no rate, no impairment: none passed
  EXPECT_EQ(
      robot::follower_options_of(parse(robot::add_follower_flags, robot::follower_args(plain))),
      plain);
}

TEST(ChildArgs, TheMonitorsFlagsReadBackAsTheOptions) {
  monitor::MonitorOptions o{true, true, "m.json", "s.csv", "r.mcap", some_dds(), true};
  monitor::MonitorFlags parsed = parse(monitor::add_monitor_flags, monitor::monitor_args(o));
  EXPECT_EQ(monitor::monitor_options_of(parsed), o);
  monitor::MonitorOptions dashboard{false, false, "m.json", "", "r.mcap", {}};
  EXPECT_EQ(monitor::monitor_options_of(
                parse(monitor::add_monitor_flags, monitor::monitor_args(dashboard))),
            dashboard);
}

}  // namespace
}  // namespace twr::launch
