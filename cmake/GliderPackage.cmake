# The Debian package `gliderd` (CPack DEB): install rules and package metadata. Included by the
# top-level CMakeLists.txt once every packaged target exists (before tests/, whose package test reads
# the lists below). `tools/glider package` builds it. Everything goes into the install component
# `gliderd`, and only that component is packaged: an install rule added elsewhere stays out of it.
#
#   /usr/bin/                         the binaries below that this tree defines
#   /usr/share/gliderd/vehicles/      model/vehicles/*.yaml
#   /usr/share/gliderd/missions/      tools/missions/*.yaml (none yet is fine)
#   /usr/share/gliderd/glider_msgs.jar  the LCM types for lcm-spy
#   /etc/gliderd/gliderd.yaml         the default config (a conffile)
#   /lib/systemd/system/gliderd.service

set(GLIDER_PACKAGE_COMPONENT gliderd)

# The programs a vehicle or a bench runs; one not (yet) defined in this tree is left out.
set(GLIDER_PACKAGE_BINARIES "")
foreach(exe gliderd glider-replay glider-command glider-plant glider-sim glider-ident)
  if(TARGET ${exe})
    install(TARGETS ${exe} RUNTIME DESTINATION bin COMPONENT ${GLIDER_PACKAGE_COMPONENT})
    list(APPEND GLIDER_PACKAGE_BINARIES ${exe})
  endif()
endforeach()
if(NOT "gliderd" IN_LIST GLIDER_PACKAGE_BINARIES)
  message(STATUS "gliderd package: no gliderd target in this tree yet; the package holds the tools only")
endif()

file(GLOB GLIDER_PACKAGE_VEHICLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/model/vehicles/*.yaml)
file(GLOB GLIDER_PACKAGE_MISSIONS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/missions/*.yaml)
install(FILES ${GLIDER_PACKAGE_VEHICLES} DESTINATION share/gliderd/vehicles
  COMPONENT ${GLIDER_PACKAGE_COMPONENT})
if(GLIDER_PACKAGE_MISSIONS)
  install(FILES ${GLIDER_PACKAGE_MISSIONS} DESTINATION share/gliderd/missions
    COMPONENT ${GLIDER_PACKAGE_COMPONENT})
endif()
if(TARGET glider_msgs_jar)
  install(FILES ${PROJECT_BINARY_DIR}/gen/glider_msgs.jar DESTINATION share/gliderd
    COMPONENT ${GLIDER_PACKAGE_COMPONENT})
endif()

set(GLIDER_PACKAGE_CONFIG ${PROJECT_SOURCE_DIR}/firmware/config/gliderd.yaml)
set(GLIDER_PACKAGE_UNIT ${PROJECT_SOURCE_DIR}/firmware/deploy/gliderd.service)
install(FILES ${GLIDER_PACKAGE_CONFIG} DESTINATION /etc/gliderd COMPONENT ${GLIDER_PACKAGE_COMPONENT})
install(FILES ${GLIDER_PACKAGE_UNIT} DESTINATION /lib/systemd/system COMPONENT ${GLIDER_PACKAGE_COMPONENT})

# dpkg treats a file under /etc as the admin's only when the control archive lists it in conffiles.
set(deb_control ${PROJECT_BINARY_DIR}/deb-control)
file(WRITE ${deb_control}/conffiles "/etc/gliderd/gliderd.yaml\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME gliderd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "UPPGlider runtime project")
set(CPACK_PACKAGE_CONTACT "UPPGlider runtime developers <gliderd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "UPPGlider underwater glider onboard runtime (gliderd) and tools")
set(CPACK_PACKAGE_DESCRIPTION
  "The real-time control loop of the UPPGlider (drivers, navigation filter, controller, supervisor),
its HIL mode against the simulated plant, log replay, the authenticated command sender, glider-sim
and glider-ident, the vehicle files, the missions, a systemd unit and the LCM types for lcm-spy.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};${GLIDER_PACKAGE_COMPONENT};/")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends from the binaries' shared libraries (dpkg-shlibdeps, from dpkg-dev).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "liblcm-bin, liblcm-java")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${deb_control}/conffiles
  ${PROJECT_SOURCE_DIR}/firmware/deploy/postinst
  ${PROJECT_SOURCE_DIR}/firmware/deploy/prerm
  ${PROJECT_SOURCE_DIR}/firmware/deploy/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
