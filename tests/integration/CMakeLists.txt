# Multi-process integration tests. Each test gets its own DDS domain id (100-199 are the
# tests'; this directory uses ids from 116 to 199), a TIMEOUT, and namespaces of its own or
# the "dds" resource lock (below), so that its /dev/shm check sees only its own processes.
# Test-only: writes crafted bad samples on one robot's topics (bad_input_test.cpp).
add_executable(twr-injector injector_main.cpp)
target_link_libraries(twr-injector PRIVATE twr_comm twr_guard CLI11::CLI11)
twr_warnings(twr-injector)
# Test-only: replays and forges a domain's datagrams on lo (forge_test.cpp).
add_executable(twr-forger forger_main.cpp)
target_link_libraries(twr-forger PRIVATE CLI11::CLI11)
twr_warnings(twr-forger)

add_executable(twr_integration_test bad_input_test.cpp cli_test.cpp fault_test.cpp hosts_test.cpp hosts_launch_test.cpp impairment_test.cpp
  launch_files_test.cpp launcher_test.cpp lockstep_test.cpp monitor_test.cpp process_group.cpp realtime_test.cpp
  secure_test.cpp capture_test.cpp forge_test.cpp world_rules_test.cpp
  discovery_test.cpp recording_test.cpp)
target_link_libraries(twr_integration_test PRIVATE twr_launch twr_plot twr_mcap twr_version twr_comm nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(twr_integration_test PRIVATE
  TWR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  TWR_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch"
  TWR_JUNIT_XSD="${PROJECT_SOURCE_DIR}/tests/launch/junit.xsd"
  TWR_DISCOVERY_SERVER_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/discovery-server"
  TWR_KILL_SURVIVAL_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/kill-survival"
  TWR_BUILD_DIR="${PROJECT_BINARY_DIR}"
)
if(TWR_MAN_PAGES)
  target_compile_definitions(twr_integration_test PRIVATE TWR_MAN_DIR="${PROJECT_BINARY_DIR}/man")
endif()
twr_program_paths(twr_integration_test twr-sim twr-leader twr-follower twr-monitor twr-convoy twr-injector
  twr-forger twr-plot twr-bench twr-design twr-paper twr-replay)
twr_warnings(twr_integration_test)

# The security tests' intruder: writes one robot's commands with any DDS flags.
add_executable(twr_test_cmd_writer cmd_writer_main.cpp)
target_link_libraries(twr_test_cmd_writer PRIVATE twr_comm twr_cli)
twr_warnings(twr_test_cmd_writer)
target_compile_definitions(twr_integration_test PRIVATE
  TWR_TEST_CMD_WRITER_BIN="$<TARGET_FILE:twr_test_cmd_writer>"
  TWR_TEST_PKI="${CMAKE_CURRENT_BINARY_DIR}/pki"
  TWR_TEST_PKI_OTHER="${CMAKE_CURRENT_BINARY_DIR}/pki-other"
  TWR_DISCOVERY_SERVER_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/discovery-server"
  TWR_MAKE_PKI="${PROJECT_SOURCE_DIR}/scripts/make-pki"
)
add_dependencies(twr_integration_test twr_test_cmd_writer)

# Isolation (scripts/isolated): each test on a network namespace and a
# /dev/shm of its own, when configure can make them (root). Isolated tests never see each
# other, so they need no common lock and three run at once (CMakePresets.json: jobs 3):
# - real-time tests (argument "realtime") at niceness 0, two at once at most: each takes one
#   of the locks "realtime_a" and "realtime_b", in turn as they are registered;
# - real-time tests whose figures are timings (argument "realtime_alone": step deadlines,
#   braking within so many steps) take both, so no other real-time convoy runs beside them;
# - every other test (lock "cpu": a lockstep convoy runs as fast as the CPU lets it, and two
#   at once starve their passive monitors of samples) at niceness 10, one at a time.
# Without isolation every test takes the "dds" lock: one at a time, as its /dev/shm check
# must see only its own processes. -DTWR_ISOLATE_TESTS=OFF forces that mode.
option(TWR_ISOLATE_TESTS "Run each multi-process test in namespaces of its own when possible" ON)
set(TWR_ISOLATE ${PROJECT_SOURCE_DIR}/scripts/isolated)
set(twr_isolated OFF)
if(TWR_ISOLATE_TESTS AND NOT TWR_NO_ISOLATION)  # probed in tests/CMakeLists.txt
  set(twr_isolated ON)
endif()
if(twr_isolated)
  message(STATUS "Multi-process tests: each in namespaces of its own (scripts/isolated), up to three at once")
elseif(TWR_NO_ISOLATION)
  message(STATUS "Multi-process tests: one at a time on the host's loopback (${TWR_NO_ISOLATION})")
else()
  message(STATUS "Multi-process tests: one at a time on the host's loopback (TWR_ISOLATE_TESTS=OFF)")
endif()

# twr_integration_test_case(NAME FILTER DOMAIN TIMEOUT [LOCKS...])
# LOCKS: "realtime" or "realtime_alone" (above), or any other resource lock.
# hosts.* tests make network namespaces of their own and run outside scripts/isolated.
set_property(GLOBAL PROPERTY twr_realtime_pool a)
function(twr_integration_test_case name filter domain timeout)
  set(locks ${ARGN})
  set(realtime OFF)
  if("realtime" IN_LIST locks OR "realtime_alone" IN_LIST locks)
    set(realtime ON)
  endif()
  if("realtime_alone" IN_LIST locks OR (NOT twr_isolated AND realtime) OR name MATCHES "^hosts\\.")
    list(APPEND locks realtime_a realtime_b)
  elseif(realtime)
    get_property(pool GLOBAL PROPERTY twr_realtime_pool)
    list(APPEND locks realtime_${pool})
    if(pool STREQUAL "a")
      set_property(GLOBAL PROPERTY twr_realtime_pool b)
    else()
      set_property(GLOBAL PROPERTY twr_realtime_pool a)
    endif()
  endif()
  list(REMOVE_ITEM locks realtime realtime_alone)
  if(twr_isolated AND NOT name MATCHES "^hosts\\.")
    set(nice 0)
    if(NOT realtime)
      set(nice 10)
      list(APPEND locks cpu)
    endif()
    add_test(NAME ${name} COMMAND ${TWR_ISOLATE} --nice ${nice} $<TARGET_FILE:twr_integration_test>
      --gtest_filter=${filter})
  else()
    add_test(NAME ${name} COMMAND twr_integration_test --gtest_filter=${filter})
    list(APPEND locks dds)
  endif()
  list(REMOVE_DUPLICATES locks)
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} LABELS "integration"
    ENVIRONMENT "TWR_TEST_DOMAIN=${domain};TWR_SKIP_NOTE=${TWR_SKIP_NOTES}/${name}.txt;TWR_NO_ISOLATION=${TWR_NO_ISOLATION}")
  if(locks)
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK "${locks}")
  endif()
