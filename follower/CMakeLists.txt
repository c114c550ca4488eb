add_executable(twr-follower follower_main.cpp)
target_link_libraries(twr-follower PRIVATE twr_robot twr_core)
twr_warnings(twr-follower)
