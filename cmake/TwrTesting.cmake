# twr_discover_tests(<target> LABELS <l1;l2> [PROPERTIES <prop> <value> ...])
# gtest_discover_tests with a list of labels. (CMake 3.25 splits a list value given in
# gtest_discover_tests's PROPERTIES, so the labels are set from a test include file that
# runs after the discovered tests are defined.) Each test runs through tests/fresh_tmpdir,
# with an empty temp directory of its own: one that reads a file it did not write fails.
function(twr_discover_tests target)
  cmake_parse_arguments(ARG "" "" "LABELS;PROPERTIES" ${ARGN})
  set_property(TARGET ${target} PROPERTY CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/fresh_tmpdir)
  gtest_discover_tests(${target} PROPERTIES ${ARG_PROPERTIES})
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${file}
    "set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

# twr_program_paths(<target> <program>...)
# Compiles the path of each of the project's programs into <target> as TWR_<NAME>_BIN
# (twr-sim -> TWR_SIM_BIN) and builds them first: for launchers, benchmarks and tests
# that start the programs as child processes.
function(twr_program_paths target)
  foreach(program ${ARGN})
    string(REGEX REPLACE "^twr-" "" name ${program})
    string(TOUPPER ${name} name)
    target_compile_definitions(${target} PRIVATE TWR_${name}_BIN="$<TARGET_FILE:${program}>")
  endforeach()
  add_dependencies(${target} ${ARGN})
endfunction()
