# The programs' shared flag groups (twr_cli) that need no DDS.
add_executable(twr_rt_flags_test rt_flags_test.cpp)
target_link_libraries(twr_rt_flags_test PRIVATE twr_cli GTest::gmock_main)
twr_warnings(twr_rt_flags_test)
twr_discover_tests(twr_rt_flags_test LABELS "unit;cli" PROPERTIES TIMEOUT 60)
add_executable(twr_shutdown_test shutdown_test.cpp)
target_link_libraries(twr_shutdown_test PRIVATE twr_cli GTest::gtest_main)
twr_warnings(twr_shutdown_test)
twr_discover_tests(twr_shutdown_test LABELS "unit;cli" PROPERTIES TIMEOUT 60)
