# Fuzz targets: the YAML loaders, the sample handlers, the MCAP reader and the CDR view
# (one LLVMFuzzerTestOneInput each, in fuzz_<name>.cpp; seed corpus in corpus/<name>/).
#
# - Corpus replay (default tests, labels unit and fuzz-replay): each target built with
#   the project's compiler and replay_main.cpp, fed every seed once.
# - Bounded fuzzing (label fuzz, left out of the default test preset; run it with
#   `ctest --test-dir build -L fuzz`): with TWR_FUZZ (on when clang++ is found), the
#   targets are built by clang++ with -fsanitize=fuzzer,address (target twr_fuzzers, not
#   part of the default build; the fuzz.build test builds it) and each runs for
#   TWR_FUZZ_SECONDS on a copy of its seeds.

set(fuzz_targets launch_config world_file waypoints samples mcap)
set(replay_libs_launch_config twr_launch)
set(replay_libs_world_file twr_live_world)
set(replay_libs_waypoints twr_cli)
set(replay_libs_samples twr_guard twr_world twr_core)
set(replay_libs_mcap twr_recording)

# The MCAP seed corpus is the output of twr_mcap_corpus (mcap_corpus_main.cpp says what
# each file is): `build/tests/fuzz/twr_mcap_corpus tests/fuzz/corpus/mcap`.
add_executable(twr_mcap_corpus mcap_corpus_main.cpp)
target_link_libraries(twr_mcap_corpus PRIVATE twr_mcap)
twr_warnings(twr_mcap_corpus)

foreach(t ${fuzz_targets})
  add_executable(twr_fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(twr_fuzz_replay_${t} PRIVATE ${replay_libs_${t}})
  twr_warnings(twr_fuzz_replay_${t})
  add_test(NAME fuzz_replay.${t} COMMAND twr_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_replay.${t} PROPERTIES TIMEOUT 60 LABELS "unit;fuzz-replay")
endforeach()

find_program(TWR_CLANGXX clang++)
if(TWR_CLANGXX)
  set(fuzz_default ON)
else()
  set(fuzz_default OFF)
endif()
option(TWR_FUZZ "Build libFuzzer targets with clang++ and register the bounded fuzzing runs (label fuzz)" ${fuzz_default})
set(TWR_FUZZ_SECONDS 30 CACHE STRING "Bounded fuzzing: seconds per target")
if(NOT TWR_FUZZ)
  return()
endif()

# The code under test is compiled by clang++ with the fuzzer's instrumentation; the rest
# links from the project's own static libraries (libstdc++ both ways).
set(S ${PROJECT_SOURCE_DIR})
set(fuzz_sources_launch_config ${S}/launch/launch_config.cpp ${S}/launch/expect.cpp ${S}/launch/schema.cpp
  ${S}/comm/transport.cpp)
set(fuzz_sources_world_file ${S}/sim_world/world_file.cpp)
set(fuzz_sources_waypoints ${S}/cli/convoy_flags.cpp)
set(fuzz_sources_samples ${S}/guard/sample_guard.cpp ${PROJECT_BINARY_DIR}/idl/gen/twr.cxx)
set(fuzz_sources_mcap ${S}/mcap/records.cpp ${S}/mcap/reader.cpp ${S}/recording/cdr_view.cpp)
set(fuzz_libs_launch_config -lyaml-cpp)
set(fuzz_libs_world_file $<TARGET_FILE:twr_world> $<TARGET_FILE:twr_protocol> $<TARGET_FILE:twr_core> -lyaml-cpp)
set(fuzz_libs_waypoints $<TARGET_FILE:twr_core> -lyaml-cpp)
set(fuzz_libs_samples $<TARGET_FILE:twr_world> $<TARGET_FILE:twr_protocol> $<TARGET_FILE:twr_core> -lfastcdr)
set(fuzz_libs_mcap -lzstd -llz4)

set(fuzzers)
foreach(t ${fuzz_targets})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/twr_fuzz_${t})
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${TWR_CLANGXX} -std=c++20 -g -O1 -fsanitize=fuzzer,address -I${S} -I${CMAKE_CURRENT_SOURCE_DIR}
            -isystem ${PROJECT_BINARY_DIR}/idl/gen -isystem ${EIGEN3_INCLUDE_DIRS}
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp ${fuzz_sources_${t}} ${fuzz_libs_${t}} -o ${out}
    DEPENDS fuzz_${t}.cpp yaml_file.hpp ${fuzz_sources_${t}} twr_world twr_protocol twr_core twr_idl
    COMMENT "clang++ libFuzzer: twr_fuzz_${t}"
    VERBATIM)
  list(APPEND fuzzers ${out})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${t})
  add_test(NAME fuzz.${t}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                   ${out} -max_total_time=${TWR_FUZZ_SECONDS} -rss_limit_mb=1024 -artifact_prefix=${work}/crash-
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz.${t} PROPERTIES TIMEOUT 300 LABELS "fuzz" FIXTURES_REQUIRED twr_fuzzers)
  file(MAKE_DIRECTORY ${work})
endforeach()
add_custom_target(twr_fuzzers DEPENDS ${fuzzers})
add_test(NAME fuzz.build COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target twr_fuzzers)
set_tests_properties(fuzz.build PROPERTIES TIMEOUT 600 LABELS "fuzz" FIXTURES_SETUP twr_fuzzers)
