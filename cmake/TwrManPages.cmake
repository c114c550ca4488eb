# The programs and their man pages, made from each program's --help and --version by
# help2man at build time (target twr_man_pages, part of the default build) and installed to
# share/man/man1.
include(GNUInstallDirs)

set(TWR_PROGRAMS twr-sim twr-leader twr-follower twr-monitor twr-convoy twr-plot twr-bench
  twr-design twr-paper twr-replay)
# One line each for the man pages' NAME section.
set(TWR_SUMMARY_twr-sim "the convoy's world: physics of every robot, over DDS or offline")
set(TWR_SUMMARY_twr-leader "the convoy's leader robot, driving a velocity profile")
set(TWR_SUMMARY_twr-follower "one follower robot, tracking the robot ahead of it")
set(TWR_SUMMARY_twr-monitor "watch a convoy on a DDS domain (dashboard or headless report)")
set(TWR_SUMMARY_twr-convoy "launch and supervise a multi-process convoy from a YAML file")
set(TWR_SUMMARY_twr-plot "figures of a convoy recording and of monitor latencies (gnuplot)")
set(TWR_SUMMARY_twr-bench "latency, scaling, lockstep and impairment benchmarks of the convoy")
set(TWR_SUMMARY_twr-design "region of attraction and controller design for the trackers")
set(TWR_SUMMARY_twr-replay "publish an MCAP recording of a convoy onto a DDS domain")
set(TWR_SUMMARY_twr-paper "the paper's scenario for every controller, its table and figures")

# Man pages from each program's --help and --version (help2man), made by the default build.
find_program(TWR_HELP2MAN help2man)
if(TWR_HELP2MAN)
  set(twr_man_default ON)
else()
  set(twr_man_default OFF)
endif()
option(TWR_MAN_PAGES "Make and install man pages with help2man (scripts/install-deps installs it)"
  ${twr_man_default})
if(TWR_MAN_PAGES)
  if(NOT TWR_HELP2MAN)
    message(FATAL_ERROR "TWR_MAN_PAGES is ON but help2man is not found (scripts/install-deps installs it)")
  endif()
  # Programs with subcommands: their pages also show each subcommand's --help.
  set(TWR_SUBCOMMANDS_twr-convoy run)
  set(TWR_SUBCOMMANDS_twr-design roa gains tune)
  set(pages)
  foreach(program ${TWR_PROGRAMS})
    set(page ${PROJECT_BINARY_DIR}/man/${program}.1)
    set(include_cmd)
    set(include_args)
    if(TWR_SUBCOMMANDS_${program})
      set(extra ${PROJECT_BINARY_DIR}/man/${program}.subcommands)
      string(REPLACE ";" "," subs "${TWR_SUBCOMMANDS_${program}}")
      set(include_cmd COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=${program}
        -DSUBCOMMANDS=${subs} -DOUT=${extra} -P ${PROJECT_SOURCE_DIR}/cmake/man_subcommands.cmake)
      set(include_args --include ${extra})
    endif()
    add_custom_command(
      OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      ${include_cmd}
      COMMAND ${TWR_HELP2MAN} --no-info --no-discard-stderr --section 1
              --name "${TWR_SUMMARY_${program}}" ${include_args} --output ${page}
              $<TARGET_FILE:${program}>
      DEPENDS ${program} ${PROJECT_SOURCE_DIR}/cmake/man_subcommands.cmake
      COMMENT "help2man: ${program}.1"
      VERBATIM)
    list(APPEND pages ${page})
  endforeach()
  add_custom_target(twr_man_pages ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
