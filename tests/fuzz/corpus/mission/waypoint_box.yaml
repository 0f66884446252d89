# A 200 m waypoint box (north, east, south, west) flown in yos between 5 and 40 m, with current
# correction from the estimator's current. UPPGlider. Format: docs/controller.md.
name: waypoint_box
autostart: false
origin: {lat_deg: 59.60, lon_deg: 18.90}
current_correction: true
waypoint_radius: 10
surfacing: {depth: 1.0, gps_fix_timeout: 300, interval: 60}
abort:
  max_depth: 50
  max_dive_time: 5000
  max_mission_time: 6000
  stall_time: 120
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 0
legs:
  - dive_depth: 40
    climb_depth: 5
    glide_angle_deg: 25
    net_buoyancy: 0.2
    waypoints:
      - [59.6017952, 18.9000000]   # 200 m north of the origin
      - [59.6017952, 18.9035416]   # then 200 m east
      - [59.6000000, 18.9035416]   # then 200 m south
      - [59.6000000, 18.9000000]   # back to the origin
