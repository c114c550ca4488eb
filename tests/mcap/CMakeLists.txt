add_executable(twr_mcap_test mcap_test.cpp hostile_test.cpp)
target_link_libraries(twr_mcap_test PRIVATE twr_mcap GTest::gtest_main)
twr_warnings(twr_mcap_test)
twr_discover_tests(twr_mcap_test LABELS "unit;mcap" PROPERTIES TIMEOUT 60)

add_executable(twr_recording_test recorder_test.cpp recorder_errors_test.cpp replay_test.cpp)
target_link_libraries(twr_recording_test PRIVATE twr_recording twr_comm twr_plot GTest::gtest_main)
twr_warnings(twr_recording_test)
twr_discover_tests(twr_recording_test LABELS "unit;mcap" PROPERTIES TIMEOUT 60)

# Every reader of MCAP on the refused-* seeds of the fuzz corpus: exit 1, the file named.
set(TWR_MCAP_CORPUS ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/mcap)
set(TWR_HOSTILE_TMP ${CMAKE_CURRENT_BINARY_DIR}/hostile)
file(MAKE_DIRECTORY ${TWR_HOSTILE_TMP})
add_test(NAME mcap.hostile_files.replay
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:twr-replay> -DCORPUS=${TWR_MCAP_CORPUS}
                 "-DARGS=--wait-readers;0;--domain;197" -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile_files.cmake)
add_test(NAME mcap.hostile_files.plot
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:twr-plot> -DCORPUS=${TWR_MCAP_CORPUS}
                 "-DARGS=--out-dir;${TWR_HOSTILE_TMP}" -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile_files.cmake)
set_tests_properties(mcap.hostile_files.replay mcap.hostile_files.plot
                     PROPERTIES TIMEOUT 120 LABELS "unit;mcap")
