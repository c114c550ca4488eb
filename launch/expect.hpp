#pragma once
// Expectations: checks on what a convoy run measures (launch/summary.hpp), from the launch
// file's `expect:` section and `--expect KEY<OP>VALUE` flags; `twr-convoy test` evaluates
// them, prints a pass/fail table, writes JUnit XML and exits kExitExpectationFailed when
// one does not hold. Every key is one row of expectation_keys(), from which the parser,
// the checks and the docs' table (`twr-convoy test --keys`) come.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "launch/summary.hpp"

namespace YAML {
class Node;
}

namespace twr::launch {

/// `twr-convoy test`: the run completed and an expectation did not hold (or a during-run
/// gate stopped it). 1 stays "the run itself failed", 2 "a bad configuration".
inline constexpr int kExitExpectationFailed = 3;

enum class Bound { kAtMost, kAtLeast, kTrue };
/// Which robots a check applies to when the expectation does not say.
enum class RobotsDefault { kAll, kFollowers, kRun };

struct ExpectKey {
  std::string_view key;
  Bound bound;
  bool integer;   ///< an integer limit (counts)
  double lo, hi;  ///< the limit's range, inclusive ...
  bool lo_open;   ///< ... except lo when set (> lo)
  RobotsDefault robots;
  bool during;  ///< can be checked while the run goes (during: true)
  std::string_view unit;
  std::string_view help;
};

/// The table of expectation keys.
std::span<const ExpectKey> expectation_keys();
/// The row of `key`, or nullptr.
const ExpectKey* find_expectation_key(std::string_view key);

struct RobotSelection {
  enum class Kind { kDefault, kAll, kFollowers, kList } kind = Kind::kDefault;
  std::vector<int> ids;  ///< kList
};

struct Expectation {
  const ExpectKey* key = nullptr;
  double limit = 0.0;  ///< 1 for kTrue
  RobotSelection robots;
  bool during = false;
  std::string where;  ///< "file:line:col: " or "--expect 'TEXT': ", for messages
  /// "max_error_m <= 0.05", "no_child_failed".
  std::string text() const;
};

/// Reads the launch file's `expect:` node (a map of key to a limit, or to a map with
/// max/min, robots and during, or to a list of such maps). Throws std::invalid_argument
/// "file:line:col: ..." naming the key and the allowed keys or values.
std::vector<Expectation> read_expectations(const YAML::Node& node, const std::string& file);

/// Parses one `--expect KEY[ROBOTS]<OP>VALUE[@during]` (ROBOTS: all, followers or ids
/// "1,3"; OP <= for an upper bound, >= for a lower one, = for no_child_failed=true).
/// Throws std::invalid_argument naming the flag's text.
Expectation parse_expect_flag(const std::string& text);

/// Checks the robot ids the expectations name against the convoy's (0 and `follower_ids`).
void check_expectation_robots(const std::vector<Expectation>& e,
                              const std::vector<int>& follower_ids);

/// A during-run gate's first violation.
struct GateViolation {
  std::size_t expectation = 0;  ///< index into the expectations
  double t = 0.0;               ///< sim time [s]
  int robot = 0, other = 0;     ///< the robot, and the one it came too close to
  double measured = 0.0;
  std::string describe(const std::vector<Expectation>& e) const;
};

/// How the run went, beside what it measured.
struct RunOutcome {
  std::vector<std::string> failed_children;  ///< "follower-2 exited with status 1 ..."
  std::optional<GateViolation> gate;
};

struct CheckResult {
  std::string name;  ///< "max_error_m <= 0.05"
  std::string key;
  int robot = -1;  ///< -1: the run as a whole
  bool passed = false;
  double measured = kNotMeasured;
  double limit = 0.0;
  std::string message;  ///< "robot 1: max_error_m 0.0713 m, limit <= 0.05 m"
};

/// One result per expectation and robot it applies to.
std::vector<CheckResult> evaluate(const std::vector<Expectation>& e, const RunMeasures& m,
                                  const RunOutcome& o);

/// The pass/fail table.
std::string results_table(const std::vector<CheckResult>& r);

/// JUnit XML (the Ant/Jenkins schema GitLab, Jenkins and GitHub reporters read): one
/// testsuite `suite`, one testcase per result, a <failure> with the figures for each that
/// failed; `time_s` the run's wall time.
std::string junit_xml(const std::vector<CheckResult>& r, const std::string& suite, double time_s);

/// The keys as a Markdown table (docs/testing-convoys.md is checked against it).
std::string keys_markdown();

}  // namespace twr::launch
