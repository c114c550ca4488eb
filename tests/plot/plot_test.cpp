// twr-plot: the CSV readers, percentiles, and the command on a real offline recording.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "plot/csv.hpp"
#include "plot/latency.hpp"
#include "plot/recording.hpp"

namespace twr::plot {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "twr_plot_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string what_of(void (*f)(const std::string&), const std::string& path) {
  try {
    f(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}

void read_rec(const std::string& p) { read_recording(p); }
void read_lat(const std::string& p) { read_latency(p); }

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

// Runs a shell command line, collecting its output.
Outcome run(const std::string& command) {
  Outcome o;
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) o.output.append(buf.data(), n);
  const int status = ::pclose(p);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

std::string plot_cmd(const std::string& args) { return std::string(TWR_PLOT_BIN) + " " + args; }

const char* kHeader = "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e";

TEST(SplitFields, KeepsEmptyFieldsAndDropsCarriageReturn) {
  EXPECT_THAT(split_fields("a,,b\r"), ::testing::ElementsAre("a", "", "b"));
  EXPECT_THAT(split_fields(""), ::testing::ElementsAre(""));
  EXPECT_THAT(split_fields("0,0,,1,"), ::testing::ElementsAre("0", "0", "", "1", ""));
}

TEST(Percentiles, NearestRank) {
  // Given 1..100, p50 is the 50th smallest (50), p99 the 99th (99), max 100.
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.n, 100u);
  EXPECT_NEAR(p.p50, 50.0, 1e-12);
  EXPECT_NEAR(p.p99, 99.0, 1e-12);
  EXPECT_NEAR(p.max, 100.0, 1e-12);
  // One sample is every percentile; none gives zeros.
  EXPECT_NEAR(percentiles({7.0}).p99, 7.0, 1e-12);
  EXPECT_EQ(percentiles({}).n, 0u);
}

TEST(ReadRecording, SplitsRowsByRobotWithoutAssumingTheCount) {
  // Given three steps of a leader (0) and robots 4 -> 0 and 9 -> 4, in that order.
  std::string text = std::string(kHeader) + "\n";
  for (int k = 0; k < 3; ++k) {
    const std::string t = std::to_string(0.5 * k);
    text += t + ",0,,1,2,0.5,1,0,,,\n";
    text += t + ",4,0,0,2,0.5,1,0,0.3,0.4,0.1\n";
    text += t + ",9,4,-1,2,0.5,1,0,0.6,-0.8,0\n";
  }
  const Recording r = read_recording(write_temp("three.csv", text));
  ASSERT_EQ(r.robots.size(), 3u);
  EXPECT_EQ(r.robots[0].id, 0);
  EXPECT_EQ(r.robots[0].target, -1);
  EXPECT_EQ(r.robots[2].id, 9);
  EXPECT_EQ(r.robots[2].target, 4);
  ASSERT_EQ(r.robots[1].samples.size(), 3u);
  EXPECT_NEAR(r.robots[1].samples[2].t, 1.0, 1e-12);
  EXPECT_NEAR(r.robots[2].samples[0].y_e, -0.8, 1e-12);
  EXPECT_TRUE(std::isnan(r.robots[0].samples[0].x_e));  // the leader has no error
  EXPECT_TRUE(r.extra_columns.empty());
}

TEST(ReadRecording, AcceptsTheRealTimeColumns) {
  const std::string text = std::string(kHeader) +
                           ",answered_seq,late,braking\n0,0,,0,0,0,0,0,,,,0,0,0\n"
                           "0,1,0,-1,0,0,0,0,1,0,0,0,0,1\n";
  const Recording r = read_recording(write_temp("rt.csv", text));
  ASSERT_EQ(r.robots.size(), 2u);
  EXPECT_THAT(r.extra_columns, ::testing::ElementsAre("answered_seq", "late", "braking"));
}

TEST(ReadRecording, NamesWhatIsWrong) {
  const std::string missing = ::testing::TempDir() + "twr_plot_no_such.csv";
  EXPECT_THAT(what_of(read_rec, missing), HasSubstr("cannot open " + missing));

  const std::string monitor = write_temp("not_rec.csv", std::string(kMonitorCsvHeader) + "\n");
  const std::string e1 = what_of(read_rec, monitor);
  EXPECT_THAT(e1, HasSubstr(monitor + ":1: not a world recording"));
  EXPECT_THAT(e1, HasSubstr("expected a header beginning '" + std::string(kHeader) + "'"));
  EXPECT_THAT(e1, HasSubstr("found 'kind,robot,seq"));

  const std::string short_row =
      write_temp("short.csv", std::string(kHeader) + "\n0,0,,0,0,0,0,0,,,\n0,1,0,0,0\n");
  EXPECT_THAT(what_of(read_rec, short_row), HasSubstr(short_row + ":3: 5 fields, expected 11"));

  const std::string bad_number =
      write_temp("nan.csv", std::string(kHeader) + "\n0,0,,zero,0,0,0,0,,,\n");
  EXPECT_THAT(what_of(read_rec, bad_number),
              HasSubstr(bad_number + ":2: column 'x' is not a number (got 'zero')"));

  const std::string header_only = write_temp("empty.csv", std::string(kHeader) + "\n");
  EXPECT_THAT(what_of(read_rec, header_only), HasSubstr("a header but no rows"));
}

TEST(ReadRecording, ReadsUpToTheLastCompleteRowAndCountsTheCutOne) {
  // A world killed mid-write leaves its last row without its end of line.
  const std::string text = std::string(kHeader) + "\n0,0,,1,2,0.5,1,0,,,\n0,1,0,0,2,0.5,1,0,0.3,0.4,0.1\n"
                                                   "0.01,0,,1.01,2,0.5,1,0,,,\n0.01,1,0,0.0";
  const Recording r = read_recording(write_temp("cut.csv", text));
  EXPECT_EQ(r.cut_rows, 1u);
  ASSERT_EQ(r.robots.size(), 2u);
  EXPECT_EQ(r.robots[0].samples.size(), 2u);
  EXPECT_EQ(r.robots[1].samples.size(), 1u);
  // A complete file cuts nothing; a complete row that is short is still an error.
  EXPECT_EQ(read_recording(write_temp("whole.csv", std::string(kHeader) + "\n0,0,,1,2,0.5,1,0,,,\n")).cut_rows,
            0u);
  // A file whose only row is cut has no rows.
  const std::string only_cut = write_temp("only_cut.csv", std::string(kHeader) + "\n0,0,,1");
  EXPECT_THAT(what_of(read_rec, only_cut), HasSubstr("a header but no rows (1 row cut at the end)"));
}

// A monitor CSV: state seq 1 stamped at 1 000 000 ns, seen 50 us later; its command
// stamped 1 080 000 ns, seen at 1 100 000 ns: command hop 20 us, loop 100 us.
std::string monitor_text() {
  return std::string(kMonitorCsvHeader) +
         "\nstate,1,1,,0.001,1000000,,1050000,0,0,0,1,0,,,\n"
         "cmd,1,1,1,0.001,1080000,1000000,1100000,,,,1,0,0.1,0,0\n";
}

TEST(ReadLatency, HopAndLoopFromTheStamps) {
  const LatencySamples s = read_latency(write_temp("mon.csv", monitor_text()));
  ASSERT_EQ(s.state_hop.size(), 1u);
  ASSERT_EQ(s.cmd_hop.size(), 1u);
  ASSERT_EQ(s.loop.size(), 1u);
  EXPECT_NEAR(s.state_hop[0], 50.0, 1e-9);  // 1 050 000 - 1 000 000 ns
  EXPECT_NEAR(s.cmd_hop[0], 20.0, 1e-9);    // 1 100 000 - 1 080 000 ns
  EXPECT_NEAR(s.loop[0], 100.0, 1e-9);      // 1 100 000 - 1 000 000 ns
}

TEST(ReadLatency, NamesWhatIsWrong) {
  const std::string rec = write_temp("rec_as_mon.csv", std::string(kHeader) + "\n");
  const std::string e1 = what_of(read_lat, rec);
  EXPECT_THAT(e1, HasSubstr(rec + ":1: not a monitor latency CSV"));
  EXPECT_THAT(e1, HasSubstr("expected a header beginning '" + std::string(kMonitorCsvHeader)));
  EXPECT_THAT(e1, HasSubstr("found '" + std::string(kHeader) + "'"));

  const std::string kind =
      write_temp("kind.csv", std::string(kMonitorCsvHeader) + "\nstatus,1,1,,0,1,,2,,,,,,,,\n");
  EXPECT_THAT(what_of(read_lat, kind), HasSubstr(":2: column 'kind' must be state or cmd"));

  const std::string fields = write_temp("fields.csv", std::string(kMonitorCsvHeader) + "\nstate,1\n");
  EXPECT_THAT(what_of(read_lat, fields), HasSubstr(fields + ":2: 2 fields, expected 16"));
}

// The command, end to end: a 3 s offline recording of a leader and two followers, in a
// directory of each test's own (ctest runs them in parallel).
class TwrPlot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "twr_plot_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    recording_ = dir_ + "/run.csv";
    const Outcome sim = run(std::string(TWR_SIM_BIN) +
                            " --offline --scenario line --followers 2 --profile circle "
                            "--duration 3 --csv " + recording_);
    ASSERT_EQ(sim.code, 0) << sim.output;
    monitor_ = dir_ + "/monitor.csv";
    std::ofstream(monitor_) << monitor_text();
  }
  std::string dir_, recording_, monitor_;
};

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  return in && magic == "\x89PNG\r\n\x1a\n";
}

