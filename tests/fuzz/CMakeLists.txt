# Fuzzing (docs/fuzzing.md). Two parts:
#  - fuzz_regressions_test: every seed and every input in corpus/regressions/ (a finding of the
#    fuzzers, now fixed) through the same harnesses built normally; part of every build (gcc too).
#  - with GLIDER_FUZZ (clang, build-fuzz/): one libFuzzer binary per *_fuzz.cpp, fuzz_<name>, and
#    a ctest test of each (label fuzz) that runs it for GLIDER_FUZZ_SECONDS on its seed corpus.
# The harnesses compiled into it with their entry point renamed glider_fuzz_<name>.
file(GLOB fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
add_executable(fuzz_regressions_test regressions_test.cpp)
foreach(src ${fuzzers})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  add_library(fuzz_harness_${name} OBJECT ${src})
  target_compile_definitions(fuzz_harness_${name} PRIVATE LLVMFuzzerTestOneInput=glider_fuzz_${name}
    GLIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_harness_${name} PRIVATE glider_firmware glider_sim_core glider_warnings)
  target_sources(fuzz_regressions_test PRIVATE $<TARGET_OBJECTS:fuzz_harness_${name}>)
endforeach()
target_link_libraries(fuzz_regressions_test PRIVATE glider_firmware glider_sim_core
  GTest::gtest GTest::gtest_main glider_warnings)
target_compile_definitions(fuzz_regressions_test PRIVATE GLIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fuzz_regressions_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz_regressions)

if(NOT GLIDER_FUZZ)
  return()
endif()

# The code the targets reach, compiled once with the fuzzer's instrumentation: the parsers and
# decoders and what they call (the plant and the steady-state solvers for the mission checks), not
# the rest of the runtime -- a shorter CI build (docs/fuzzing.md has the time).
find_package(OpenSSL REQUIRED)
file(GLOB model_srcs ${PROJECT_SOURCE_DIR}/model/*.cpp)
file(GLOB_RECURSE driver_srcs ${PROJECT_SOURCE_DIR}/drivers/*.cpp)
list(FILTER driver_srcs EXCLUDE REGEX "/drivers/(linux|gps)/")
add_library(glider_fuzz_code STATIC ${model_srcs} ${driver_srcs}
  ${PROJECT_SOURCE_DIR}/estimator/estimator_config.cpp
  ${PROJECT_SOURCE_DIR}/controller/mission.cpp
  ${PROJECT_SOURCE_DIR}/tools/sim/scenario.cpp
  ${PROJECT_SOURCE_DIR}/tools/sim/schedule.cpp
  ${PROJECT_SOURCE_DIR}/firmware/telemetry/command_auth.cpp
  ${PROJECT_SOURCE_DIR}/firmware/telemetry/tick_codec.cpp
  ${PROJECT_SOURCE_DIR}/firmware/config/runtime_config.cpp
  ${PROJECT_SOURCE_DIR}/firmware/config/yaml_fields.cpp)
target_include_directories(glider_fuzz_code PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools/sim)
target_link_libraries(glider_fuzz_code PUBLIC Eigen3::Eigen yaml-cpp glider_msgs OpenSSL::Crypto Threads::Threads)

set(fuzz_targets "")
foreach(src ${fuzzers})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  set(target fuzz_${name})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE glider_fuzz_code glider_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE GLIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND fuzz_targets ${target})
  # New inputs go to the build's own corpus (the first folder); the seeds and the regressions
  # are read only. A crash input lands in fuzz-artifacts/ and fails the test.
  set(work ${PROJECT_BINARY_DIR}/fuzz-corpus/${name})
  file(MAKE_DIRECTORY ${work} ${PROJECT_BINARY_DIR}/fuzz-artifacts)
  set(dirs ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/regressions/${name})
  endif()
  add_test(NAME fuzz_${name}
    COMMAND ${target} -max_total_time=${GLIDER_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 -artifact_prefix=${PROJECT_BINARY_DIR}/fuzz-artifacts/${name}- ${dirs})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
add_custom_target(fuzz_targets DEPENDS ${fuzz_targets})
