# HIL demo for newcomers (tools/glider hil): starts by itself, floats for 300 s of GPS fixes (the
# estimator learns the drift there), then three yos between 3 and 30 m heading east and one
# surfacing; about 23 min simulated. UPPGlider. Format: docs/controller.md.
name: demo
autostart: true
surfacing: {depth: 1.0, gps_fix_timeout: 60, interval: 30, first_dive_gps_time: 300}
abort:
  max_depth: 40
  max_dive_time: 1500
  max_mission_time: 1800
  stall_time: 120
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 0
legs:
  - {dive_depth: 30, climb_depth: 3, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 90, yos: 3}
