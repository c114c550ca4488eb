# twr_guard: checks on received states and commands (pure; the IDL types, no DDS use).
add_library(twr_guard message_check.cpp sample_guard.cpp state_batch.cpp)
add_library(twr::guard ALIAS twr_guard)
target_include_directories(twr_guard PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_guard PUBLIC twr_idl)
twr_warnings(twr_guard)
