// Expectations: the launch file's expect: section and --expect flags (bad ones name the
// file, line and column or the flag), each kind of check against measured figures, the
// pass/fail table, JUnit XML checked by xmllint against tests/launch/junit.xsd, the
// during-run gate on a recording being written, and the docs' key table.

#include "launch/expect.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "launch/gate.hpp"
#include "launch/launch_config.hpp"

namespace twr::launch {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("twr_expect_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fresh_dir(name) / "convoy.yaml";
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::string& name, const std::string& text) {
  const fs::path p = write(name, text);
  try {
    validate(read_launch_file(p.string()));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

std::string flag_error(const std::string& text) {
  try {
    parse_expect_flag(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// A leader (0), follower 1 behind it, follower 2 behind 1, with every figure set.
RunMeasures measures() {
  RunMeasures m;
  m.monitor_report = true;
  m.realtime_columns = true;
  for (int id = 0; id < 3; ++id) {
    RobotMeasures r;
    r.id = id;
    r.target = id - 1;
    r.rows = 1000;
    r.nearest_m = 0.8 - 0.1 * id;
    r.late_steps = 10.0 * id;
    r.deadline_misses = id;
    r.dropped_samples = 0;
    r.state_hop = {100, 400, 900};
    r.cmd_hop = {80, 300, 700};
    r.loop = {300, 900, 2000};
    if (id > 0) {
      r.converged_at_s = 3.0 * id;
      r.max_error_m = 0.02 * id;
      r.rms_error_m = 0.01 * id;
      r.final_error_m = 0.001;
    }
    if (id == 2) r.string_ratio = 1.2;
    m.robots.push_back(r);
  }
  return m;
}

std::vector<CheckResult> check(const std::string& flag, const RunMeasures& m = measures(),
                               const RunOutcome& o = {}) {
  return evaluate({parse_expect_flag(flag)}, m, o);
}

// ---- each kind of check ----

TEST(Expect, ConvergedWithinIsPerFollowerAndNamesTheFigure) {
  const auto r = check("converged_within_s<=4");
  ASSERT_EQ(r.size(), 2u);  // the followers by default
  EXPECT_TRUE(r[0].passed);
  EXPECT_EQ(r[1].robot, 2);
  EXPECT_FALSE(r[1].passed);
  EXPECT_EQ(r[1].message, "robot 2: converged_within_s 6 s, limit <= 4 s");
}

TEST(Expect, AFollowerThatNeverConvergedFailsEveryErrorCheck) {
  RunMeasures m = measures();
  m.robots[1].converged_at_s = m.robots[1].max_error_m = m.robots[1].rms_error_m = kNotMeasured;
  m.robots[1].final_error_m = 1.43;
  for (const char* f : {"converged_within_s<=100", "max_error_m<=10", "rms_error_m<=10"}) {
    const auto r = check(f, m);
    ASSERT_EQ(r.size(), 2u) << f;
    EXPECT_FALSE(r[0].passed) << f;
    EXPECT_THAT(r[0].message, HasSubstr("never converged (|e| at the end 1.43 m)")) << f;
  }
}

TEST(Expect, MaxAndRmsErrorAfterConvergence) {
  auto r = check("max_error_m<=0.03");
  EXPECT_TRUE(r[0].passed);
  EXPECT_FALSE(r[1].passed);
  EXPECT_EQ(r[1].measured, 0.04);
  r = check("rms_error_m[2]<=0.03");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].passed);
}

TEST(Expect, ClosestApproachIsALowerBoundOverAllRobots) {
  const auto r = check("closest_approach_m>=0.65");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_TRUE(r[0].passed);
  EXPECT_TRUE(r[1].passed);
  EXPECT_FALSE(r[2].passed);
  EXPECT_EQ(r[2].message, "robot 2: closest_approach_m 0.6 m, limit >= 0.65 m");
}

TEST(Expect, LateStepRateNeedsTheRealTimeColumns) {
  auto r = check("late_step_rate<=0.015");
  EXPECT_TRUE(r[1].passed);   // 10 of 1000
  EXPECT_FALSE(r[2].passed);  // 20 of 1000
  RunMeasures lockstep = measures();
  for (auto& robot : lockstep.robots) robot.late_steps = kNotMeasured;
  r = check("late_step_rate<=1", lockstep);
  EXPECT_FALSE(r[0].passed);
  EXPECT_THAT(r[0].message, HasSubstr("no late column"));
}

TEST(Expect, DeadlineMissesAndDroppedSamplesAreCounts) {
  auto r = check("deadline_misses<=1");
  EXPECT_TRUE(r[1].passed);
  EXPECT_FALSE(r[2].passed);
  RunMeasures m = measures();
  m.robots[0].dropped_samples = 3;
  r = check("dropped_samples<=0", m);
  EXPECT_FALSE(r[0].passed);
  EXPECT_TRUE(r[1].passed);
  m.monitor_report = false;
  m.robots[1].dropped_samples = kNotMeasured;
  r = check("dropped_samples[1]<=0", m);
  EXPECT_THAT(r[0].message, HasSubstr("no monitor report"));
}

TEST(Expect, LatencyPercentilesOfEachHop) {
  const std::vector<std::pair<std::string, bool>> cases{
      {"state_hop_p50_us<=100", true}, {"state_hop_p99_us<=399", false},
      {"state_hop_max_us<=900", true}, {"cmd_hop_p50_us<=79", false},
      {"cmd_hop_p99_us<=300", true},   {"cmd_hop_max_us<=699", false},
      {"loop_p50_us<=300", true},      {"loop_p99_us<=899", false},
      {"loop_max_us<=2000", true}};
  for (const auto& [flag, pass] : cases) {
    const auto r = check(flag);
    ASSERT_EQ(r.size(), 3u) << flag;
    EXPECT_EQ(r[1].passed, pass) << flag << ": " << r[1].message;
  }
}

TEST(Expect, StringRatioIsForFollowersBehindAFollower) {
  const auto r = check("string_ratio<=1.1");
  ASSERT_EQ(r.size(), 1u);  // follower 1 tracks the leader: no ratio, left out
  EXPECT_EQ(r[0].robot, 2);
  EXPECT_FALSE(r[0].passed);
  const auto listed = check("string_ratio[1]<=1.1");
  ASSERT_EQ(listed.size(), 1u);  // named: it must be measured
  EXPECT_FALSE(listed[0].passed);
}

TEST(Expect, NoChildFailedNamesTheChildren) {
  auto r = check("no_child_failed=true");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].passed);
  EXPECT_EQ(r[0].robot, -1);
  r = check("no_child_failed=true", measures(), {{"follower-2 exited with status 1"}, {}});
  EXPECT_FALSE(r[0].passed);
  EXPECT_EQ(r[0].message, "follower-2 exited with status 1");
}

TEST(Expect, AGateViolationIsReportedWithItsTimeAndRobots) {
  const std::vector<Expectation> e{parse_expect_flag("closest_approach_m>=0.3@during")};
  const GateViolation v{0, 4.25, 2, 1, 0.27};
  const auto r = evaluate(e, measures(), {{}, v});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_FALSE(r[2].passed);
  EXPECT_THAT(r[2].message, HasSubstr("0.27 m at sim time 4.25 s (with robot 1)"));
  EXPECT_EQ(v.describe(e),
            "closest_approach_m >= 0.3 (during) failed during the run: robot 2 came within 0.270 m "
            "of robot 1 at "
            "sim time 4.250 s");
}

// ---- the launch file and the flags ----

TEST(Expect, TheLaunchFilesExpectSection) {
  const fs::path p = write("section", R"(followers: {count: 3}
expect:
  converged_within_s: 15
  max_error_m: {max: 0.05, robots: [1, 3]}
  closest_approach_m: {min: 0.3, during: true}
  loop_p99_us:
    - {max: 5000, robots: followers}
    - {max: 9000, robots: all}
  no_child_failed: true
)");
  const LaunchConfig c = read_launch_file(p.string());
  validate(c);
  ASSERT_EQ(c.expectations.size(), 6u);
  EXPECT_EQ(c.expectations[0].text(), "converged_within_s <= 15");
  EXPECT_EQ(c.expectations[1].robots.ids, (std::vector<int>{1, 3}));
  EXPECT_TRUE(c.expectations[2].during);
  EXPECT_EQ(c.expectations[2].text(), "closest_approach_m >= 0.3 (during)");
  EXPECT_EQ(c.expectations[4].robots.kind, RobotSelection::Kind::kAll);
  EXPECT_EQ(c.expectations[5].text(), "no_child_failed");
  EXPECT_THAT(c.expectations[1].where, HasSubstr("convoy.yaml:4:16: "));
}

TEST(Expect, BadExpectationsAreConfigErrorsWithFileLineAndColumn) {
  EXPECT_THAT(
      error_of("unknown", "expect:\n  max_eror_m: 0.1\n"),
      HasSubstr(
          "convoy.yaml:2:3: unknown key 'max_eror_m' in expect (allowed: converged_within_s,"));
  EXPECT_THAT(
      error_of("negative", "expect:\n  max_error_m: -1\n"),
      HasSubstr(
          "convoy.yaml:2:16: expect.max_error_m must be a number > 0 and <= 1e+06 (got '-1')"));
  EXPECT_THAT(error_of("rate", "expect:\n  late_step_rate: 2\n"),
              HasSubstr(":2:19: expect.late_step_rate must be a number >= 0 and <= 1 (got '2')"));
  EXPECT_THAT(error_of("count", "expect:\n  deadline_misses: 0.5\n"),
              HasSubstr("deadline_misses must be an integer >= 0"));
  EXPECT_THAT(
      error_of("text", "expect:\n  max_error_m: small\n"),
      HasSubstr(":2:16: expect.max_error_m must be a number > 0 and <= 1e+06 (got 'small')"));
  EXPECT_THAT(error_of("bound", "expect:\n  max_error_m: {min: 0.1}\n"),
              HasSubstr(":2:17: unknown key 'min' in expect.max_error_m (allowed: max, robots)"));
  EXPECT_THAT(error_of("during", "expect:\n  max_error_m: {max: 0.1, during: true}\n"),
              HasSubstr("expect.max_error_m cannot be checked during the run"));
  EXPECT_THAT(
      error_of("robot",
               "followers: {count: 2}\nexpect:\n  max_error_m: {max: 0.1, robots: [1, 7]}\n"),
      HasSubstr("convoy.yaml:3:16: max_error_m: robot 7 is not in the convoy (ids: 0, 1, 2)"));
  EXPECT_THAT(
      error_of("robots", "expect:\n  max_error_m: {max: 0.1, robots: some}\n"),
      HasSubstr(
          "expect.max_error_m.robots must be all, followers or a list of robot ids (got 'some')"));
  EXPECT_THAT(error_of("child", "expect:\n  no_child_failed: false\n"),
              HasSubstr(":2:20: expect.no_child_failed must be true (got 'false')"));
  EXPECT_THAT(error_of("nomax", "expect:\n  max_error_m: {robots: all}\n"),
              HasSubstr("expect.max_error_m needs max"));
  EXPECT_THAT(error_of("list", "expect: [1]\n"),
              HasSubstr(":1:9: expect must be a map of expectation keys"));
}

TEST(Expect, TheExpectFlag) {
  const Expectation e = parse_expect_flag("max_error_m[1,3]<=0.05");
  EXPECT_EQ(e.text(), "max_error_m <= 0.05");
  EXPECT_EQ(e.robots.ids, (std::vector<int>{1, 3}));
  EXPECT_EQ(parse_expect_flag("closest_approach_m[followers]>=0.3@during").robots.kind,
            RobotSelection::Kind::kFollowers);
  EXPECT_EQ(flag_error("max_error_m>=0.05"),
            "--expect 'max_error_m>=0.05': max_error_m is an upper bound: use <=");
  EXPECT_EQ(flag_error("closest_approach_m<=1"),
            "--expect 'closest_approach_m<=1': closest_approach_m is a lower bound: use >=");
  EXPECT_THAT(flag_error("speed<=1"),
              HasSubstr("--expect 'speed<=1': unknown key 'speed' (allowed: "));
  EXPECT_EQ(flag_error("max_error_m<=0"),
            "--expect 'max_error_m<=0': max_error_m must be a number > 0 and <= 1e+06 (got '0')");
  EXPECT_EQ(flag_error("max_error_m<=x"),
            "--expect 'max_error_m<=x': max_error_m must be a number > 0 and <= 1e+06 (got 'x')");
  EXPECT_THAT(flag_error("max_error_m<=1@during"), HasSubstr("cannot be checked during the run"));
  EXPECT_THAT(flag_error("no_child_failed[1]=true"),
              HasSubstr("applies to the run, not to robots"));
  EXPECT_THAT(flag_error("max_error_m"), HasSubstr("must be KEY<=VALUE"));
}

// ---- the table and the JUnit XML ----

TEST(Expect, TheTableShowsMeasuredAgainstLimit) {
  const std::string t = results_table(check("max_error_m<=0.03"));
  EXPECT_THAT(t, HasSubstr("max_error_m <= 0.03"));
  EXPECT_THAT(t, HasSubstr("0.04         0.03  FAIL"));
  EXPECT_THAT(t, HasSubstr("1 of 2 expectations hold, 1 failed"));
}

TEST(Expect, JunitXmlIsValidAgainstTheJunitSchema) {
  if (std::system("command -v xmllint >/dev/null") != 0) {
    FAIL() << "xmllint is missing: scripts/install-deps installs libxml2-utils";
  }
  std::vector<CheckResult> r = check("max_error_m<=0.03");
  r.push_back({"odd <&\"'> name", "x", -1, false, 1, 2, "a message with <&\"'> in it"});
  const std::string xml = junit_xml(r, "convoy.yaml", 12.5);
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"convoy.yaml\" tests=\"3\" failures=\"2\""));
  EXPECT_THAT(xml, HasSubstr("name=\"max_error_m &lt;= 0.03 [robot 2]\""));
  EXPECT_THAT(xml,
              HasSubstr("<failure message=\"robot 2: max_error_m 0.04 m, limit &lt;= 0.03 m\""));
  const fs::path dir = fresh_dir("junit");
  std::ofstream(dir / "results.xml") << xml;
  const std::string cmd = "xmllint --noout --schema '" + std::string(TWR_JUNIT_XSD) + "' '" +
                          (dir / "results.xml").string() + "' 2>'" +
                          (dir / "xmllint.txt").string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_all(dir / "xmllint.txt") << xml;
  // The schema is not one that passes anything: a testcase without a classname fails it.
  std::ofstream(dir / "bad.xml")
      << "<testsuites><testsuite name=\"a\" tests=\"1\"><testcase name=\"b\"/>"
         "</testsuite></testsuites>\n";
  const std::string bad = "xmllint --noout --schema '" + std::string(TWR_JUNIT_XSD) + "' '" +
                          (dir / "bad.xml").string() + "' 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

TEST(Expect, TheDocsCarryTheKeyTable) {
  const std::string doc = read_all(fs::path(TWR_DOCS_DIR) / "testing-convoys.md");
  EXPECT_NE(doc.find(keys_markdown()), std::string::npos)
      << "docs/testing-convoys.md lacks this table (paste `twr-convoy test --keys`):\n"
      << keys_markdown();
}

// ---- the during-run gate ----

TEST(Gate, FollowsARecordingAsItIsWrittenAndStopsAtTheFirstViolation) {
  const fs::path dir = fresh_dir("gate");
  const fs::path csv = dir / "world.csv";
  const std::vector<Expectation> e{parse_expect_flag("max_error_m<=1"),
                                   parse_expect_flag("closest_approach_m>=0.3@during")};
  RecordingWatch watch(csv.string(), e);
  EXPECT_FALSE(watch.poll());  // no file yet
  std::ofstream out(csv);
  out << "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e\n0,0,,0,0,0,0,0,,,\n0,1,0,-0.5,0,0,0,0,0,0,0\n";
  out << "0.01,0,,0.01,0,0,1,0,,,\n0.01,1,0,-0.4";  // a row cut mid-write
  out.flush();
  EXPECT_FALSE(watch.poll());
  EXPECT_EQ(watch.last_step_t(), 0.0);
  out << ",0,0,0,0,0,0,0\n0.02,0,,0.02,0,0,1,0,,,\n0.02,1,0,-0.26,0,0,0,0,0,0,0\n0.03,0,,0.03,0,0,"
         "1,0,,,\n";
  out.flush();
  const auto v = watch.poll();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->expectation, 1u);
  EXPECT_EQ(v->t, 0.02);
  EXPECT_EQ(v->robot, 0);
  EXPECT_EQ(v->other, 1);
  EXPECT_NEAR(v->measured, 0.28, 1e-12);
  EXPECT_FALSE(watch.poll());  // once
}

}  // namespace
}  // namespace twr::launch
