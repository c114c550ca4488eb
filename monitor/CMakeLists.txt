# twr_monitor: what the monitor knows (model), its DDS readers (link), the ncurses
# dashboard and the JSON report; twr-monitor is the program.
set(CURSES_NEED_WIDE TRUE)
find_package(Curses REQUIRED)

add_library(twr_monitor dashboard.cpp link.cpp model.cpp report.cpp)
target_include_directories(twr_monitor PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(twr_monitor PUBLIC twr_comm twr_core twr_guard twr_protocol twr_recording PRIVATE ${CURSES_LIBRARIES}
                      nlohmann_json::nlohmann_json)
twr_warnings(twr_monitor)

# twr-monitor's flags (the launcher builds its argv with them).
add_library(twr_monitor_flags monitor_flags.cpp)
target_include_directories(twr_monitor_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_monitor_flags PUBLIC twr_cli)
twr_warnings(twr_monitor_flags)

add_executable(twr-monitor monitor_main.cpp)
target_link_libraries(twr-monitor PRIVATE twr_monitor twr_monitor_flags twr_cli)
twr_warnings(twr-monitor)
