# libFuzzer targets (tests/fuzz/, docs/fuzzing.md): clang only, in a build directory of their own
# (tools/glider fuzz uses build-fuzz/). Every library of ours in that build carries libFuzzer's
# coverage instrumentation and ASan+UBSan; the fuzzer's main() links only into the targets.
option(GLIDER_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
set(GLIDER_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs as a ctest test (label fuzz)")
if(GLIDER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLIDER_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(GLIDER_SANITIZE OR GLIDER_TSAN)
    message(FATAL_ERROR "GLIDER_FUZZ brings its own sanitizers: do not combine it with GLIDER_SANITIZE/GLIDER_TSAN")
  endif()
  # float-cast-overflow as in GLIDER_SANITIZE; any UBSan report ends the run (a finding, not a note).
  # -O1 with line tables, after the build type's flags so that it wins: the usual libFuzzer build,
  # and half the compile time of -O2 -g on the Eigen-heavy plant (configure Debug to keep asserts).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
    -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
