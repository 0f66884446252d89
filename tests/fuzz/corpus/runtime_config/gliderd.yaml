# gliderd on the vehicle (installed as /etc/gliderd/gliderd.yaml). Every key is in docs/runtime.md.
vehicle: /usr/share/gliderd/vehicles/uppglider.yaml
mission: /usr/share/gliderd/missions/survey_100m.yaml
mode: hw
loop:
  rate_hz: 50
  watchdog_timeout_s: 0.5
  realtime_priority: 50
  io_realtime_priority: 45
  lock_memory: true
sensors:
  i2c_device: /dev/i2c-1
  imu_address: 0x68
  pressure_address: 0x76
  imu_rate_hz: 100
  imu_mounting_deg: {roll: 0, pitch: 0, yaw: 0}
  water_density: 1025
  surface_pressure: 101325
can:
  interface: can0
gps:
  source: gpsd
  host: localhost
  port: "2947"
telemetry:
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"
log:
  folder: /var/log/gliderd
  rotate_mb: 256
  flush_interval_s: 1.0
security:
  key_file: /etc/gliderd/command.key
  counter_file: /var/lib/gliderd/command.counter
  max_command_age_s: 600
