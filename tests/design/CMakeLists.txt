# twr_design: closed-loop runs, ROA sweeps, gain reports, the tuning search (in process),
# and the twr-design command's output and errors (run as a child; no DDS anywhere).
add_executable(twr_design_test closed_loop_test.cpp command_test.cpp gains_test.cpp
  roa_test.cpp tune_test.cpp)
target_link_libraries(twr_design_test PRIVATE twr_design twr_paper nlohmann_json::nlohmann_json
  GTest::gmock_main)
twr_program_paths(twr_design_test twr-design)
twr_warnings(twr_design_test)
set(TWR_DESIGN_TEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${TWR_DESIGN_TEST_TMP})
twr_discover_tests(twr_design_test LABELS "unit;design"
  PROPERTIES TIMEOUT 60 ENVIRONMENT "TEST_TMPDIR=${TWR_DESIGN_TEST_TMP}")
