# Estimator config of the real-log replay (docs/estimator.md, "Real data: comet"): the kinematic
# process (no vehicle file for a Slocum), attitude and through-water velocity as measurements.
process_model: kinematic
kinematic_velocity_process_noise: 0.01   # m/s^2/rtHz: the glide speed changes by ~0.1 m/s in ~30 s at an inflection
surface_velocity_process_noise: 0.01
surface_depth: 0.5
gyro_fault_rate_noise: 0.05              # rad/s/rtHz: no gyro; the attitude walks between 4 s samples
current_random_walk: 5.0e-4              # m/s/rts: tidal / inertial currents (0.03 m/s per hour)
initial_current_sigma: 0.3               # m/s: nothing known at the start
initial_velocity_sigma: 0.1
initial_heading_sigma: 0.1
depth_noise: 0.05                        # m: Slocum pressure, waves at the surface
water_density: 1005.0                    # kg/m^3: Bornholm Basin, the flight fit's mean density
pressure_timeout: 60.0                   # s: the nav cycle is 4.3 s (surface gaps to 231 s)
imu_timeout: 1.0                         # no IMU in the log: the gyro and accelerometer read "stopped"
fusion_horizon: 0.0                      # a replay has nothing late
max_step: 0.1
gps_gate: 10.0                           # the first fix after a 40 min dive carries the whole DR error
attitude_gate: 10.0
water_velocity_gate: 10.0
