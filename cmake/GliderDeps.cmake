# Every dependency comes from Debian's packages (tools/glider setup installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
include(GoogleTest)
if(GLIDER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# LCM 1.3.1 ships no CMake config: pkg-config (lcm.pc needs glib-2.0's .pc too).
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)

# libi2c: <i2c/smbus.h> has no extern "C" guard; drivers/linux wraps it.
find_path(I2C_INCLUDE_DIR i2c/smbus.h REQUIRED)
find_library(I2C_LIBRARY i2c REQUIRED)
add_library(glider_libi2c INTERFACE)
target_include_directories(glider_libi2c SYSTEM INTERFACE ${I2C_INCLUDE_DIR})
target_link_libraries(glider_libi2c INTERFACE ${I2C_LIBRARY})

# SocketCAN headers come with the kernel headers (linux-libc-dev).
include(CheckIncludeFileCXX)
check_include_file_cxx(linux/can/raw.h GLIDER_HAVE_SOCKETCAN_HEADERS)
if(NOT GLIDER_HAVE_SOCKETCAN_HEADERS)
  message(FATAL_ERROR "linux/can/raw.h not found: install linux-libc-dev (tools/glider setup)")
endif()

# libgps (Debian libgps-dev) for the gpsd GPS backend; without it GpsdSource refuses to start.
pkg_check_modules(LIBGPS IMPORTED_TARGET libgps)
add_library(glider_libgps INTERFACE)
if(LIBGPS_FOUND)
  target_link_libraries(glider_libgps INTERFACE PkgConfig::LIBGPS)
  target_compile_definitions(glider_libgps INTERFACE GLIDER_HAVE_LIBGPS=1)
else()
  message(STATUS "libgps not found: the gpsd backend is disabled (install libgps-dev)")
endif()
