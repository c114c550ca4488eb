add_executable(twr_protocol_test world_loop_test.cpp)
target_link_libraries(twr_protocol_test PRIVATE twr_protocol GTest::gtest_main)
twr_warnings(twr_protocol_test)
twr_discover_tests(twr_protocol_test LABELS "unit;protocol" PROPERTIES TIMEOUT 60)
