# The protocol rules (protocol/): in process, fake time, no DDS. Label "protocol".
# One test file per state machine; add a file to the list to add its tests.
set(TWR_PROTOCOL_TESTS
  robot_loop_test.cpp
  world_loop_test.cpp
  world_source_test.cpp
)
add_executable(twr_protocol_test ${TWR_PROTOCOL_TESTS})
target_link_libraries(twr_protocol_test PRIVATE twr_protocol GTest::gtest_main)
twr_warnings(twr_protocol_test)
twr_discover_tests(twr_protocol_test LABELS "protocol;unit" PROPERTIES TIMEOUT 30)
