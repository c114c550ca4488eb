# twr_design: region-of-attraction sweeps, gain reports and the tuning search (core maths
# only, no DDS; twr_plot for gnuplot, which brings twr_world and its paper scenario).
# twr-design: the command.
add_library(twr_design closed_loop.cpp gains.cpp maps.cpp progress.cpp report.cpp roa.cpp
  tune.cpp)
add_library(twr::design ALIAS twr_design)
target_include_directories(twr_design PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_design PUBLIC twr_core twr_plot nlohmann_json::nlohmann_json)
twr_warnings(twr_design)

add_executable(twr-design main.cpp gains_command.cpp roa_command.cpp sweep_flags.cpp
  tune_command.cpp)
target_link_libraries(twr-design PRIVATE twr_design twr_cli)
twr_warnings(twr-design)
