# Surface test: one shallow yo to 10 m, surface, wait for a GPS fix (at most 5 min) and 2 min at the
# surface, then the same again and end at the surface. UPPGlider. Format: docs/controller.md.
name: surface_test
autostart: false
surfacing: {depth: 1.0, gps_fix_timeout: 300, interval: 120}
abort:
  max_depth: 15
  max_dive_time: 600
  max_mission_time: 1800
  stall_time: 90
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 900   # the operator must be heard at least every 15 min
legs:
  - {dive_depth: 10, climb_depth: 3, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 0, yos: 1}
  - {dive_depth: 10, climb_depth: 3, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 180, yos: 1}
