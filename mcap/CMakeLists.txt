# twr_mcap: MCAP files written and read from the format's specification (mcap.hpp). No
# DDS; zstd and lz4 (frame format) compress the chunks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TWR_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(TWR_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(twr_mcap records.cpp reader.cpp writer.cpp)
add_library(twr::mcap ALIAS twr_mcap)
target_include_directories(twr_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_mcap PRIVATE PkgConfig::TWR_ZSTD PkgConfig::TWR_LZ4)
twr_warnings(twr_mcap)
