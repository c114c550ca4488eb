# Why tests skipped: a test that skips writes its reason to $TWR_SKIP_NOTE
# (TWR_SKIP_NOTES/<ctest name>.txt); ctest clears the notes before a run and prints them
# after it (CTestCustom.cmake is read from the top of the build tree).
set(TWR_SKIP_NOTES ${CMAKE_BINARY_DIR}/Testing/skip-notes)
file(WRITE ${CMAKE_BINARY_DIR}/CTestCustom.cmake
  "set(CTEST_CUSTOM_PRE_TEST \"\\\"${CMAKE_COMMAND}\\\" -E rm -rf \\\"${TWR_SKIP_NOTES}\\\"\")\n"
  "set(CTEST_CUSTOM_POST_TEST \"\\\"${CMAKE_COMMAND}\\\" -DNOTES=${TWR_SKIP_NOTES} -P \\\"${CMAKE_CURRENT_SOURCE_DIR}/print_skip_notes.cmake\\\"\")\n")

# Namespaces, probed once: install.lockstep_convoy makes a mount namespace of its own and
# fault.kill_survival_script runs scripts/isolated (a network and a mount namespace). Both
# need root and a root filesystem whose propagation can be changed, which a chroot whose
# root is no mount point or a container without CAP_SYS_ADMIN does not give. Where a probe
# fails, TWR_NO_MOUNT_NS / TWR_NO_ISOLATION hold the reason and those tests skip with it.
function(twr_probe_namespaces var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  set(reason "")
  if(NOT rc EQUAL 0)
    string(STRIP "${err} ${rc}" err)
    string(REGEX REPLACE "[;\n\r\"]+" " " err "${err}")
    list(JOIN ARGN " " command)
    set(reason "`${command}` fails: ${err}")
  endif()
  set(${var} "${reason}" PARENT_SCOPE)
endfunction()
twr_probe_namespaces(TWR_NO_MOUNT_NS unshare --mount --propagation private true)
twr_probe_namespaces(TWR_NO_ISOLATION ${PROJECT_SOURCE_DIR}/scripts/isolated true)
if(TWR_NO_MOUNT_NS)
  message(STATUS "No private mount namespace: install.lockstep_convoy will skip (${TWR_NO_MOUNT_NS})")
endif()

add_subdirectory(core)
add_subdirectory(protocol)
if(NOT TWR_BUILD_DDS)
  return()  # the core alone
endif()
add_subdirectory(guard)
add_subdirectory(cli)
add_subdirectory(sim_world)
add_subdirectory(comm)
add_subdirectory(mcap)
add_subdirectory(integration)
add_subdirectory(plot)
add_subdirectory(design)
add_subdirectory(monitor)
add_subdirectory(launch)
add_subdirectory(fuzz)

# scripts/install-deps installs what every build step and test runs (a fresh machine).
add_test(NAME deps.install_deps COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deps/install_deps_test.sh
  ${PROJECT_SOURCE_DIR})
set_tests_properties(deps.install_deps PROPERTIES TIMEOUT 240 LABELS "unit")

# scripts/make-pki refuses a directory it did not make and keeps an existing CA unless
# --force (bash + openssl, no DDS).
add_test(NAME scripts.make_pki_refuses COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/make_pki_test.sh
  ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.make_pki_refuses PROPERTIES TIMEOUT 120 LABELS "unit")

# An installed prefix runs a lockstep convoy with the source and build trees hidden (a
# mount namespace; root only, else skipped with the reason). Domain 157.
add_test(NAME install.lockstep_convoy COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} 157)
set_tests_properties(install.lockstep_convoy PROPERTIES TIMEOUT 180 LABELS "integration"
  RESOURCE_LOCK dds SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
  ENVIRONMENT "TWR_SKIP_NOTE=${TWR_SKIP_NOTES}/install.lockstep_convoy.txt;TWR_NO_MOUNT_NS=${TWR_NO_MOUNT_NS}")

# The .deb (cpack -G DEB) and what dpkg-deb -I / -c show of it. Label "package".
add_test(NAME package.deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.deb PROPERTIES TIMEOUT 300 LABELS "package")

# The .deb installed by apt-get into a clean Debian 12 root (debootstrap, chroot; root and
# Debian's mirror needed, else skipped with the reason), then a lockstep convoy from the
# installed programs inside it. Label "package". Domain 197 (in a network namespace).
add_test(NAME package.deb_clean_root COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/chroot_test.sh
  ${PROJECT_BINARY_DIR} 197)
set_tests_properties(package.deb_clean_root PROPERTIES TIMEOUT 1500 LABELS "package"
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
  ENVIRONMENT "TWR_SKIP_NOTE=${TWR_SKIP_NOTES}/package.deb_clean_root.txt")

# twr_core's CMake package: a core-only build (no DDS libraries findable), installed, and a
# consumer project built against it. Label "package".
add_test(NAME package.core_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/core_package_test.sh
  ${PROJECT_SOURCE_DIR})
set_tests_properties(package.core_consumer PROPERTIES TIMEOUT 600 LABELS "package")