endfunction()

twr_integration_test_case(lockstep.paper_equals_offline
  Lockstep.PaperRunEqualsOfflineByteForByteTwice 120 180)
twr_integration_test_case(lockstep.five_followers_circle
  Lockstep.FiveFollowersOnACircleKeepTheirReferences 121 300)
twr_integration_test_case(lockstep.twelve_processes
  Lockstep.TwelveProcessesDiscoverEachOtherAndRun500Steps 122 240)
twr_integration_test_case(lockstep.batch_paper_equals_offline
  Lockstep.BatchedStatesPaperRunEqualsOfflineByteForByte 116 180)
twr_integration_test_case(lockstep.batch_equals_topics
  Lockstep.BatchedStatesEqualPerRobotTopicsAndTheMonitorSeesEveryRobot 117 240)
# Real-time tests whose figures are timings: no other real-time convoy beside them.
twr_integration_test_case(realtime.paper_chain_of_three
  RealTime.ChainOfThreeConvergesOnThePaperScenario 123 120 realtime_alone)
twr_integration_test_case(realtime.control_50hz_world_200hz
  RealTime.FiftyHertzControlAgainstA200HzWorldConverges 124 120 realtime_alone)
twr_integration_test_case(realtime.silent_follower_brakes
  RealTime.ASilentFollowerIsBrakedWithinTheTimeoutPlusOneStep 125 120 realtime_alone)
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
twr_integration_test_case(launch_files.stop_and_go LaunchFiles.StopAndGo 110 300)
twr_integration_test_case(launch_files.figure8 LaunchFiles.FigureEight 111 300)
twr_integration_test_case(launch_files.demo LaunchFiles.Demo 112 300)
twr_integration_test_case(launch_files.chain20 LaunchFiles.ChainOfTwenty 113 300)
twr_integration_test_case(launch_files.paper LaunchFiles.Paper 114 300)
twr_integration_test_case(launcher.world_killed_summary
  Launcher.AWorldKilledMidRunStillGetsItsSummary 143 150 realtime)
