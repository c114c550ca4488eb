#pragma once
// The physical and timing defaults of a convoy outside the paper's scenario (which states
// no limits), named once for the world, the robots, the tools and their help texts.

namespace twr::core {

inline constexpr double kDefaultWheelSpeed = 1.5;    ///< largest wheel rim speed [m/s]
inline constexpr double kDefaultWheelAccel = 3.0;    ///< largest wheel acceleration [m/s^2]
inline constexpr double kDefaultTrackWidth = 0.3;    ///< distance between the wheels [m]
inline constexpr double kDefaultRobotRadius = 0.15;  ///< for collisions and the safety filter [m]
inline constexpr double kDefaultSafetyGap = 0.1;     ///< free space the safety filter keeps [m]

inline constexpr double kDefaultWorldRateHz = 200.0;  ///< real-time world step rate [Hz]
inline constexpr double kDefaultCmdTimeoutS = 0.5;    ///< older commands brake their robot [s]
/// The world's and the robots' status rate [Hz of sim time].
inline constexpr double kStatusRateHz = 10.0;

}  // namespace twr::core
