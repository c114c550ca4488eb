add_executable(twr_guard_test sample_guard_test.cpp state_batch_test.cpp)
target_link_libraries(twr_guard_test PRIVATE twr_guard GTest::gtest_main)
twr_warnings(twr_guard_test)
twr_discover_tests(twr_guard_test LABELS "unit;guard" PROPERTIES TIMEOUT 60)
