# The estimator's noise model of the simulation the estimator tests fly (tests/estimator/
# emulated_sensors.h, flight_harness.h), for the NEES test of ekf_hil_test.cpp
# (EkfHil.*NeesWithTheSimulationsNoiseModel; docs/estimator.md, "NEES with the simulation's noise
# model"). Not for a vehicle: at sea the model misses far more than here (keep the defaults).
# Every key not given is the default; the walks (current, buoyancy offset, biases) are the
# defaults' and the truth walks as they say.

# The emulated ICM-20948's rate noise, DS-000189 0.015 dps/rtHz (the default doubles it).
gyro_noise_density: 2.6e-4
# The emulated accelerometer's 0.013 m/s^2 per sample (230 ug/rtHz over ~34 Hz) and the moving
# mass's acceleration, which the filter takes as zero.
accel_noise: 0.02
# The emulated MS5837-30BA's 20 Pa (2 mm) and its 0.1 mbar (1 mm) output step.
depth_noise: 0.003
# The AK09916's 0.3 uT per axis is ~0.012 rad of heading here; the levelled-field heading fusion
# leaves out its tilt dependence (docs/estimator.md, "Known limits"): with the default 0.035 the
# UPPGlider's heading was optimistic, e^2/P 1.69 over seeds 1-50 (session 11).
heading_noise: 0.045
# Under water the filter's model is the simulated plant: it leaves out the moving mass's
# acceleration and nothing else. Found by lowering the defaults (5e-4) until the velocity states
# were consistent in 3 seeds of each vehicle (1e-5), then doubled when ROGUE's 50 seeds came out
# optimistic with 1e-5 (NEES 22.0, heave e^2/P 1.40; session 11). Sway needed more: with 1e-5 the
# UPPGlider's sway (it turns on the rudder) was optimistic, e^2/P 1.55; why is not known.
velocity_process_noise: 2.0e-5
steady_velocity_process_noise: 2.0e-5
sway_velocity_process_noise: 1.0e-4
