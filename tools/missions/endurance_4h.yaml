# Four hours of yos to 100 m with surfacings: the runtime's lockstep endurance run (issue 14,
# acceptance; docs/runtime.md). UPPGlider (rated 100 m). Three legs of four yos between 5 and 95 m
# (about 1150 s a yo at 0.17 m/s vertical), each followed by a surfacing with a GPS fix, then a
# fourth leg of yos until the 4 h mark. It floats for 300 s of GPS fixes first, as a real glider
# does, so that the estimator learns the drift. Format: docs/controller.md.
name: endurance_4h
autostart: true
surfacing: {depth: 1.0, gps_fix_timeout: 120, interval: 60, first_dive_gps_time: 300}
abort:
  max_depth: 100
  max_dive_time: 6000       # s submerged between surfacings (4 yos ~ 4600 s)
  max_mission_time: 15500   # s
  stall_time: 180
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 0
legs:
  - {dive_depth: 95, climb_depth: 5, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 90, yos: 4}
  - {dive_depth: 95, climb_depth: 5, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 0, yos: 4}
  - {dive_depth: 95, climb_depth: 5, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 270, yos: 4}
