# tests/ mirrors the layers: tests/<layer>/*_test.cpp, one GoogleTest binary each.
glider_tests(model LINKS glider_model)
glider_tests(drivers LINKS glider_drivers)
# Estimator tests may run the sensor emulators and drivers (scripted HIL of the sensor half), and
# read the shipped missions' surfacing settings (controller's parser).
glider_tests(estimator LINKS glider_estimator glider_drivers glider_controller)
glider_tests(controller LINKS glider_controller)
glider_tests(firmware LINKS glider_firmware)
glider_tests(tools LINKS glider_model glider_msgs)

# Layering rules of DESIGN.md, checked on the sources.
add_test(NAME layering_includes
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tests/check_layering.cmake)

if(GLIDER_BUILD_BENCHMARKS)
  file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  foreach(src ${benches})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(${stem} ${src})
    target_link_libraries(${stem} PRIVATE glider_model glider_drivers glider_estimator glider_controller
      benchmark::benchmark glider_warnings)
    target_compile_definitions(${stem} PRIVATE GLIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# Tests that need a subfolder's own CMakeLists (scripts, CLIs, Python).
file(GLOB extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(f ${extra})
  get_filename_component(d ${f} DIRECTORY)
  add_subdirectory(${d})
endforeach()
