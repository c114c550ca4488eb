add_executable(twr_core_test
  headway_test.cpp
  impairment_test.cpp
  latency_test.cpp
  leader_profile_test.cpp
  metrics_test.cpp
  pole_design_test.cpp
  posture_test.cpp
  profile_test.cpp
  safety_test.cpp
  spacing_test.cpp
  standstill_test.cpp
  trackers_test.cpp
  unicycle_test.cpp
)
target_link_libraries(twr_core_test PRIVATE twr_core GTest::gmock_main)
twr_warnings(twr_core_test)
twr_discover_tests(twr_core_test LABELS "unit;core" PROPERTIES TIMEOUT 60)
