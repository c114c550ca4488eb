#pragma once
// The launch file's schema: one row per key (launch/schema.cpp). From the table come the
// keys each map of the file allows, the reader's type and range checks and their
// messages, validate()'s range checks, the twr-convoy flags that override a key, and the
// Markdown table of docs/launch.md (`twr-convoy schema`). Only the `expect:` section has
// a table of its own (launch/expect.hpp).

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace twr::launch {

struct LaunchConfig;
enum class Restart;

enum class KeyType { kInt, kNumber, kBool, kText, kChoice, kList, kMap };

/// One key of the launch file. A row with a field is read, checked and overridden by
/// flags through it; a `custom` row is read by read_launch_file's own code (paths relative
/// to the file, keys that depend on each other) but still checked by the row.
struct SchemaKey {
  std::string_view path;  ///< "world.rate_hz"; "followers.list[].id" for a list's entries
  KeyType type = KeyType::kText;
  /// kInt / kNumber: the range [lo, hi], each end open when set. `nonzero`: any finite
  /// number but 0 (the range is then unused).
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false, nonzero = false;
  std::span<const std::string_view> values{};  ///< kChoice: the allowed values
  /// kText: the value's form when it has one ("A.B.C.D:PORT"), and its check.
  std::string_view form{};
  bool (*valid)(std::string_view) = nullptr;
  std::string_view unit{};   ///< shown after a bounded range: "Hz", "s"
  std::string_view whose{};  ///< the child's range it shares: "twr-sim's --rate range"
  std::string_view flag{};   ///< the twr-convoy run/test flag that overrides it
  std::string_view def{};    ///< the default as shown, where no field holds it
  std::string_view help;
  bool custom = false;  ///< read by read_launch_file's own code
  // Where the value lives in LaunchConfig (at most one).
  int& (*int_field)(LaunchConfig&) = nullptr;
  double& (*number_field)(LaunchConfig&) = nullptr;
  bool& (*bool_field)(LaunchConfig&) = nullptr;
  std::string& (*text_field)(LaunchConfig&) = nullptr;
  std::vector<std::string>& (*list_field)(LaunchConfig&) = nullptr;
  Restart& (*restart_field)(LaunchConfig&) = nullptr;
};

/// The table, in the order the file's keys are listed in messages and in the docs.
std::span<const SchemaKey> schema_keys();
/// The row of `path`; throws std::logic_error for a path the table does not have.
const SchemaKey& schema_key(std::string_view path);
/// The keys a map allows: its rows' last path parts ("" for the top level, "world",
/// "followers.list[]").
std::vector<std::string_view> keys_of(std::string_view section);

/// The range in words: "> 0", "in 1..250", ">= 0 and < 100", "> 0 and <= 3600 s" (a
/// bounded range with its unit), "nonzero"; with the child it comes from, if any.
std::string range_text(const SchemaKey& k);
/// What a value of the key must be, as the reader says it: "a number > 0", "an integer in
/// 0..232", "one of line, paper", "true or false", "A.B.C.D:PORT".
std::string expected_text(const SchemaKey& k);
/// Whether a number lies in the key's range (finite; a whole number for kInt).
bool in_range(const SchemaKey& k, double v);
/// The key's default as the docs show it (from LaunchConfig{} where the row has a field).
std::string default_text(const SchemaKey& k);

/// The schema as a Markdown table (docs/launch.md is checked against it).
std::string schema_markdown();

}  // namespace twr::launch
