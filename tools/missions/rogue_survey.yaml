# A 10-yo survey for ROGUE (Leonard & Graver's laboratory glider; its vehicle file rates it to
# ballast.max_depth = 10 m, a tank). Bands 2-8 m at Leonard & Graver's 35 deg glide with their
# |m0| = 0.36 kg... reduced to 0.2 kg so that the pump (0.02 kg/s) turns it within the band.
# ROGUE has no rudder effect (K_N_delta = 0): no heading is commanded. 300 s of GPS fixes at the
# surface before the first dive (the estimator learns the drift there). Format: docs/controller.md.
name: rogue_survey
autostart: false
surfacing: {depth: 0.5, gps_fix_timeout: 60, interval: 30, first_dive_gps_time: 300}
abort:
  max_depth: 10
  max_dive_time: 2400
  max_mission_time: 3000
  stall_time: 120
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 0
legs:
  - {dive_depth: 8, climb_depth: 2, glide_angle_deg: 35, net_buoyancy: 0.2, yos: 10}
