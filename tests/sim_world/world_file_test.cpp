#include "sim_world/world_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "cli/convoy_flags.hpp"

namespace twr::sim {
namespace {

using ::testing::HasSubstr;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(WorldFile, ReadsRobotsLimitsAndRadius) {
  const std::string path = write_temp("world_ok.yaml", R"(
robot_radius: 0.2
limits: {max_wheel_speed: 2.0, max_wheel_accel: 4.0, track_width: 0.4}
robots:
  - {id: 0, pose: [1, 2, 0.5]}
  - {id: 7, target: 0, pose: [0, 2, 0.5]}
)");
  const Scenario s = read_world_file(path, Scenario{});
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[1].id, 7);
  EXPECT_EQ(s.robots[1].target, 0);
  EXPECT_EQ(s.robots[0].target, -1);
  EXPECT_NEAR(s.robots[0].start.y, 2.0, 0.0);
  EXPECT_NEAR(s.robot_radius, 0.2, 0.0);
  EXPECT_NEAR(s.limits.max_wheel_accel, 4.0, 0.0);
  EXPECT_NEAR(s.limits.track_width, 0.4, 0.0);
}

TEST(WorldFile, NamesTheLineAndFieldOfBadInput) {
  struct Case {
    const char* text;
    const char* needle;
  };
  const Case cases[] = {
      {"robots:\n  - {id: 0, pose: [0, 0]}\n", ":2:5: robots[0].pose must be [x, y, psi]"},
      {"robots:\n  - {id: 0, pose: [0, zero, 0]}\n",
       "robots[0].pose[1] must be a finite number (got 'zero')"},
      {"robots:\n  - {id: 0, pose: [0, .nan, 0]}\n",
       ":2:23: robots[0].pose[1] must be a finite number (got '.nan')"},
      {"robots:\n  - {id: 0, pose: [0, 0, 0], size: 2}\n",
       ":2:30: unknown key 'size' in robots[0] (known: id"},
      {"robot: []\n",
       ":1:1: unknown key 'robot' in the robots file (known: robot_radius, limits, robots)"},
      {"robot_radius: 0\nrobots:\n  - {id: 0, pose: [0, 0, 0]}\n",
       "robot_radius must be a number > 0 (got 0)"},
      {"robots:\n  - {id: 0, pose: [0, 0, 0]}\n  - {id: 0, target: 0, pose: [1, 0, 0]}\n",
       "robots[1].id 0 is negative or repeated"},
      {"robots:\n  - {id: 0, pose: [0, 0, 0]}\n  - {id: 1, target: 5, pose: [1, 0, 0]}\n",
       "robot 1 tracks unknown robot 5"},
      {"limits: {max_wheel_sped: 1}\nrobots:\n  - {id: 0, pose: [0, 0, 0]}\n",
       "unknown field limits.max_wheel_sped"},
      {"limits: {max_wheel_accel: -2}\nrobots:\n  - {id: 0, pose: [0, 0, 0]}\n",
       "max_wheel_accel must be > 0 (got -2)"},
      {"robots: []\n", "needs a non-empty 'robots' list"},
      {"robots:\n  - {id: 1, target: 0, pose: [0, 0, 0]}\n", "robots[0] must be the leader"},
      // Ids are whole numbers in 0..1000000, never cast from a fraction or a huge value.
      {"robots:\n  - {id: 3.7, pose: [0, 0, 0]}\n", ":2:10: robots[0].id must be a whole number in 0..1000000 (got 3.7)"},
      {"robots:\n  - {id: 3000000000, pose: [0, 0, 0]}\n",
       "robots[0].id must be a whole number in 0..1000000 (got 3000000000)"},
      {"robots:\n  - {id: 0, pose: [0, 0, 0]}\n  - {id: 1, target: 0.5, pose: [1, 0, 0]}\n",
       "robots[1].target must be a whole number in 0..1000000 (got 0.5)"},
      // A robot cannot track itself, nor a cycle of robots (none of them would reach the leader).
      {"robots:\n  - {id: 0, pose: [0, 0, 0]}\n  - {id: 1, target: 1, pose: [1, 0, 0]}\n",
       "robot 1 tracks itself"},
      {"robots:\n  - {id: 0, pose: [0, 0, 0]}\n  - {id: 1, target: 2, pose: [1, 0, 0]}\n"
       "  - {id: 2, target: 1, pose: [2, 0, 0]}\n",
       "robots 1 -> 2 -> 1 track each other in a cycle"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    const std::string path = write_temp("world_bad.yaml", c.text);
    EXPECT_THAT([&] { read_world_file(path, Scenario{}); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(c.needle)));
  }
}

TEST(WaypointsFile, ReadsPointsAndNamesBadOnes) {
  const std::string ok = write_temp("wp_ok.yaml", "points: [[1, 0], [1, 2.5]]\n");
  const core::WaypointProfile w = cli::read_waypoints(ok);
  ASSERT_EQ(w.points.size(), 2u);
  EXPECT_NEAR(w.points[1].y, 2.5, 0.0);
  const std::string bad = write_temp("wp_bad.yaml", "points:\n  - [1, 0]\n  - [1, two]\n");
  EXPECT_THAT([&] { cli::read_waypoints(bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("points[1] (line 3) is not two numbers")));
}

}  // namespace
}  // namespace twr::sim
