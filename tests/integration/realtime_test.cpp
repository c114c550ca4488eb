// Real-time convoys: the world paced on the wall clock at 200 Hz, robots as separate
// processes. Judged from the world's sim-time recording (with its answered_seq, late and
// braking columns), never from sleeps.

#include <algorithm>
#include <cmath>
#include <string>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

// The body-frame error of every follower over the last 0.5 s of sim time: its median
// below `tolerance` (converged), and no sample above ten times it. A single late command
// of a loaded machine in the last steps moves one sample, not the median.
void expect_converged(const Record& rec, int followers, double tolerance,
                      double worst_factor = 10) {
  for (int i = 1; i <= followers; ++i) {
    const auto& rows = rec.robots.at(i);
    const double t_end = rows.back().t;
    std::vector<double> x, y, psi;
    for (const Sample& s : rows) {
      if (s.t < t_end - 0.5) continue;
      x.push_back(std::abs(s.x_e));
      y.push_back(std::abs(s.y_e));
      psi.push_back(std::abs(s.psi_e));
    }
    ASSERT_FALSE(x.empty()) << "follower " << i;
    const char* names[] = {"x_e", "y_e", "psi_e"};
    int n = 0;
    for (auto* v : {&x, &y, &psi}) {
      std::sort(v->begin(), v->end());
      std::printf("follower %d, last 0.5 s: %s median %.2e, worst %.2e (limits %.0e, %.0e)\n", i,
                  names[n++], (*v)[v->size() / 2], v->back(), tolerance, worst_factor * tolerance);
      EXPECT_LT((*v)[v->size() / 2], tolerance) << "follower " << i << ": median of the last 0.5 s";
      EXPECT_LT(v->back(), worst_factor * tolerance)
          << "follower " << i << ": worst of the last 0.5 s";
    }
  }
}

class RealTime : public ConvoyTest {
 protected:
  // The paper scenario at 200 Hz with a chain of three (leader + 2 followers, gap 0).
  Record run_paper_chain(const std::string& name, const std::vector<std::string>& follower_extra) {
    const auto dir = test_dir(name);
    const auto record = dir / "live.csv";
    ProcessGroup g(dir);
    std::vector<std::string> f{"--gap-s", "0", "--d0", "0"};
    f.insert(f.end(), follower_extra.begin(), follower_extra.end());
    start_convoy(
        g,
        {"--scenario", "paper", "--followers", "2", "--rate", "200", "--record", record.string()},
        {"--profile", "paper"}, f, 2);
    EXPECT_TRUE(g.wait_all(120s)) << g.report();
    EXPECT_EQ(g.exit_code("world"), 0) << g.report();
    // Each robot's late steps, from the recording's late column: shown in the test output.
    Record rec = parse_record(read_file(record));
    std::printf("late steps per robot (of %zu recorded):",
                rec.robots.empty() ? std::size_t{0} : rec.robots.begin()->second.size());
    for (const auto& [id, samples] : rec.robots) {
      std::size_t late = 0;
      for (const Sample& s : samples) late += s.late == 1;
      std::printf(" %d: %zu", id, late);
    }
    std::printf("\n");
    return rec;
  }
};

TEST_F(RealTime, ChainOfThreeConvergesOnThePaperScenario) {
  const Record rec = run_paper_chain("rt_paper", {});
  ASSERT_EQ(rec.robots.size(), 3u);
  // 2 pi s at 200 Hz: steps 0..1256.
  EXPECT_EQ(rec.robots.at(0).size(), 1257u);
  expect_converged(rec, 2, 1e-3);
  // Every step's applied command answers a state no older than that step.
  for (const auto& [id, samples] : rec.robots) {
    for (std::size_t k = 1; k < samples.size(); ++k) {
      ASSERT_LE(samples[k].answered_seq, static_cast<long long>(k)) << "robot " << id;
    }
  }
}

// Robot `id`'s disturbances in the last 2 s of sim time: its late steps (no new command
// in time) or, with `hold` > 0, its commands applied for other than `hold` world steps (a
// command's hold: the steps its answered_seq stays).
std::size_t disturbances(const Record& rec, int id, std::size_t hold) {
  const auto& rows = rec.robots.at(id);
  const double from = rows.back().t - 2.0;
  std::size_t n = 0, run = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (hold == 0) {
      n += rows[k].t >= from && rows[k].late == 1;
      continue;
    }
    ++run;
    if (rows[k].answered_seq == rows[k - 1].answered_seq) continue;
    n += rows[k].t >= from && run != hold;
    run = 0;
  }
  return n;
}

