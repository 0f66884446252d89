# The .deb: built with cpack from this build tree (after the full build), its contents and control
# files checked, and the unit checked by systemd-analyze verify where systemd-analyze exists.
find_program(DPKG_DEB dpkg-deb)
find_program(DPKG_SHLIBDEPS dpkg-shlibdeps)
if(NOT DPKG_DEB OR NOT DPKG_SHLIBDEPS)
  message(STATUS "dpkg-deb or dpkg-shlibdeps missing (dpkg-dev): the package test is not registered")
  return()
endif()
find_program(SYSTEMD_ANALYZE systemd-analyze)
set(jar OFF)
if(TARGET glider_msgs_jar)
  set(jar ON)
endif()
list(TRANSFORM GLIDER_PACKAGE_VEHICLES REPLACE ".*/" "" OUTPUT_VARIABLE vehicles)
list(TRANSFORM GLIDER_PACKAGE_MISSIONS REPLACE ".*/" "" OUTPUT_VARIABLE missions)
add_test(NAME package_deb
  COMMAND ${CMAKE_COMMAND}
    -DCPACK=${CMAKE_CPACK_COMMAND} -DDPKG_DEB=${DPKG_DEB} -DSYSTEMD_ANALYZE=${SYSTEMD_ANALYZE}
    -DBUILD=${PROJECT_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/package_deb
    -DVERSION=${PROJECT_VERSION} "-DBINARIES=${GLIDER_PACKAGE_BINARIES}"
    "-DVEHICLES=${vehicles}" "-DMISSIONS=${missions}" -DJAR=${jar}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
set_tests_properties(package_deb PROPERTIES TIMEOUT 120 LABELS package)
