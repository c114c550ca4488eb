# cmake -DNOTES=<dir> -P print_skip_notes.cmake: prints why each skipped test of the ctest
# run that just ended skipped (the files tests write through skip_note(); ctest itself shows
# only "Skipped"). Run by ctest after the tests (CTEST_CUSTOM_POST_TEST).
file(GLOB notes "${NOTES}/*.txt")
foreach(note IN LISTS notes)
  get_filename_component(test ${note} NAME_WLE)
  file(READ ${note} reason)
  string(STRIP "${reason}" reason)
  message(STATUS "skipped ${test}: ${reason}")
endforeach()
