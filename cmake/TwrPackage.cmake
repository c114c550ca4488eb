# The Debian package, made from the build tree: cd build && cpack -G DEB. Depends is
# computed by dpkg-shlibdeps from the programs' shared libraries (Fast DDS, yaml-cpp,
# ncurses, ...), so `apt install ./twr-convoy_<version>_<arch>.deb` pulls them in; the
# programs that the scripts and twr-plot run are added by name.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME twr-convoy)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "convoys of two-wheeled robots as DDS processes (world, leader, followers, monitor)")
set(CPACK_PACKAGE_DESCRIPTION
  "Each robot, the world simulator and the monitor is its own process, talking over Fast DDS; \
followers track the robot ahead with the pole-domination tracker or its GAS law. \
Includes the launcher twr-convoy, the dashboard twr-monitor, plots, benchmarks and design tools.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)  # the programs without their debug information
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "twr-convoy project")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# twr-plot and twr-paper run gnuplot; twr-make-pki runs openssl; twr-discovery-server runs
# fast-discovery-server.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot, openssl, fastdds-tools")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "tmux")
include(CPack)
