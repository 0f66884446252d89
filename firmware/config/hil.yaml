# gliderd on the bench: HIL against the simulated plant (tools/glider hil). Every key is in
# docs/runtime.md; paths are relative to this file.
vehicle: ../../model/vehicles/uppglider.yaml
mission: ../../tools/missions/demo.yaml
mode: hil
loop:
  rate_hz: 50
  watchdog_timeout_s: 0.5
  realtime_priority: 50
  io_realtime_priority: 45
sensors:
  imu_address: 0x68
  imu_rate_hz: 100
  imu_mounting_deg: {roll: 0, pitch: 0, yaw: 0}
  water_density: 1030   # the UPPGlider file's nominal density, which the HIL sea has
telemetry:
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"
  estimate_rate_hz: 10
  sensor_rate_hz: 10
log:
  folder: ../../runs/hil
  rotate_mb: 256
  flush_interval_s: 1.0
security:
  key_file: ../../runs/command.key
  counter_file: ../../runs/command.counter
hil:
  seed: 1
  # 0.1 m/s northward: across the demo mission's eastward heading (tools/missions/demo.yaml).
  current_ne: [0.1, 0.0]
  plant_dt_s: 0.01
