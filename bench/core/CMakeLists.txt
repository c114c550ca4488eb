# twr-core-bench: micro-benchmarks of the control maths and the offline runner (no DDS).
find_package(benchmark REQUIRED)

add_executable(twr-core-bench core_bench.cpp)
target_link_libraries(twr-core-bench PRIVATE twr_core twr_world benchmark::benchmark
                                             benchmark::benchmark_main)
twr_warnings(twr-core-bench)
