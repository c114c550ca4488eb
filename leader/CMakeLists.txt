add_executable(twr-leader leader_main.cpp)
target_link_libraries(twr-leader PRIVATE twr_robot twr_core)
twr_warnings(twr-leader)
