# twr_protocol: the protocol rules as pure state machines (time passed in; no DDS, no
# threads, no signals).
add_library(twr_protocol STATIC world_loop.cpp)
add_library(twr::protocol ALIAS twr_protocol)
target_include_directories(twr_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_protocol PUBLIC twr_core)
twr_warnings(twr_protocol)
