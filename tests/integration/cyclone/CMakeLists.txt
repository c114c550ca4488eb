# twr_cyclone_cmd_writer: a foreign DDS peer built with Cyclone DDS (cyclonedds-dev,
# cyclonedds-tools), for fault.cyclone_cmd_writer_locks_nothing. Its C types and type
# support come from idlc run on idl/twr.idl at build time (nothing generated is
# committed); no Fast DDS code is linked. Types are final (-x final, idlc's current
# default spelled out): their wire form is XCDR1, as fastddsgen's are. CYCLONE_IDLC: the
# parent directory found idlc.
enable_language(C)

set(TWR_CYCLONE_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(
  OUTPUT ${TWR_CYCLONE_GEN_DIR}/twr.c ${TWR_CYCLONE_GEN_DIR}/twr.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TWR_CYCLONE_GEN_DIR}
  COMMAND ${CYCLONE_IDLC} -x final -o ${TWR_CYCLONE_GEN_DIR} ${PROJECT_SOURCE_DIR}/idl/twr.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/twr.idl
  COMMENT "idlc: generating Cyclone DDS type support for twr.idl"
  VERBATIM
)

# Generated code: no project warnings.
add_library(twr_cyclone_idl STATIC ${TWR_CYCLONE_GEN_DIR}/twr.c)
target_include_directories(twr_cyclone_idl SYSTEM PUBLIC ${TWR_CYCLONE_GEN_DIR})
target_link_libraries(twr_cyclone_idl PUBLIC CycloneDDS::ddsc)

add_executable(twr_cyclone_cmd_writer cyclone_cmd_writer_main.cpp)
target_include_directories(twr_cyclone_cmd_writer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_cyclone_cmd_writer PRIVATE twr_cyclone_idl CLI11::CLI11)
twr_warnings(twr_cyclone_cmd_writer)