TEST_F(TwrPlot, DrawsEveryFigureAndKeepsTheScript) {
  const std::string out = dir_ + "/figs";
  const Outcome r = run(plot_cmd(recording_ + " --latency " + monitor_ + " --out-dir " + out));
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* png : {"paths.png", "errors.png", "distance.png", "latency.png"}) {
    SCOPED_TRACE(png);
    const fs::path p = fs::path(out) / png;
    ASSERT_TRUE(fs::exists(p));
    EXPECT_TRUE(is_png(p));
    EXPECT_GT(fs::file_size(p), 10'000u);  // a drawn figure, not an empty canvas
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / "plots.gp"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "data/robot_2.dat"));
  // The latencies of monitor_text(), on stdout.
  EXPECT_THAT(r.output, HasSubstr("p50 [us]"));
  EXPECT_THAT(r.output, ::testing::ContainsRegex("state hop +1 +50\\.0 +50\\.0 +50\\.0"));
  EXPECT_THAT(r.output, ::testing::ContainsRegex("loop +1 +100\\.0 +100\\.0 +100\\.0"));
}

// A recording whose followers have no error yet (a monitor killed 1.2 s into a loaded run
// left one): gnuplot refuses a plot whose points are all undefined, and twr-plot failed.
// Now each figure is drawn, the followers without data named in it.
TEST_F(TwrPlot, FollowersWithoutAnyRecordedErrorStillGetEveryFigure) {
  for (const std::string blank : {"2", "12"}) {  // robot 2 alone; then robots 1 and 2
    SCOPED_TRACE("no errors for robots " + blank);
    std::ifstream in(recording_);
    const std::string cut = dir_ + "/cut_" + blank + ".csv";
    std::ofstream out(cut);
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      for (const auto field : split_fields(line)) f.emplace_back(field);
      if (f.size() > 10 && blank.find(f[1]) != std::string::npos) f[8] = f[9] = f[10] = "";
      for (std::size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << f[i];
      out << "\n";
    }
    out.close();
    const std::string figs = dir_ + "/figs_" + blank;
    const Outcome r = run(plot_cmd(cut + " --out-dir " + figs));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* png : {"paths.png", "errors.png", "distance.png"}) {
      EXPECT_TRUE(is_png(fs::path(figs) / png)) << png;
    }
    std::ifstream gp(fs::path(figs) / "plots.gp");
    const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
    EXPECT_THAT(script, HasSubstr("robot 2 (tracks 1)"));
    EXPECT_THAT(script, HasSubstr(": no error recorded"));
  }
}

