# Warning and sanitizer flags for our own targets only (not for generated or third-party code).
add_library(glider_warnings INTERFACE)
target_compile_options(glider_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wconversion-null $<$<BOOL:${GLIDER_WERROR}>:-Werror>)

option(GLIDER_TSAN "Build with ThreadSanitizer (tools/glider sanitize builds the threaded tests so)" OFF)
if(GLIDER_SANITIZE AND GLIDER_TSAN)
  message(FATAL_ERROR "GLIDER_SANITIZE (ASan) and GLIDER_TSAN cannot be combined: use two build dirs")
endif()
if(GLIDER_SANITIZE)
  # vptr is off: LCM 1.3.1's header-only C++ subscription callbacks fail GCC 12's vptr check
  # (and then misbehave under it), while plain ASan and the rest of UBSan pass them.
  # float-cast-overflow is not in -fsanitize=undefined: a double -> integer conversion out of
  # range is UB that otherwise goes unseen (the square-wave schedule had one).
  # -Wno-maybe-uninitialized: with the sanitizers' instrumentation GCC 12 reports libstdc++'s own
  # std::function inside <regex> as maybe uninitialized at -O1 (GCC's manual warns that
  # -fsanitize builds give false warnings); the Release build keeps the warning.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize=vptr
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(GLIDER_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# glider_layer_library(NAME DIR LINKS...): one library per layer, its sources globbed from DIR
# (and its subfolders), so that adding a file needs no edit here. Includes are from the repo root:
# #include "model/rigid_body.h".
function(glider_layer_library name)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX ".*/(main|.*_main)\\.cpp$")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_LINKS} PRIVATE glider_warnings)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_LINKS})
  endif()
endfunction()

# glider_tests(DIR LINKS...): each DIR/*_test.cpp becomes one GoogleTest binary, its cases
# registered with ctest. Test data paths come in through GLIDER_SOURCE_DIR.
function(glider_tests dir)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(stem ${src} NAME_WE)
    set(target "${dir}_${stem}")
    string(REPLACE "/" "_" target ${target})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${ARG_LINKS} GTest::gtest GTest::gmock GTest::gtest_main glider_warnings)
    target_compile_definitions(${target} PRIVATE GLIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GLIDER_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${dir})
  endforeach()
endfunction()
