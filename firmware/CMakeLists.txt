# The runtime: composes every layer; the only place with clocks, threads, files and LCM.
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(OpenSSL REQUIRED)
glider_layer_library(glider_firmware LINKS glider_model glider_drivers glider_estimator glider_controller
  glider_msgs spdlog::spdlog fmt::fmt Threads::Threads PkgConfig::SYSTEMD OpenSSL::Crypto)

add_executable(gliderd gliderd_main.cpp)
target_link_libraries(gliderd PRIVATE glider_firmware CLI11::CLI11 glider_warnings)

add_executable(glider-plant plant_main.cpp)
target_link_libraries(glider-plant PRIVATE glider_firmware CLI11::CLI11 glider_warnings)

add_executable(glider-replay replay_main.cpp)
target_link_libraries(glider-replay PRIVATE glider_firmware CLI11::CLI11 glider_warnings)

add_executable(glider-command command_main.cpp)
target_link_libraries(glider-command PRIVATE glider_firmware CLI11::CLI11 glider_warnings)
