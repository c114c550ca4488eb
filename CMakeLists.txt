cmake_minimum_required(VERSION 3.25)
project(twr_convoy VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Lockstep runs must equal the offline runner byte for byte: keep floating point
# strict (no -ffast-math, no -march=native, no FMA contraction).
add_compile_options(-ffp-contract=off)

option(TWR_WERROR "Treat warnings as errors" OFF)
set(TWR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(TWR_WERROR)
  list(APPEND TWR_WARNINGS -Werror)
endif()

# Applies the project's warning set to one of its own targets (never to generated code).
function(twr_warnings target)
  target_compile_options(${target} PRIVATE ${TWR_WARNINGS})
endfunction()

# TWR_BUILD_DDS=OFF builds the control maths alone (twr_core, Eigen only) and its CMake
# package; with BUILD_TESTING=OFF too, nothing else is needed (no Fast DDS, GoogleTest or
# ncurses).
option(TWR_BUILD_DDS "Build the DDS programs and their libraries; OFF: twr_core alone" ON)
option(BUILD_TESTING "Build the tests" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(TWR_BUILD_DDS)
  find_package(CLI11 REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)

  # twr_version: the generated twr/version.hpp (kVersion = PROJECT_VERSION) and
  # cli/version.hpp's --version flag, for every program.
  configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/twr/version.hpp @ONLY)
  add_library(twr_version INTERFACE)
  target_include_directories(twr_version INTERFACE ${PROJECT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR})
  target_link_libraries(twr_version INTERFACE CLI11::CLI11)
endif()
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
include(cmake/TwrTesting.cmake)

add_subdirectory(core)
add_subdirectory(protocol)
if(TWR_BUILD_DDS)
  add_subdirectory(cli)
  add_subdirectory(idl)
  add_subdirectory(guard)
  add_subdirectory(comm)
  add_subdirectory(mcap)
  add_subdirectory(recording)
  add_subdirectory(sim_world)
  add_subdirectory(robot)
  add_subdirectory(leader)
  add_subdirectory(follower)
  add_subdirectory(plot)
  add_subdirectory(design)
  add_subdirectory(monitor)
  add_subdirectory(launch)
  add_subdirectory(bench/core)
  add_subdirectory(bench/twr_bench)
  include(cmake/TwrManPages.cmake)
  include(cmake/TwrInstall.cmake)
endif()
include(cmake/TwrPackage.cmake)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
