# tests/tools/*_test.cpp are built by tests/CMakeLists.txt; the glider-sim ones also need its core
# library, and the CLI test the binary itself.
if(TARGET tools_scenario_test)
  target_link_libraries(tools_scenario_test PRIVATE glider_sim_core)
endif()
if(TARGET tools_glider_sim_cli_test)
  target_link_libraries(tools_glider_sim_cli_test PRIVATE glider_sim_core)
  add_dependencies(tools_glider_sim_cli_test glider-sim)
  target_compile_definitions(tools_glider_sim_cli_test PRIVATE GLIDER_TEST_PYTHON="${GLIDER_PYTHON}")
endif()
if(TARGET tools_paper_scenario_test)
  target_link_libraries(tools_paper_scenario_test PRIVATE glider_sim_core)
endif()
