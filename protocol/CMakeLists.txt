# twr_protocol: the processes' rules as state machines with time passed in (no DDS, no
# threads, no signals, no clock read): robot_loop (a leader or follower process) and
# world_loop (the world's step and command acceptance rules) and world_source (whose states
# and rosters a robot believes).
add_library(twr_protocol STATIC robot_loop.cpp robot_loop_roster.cpp world_loop.cpp world_source.cpp)
add_library(twr::protocol ALIAS twr_protocol)
target_include_directories(twr_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_protocol PUBLIC twr_core)
twr_warnings(twr_protocol)
