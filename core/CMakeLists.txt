# twr_core: the control maths. Eigen only; no DDS, no I/O.
include(GNUInstallDirs)
add_library(twr_core
  controllers.cpp
  delayed_follower.cpp
  headway.cpp
  envelope.cpp
  follower.cpp
  impairment.cpp
  latency.cpp
  metrics.cpp
  pole_design.cpp
  posture.cpp
  profile.cpp
  safety.cpp
  spacing.cpp
  trackers.cpp
  unicycle.cpp
)
add_library(twr::core ALIAS twr_core)
target_include_directories(twr_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twr>)
target_link_libraries(twr_core PUBLIC Eigen3::Eigen)
twr_warnings(twr_core)

# The CMake package twr_core: find_package(twr_core) gives twr::core (static library,
# headers as #include "core/<name>.hpp" from include/twr, Eigen 3.4 as its one dependency).
include(CMakePackageConfigHelpers)
set_target_properties(twr_core PROPERTIES EXPORT_NAME core)
file(GLOB twr_core_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
install(TARGETS twr_core EXPORT twr_coreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${twr_core_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twr/core)
set(twr_core_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/twr_core)
install(EXPORT twr_coreTargets NAMESPACE twr:: DESTINATION ${twr_core_cmake_dir})
configure_package_config_file(twr_coreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/twr_coreConfig.cmake INSTALL_DESTINATION ${twr_core_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/twr_coreConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/twr_coreConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/twr_coreConfigVersion.cmake DESTINATION ${twr_core_cmake_dir})
