# The launch file reader and its rules (twr_launch's launch_config.cpp).
add_executable(twr_launch_config_test launch_config_test.cpp launch_rules_test.cpp
  shm_cleanup_test.cpp)
target_link_libraries(twr_launch_config_test PRIVATE twr_launch GTest::gmock_main)
target_compile_definitions(twr_launch_config_test PRIVATE TWR_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")
twr_warnings(twr_launch_config_test)
twr_discover_tests(twr_launch_config_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# The launch schema's table (launch/schema.cpp), docs/launch.md's copy of it, and each
# child's argv builder against the child's own parser.
add_executable(twr_launch_schema_test schema_test.cpp)
target_link_libraries(twr_launch_schema_test PRIVATE twr_launch twr_sim_flags twr_robot twr_monitor_flags
  GTest::gmock_main)
target_compile_definitions(twr_launch_schema_test PRIVATE TWR_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
twr_warnings(twr_launch_schema_test)
twr_discover_tests(twr_launch_schema_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# The child supervisor and the run summary (shell children; no DDS).
add_executable(twr_supervisor_test supervisor_test.cpp supervisor_files_test.cpp files_test.cpp)
target_link_libraries(twr_supervisor_test PRIVATE twr_launch nlohmann_json::nlohmann_json GTest::gmock_main)
twr_warnings(twr_supervisor_test)
twr_discover_tests(twr_supervisor_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# The run summary's errors to the true reference (synthetic recordings; no DDS).
add_executable(twr_summary_test summary_test.cpp)
target_link_libraries(twr_summary_test PRIVATE twr_launch nlohmann_json::nlohmann_json GTest::gmock_main)
target_compile_definitions(twr_summary_test PRIVATE
  TWR_MCAP_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/mcap")
twr_warnings(twr_summary_test)
twr_discover_tests(twr_summary_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# Expectations, their JUnit XML (xmllint against junit.xsd) and the during-run gate.
add_executable(twr_expect_test expect_test.cpp)
target_link_libraries(twr_expect_test PRIVATE twr_launch GTest::gmock_main)
target_compile_definitions(twr_expect_test PRIVATE TWR_JUNIT_XSD="${CMAKE_CURRENT_SOURCE_DIR}/junit.xsd"
  TWR_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
twr_warnings(twr_expect_test)
twr_discover_tests(twr_expect_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# The RTPS port room of a domain and the launcher's check of it.
add_executable(twr_port_room_test port_room_test.cpp)
target_link_libraries(twr_port_room_test PRIVATE twr_launch GTest::gmock_main)
twr_warnings(twr_port_room_test)
twr_discover_tests(twr_port_room_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# The launcher's choice of discovery (no DDS).
add_executable(twr_discovery_plan_test discovery_test.cpp)
target_link_libraries(twr_discovery_plan_test PRIVATE twr_launch GTest::gmock_main)
twr_warnings(twr_discovery_plan_test)
twr_discover_tests(twr_discovery_plan_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
# docs/launch.md's schema block is what `twr-convoy schema` prints.
add_test(NAME launcher.schema_matches_docs
  COMMAND ${CMAKE_COMMAND} -DCONVOY=$<TARGET_FILE:twr-convoy> -DDOC=${PROJECT_SOURCE_DIR}/docs/launch.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/schema_doc.cmake)
set_tests_properties(launcher.schema_matches_docs PROPERTIES TIMEOUT 30 LABELS "unit;launch")
# runner: in the launch file and the launcher's use of it (no DDS, no child process).
add_executable(twr_runner_test runner_test.cpp)
target_link_libraries(twr_runner_test PRIVATE twr_launch GTest::gmock_main)
twr_warnings(twr_runner_test)
twr_discover_tests(twr_runner_test LABELS "unit;launch" PROPERTIES TIMEOUT 60)
