#pragma once
// The physical defaults of a convoy outside the paper's scenario (which states no limits),
// named once for the world, the robots and the tools.

namespace twr::core {

inline constexpr double kDefaultWheelSpeed = 1.5;    ///< largest wheel rim speed [m/s]
inline constexpr double kDefaultWheelAccel = 3.0;    ///< largest wheel acceleration [m/s^2]
inline constexpr double kDefaultRobotRadius = 0.15;  ///< for collisions and the safety filter [m]
inline constexpr double kDefaultSafetyGap = 0.1;     ///< free space the safety filter keeps [m]

}  // namespace twr::core
