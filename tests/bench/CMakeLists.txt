# The paper-scenario benchmark runs glider-sim's scenario runner (tools/sim/glider_sim_core).
if(TARGET paper_scenario_bench)
  target_link_libraries(paper_scenario_bench PRIVATE glider_sim_core)
endif()
# The loop-latency benchmark runs the whole runtime (firmware/) in real-time HIL.
if(TARGET loop_latency_bench)
  target_link_libraries(loop_latency_bench PRIVATE glider_firmware)
endif()
