add_executable(twr_mcap_test mcap_test.cpp)
target_link_libraries(twr_mcap_test PRIVATE twr_mcap GTest::gtest_main)
twr_warnings(twr_mcap_test)
twr_discover_tests(twr_mcap_test LABELS "unit;mcap" PROPERTIES TIMEOUT 60)

add_executable(twr_recording_test recorder_test.cpp recorder_errors_test.cpp)
target_link_libraries(twr_recording_test PRIVATE twr_recording twr_comm twr_plot GTest::gtest_main)
twr_warnings(twr_recording_test)
twr_discover_tests(twr_recording_test LABELS "unit;mcap" PROPERTIES TIMEOUT 60)
