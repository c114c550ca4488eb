# twr_robot: a robot process's DDS endpoints, an adapter over protocol::RobotLoop.
add_library(twr_robot convert.cpp node_batch.cpp node_flags.cpp node_status.cpp node_world.cpp robot_flags.cpp
  robot_node.cpp)
target_include_directories(twr_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_robot PUBLIC twr_comm twr_cli twr_core twr_guard twr_protocol)
twr_warnings(twr_robot)
