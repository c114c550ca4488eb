# cmake -DPROGRAM=<exe> -DNAME=<name> -DSUBCOMMANDS=<a,b> -DOUT=<file> -P man_subcommands.cmake
# Writes a help2man --include file with a SUBCOMMANDS section: each subcommand's --help,
# verbatim (roff-escaped), so that a program's man page shows its subcommands' options.
string(REPLACE "," ";" SUBCOMMANDS "${SUBCOMMANDS}")
set(text "[SUBCOMMANDS]\n")
foreach(sub IN LISTS SUBCOMMANDS)
  execute_process(COMMAND ${PROGRAM} ${sub} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${PROGRAM} ${sub} --help exited ${rc}")
  endif()
  # The usage line names the program by its path: by its name instead.
  string(REPLACE "${PROGRAM}" "${NAME}" help "${help}")
  string(REPLACE "\\" "\\e" help "${help}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
  string(APPEND text ".SS \"${NAME} ${sub}\"\n.nf\n${help}.fi\n")
endforeach()
file(WRITE ${OUT} "${text}")