TEST_F(TwrPlot, DefaultOutputDirectoryIsBesideTheInput) {
  const Outcome r = run(plot_cmd(recording_));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(is_png(dir_ + "/run-plots/paths.png"));
  EXPECT_FALSE(fs::exists(dir_ + "/run-plots/latency.png"));
}

TEST_F(TwrPlot, ErrorsNameTheProblem) {
  struct Case {
    std::string args;
    std::string needle;
  };
  const std::string bad = write_temp("e2e_short.csv", std::string(kHeader) + "\n0,0,,0\n");
  const std::vector<Case> cases{
      {dir_ + "/missing.csv", "cannot open " + dir_ + "/missing.csv: No such file"},
      {monitor_, "not a world recording: expected a header beginning '" + std::string(kHeader)},
      {bad, bad + ":2: 4 fields, expected 11"},
      {recording_ + " --latency " + recording_, "not a monitor latency CSV"},
      {recording_ + " --out-dir " + dir_ + "/nogp --gnuplot " + dir_ + "/no/gnuplot",
       "scripts/install-deps"},
      {"", "give a recording, --latency FILE, or both"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome r = run(plot_cmd(c.args));
    EXPECT_NE(r.code, 0);
    EXPECT_THAT(r.output, HasSubstr(c.needle));
  }
  // gnuplot not in PATH: the same advice, and the script is still there to run later.
  const Outcome r = run("PATH=/nonexistent " + plot_cmd(recording_ + " --out-dir " + dir_ + "/nopath"));
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr("gnuplot not found (looked for 'gnuplot' in PATH); "
                                  "scripts/install-deps installs it"));
  EXPECT_TRUE(fs::exists(dir_ + "/nopath/plots.gp"));
}

TEST_F(TwrPlot, HelpListsTheFlagsAndFigures) {
  const Outcome r = run(plot_cmd("--help"));
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"--latency", "--out-dir", "paths.png", "errors.png", "distance.png",
                        "latency.png", "plots.gp"}) {
    EXPECT_THAT(r.output, HasSubstr(s));
  }
}

}  // namespace
}  // namespace twr::plot