twr_integration_test_case(monitor.stop_while_samples_arrive
  Monitor.StoppingWhileSamplesArriveNeverCrashes 142 150 realtime)
twr_integration_test_case(launcher.children_die_with_launcher
  Launcher.ChildrenDoNotOutliveAKilledLauncher 147 120 realtime)
twr_integration_test_case(launcher.bad_yaml Launcher.BadYamlNamesFileLineAndColumn 131 60)
twr_integration_test_case(launcher.busy_domain Launcher.RefusesABusyDomainUnlessForced 132 90)
twr_integration_test_case(launcher.twr_domain
  Launcher.TwrDomainPicksTheDomainAndAHighOneIsWarnedAbout 158 120)
twr_integration_test_case(launcher.no_overwrite Launcher.AnEarlierRunIsNotOverwrittenUnlessForced 159 180)
twr_integration_test_case(launcher.test_pass_junit Launcher.TestOfAPassingFileExitsZeroAndWritesValidJunit 165 240)
twr_integration_test_case(launcher.test_expectation_fails
  Launcher.ABrokenExpectationExitsThreeNamingCheckRobotAndValue 166 150)
twr_integration_test_case(launcher.test_during_gate Launcher.ADuringRunGateStopsTheRunEarly 167 150)
twr_integration_test_case(launcher.test_frozen_follower
  Launcher.AFrozenFollowerFailsItsMaxErrorExpectation 168 180 realtime)

twr_integration_test_case(impairment.lockstep_equals_offline
  Impairment.LockstepWithDelayJitterAndLossEqualsOfflineByteForByte 134 180)
twr_integration_test_case(impairment.realtime_delay_compensated
  Impairment.RealTimeDelayActsOnTheWallClockAndCompensationConverges 135 120 realtime_alone)
twr_integration_test_case(impairment.lossy_udp_five_robots
  Impairment.TwentyPercentNetworkLossFiveRobotsCompleteTheRun 136 150 realtime_alone)
# Label "lossy", left out of the default run (CMakePresets.json): over Fast DDS's test UDP
# transport, participant discovery (SPDP) sometimes stays incomplete and one-sided for
# the whole start timeout: in one failed run the world saw 4 of the 5 robots, no robot saw
# the world, and the followers saw 1 to 4 of the others (the start reports of twr-sim and
# of each robot; about 1 run in 6 on a 2-core machine, with the matched-status fix of
# comm/endpoint_util.hpp in). Cause not found yet. Run it with: ctest --test-dir build -L lossy
set_tests_properties(impairment.lossy_udp_five_robots PROPERTIES LABELS "lossy")
twr_integration_test_case(fault.leader_killed
  Fault.LeaderKilledTheConvoyStopsBehindItSafely 137 120 realtime)
twr_integration_test_case(fault.follower_killed_and_restarted
  Fault.FollowerKilledIsBrakedAndARestartResumesTheConvoy 138 120 realtime)
twr_integration_test_case(fault.world_killed_hold_resume
  Fault.WorldKilledRobotsHoldThenResumeOrStayAsConfigured 139 150 realtime)
twr_integration_test_case(fault.frozen_follower
  Fault.AFollowerFrozenForOneSecondIsBrakedAndRecovers 140 120 realtime)
twr_integration_test_case(fault.kill_survival_script
  Fault.KillSurvivalScriptRunsAConvoyAndRefusesBadInput 148 120 realtime)
twr_integration_test_case(fault.retarget_removed_robot
  Fault.ARobotRemovedFromTheWorldIsReplacedByItsTargetForTheRobotBehind 141 120 realtime)
twr_integration_test_case(fault.retarget_removed_robot_batch
  Fault.WithBatchedStatesARemovedRobotIsReplacedByItsTarget 118 120 realtime)
twr_integration_test_case(fault.holding_robot_stays
  Fault.AHoldingRobotStaysInTheWorldAndStandsStill 144 120 realtime)
# A real-time convoy whose output directory is a 64 KiB tmpfs (disk_full_test.sh; root
# only, else skipped with the reason): every lost write named with its errno, the world
# runs to its end, exit 1. Domain 189.
set(twr_disk_full_locks realtime_a realtime_b)
set(twr_disk_full_wrap "")
if(twr_isolated)
  set(twr_disk_full_wrap ${TWR_ISOLATE} --nice 0)
