// scale_plan.hpp: the scenario of twr-bench scale sized to its chain (pure geometry, no
// DDS). The world's line scenario puts the leader at the origin heading +x and follower i
// at (-i d0, 0) at rest; the leader drives a left circle of radius R from the origin (the
// circle is tangent to the line there). Once moving, each follower keeps d0 + gap_s v
// behind the one ahead, so the chain is at most N (d0 + gap_s v) long. The leader's
// circle comes back to the line's start after 2 pi R: the robots cannot meet while the
// leader has travelled less than 2 pi R minus the chain's length. A circle sized by
// scale_circle_radius keeps that true for the whole run, with a margin.
#pragma once

#include <algorithm>
#include <numbers>
#include <string>

namespace twr::bench {

/// The longest the chain of `followers` gets [m]: every gap d0 + gap_s * speed.
inline double chain_length_m(int followers, double d0, double gap_s, double speed) {
  return std::max(0, followers) * (d0 + gap_s * speed);
}

/// The margin kept between the leader's path and the chain's tail [m]: four robot
/// diameters and a metre.
inline double chain_margin_m(double robot_radius) { return 8.0 * robot_radius + 1.0; }

/// The smallest circle radius [m] (at least 3 m, the leader's default) on which a chain of
/// `followers` (line scenario, spacing d0 + gap_s * speed) runs for `duration_s` at
/// `speed` without the leader reaching the chain's tail.
inline double scale_circle_radius(int followers, double d0, double gap_s, double speed,
                                  double duration_s, double robot_radius) {
  const double needed = chain_length_m(followers, d0, gap_s, speed) + speed * duration_s +
                        chain_margin_m(robot_radius);
  return std::max(3.0, needed / (2.0 * std::numbers::pi));
}

/// The name of one scale run's logs and recording: "scale-n16-shm-rep2-d117". Unique
/// within one invocation: the domains cycle, so the repetition is part of it (with the
/// domain alone a later repetition appended to an earlier one's world log).
inline std::string scale_run_tag(int followers, const std::string& variant, int reps, int rep,
                                 int domain) {
  return "scale-n" + std::to_string(followers) + (variant.empty() ? "" : "-" + variant) +
         (reps > 1 ? "-rep" + std::to_string(rep) : "") + "-d" + std::to_string(domain);
}

}  // namespace twr::bench
