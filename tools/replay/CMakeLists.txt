# glider-real-replay: the project's EKF over a real glider log (docs/estimator.md, "Real data:
# comet"). glider_realnav (loader, replay) is a library so the test runs the same code.
add_library(glider_realnav STATIC real_log.cpp real_replay.cpp)
target_include_directories(glider_realnav PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(glider_realnav PUBLIC glider_estimator glider_model yaml-cpp PRIVATE glider_warnings)

add_executable(glider-real-replay main.cpp)
target_link_libraries(glider-real-replay PRIVATE glider_realnav CLI11::CLI11 glider_warnings)