else()
  list(APPEND twr_disk_full_locks dds)
endif()
add_test(NAME fault.disk_full COMMAND ${twr_disk_full_wrap} ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh
  $<TARGET_FILE:twr-convoy> 189 ${CMAKE_CURRENT_BINARY_DIR}/tmp/disk_full)
set_tests_properties(fault.disk_full PROPERTIES TIMEOUT 120 LABELS "integration"
  RESOURCE_LOCK "${twr_disk_full_locks}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
  ENVIRONMENT "TWR_SKIP_NOTE=${TWR_SKIP_NOTES}/fault.disk_full.txt")
twr_integration_test_case(fault.sigterm_writes_hold
  Fault.ARobotStoppedBySigtermHoldsAtOnce 145 120 realtime)
# A robot without a world names what it discovered: domain 169.
twr_integration_test_case(fault.no_world_names_what_it_discovered
  Fault.ARobotWithoutAWorldNamesTheParticipantsItDiscovered 169 60)
twr_integration_test_case(fault.slow_follower_stops
  Fault.AFollowerAtATenthOfAHertzStopsAtOnce 146 120 realtime)
# The world's rules (protocol/world_loop.hpp): domains 160-164.
twr_integration_test_case(fault.foreign_cmd_writer_locks_nothing
  WorldRules.AForeignWriterOnARobotsCommandsLocksNothingOnceItStops 160 120 realtime)
twr_integration_test_case(fault.lockstep_follower_restarted
  WorldRules.LockstepFollowerKilledAndRestartedFinishes 161 180 realtime)
twr_integration_test_case(world.two_cmd_writers_reported
  WorldRules.TwoWritersOnOneRobotsCommandsAreReported 162 90 realtime)
twr_integration_test_case(world.no_stand_in_for_a_missing_follower
  WorldRules.NoReaderOrForeignWriterStandsInForAMissingFollower 163 90)
# The same hijack by a foreign DDS implementation: a Cyclone DDS writer built from
# idl/twr.idl (tests/integration/cyclone). Without Cyclone DDS (scripts/install-deps
# installs it) the test is still registered and skips, saying why. Domain 184.
find_package(CycloneDDS QUIET)
find_program(CYCLONE_IDLC idlc)  # cyclonedds-tools
if(CycloneDDS_FOUND AND CYCLONE_IDLC)
  add_subdirectory(cyclone)
  target_compile_definitions(twr_integration_test PRIVATE
    TWR_CYCLONE_CMD_WRITER_BIN="$<TARGET_FILE:twr_cyclone_cmd_writer>")
  add_dependencies(twr_integration_test twr_cyclone_cmd_writer)
else()
  message(STATUS "Cyclone DDS (its library or idlc) not found: fault.cyclone_cmd_writer_locks_nothing will skip")
endif()
twr_integration_test_case(fault.cyclone_cmd_writer_locks_nothing
  WorldRules.ACycloneDdsWriterOnARobotsCommandsLocksNothingOnceItStops 184 120 realtime)
