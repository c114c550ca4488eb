# A program of another project that uses the installed twr_core package.
cmake_minimum_required(VERSION 3.25)
project(twr_core_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(twr_core 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE twr::core)
