# twr_world: the world's physics and the offline runner (pure; no DDS).
add_library(twr_world offline.cpp world.cpp)
add_library(twr::world ALIAS twr_world)
target_include_directories(twr_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_world PUBLIC twr_core twr_protocol)
twr_warnings(twr_world)

# twr_live_world: the same world over DDS (lockstep), and its YAML robots file.
add_library(twr_live_world live_run.cpp live_world.cpp realtime_world.cpp world_file.cpp world_link.cpp)
target_include_directories(twr_live_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_live_world PUBLIC twr_world twr_protocol twr_comm twr_cli twr_guard yaml-cpp)
twr_warnings(twr_live_world)

# twr-sim's flags (the launcher builds its argv with them).
add_library(twr_sim_flags sim_flags.cpp)
target_include_directories(twr_sim_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_sim_flags PUBLIC twr_cli)
twr_warnings(twr_sim_flags)

add_executable(twr-sim sim_main.cpp)
target_link_libraries(twr-sim PRIVATE twr_live_world twr_sim_flags twr_cli)
twr_warnings(twr-sim)

add_library(twr_paper paper.cpp plots.cpp)
target_include_directories(twr_paper PUBLIC ${PROJECT_SOURCE_DIR})
# twr_plot runs gnuplot (without a shell).
target_link_libraries(twr_paper PUBLIC twr_world PRIVATE twr_plot)
twr_warnings(twr_paper)

add_executable(twr-paper paper_main.cpp)
target_link_libraries(twr-paper PRIVATE twr_paper twr_version CLI11::CLI11)
twr_warnings(twr-paper)
