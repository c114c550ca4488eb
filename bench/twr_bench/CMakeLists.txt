# twr-bench: latency floor, own state hop, scaling, lockstep, security-cost and
# impairment-sweep benchmarks (bench/README.md).
add_executable(twr-bench main.cpp common.cpp process.cpp floor.cpp convoy.cpp scale.cpp secure.cpp soak.cpp
  sweep.cpp sweep_plot.cpp headway.cpp record.cpp)
target_link_libraries(twr-bench PRIVATE twr_comm twr_core twr_world twr_cli twr_launch twr_plot
  nlohmann_json::nlohmann_json)
twr_program_paths(twr-bench twr-sim twr-leader twr-follower twr-monitor)
target_compile_definitions(twr-bench PRIVATE TWR_MAKE_PKI="${PROJECT_SOURCE_DIR}/scripts/make-pki")
twr_warnings(twr-bench)
