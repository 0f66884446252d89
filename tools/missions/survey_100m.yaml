# A 10-yo survey to 100 m for the UPPGlider (rated 100 m: Table 1's operating depth), heading east.
# Bands 5-95 m at a 25 deg glide with 0.2 kg of net buoyancy (0.41 m/s, 0.17 m/s vertical), then
# one surfacing. Before the first dive it floats for 300 s of GPS fixes (the estimator learns the
# surface drift there: docs/controller.md, the GPS wait). Format: docs/controller.md.
name: survey_100m
autostart: false
surfacing: {depth: 1.0, gps_fix_timeout: 300, interval: 60, first_dive_gps_time: 300}
abort:
  max_depth: 100            # m: the vehicle's rating
  max_dive_time: 14000      # s: the whole survey is one dive (~11,500 s)
  max_mission_time: 16000   # s
  stall_time: 180           # s without 1 m of depth change while it should move
  min_battery_voltage: 13.0 # V
  max_loop_overruns: 10
  operator_link_timeout: 0  # no link demanded under water
legs:
  - dive_depth: 95
    climb_depth: 5
    glide_angle_deg: 25
    net_buoyancy: 0.2
    heading_deg: 90
    yos: 10
