# twr_core: the control maths. Eigen only; no DDS, no I/O.
add_library(twr_core
  controllers.cpp
  delayed_follower.cpp
  headway.cpp
  envelope.cpp
  follower.cpp
  impairment.cpp
  latency.cpp
  metrics.cpp
  pole_design.cpp
  posture.cpp
  profile.cpp
  safety.cpp
  spacing.cpp
  trackers.cpp
  unicycle.cpp
)
add_library(twr::core ALIAS twr_core)
target_include_directories(twr_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_core PUBLIC Eigen3::Eigen)
twr_warnings(twr_core)
