# twr_recording: a convoy's samples into an MCAP file (Recorder) and their CDR decoded by
# hand for plots (cdr_view); no DDS. twr-replay: a recording published onto a domain.
add_library(twr_recording cdr_view.cpp recorder.cpp replay.cpp)
target_include_directories(twr_recording PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${PROJECT_BINARY_DIR}/idl/gen)  # twr_idl_text.hpp
target_link_libraries(twr_recording PUBLIC twr_mcap)
twr_warnings(twr_recording)

add_executable(twr-replay replay_main.cpp)
target_link_libraries(twr-replay PRIVATE twr_recording twr_comm twr_cli twr_version)
twr_warnings(twr-replay)
