add_executable(twr_world_test convoy_safety_test.cpp paper_test.cpp plots_test.cpp scale_plan_test.cpp
  world_file_test.cpp world_test.cpp)
target_link_libraries(twr_world_test PRIVATE twr_paper twr_live_world twr_cli GTest::gmock_main)
twr_warnings(twr_world_test)
twr_discover_tests(twr_world_test LABELS "unit;world" PROPERTIES TIMEOUT 120)