TEST_F(RealTime, FiftyHertzControlAgainstA200HzWorldConverges) {
  const Record rec = run_paper_chain("rt_50hz", {"--rate", "50"});
  // Sampled regularly (the leader never late, each follower command held exactly 4 world
  // steps) the chain converges to round-off. The follower's 50 Hz timer and the world's
  // 200 Hz steps run on one clock at a phase that each run draws anew; near a step's edge,
  // or on a loaded machine, some commands are held 3 or 5 steps, or the leader's is late,
  // and each is a disturbance the law then corrects: a hold one step (5 ms) long or short
  // at about 1 m/s moves the robot 5 mm from where its law expects it (measured: worst
  // errors of the last 0.5 s of 5.0 mm after such holds, and 10.0 mm in a run that the
  // strict bound below failed; most decay to round-off within a second). With none in the
  // last 2 s the chain must have converged (median below 1 mm, worst 1 cm); after one, stay
  // within 1 cm (median) and 5 cm (worst): a diverging law leaves both far behind.
  const std::size_t n = disturbances(rec, 0, 0) + disturbances(rec, 1, 4) + disturbances(rec, 2, 4);
  std::printf("disturbances in the last 2 s (leader late steps, follower holds not 4 steps): %zu\n",
              n);
  if (n == 0) {
    expect_converged(rec, 2, 1e-3);
  } else {
    expect_converged(rec, 2, 1e-2, 5);
  }
  // At 50 Hz a follower answers about one state in four: most of its steps are late.
  std::size_t late = 0;
  for (const Sample& s : rec.robots.at(1)) late += static_cast<std::size_t>(s.late);
  EXPECT_GT(late, rec.robots.at(1).size() / 2);
}

TEST_F(RealTime, ASilentFollowerIsBrakedWithinTheTimeoutPlusOneStep) {
  // Two followers on a circle at 200 Hz; follower 2 goes silent at sim time 4 s (it keeps
  // running but sends no command). Its robot must start braking within cmd_timeout
  // (0.5 s = 100 steps) plus one step of the last command arriving, and come to rest.
  const auto dir = test_dir("rt_brake");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_convoy(g,
               {"--scenario", "line", "--followers", "2", "--rate", "200", "--duration", "6",
                "--record", record.string()},
               {"--profile", "circle", "--radius", "3"}, {}, 1);
  g.start("follower-2", with_domain({TWR_FOLLOWER_BIN, "--id", "2", "--silent-after", "4"}));
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  EXPECT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-2"), 0) << g.report();

  const Record rec = parse_record(read_file(record));
  const auto& r2 = rec.robots.at(2);
  // The step at which the last command of follower 2 was first applied.
  const long long final_seq = r2.back().answered_seq;
  std::size_t k_last = 0;
  while (k_last < r2.size() && r2[k_last].answered_seq != final_seq) ++k_last;
  ASSERT_LT(k_last, r2.size());
  // Silent from sim time 4 s: the last command answers state 799 (t = 3.995 s).
  EXPECT_EQ(final_seq, 799);
  ASSERT_LT(k_last + 150, r2.size()) << "follower 2 never stopped answering";
  std::size_t k_brake = k_last;
  while (k_brake < r2.size() && !r2[k_brake].braking) ++k_brake;
  ASSERT_LT(k_brake, r2.size()) << "robot 2 never braked";
  EXPECT_LE(k_brake - k_last, 100u + 1u) << "braking began " << (k_brake - k_last) << " steps late";
  EXPECT_GE(k_brake - k_last, 99u) << "braking began before the timeout";
  // It slows down at the wheels' 3 m/s^2 (about 1 m/s in 0.33 s) and stays stopped.
  EXPECT_GT(std::abs(r2[k_brake].u), 0.5);
  EXPECT_LT(std::abs(r2.back().u), 1e-9);
  // Follower 1 kept going.
  EXPECT_GT(std::abs(rec.robots.at(1).back().u), 0.5);
}

}  // namespace
}  // namespace twr::test
