# twr_launch: the launch file, the child-process supervisor and the run summary;
# twr-convoy: the launcher.
add_library(twr_launch discovery.cpp expect.cpp gate.cpp grants.cpp launch_config.cpp port_room.cpp programs.cpp
  runner.cpp schema.cpp shm_cleanup.cpp summary.cpp supervisor.cpp files.cpp)
target_include_directories(twr_launch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_launch PUBLIC twr_core twr_plot yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE twr_comm twr_cli)
# The build tree: its programs are used only by a program that runs from it (programs.hpp).
target_compile_definitions(twr_launch PRIVATE TWR_BUILD_DIR="${PROJECT_BINARY_DIR}"
  TWR_DISCOVERY_SERVER_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/discovery-server")
twr_warnings(twr_launch)

add_executable(twr-convoy convoy_main.cpp children.cpp)
target_link_libraries(twr-convoy PRIVATE twr_launch twr_comm twr_cli twr_sim_flags twr_robot twr_monitor_flags)
twr_program_paths(twr-convoy twr-sim twr-leader twr-follower twr-monitor)
twr_warnings(twr-convoy)
