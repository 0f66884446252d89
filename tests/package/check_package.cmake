# Builds the gliderd .deb from the build tree BUILD into OUT and checks it: control fields (the
# Depends from dpkg-shlibdeps), every file the install layout promises, the conffile, the maintainer
# scripts, the unit's required settings, and `systemd-analyze verify` on the unit as packaged.
# cmake -DCPACK= -DDPKG_DEB= -DSYSTEMD_ANALYZE= -DBUILD= -DOUT= -DVERSION= -DBINARIES= -DVEHICLES=
#       -DMISSIONS= -DJAR=ON|OFF -P check_package.cmake

cmake_minimum_required(VERSION 3.22)

function(run)  # run(OUT_VAR cmd args...): the command's stdout; stops the test when it fails
  list(POP_FRONT ARGV var)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}${err}")
  endif()
  set(${var} "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
run(log ${CPACK} -G DEB --config ${BUILD}/CPackConfig.cmake -B ${OUT})
file(GLOB debs ${OUT}/*.deb)
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${OUT}, found ${n}: ${debs}\n${log}")
endif()
set(deb ${debs})
message(STATUS "package: ${deb}")

# Control fields.
run(package ${DPKG_DEB} -f ${deb} Package)
run(version ${DPKG_DEB} -f ${deb} Version)
run(depends ${DPKG_DEB} -f ${deb} Depends)
string(STRIP "${package}" package)
string(STRIP "${version}" version)
if(NOT package STREQUAL "gliderd" OR NOT version STREQUAL VERSION)
  message(FATAL_ERROR "control: Package '${package}' Version '${version}', expected gliderd ${VERSION}")
endif()
# dpkg-shlibdeps names the C library of every binary and LCM of those that publish.
foreach(lib "libc6 " "liblcm1")
  string(FIND "${depends}" "${lib}" at)
  if(at LESS 0)
    message(FATAL_ERROR "Depends lacks ${lib} (dpkg-shlibdeps not run?): ${depends}")
  endif()
endforeach()
message(STATUS "Depends: ${depends}")

# Contents: every promised path, binaries executable.
run(listing ${DPKG_DEB} -c ${deb})
set(expected ./etc/gliderd/gliderd.yaml ./lib/systemd/system/gliderd.service)
foreach(b ${BINARIES})
  list(APPEND expected ./usr/bin/${b})
  if(NOT listing MATCHES "\n?-rwxr-xr-x [^\n]* \\./usr/bin/${b}\n")
    message(FATAL_ERROR "/usr/bin/${b} missing or not executable:\n${listing}")
  endif()
endforeach()
foreach(v ${VEHICLES})
  list(APPEND expected ./usr/share/gliderd/vehicles/${v})
endforeach()
foreach(m ${MISSIONS})
  list(APPEND expected ./usr/share/gliderd/missions/${m})
endforeach()
if(JAR)
  list(APPEND expected ./usr/share/gliderd/glider_msgs.jar)
endif()
foreach(p ${expected})
  string(FIND "${listing}" " ${p}\n" at)
  if(at LESS 0)
    message(FATAL_ERROR "${p} not in the package:\n${listing}")
  endif()
endforeach()
list(LENGTH expected n_expected)
message(STATUS "contents: all ${n_expected} expected files present")

# Control archive: the config is a conffile; the maintainer scripts parse.
run(ignored ${DPKG_DEB} -e ${deb} ${OUT}/control)
file(STRINGS ${OUT}/control/conffiles conffiles)
if(NOT conffiles STREQUAL "/etc/gliderd/gliderd.yaml")
  message(FATAL_ERROR "conffiles: '${conffiles}', expected /etc/gliderd/gliderd.yaml")
endif()
foreach(s postinst prerm postrm)
  run(ignored sh -n ${OUT}/control/${s})
endforeach()

# postinst makes the command key once (mode 600, 32 bytes in hex: what gliderd's loader takes) and
# keeps it on upgrade; purge removes it. Run into a scratch root (DPKG_ROOT), never the host's /etc.
set(sroot ${OUT}/scripts-root)
set(key ${sroot}/etc/gliderd/command.key)
run(ignored ${CMAKE_COMMAND} -E env DPKG_ROOT=${sroot} sh ${OUT}/control/postinst configure)
file(STRINGS ${key} key1)
execute_process(COMMAND stat -c %a ${key} OUTPUT_VARIABLE mode OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT key1 MATCHES "^[0-9a-f]+$" OR NOT mode STREQUAL "600")
  message(FATAL_ERROR "postinst: command key '${key1}' mode ${mode}, expected hex, mode 600")
endif()
string(LENGTH "${key1}" key_len)
if(NOT key_len EQUAL 64)
  message(FATAL_ERROR "postinst: command key of ${key_len} hex digits, expected 64 (32 bytes)")
endif()
run(ignored ${CMAKE_COMMAND} -E env DPKG_ROOT=${sroot} sh ${OUT}/control/postinst configure 0.0.1)
file(STRINGS ${key} key2)
if(NOT key2 STREQUAL key1)
  message(FATAL_ERROR "postinst: an upgrade replaced the command key")
endif()
run(ignored ${CMAKE_COMMAND} -E env DPKG_ROOT=${sroot} sh ${OUT}/control/prerm remove)
run(ignored ${CMAKE_COMMAND} -E env DPKG_ROOT=${sroot} sh ${OUT}/control/postrm purge)
if(EXISTS ${key})
  message(FATAL_ERROR "postrm purge left the command key ${key}")
endif()

# The unit as packaged: the settings the runtime relies on.
set(root ${OUT}/root)
file(MAKE_DIRECTORY ${root})
# The host's units first (sysinit.target & co. for verify), the package's files over them.
set(host_units /lib/systemd/system)
if(EXISTS ${host_units}/sysinit.target)
  file(COPY ${host_units}/ DESTINATION ${root}/lib/systemd/system)
endif()
run(ignored ${DPKG_DEB} -x ${deb} ${root})
# The default config names a vehicle and a mission file that the package installs.
file(STRINGS ${root}/etc/gliderd/gliderd.yaml named REGEX "^(vehicle|mission): ")
foreach(line ${named})
  string(REGEX REPLACE "^[a-z]+: *\"?([^\" #]*).*" "\\1" path "${line}")
  if(NOT EXISTS ${root}${path})
    message(FATAL_ERROR "gliderd.yaml: '${line}': ${path} is not in the package")
  endif()
endforeach()
message(STATUS "default config names: ${named}")

set(unit ${root}/lib/systemd/system/gliderd.service)
file(STRINGS ${unit} lines REGEX "^[A-Za-z]+=")
foreach(want "Type=notify" "WatchdogSec=2" "ExecStart=/usr/bin/gliderd --config /etc/gliderd/gliderd.yaml"
             "Restart=on-failure" "LimitRTPRIO=99" "LimitMEMLOCK=infinity" "LogsDirectory=gliderd"
             "StateDirectory=gliderd")
  if(NOT want IN_LIST lines)
    message(FATAL_ERROR "${unit}: no line '${want}'")
  endif()
endforeach()
foreach(line ${lines})
  if(line MATCHES "^CPUScheduling")
    message(FATAL_ERROR "${unit}: '${line}': gliderd chooses its scheduling itself")
  endif()
endforeach()

# systemd-analyze verify, offline, on the package's tree. It prints nothing for a good unit and
# only warns (exit 0) for an unknown key or a bad value, so any output fails.
if(NOT SYSTEMD_ANALYZE)
  message(STATUS "SKIPPED systemd-analyze verify: systemd-analyze not installed (Debian package systemd)")
  return()
endif()
if(NOT EXISTS ${host_units}/sysinit.target)
  message(STATUS "SKIPPED systemd-analyze verify: no ${host_units}/sysinit.target on this host")
  return()
endif()
if(NOT EXISTS ${root}/usr/bin/gliderd)
  # The tree defines no gliderd yet: a stand-in executable so that verify checks the rest.
  message(STATUS "no /usr/bin/gliderd in the package yet: verify runs against a stand-in")
  file(WRITE ${root}/usr/bin/gliderd "#!/bin/sh\nexit 0\n")
  file(CHMOD ${root}/usr/bin/gliderd PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
    GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endif()
# A control unit first: where verify cannot run at all (no manager possible here), skip and say why.
file(WRITE ${root}/lib/systemd/system/glider-verify-control.service
  "[Unit]\nDescription=control\n[Service]\nExecStart=/usr/bin/gliderd\n")
execute_process(COMMAND ${SYSTEMD_ANALYZE} verify --root=${root} glider-verify-control.service
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT "${out}${err}" STREQUAL "")
  message(STATUS "SKIPPED systemd-analyze verify: it fails on a minimal unit here (${rc}): ${out}${err}")
  return()
endif()
execute_process(COMMAND ${SYSTEMD_ANALYZE} verify --root=${root} gliderd.service
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT "${out}${err}" STREQUAL "")
  message(FATAL_ERROR "systemd-analyze verify gliderd.service (${rc}):\n${out}${err}")
endif()
run(version_line ${SYSTEMD_ANALYZE} --version)
string(REGEX MATCH "^[^\n]*" version_line "${version_line}")
message(STATUS "systemd-analyze verify: gliderd.service passes (${version_line})")
