# The paper's Section 5 pattern, closed loop: yos between 10 and 28 m (the open-loop run's depth
# range, docs/simulation.md) at a steep glide with most of the ballast (the paper switches
# m_b = +-0.5 kg and r_p1 = +-0.3 m every 30 s), heading straight, then turned to starboard and
# back to port as the paper's +20 / -20 deg rudder phases turn it (+36 / -42 deg of yaw), then
# straight. UPPGlider. Format: docs/controller.md.
name: paper_section5
autostart: false
surfacing: {depth: 1.0, gps_fix_timeout: 120, interval: 30}
abort:
  max_depth: 35
  max_dive_time: 3600
  max_mission_time: 4000
  stall_time: 120
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 0
legs:
  - {dive_depth: 28, climb_depth: 10, glide_angle_deg: 30, net_buoyancy: 0.4, heading_deg: 0, yos: 1, surface_after: false}
  - {dive_depth: 28, climb_depth: 10, glide_angle_deg: 30, net_buoyancy: 0.4, heading_deg: 36, yos: 3, surface_after: false}
  - {dive_depth: 28, climb_depth: 10, glide_angle_deg: 30, net_buoyancy: 0.4, heading_deg: -6, yos: 3, surface_after: false}
  - {dive_depth: 28, climb_depth: 10, glide_angle_deg: 30, net_buoyancy: 0.4, heading_deg: -6, yos: 1}
