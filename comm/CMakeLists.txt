# twr_comm: the only code that knows Fast DDS. Participant/transport setup, explicit
# loading of idl/qos_profiles.xml, typed Writer/Reader helpers, topic names, clocks.
add_library(twr_comm
  cdr.cpp
  participant.cpp
  profiles.cpp
  reader.cpp
  topics.cpp
  transport.cpp
  type_support.cpp
  version.cpp
  writer.cpp
)
add_library(twr::comm ALIAS twr_comm)
target_include_directories(twr_comm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twr_comm PUBLIC twr_idl fastrtps fastcdr)
# Where profiles.cpp looks for qos_profiles.xml when TWR_QOS_PROFILES is not set: next to
# the executable's installed share/ (relative to it, so the prefix may move), and the
# source tree's file only for a program that runs from this build tree.
target_compile_definitions(twr_comm PRIVATE
  TWR_QOS_PROFILES_SOURCE="${PROJECT_SOURCE_DIR}/idl/qos_profiles.xml"
  TWR_BUILD_DIR="${PROJECT_BINARY_DIR}"
)
twr_warnings(twr_comm)
