// One closed-loop run: the start posture, the reference tracks, classification, and the
// same numbers as the offline runner on the paper scenario.

#include "design/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "design/tune.hpp"
#include "sim_world/paper.hpp"

namespace twr::design {
namespace {

core::Tracker raw_tracker(const std::string& name) {
  return core::Tracker(core::paper_controller(name), core::TrackerOptions{});
}

TEST(ClosedLoop, FollowerStartInvertsTheBodyFrameError) {
  // Given a reference posture and an error, when the follower starts at follower_start,
  // then eq. (6) gives that error back.
  const core::Posture ref{1.0, -2.0, 0.7};
  for (const core::PostureError e :
       {core::PostureError{0.5, -1.0, -1.5}, core::PostureError{-2.0, 2.0, 3.0},
        core::PostureError{0.0, 0.0, 0.0}}) {
    const core::PostureError back = core::body_frame_error(follower_start(ref, e), ref);
    EXPECT_NEAR(back.x_e, e.x_e, 1e-12);
    EXPECT_NEAR(back.y_e, e.y_e, 1e-12);
    EXPECT_NEAR(back.psi_e, e.psi_e, 1e-12);
  }
}

TEST(ClosedLoop, TheTurnIsALeftCircleOfRadiusTwo) {
  // r_b = 0.5 rad/s at 1 m/s: radius 2 m, so after half a lap (2 pi s) the reference is at
  // (0, 4) heading -x. The exact arc integrator has no drift; the last step ends at
  // floor(2 pi / dt) dt, up to dt = 1 ms short of 2 pi s.
  const ReferenceTrack ref = make_reference(ReferenceKind::kTurn, 2.0 * core::kPi, 0.001);
  EXPECT_NEAR(ref.pose.back().x, 0.0, 1e-3);
  EXPECT_NEAR(ref.pose.back().y, 4.0, 1e-6);
  EXPECT_NEAR(std::abs(ref.pose.back().psi), core::kPi, 1e-3);
}

TEST(ClosedLoop, ZeroErrorConvergesAtOnceForEveryController) {
  const ReferenceTrack ref = make_reference(ReferenceKind::kPaper, 1.0, 0.001);
  for (auto name : core::paper_controller_names()) {
    const RunResult r = simulate(raw_tracker(std::string(name)), ref, {}, SimOptions{});
    EXPECT_EQ(r.outcome, Outcome::kConverged) << name;
    EXPECT_NEAR(r.settle_time, 0.0, 1e-12) << name;
    EXPECT_FALSE(r.saturated) << name;
  }
}

TEST(ClosedLoop, LasFromFarAwayFacingBackwardsIsFlaggedOrFails) {
  // 2c, 1.9 m behind and 1.9 m to the side, facing 170 deg away from a straight reference.
  // Unclipped it converges, but its first command, r = k22 y_e + k23 psi_e = 190 + 41.5
  // rad/s, leaves a 1.5 m/s envelope: flagged. Clipped into it, the robot closes the gap at
  // 0.5 m/s at most (1.5 m/s wheels against the reference's 1 m/s): not settled by 2 s.
  const ReferenceTrack ref = make_reference(ReferenceKind::kStraight, 6.0, 0.001);
  const core::PostureError far{-1.9, 1.9, 170.0 * core::kPi / 180.0};
  SimOptions o;
  o.envelope = {1.5, 0.3};
  const RunResult free = simulate(raw_tracker("2c"), ref, far, o);
  EXPECT_EQ(free.outcome, Outcome::kConverged);
  EXPECT_TRUE(free.saturated);
  o.saturate = true;
  o.horizon = 2.0;
  const RunResult clipped = simulate(raw_tracker("2c"), ref, far, o);
  EXPECT_EQ(clipped.outcome, Outcome::kNotConverged);
  EXPECT_TRUE(clipped.saturated);
}

TEST(ClosedLoop, SaturationIsFlaggedAndClipsOnlyWhenAskedTo) {
  // 2c from (0.5, -1, -90 deg) commands r = 100 (-1) + 14 (-pi/2) = -122 rad/s at once: far
  // outside a 1.5 m/s envelope. Flagged either way; clipping changes the run.
  const ReferenceTrack ref = make_reference(ReferenceKind::kPaper, 2.0, 0.001);
  SimOptions o;
  o.envelope = {1.5, 0.3};
  ErrorTrace free, clipped;
  const RunResult a = simulate(raw_tracker("2c"), ref, {0.5, -1.0, -core::kPi / 2}, o, &free);
  o.saturate = true;
  const RunResult b = simulate(raw_tracker("2c"), ref, {0.5, -1.0, -core::kPi / 2}, o, &clipped);
  EXPECT_TRUE(a.saturated);
  EXPECT_TRUE(b.saturated);
  ASSERT_EQ(free.t.size(), clipped.t.size());
  EXPECT_GT(std::abs(free.psi_e[10] - clipped.psi_e[10]), 0.1);
}

TEST(ClosedLoop, PaperScenarioMatchesTheOfflineRunner) {
  // The tuner's objective against twr-paper's run of the same controller. They differ only
  // in the reference speed at t = 0 (the offline runner's follower sees the leader's last
  // state, at rest, for one 1 ms step), so the IAE agrees to well under 1e-2.
  TuneOptions o;
  for (const char* name : {"2c", "3c"}) {
    const Evaluation e = evaluate(core::paper_controller(name), o, false);
    const sim::PaperRun run = sim::run_paper(name, 0.001, 0.01);
    EXPECT_NEAR(e.iae_x, run.x_e.iae, 5e-3) << name;
    EXPECT_NEAR(e.iae_y, run.y_e.iae, 5e-3) << name;
    EXPECT_NEAR(e.iae_psi, run.psi_e.iae, 5e-3) << name;
    EXPECT_NEAR(e.settle,
                std::max({run.x_e.settling_time, run.y_e.settling_time, run.psi_e.settling_time}),
                0.02)
        << name;
  }
}

}  // namespace
}  // namespace twr::design