set_tests_properties(fault.cyclone_cmd_writer_locks_nothing PROPERTIES
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Forged states of robot 0 by the same foreign peer, seq 2^62 + k: domain 188.
twr_integration_test_case(fault.cyclone_state_forger_locks_nothing
  WorldRules.ACycloneDdsForgerOfTheLeadersStatesLocksNoRobotOut 188 120 realtime)
set_tests_properties(fault.cyclone_state_forger_locks_nothing PROPERTIES
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Bad input: domains 170-173.
twr_integration_test_case(bad_input.samples
  BadInput.CraftedSamplesAreDroppedCountedAndMoveNoRobot 170 120)
twr_integration_test_case(bad_input.forged_batches
  BadInput.ForgedBatchEntriesAreDroppedCountedAndMoveNoRobot 119 180)
twr_integration_test_case(bad_input.duplicate_id_second
  BadInput.ASecondFollowerWithATakenIdRefusesToStart 171 60)
twr_integration_test_case(bad_input.duplicate_id_at_once
  BadInput.TwoFollowersStartedAtOnceWithOneIdLeaveExactlyOne 172 60)
twr_integration_test_case(bad_input.missing_target
  BadInput.AFollowerWhoseTargetIsMissingWaitsAndDoesNotMove 173 60)
twr_integration_test_case(bad_input.forged_status
  BadInput.AForgedStatusWithNoClaimDoesNotStopAFollower 115 60)
# DDS Security: two PKIs made at test time (never committed), the second with another
# CA. Domains 150-153.
add_test(NAME secure.pki COMMAND sh -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/pki' '${CMAKE_CURRENT_BINARY_DIR}/pki-other' && '${PROJECT_SOURCE_DIR}/scripts/make-pki' '${CMAKE_CURRENT_BINARY_DIR}/pki' 3 'twr-test CA' && '${PROJECT_SOURCE_DIR}/scripts/make-pki' '${CMAKE_CURRENT_BINARY_DIR}/pki-other' 1 'twr-other CA'")
set_tests_properties(secure.pki PROPERTIES FIXTURES_SETUP twr_pki TIMEOUT 60 LABELS "integration")
add_test(NAME secure.bundles COMMAND twr_integration_test
  --gtest_filter=SecureBundles.EachBundleHoldsExactlyItsOwnCredentialsWithPrivateKeys)
set_tests_properties(secure.bundles PROPERTIES FIXTURES_REQUIRED twr_pki TIMEOUT 30 LABELS "integration")
add_test(NAME secure.governance_origin_auth COMMAND twr_integration_test
  --gtest_filter=SecureBundles.TheRosterAndTheStatusesAreOriginAuthenticated)
set_tests_properties(secure.governance_origin_auth PROPERTIES FIXTURES_REQUIRED twr_pki TIMEOUT 30
  LABELS "integration")
twr_integration_test_case(secure.launched_convoy_converges
  Secure.LaunchedConvoyRunsAndConverges 150 120)
twr_integration_test_case(secure.no_credentials
  Secure.AProcessWithoutCredentialsReceivesNothingAndMovesNoRobot 151 90 realtime)
twr_integration_test_case(secure.impostor_identity
  Secure.Robot2sIdentityCannotWriteRobot3sCommands 152 90 realtime)
twr_integration_test_case(secure.other_ca
  Secure.ACertificateFromAnotherCaIsRejected 153 90 realtime)
# What the wire shows (raw socket on lo, root only: exit code 77 = skipped, the reason
# printed). Domains 174-175.
twr_integration_test_case(secure.capture_plain
  Capture.WithoutSecurityTheWireShowsStatesAndTopicNames 174 120 realtime)
twr_integration_test_case(secure.capture_secure
  Capture.WithSecurityNoStateAndNoTopicOutsideTheHandshakeIsOnTheWire 175 120 realtime)
set_tests_properties(secure.capture_plain secure.capture_secure PROPERTIES SKIP_RETURN_CODE 77)
# An on-path attacker replaying and forging robot 1's commands (raw socket on lo, root
# only: GTEST_SKIP with the reason). Domains 195-196.
twr_integration_test_case(secure.forge_plain
  Forge.WithoutSecurityForgedCommandsReachTheWorldWhoseRulesRefuseThem 195 120 realtime)
twr_integration_test_case(secure.forge_secure
  Forge.WithSecurityForgedAndReplayedDatagramsAreRefused 196 120 realtime)
set_tests_properties(secure.forge_plain secure.forge_secure PROPERTIES
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
set_tests_properties(secure.forge_secure PROPERTIES FIXTURES_REQUIRED twr_pki)
# Read and write access control of single identities. Domains 176-177.
twr_integration_test_case(secure.read_other_cmd
  Secure.AFollowersIdentityCannotReadAnotherRobotsCommands 176 60)
twr_integration_test_case(secure.monitor_writes_nothing
  Secure.TheMonitorsIdentityCannotWriteAnything 177 90)
# Targets the PKI does not grant. Domains 178-179.
twr_integration_test_case(secure.ungranted_target
  Secure.AFollowerTrackingARobotThePkiDoesNotGrantExitsOne 178 60)
twr_integration_test_case(secure.launch_ungranted
  Secure.TheLauncherRefusesTargetsThePkiDoesNotGrant 179 60)
# Re-targeting at run time under security. Domains 180-181.
twr_integration_test_case(secure.retarget_denied
  SecureRetarget.WithoutTheChainGrantedTheFollowerIsRefusedItsNewTargetAndExitsOne 180 120 realtime)
twr_integration_test_case(secure.retarget_granted
  SecureRetarget.WithTheChainGrantedTheFollowerTracksItsNewTarget 181 120 realtime)
set_tests_properties(secure.launched_convoy_converges secure.no_credentials secure.impostor_identity
  secure.other_ca secure.capture_secure secure.read_other_cmd secure.monitor_writes_nothing
  secure.ungranted_target secure.launch_ungranted secure.retarget_denied secure.retarget_granted
  PROPERTIES FIXTURES_REQUIRED twr_pki)

# Across hosts: network namespaces (root only; GTEST_SKIP with the reason, which ctest
# prints at the end of its run). Domains 154-156. hosts.cleanup removes the tests'
# namespaces after them, also when ctest killed one at its timeout.
twr_integration_test_case(hosts.multicast AcrossHosts.ConvoyConvergesWithMulticastDiscovery 154 90 realtime)
twr_integration_test_case(hosts.discovery_server AcrossHosts.ConvoyConvergesThroughADiscoveryServer 155 90 realtime)
twr_integration_test_case(hosts.failed_setup_leaves_nothing
  AcrossHosts.AFailedSetupRemovesWhatItMadeAndSkips 156 60)
# One launch file across the namespaces (runner: [ip, netns, exec, ...]); domains 186-187.
# launch.bad_runner needs no root and starts nothing (a configuration error); it has a
# domain of its own (198) so that a launcher that wrongly started would stay on it.
twr_integration_test_case(hosts.launch_runner LaunchAcrossHosts.OneLaunchFileRunsTheConvoyOnThreeHosts 186 180)
twr_integration_test_case(launch.bad_runner LaunchRunner.* 198 60)
twr_integration_test_case(hosts.launch_runner_sigterm
  LaunchAcrossHosts.SigtermToTheLauncherStopsEveryRemoteChild 187 150 realtime)
# The followers through ssh (an OpenSSH client on a, a Dropbear server on c): domain 185.
twr_integration_test_case(hosts.launch_ssh
  LaunchAcrossHosts.ThroughSshTheFollowersRunOnTheirHostAndStopWithTheLauncher 185 240 realtime)
set(twr_hosts_tests hosts.multicast hosts.discovery_server hosts.failed_setup_leaves_nothing hosts.launch_runner
  hosts.launch_runner_sigterm hosts.launch_ssh)
set_tests_properties(${twr_hosts_tests} PROPERTIES
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" FIXTURES_REQUIRED twr_netns)
add_test(NAME hosts.cleanup COMMAND sh -c
  "for d in 154 155 156 185 186 187; do for h in a b c sw; do for p in $(/usr/sbin/ip netns pids twr$d-$h 2>/dev/null); do kill -9 $p; done; /usr/sbin/ip netns del twr$d-$h 2>/dev/null; done; done; true")
set_tests_properties(hosts.cleanup PROPERTIES FIXTURES_CLEANUP twr_netns TIMEOUT 30 LABELS "integration")

add_test(NAME cli.command_lines COMMAND twr_integration_test --gtest_filter=CommandLine.*)
set_tests_properties(cli.command_lines PROPERTIES TIMEOUT 120 LABELS "integration")

# Discovery: the launcher's own Discovery Server, and a user's server on a free domain.
twr_integration_test_case(discovery.own_server Discovery.TheLauncherStartsItsOwnServerReportsItAndStopsIt 182 150)
twr_integration_test_case(discovery.users_server Discovery.AUsersServerDoesNotMakeTheDomainLookBusy 183 150)
# Recordings (MCAP): domains 190-194. The @mcap/core check installs its npm packages into
# the build tree on first use (skipped, saying why, without node, npm or the registry).
target_compile_definitions(twr_integration_test PRIVATE
  TWR_MCAP_JS_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/mcap_js"
  TWR_MCAP_JS_DIR="${CMAKE_CURRENT_BINARY_DIR}/mcap_js"
  TWR_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/twr.idl"
)
twr_integration_test_case(recording.mcap_core_reads_convoy
  Recording.LockstepConvoyRecordingIsReadByMcapCoreAndEqualsTheWorld 190 420)
set_tests_properties(recording.mcap_core_reads_convoy PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
twr_integration_test_case(recording.killed_and_stopped_monitor
  Recording.AMonitorKilledLeavesAFileReadToItsLastChunkAndSigtermAWholeOne 191 180)
twr_integration_test_case(recording.replay_into_monitor
  Recording.ReplayOfALockstepRunIntoTheMonitorReproducesItsFigures 192 300)
twr_integration_test_case(recording.bad_flags Recording.BadFlagsOfReplayAndMonitorAreNamed 194 60)
twr_integration_test_case(recording.replay_sigint Recording.ReplayStopsOnSigintDuringALongSleep 193 60)
