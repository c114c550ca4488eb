# Installation (GNUInstallDirs): the programs, the scripts a user runs, the QoS profiles,
# the example launch files and the man pages. At run time an installed program finds its
# siblings next to its own executable (then in PATH) and the QoS profiles at
# ../share/twr-convoy/qos_profiles.xml relative to it (launch/programs.hpp,
# comm/profiles.hpp): nothing reads the source or the build tree.
include(GNUInstallDirs)

install(TARGETS ${TWR_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS scripts/make-pki DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME twr-make-pki)
install(PROGRAMS scripts/discovery-server DESTINATION ${CMAKE_INSTALL_BINDIR}
  RENAME twr-discovery-server)
install(FILES idl/qos_profiles.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/twr-convoy)
file(GLOB twr_launch_files ${PROJECT_SOURCE_DIR}/launch/*.yaml)
install(FILES ${twr_launch_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/twr-convoy/launch)
