# twr_cli: command-line flag groups shared by the programs (CLI11, yaml-cpp); the DDS
# flags make a comm::Transport.
add_library(twr_cli controller_flags.cpp convoy_flags.cpp dds_flags.cpp rt_flags.cpp shutdown.cpp)
add_library(twr::cli ALIAS twr_cli)
target_include_directories(twr_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_cli PUBLIC twr_core twr_comm twr_version CLI11::CLI11 yaml-cpp)
twr_warnings(twr_cli)
