# twr_plot: reading recordings and monitor CSVs, and writing the gnuplot script that draws
# them (no DDS). twr-plot: the command.
add_library(twr_plot convoy_score.cpp csv.cpp figures.cpp latency.cpp mcap_recording.cpp recording.cpp)
target_include_directories(twr_plot PUBLIC ${PROJECT_SOURCE_DIR})
# twr_world for the recording's header (twr::sim::kCsvHeader), so the two cannot drift.
target_link_libraries(twr_plot PUBLIC twr_world PRIVATE twr_recording)
twr_warnings(twr_plot)

add_executable(twr-plot plot_main.cpp)
target_link_libraries(twr-plot PRIVATE twr_plot twr_version CLI11::CLI11)
twr_warnings(twr-plot)
