# twr_comm_test: unit tests of comm/ (Fast DDS glue) and one multi-process check.
#
# DDS domain ids: the project gives tests domains 100-199; comm's tests own 100-109.
# Each DDS test gets its own domain id from here as a compile definition
# (TWR_TEST_DOMAIN_<NAME>), so tests running in parallel (ctest -j) never see each
# other. All of them stay on this machine (loopback-only profiles).

# Helper process for the multi-process test: writes N RobotState samples.
add_executable(twr_comm_test_writer test_writer_main.cpp)
target_link_libraries(twr_comm_test_writer PRIVATE twr_comm)
twr_warnings(twr_comm_test_writer)

add_executable(twr_comm_test
  basics_test.cpp
  matched_set_test.cpp
  multiprocess_test.cpp
  pubsub_test.cpp
  transport_test.cpp
)
target_link_libraries(twr_comm_test PRIVATE twr_comm GTest::gtest_main)
target_compile_definitions(twr_comm_test PRIVATE
  TWR_TEST_DOMAIN_STATE=100
  TWR_TEST_DOMAIN_STATUS=101
  TWR_TEST_DOMAIN_ROSTER=102
  TWR_TEST_DOMAIN_SHM=103
  TWR_TEST_DOMAIN_UDP_LOOPBACK=104
  TWR_TEST_DOMAIN_LOCATORS=105
  TWR_TEST_DOMAIN_DEADLINE=106
  TWR_TEST_DOMAIN_UDP_INTERFACE=107
  TWR_TEST_DOMAIN_MULTIPROCESS=108
  TWR_TEST_DOMAIN_MISC=109
  TWR_COMM_TEST_WRITER="$<TARGET_FILE:twr_comm_test_writer>"
)
add_dependencies(twr_comm_test twr_comm_test_writer)
twr_warnings(twr_comm_test)
# RESOURCE_LOCK dds: tests that check /dev/shm for leftovers (tests/integration) must
# not see this suite's live segments, so DDS test processes never overlap.
twr_discover_tests(twr_comm_test LABELS "unit;comm" PROPERTIES TIMEOUT 60 RESOURCE_LOCK dds)
