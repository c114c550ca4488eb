# twr-plot: reading recordings and monitor CSVs (in process), and the command end to end
# on a fresh offline recording (needs gnuplot; scripts/install-deps installs it).
add_executable(twr_plot_test plot_test.cpp)
target_link_libraries(twr_plot_test PRIVATE twr_plot GTest::gmock_main)
twr_program_paths(twr_plot_test twr-sim twr-plot)
twr_warnings(twr_plot_test)
# Test data goes in the build tree (::testing::TempDir() reads TEST_TMPDIR).
set(TWR_PLOT_TEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${TWR_PLOT_TEST_TMP})
twr_discover_tests(twr_plot_test LABELS "unit;plot"
  PROPERTIES TIMEOUT 60 ENVIRONMENT "TEST_TMPDIR=${TWR_PLOT_TEST_TMP}")
