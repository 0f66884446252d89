cmake_minimum_required(VERSION 3.22)
project(glider_runtime VERSION 0.1.0 LANGUAGES CXX)

# Onboard controller runtime for the UPPGlider. Layers and who may link whom: ../shared/DESIGN.md.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(GLIDER_WERROR "Treat warnings in our code as errors" OFF)
option(GLIDER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLIDER_BUILD_BENCHMARKS "Build the benchmark binaries" ON)
set(GLIDER_PYTHON "" CACHE FILEPATH "Python of the project venv, for the Python tool tests")

include(cmake/GliderDeps.cmake)
include(cmake/GliderTargets.cmake)
include(cmake/GliderFuzz.cmake)

enable_testing()

add_subdirectory(tools/msgs)
add_subdirectory(model)
add_subdirectory(drivers)
add_subdirectory(estimator)
add_subdirectory(controller)
add_subdirectory(firmware)
add_subdirectory(tools)
include(cmake/GliderPackage.cmake)
add_subdirectory(tests)
