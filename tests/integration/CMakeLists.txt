# Multi-process integration tests. Each test gets its own DDS domain id (100-199 are the
# tests'; this directory uses 120-139), a TIMEOUT, and the "dds" resource lock so that its
# /dev/shm check sees only its own processes.
# Test-only: writes crafted bad samples on one robot's topics (bad_input_test.cpp).
add_executable(twr-injector injector_main.cpp)
target_link_libraries(twr-injector PRIVATE twr_comm twr_guard CLI11::CLI11)
twr_warnings(twr-injector)

add_executable(twr_integration_test bad_input_test.cpp cli_test.cpp fault_test.cpp impairment_test.cpp launcher_test.cpp lockstep_test.cpp
  monitor_test.cpp process_group.cpp realtime_test.cpp)
target_link_libraries(twr_integration_test PRIVATE twr_launch twr_plot nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(twr_integration_test PRIVATE
  TWR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
)
twr_program_paths(twr_integration_test twr-sim twr-leader twr-follower twr-monitor twr-convoy twr-injector)
twr_warnings(twr_integration_test)

# twr_integration_test_case(NAME FILTER DOMAIN TIMEOUT [LOCKS...])
function(twr_integration_test_case name filter domain timeout)
  add_test(NAME ${name} COMMAND twr_integration_test --gtest_filter=${filter})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "TWR_TEST_DOMAIN=${domain}"
    TIMEOUT ${timeout}
    RESOURCE_LOCK "dds;${ARGN}"
    LABELS "integration")
endfunction()

twr_integration_test_case(lockstep.paper_equals_offline
  Lockstep.PaperRunEqualsOfflineByteForByteTwice 120 180)
twr_integration_test_case(lockstep.five_followers_circle
  Lockstep.FiveFollowersOnACircleKeepTheirReferences 121 300)
twr_integration_test_case(lockstep.twelve_processes
  Lockstep.TwelveProcessesDiscoverEachOtherAndRun500Steps 122 240)
# Real-time tests also take the "realtime" lock (never two at once).
twr_integration_test_case(realtime.paper_chain_of_three
  RealTime.ChainOfThreeConvergesOnThePaperScenario 123 120 realtime)
twr_integration_test_case(realtime.control_50hz_world_200hz
  RealTime.FiftyHertzControlAgainstA200HzWorldConverges 124 120 realtime)
twr_integration_test_case(realtime.silent_follower_brakes
  RealTime.ASilentFollowerIsBrakedWithinTheTimeoutPlusOneStep 125 120 realtime)
twr_integration_test_case(monitor.headless_json
  Monitor.HeadlessJsonMatchesTheWorldsRecording 126 120)
twr_integration_test_case(monitor.dashboard_tmux
  Monitor.DashboardInTmuxShowsRobotsAndMapAndQuitsCleanly 127 180 realtime)
twr_integration_test_case(launcher.yaml_lockstep_summary
  Launcher.YamlRunInLockstepWithItsSummary 128 240)
twr_integration_test_case(launcher.sigint
  Launcher.SigintStopsEveryChildAndLeavesNoSegment 129 120 realtime)
twr_integration_test_case(launcher.failing_child
  Launcher.AFailingChildFailsTheLaunchAndIsNamed 130 120)
twr_integration_test_case(launcher.restart_killed_child
  Launcher.AKilledChildIsRestartedAndItsSegmentsRemoved 133 180 realtime)
twr_integration_test_case(launcher.bad_yaml Launcher.BadYamlNamesFileLineAndColumn 131 60)
twr_integration_test_case(launcher.busy_domain Launcher.RefusesABusyDomainUnlessForced 132 90)

twr_integration_test_case(impairment.lockstep_equals_offline
  Impairment.LockstepWithDelayJitterAndLossEqualsOfflineByteForByte 134 180)
twr_integration_test_case(impairment.realtime_delay_compensated
  Impairment.RealTimeDelayActsOnTheWallClockAndCompensationConverges 135 120 realtime)
twr_integration_test_case(impairment.lossy_udp_five_robots
  Impairment.TwentyPercentNetworkLossFiveRobotsCompleteTheRun 136 150 realtime)
twr_integration_test_case(fault.leader_killed
  Fault.LeaderKilledTheConvoyStopsBehindItSafely 137 120 realtime)
twr_integration_test_case(fault.follower_killed_and_restarted
  Fault.FollowerKilledIsBrakedAndARestartResumesTheConvoy 138 120 realtime)
# Bad input (issue 9): domains 170-189.
twr_integration_test_case(bad_input.samples
  BadInput.CraftedSamplesAreDroppedCountedAndMoveNoRobot 170 120)
twr_integration_test_case(bad_input.duplicate_id_second
  BadInput.ASecondFollowerWithATakenIdRefusesToStart 171 60)
twr_integration_test_case(bad_input.duplicate_id_at_once
  BadInput.TwoFollowersStartedAtOnceWithOneIdLeaveExactlyOne 172 60)
twr_integration_test_case(bad_input.missing_target
  BadInput.AFollowerWhoseTargetIsMissingWaitsAndDoesNotMove 173 60)

add_test(NAME cli.command_lines COMMAND twr_integration_test --gtest_filter=CommandLine.*)
set_tests_properties(cli.command_lines PROPERTIES TIMEOUT 120 LABELS "integration")
