add_executable(twr_monitor_test model_test.cpp sample_log_test.cpp)
target_link_libraries(twr_monitor_test PRIVATE twr_monitor nlohmann_json::nlohmann_json GTest::gtest_main)
twr_warnings(twr_monitor_test)
twr_discover_tests(twr_monitor_test LABELS "unit;monitor" PROPERTIES TIMEOUT 60)
