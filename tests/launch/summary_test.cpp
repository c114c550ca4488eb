// The run summary's errors are to the true reference (rebuilt from the world's recording),
// not the errors the followers' commands carried: a frozen follower and a follower that
// spins in place are not reported converged. Synthetic real-time recordings, no DDS.

#include "launch/summary.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/headway.hpp"
#include "plot/convoy_score.hpp"
#include "sim_world/live_world.hpp"

namespace twr::launch {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("twr_summary_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Row {
  double x, y, psi, u, r;
};

// A real-time recording at 100 Hz for 12 s: the leader drives +x at 1 m/s from x = 0; the
// follower (id 1, behind at -1 m) sits on its true reference (core::SpacingReference with
// the default spacing) unless `override_pose(t, ref)` moves it. The follower's command
// error columns carry `cmd_error` (what the follower itself reported) except where
// braking(t): empty, braking = 1. `answered(k)` fills answered_seq.
std::string recording(const fs::path& dir,
                      const std::function<Row(double, const Row&)>& override_pose,
                      const std::function<bool(double)>& braking, double cmd_error = 0.01,
                      const std::function<long long(std::size_t)>& answered = {}) {
  const fs::path path = dir / "world.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "%s\n", sim::kRealtimeCsvHeader);
  core::SpacingReference ref(core::Spacing{}, plot::default_drive(), 2000);
  Row own{-1.0, 0.0, 0.0, 0.0, 0.0};
  for (std::size_t k = 0; k <= 1200; ++k) {
    const double t = static_cast<double>(k) * 0.01;
    const Row lead{t, 0.0, 0.0, 1.0, 0.0};
    ref.observe({t, {lead.x, lead.y, lead.psi}, {lead.u, lead.r}});
    const auto r = ref.at({own.x, own.y, own.psi});
    const Row on_ref = r ? Row{r->pose.x, r->pose.y, r->pose.psi, 1.0, 0.0} : own;
    own = override_pose(t, on_ref);
    const long long seq = answered ? answered(k) : static_cast<long long>(k);
    std::fprintf(f, "%.17g,0,,%.17g,0,0,1,0,,,,%lld,0,0\n", t, lead.x, seq);
    if (braking(t)) {
      std::fprintf(f, "%.17g,1,0,%.17g,%.17g,%.17g,%.17g,%.17g,,,,%lld,1,1\n", t, own.x, own.y,
                   own.psi, own.u, own.r, seq);
    } else {
      std::fprintf(f, "%.17g,1,0,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,0,%lld,0,0\n", t, own.x,
                   own.y, own.psi, own.u, own.r, cmd_error, seq);
    }
  }
  std::fclose(f);
  return path.string();
}

const nlohmann::json& follower(const nlohmann::json& j) {
  for (const auto& r : j["robots"]) {
    if (r["id"] == 1) return r;
  }
  throw std::runtime_error("no follower in " + j.dump());
}

TEST(Summary, AFollowerFrozenForTwoSecondsIsReportedMetresBehind) {
  // SIGSTOP at t = 4 s, SIGCONT at 6 s: the follower stands while its reference drives on
  // (2 m), the world brakes it, then it closes the gap over 2 s.
  const fs::path dir = fresh_dir("frozen");
  Row frozen{};
  const auto pose = [&](double t, const Row& ref) {
    if (t < 4.0) return ref;
    if (t < 6.0) {
      if (frozen.u == 0 && frozen.x == 0) frozen = {ref.x, ref.y, ref.psi, 1e-9, 0};
      return Row{frozen.x, frozen.y, frozen.psi, 0, 0};
    }
    if (t < 8.0) {
      const double a = (t - 6.0) / 2.0;
      return Row{frozen.x + a * (ref.x - frozen.x), ref.y, ref.psi, 2.0, 0};
    }
    return ref;
  };
  const auto braking = [](double t) { return t >= 4.0 && t < 6.0; };
  const Summary s = summarize({recording(dir, pose, braking), ""});
  const nlohmann::json j = nlohmann::json::parse(s.json);
  const nlohmann::json& f = follower(j);
  SCOPED_TRACE(f.dump());
  ASSERT_TRUE(f["converged_at_s"].is_number());
  EXPECT_LT(f["converged_at_s"].get<double>(), 1.0);     // on its reference from the start
  EXPECT_GT(f["max_error_after_m"].get<double>(), 1.5);  // ~2 m at SIGCONT
  EXPECT_GT(f["rms_error_after_m"].get<double>(), 0.3);
  EXPECT_LT(f["final_error_m"].get<double>(), 0.05);
  ASSERT_EQ(f["braked"].size(), 1u);
  EXPECT_NEAR(f["braked"][0][0].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(f["braked"][0][1].get<double>(), 5.99, 1e-9);
  EXPECT_EQ(f["late_steps_recorded"], 200);
  EXPECT_EQ(s.measures.robots.at(1).braked.size(), 1u);
  EXPECT_THAT(s.table, HasSubstr("robot 1 braked 1 time(s), 1.99 s in all: 4.00-5.99 s"));
}

TEST(Summary, AFollowerSpinningInPlaceIsNotReportedConverged) {
  // A hijacked follower turns on the spot while its commands report zero error.
  const fs::path dir = fresh_dir("spinning");
  Row at{};
  const auto pose = [&at](double t, const Row& ref) {
    if (t < 2.0) {
      at = ref;
      return ref;
    }
    return Row{at.x, at.y, 3.0 * t, 0.0, 3.0};  // where it was at 2 s, turning
  };
  const Summary s = summarize({recording(
                                   dir, pose, [](double) { return false; }, 0.0),
                               ""});
  const nlohmann::json j = nlohmann::json::parse(s.json);
  const nlohmann::json& f = follower(j);
  SCOPED_TRACE(f.dump());
  EXPECT_GT(f["final_error_m"].get<double>(), 5.0);
  // Either it never converged, or its error after convergence is metres.
  if (f["converged_at_s"].is_number()) {
    EXPECT_GT(f["max_error_after_m"].get<double>(), 5.0);
  }
}

TEST(Summary, HeldIntervalsAreRowsThatAnsweredNoStateAfterAnAnswer) {
  const fs::path dir = fresh_dir("held");
  // A HOLD (state seq 0) from step 300 to 349, after answers to later states.
  const auto answered = [](std::size_t k) {
    return k >= 300 && k < 350 ? 0LL : static_cast<long long>(k);
  };
  const Summary s = summarize({recording(
                                   dir, [](double, const Row& r) { return r; },
                                   [](double) { return false; }, 0.01, answered),
                               ""});
  const nlohmann::json f = follower(nlohmann::json::parse(s.json));
  ASSERT_EQ(f["held"].size(), 1u) << f.dump();  // step 0's answer to state 0 is not a HOLD
  EXPECT_NEAR(f["held"][0][0].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(f["held"][0][1].get<double>(), 3.49, 1e-9);
  EXPECT_EQ(f["braked"].size(), 0u);
}

TEST(Summary, ConvergedAtNeedsTheBandHeldForTheHoldTime) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(converged_at(t, {1, 0.01, 1, 0.01, 0.01, 0.01, 1}, 0.05, 2.0), 3.0);
  EXPECT_EQ(converged_at(t, {1, 1, 1, 1, 1, 0.01, 0.01}, 0.05, 2.0), 5.0);  // to the end
  EXPECT_TRUE(std::isnan(converged_at(t, {1, 1, 1, 1, 1, 1, 1}, 0.05, 2.0)));
  EXPECT_TRUE(std::isnan(converged_at(t, {NAN, NAN, NAN, NAN, NAN, NAN, NAN}, 0.05, 2.0)));
}

// The summary of a convoy whose recording.mcap is hostile (the refused-* seeds of the MCAP
// fuzz corpus): an error naming the file, which the launcher prints as "no summary".
TEST(Summary, AHostileMcapRecordingIsAnErrorNamingTheFile) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(TWR_MCAP_CORPUS)) {
    const std::string path = e.path().string();
    if (!e.path().filename().string().starts_with("refused-")) continue;
    ++n;
    try {
      summarize({path, ""});
      ADD_FAILURE() << path << ": summarized";
    } catch (const std::runtime_error& err) {
      EXPECT_THAT(err.what(), HasSubstr(path)) << path;
    }
  }
  EXPECT_GT(n, 0U);
}

}  // namespace
}  // namespace twr::launch
