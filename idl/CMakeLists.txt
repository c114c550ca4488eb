# twr_idl: C++ types and Fast DDS type support generated from twr.idl at build time.
# Nothing generated is committed; fastddsgen 2.3.0 writes exactly these four files.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(TWR_IDL_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/twr.idl)
set(TWR_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(TWR_IDL_OUTPUTS
  ${TWR_IDL_GEN_DIR}/twr.h
  ${TWR_IDL_GEN_DIR}/twr.cxx
  ${TWR_IDL_GEN_DIR}/twrPubSubTypes.h
  ${TWR_IDL_GEN_DIR}/twrPubSubTypes.cxx
)

add_custom_command(
  OUTPUT ${TWR_IDL_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TWR_IDL_GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${TWR_IDL_GEN_DIR} ${TWR_IDL_SOURCE}
  DEPENDS ${TWR_IDL_SOURCE}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fastddsgen: generating type support for twr.idl"
  VERBATIM
)

add_library(twr_idl ${TWR_IDL_OUTPUTS})
add_library(twr::idl ALIAS twr_idl)
# Consumers include "twr.h" / "twrPubSubTypes.h". Generated code: no project warnings
# (SYSTEM keeps its own warnings out of the targets that include it).
target_include_directories(twr_idl SYSTEM PUBLIC ${TWR_IDL_GEN_DIR})
target_link_libraries(twr_idl PUBLIC fastrtps fastcdr)
set_target_properties(twr_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The QoS profiles file (one file for every process); comm/ loads it explicitly. Installed
# by cmake/TwrInstall.cmake.

# twr_idl_text.hpp: the text of twr.idl as a string (kIdlText), for recordings.
file(READ ${TWR_IDL_SOURCE} TWR_IDL_TEXT)
configure_file(twr_idl_text.hpp.in ${TWR_IDL_GEN_DIR}/twr_idl_text.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TWR_IDL_SOURCE})
