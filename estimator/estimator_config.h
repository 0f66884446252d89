#pragma once
// Tuning and calibration of the navigation filter (estimator/ekf.h, docs/estimator.md). Every
// noise is 1 sigma in SI; "_density" noises are per sqrt(Hz) (continuous white noise), the others
// per sample. Defaults are for the UPPGlider with the ICM-20948 (TDK DS-000189) and the
// MS5837-30BA; docs/estimator.md gives the source of each. The mission origin is not here: GPS
// arrives already in local north-east metres.
#include <array>
#include <string>

#include <Eigen/Core>

namespace YAML {
class Node;
}

namespace glider::estimator {

// A density sample of a water profile (depth m, z down; density kg/m^3).
struct DensityPoint {
  double depth = 0.0;
  double density = 1025.0;
};

// What carries the velocity between measurements (docs/estimator.md): model/'s glider dynamics
// with a vehicle file, or (a vehicle without one, e.g. a Slocum replayed from its log) a random
// walk held by a through-water velocity measurement.
enum class ProcessModelKind { kGliderModel = 0, kKinematic };

struct EstimatorConfig {
  static constexpr int kMaxDensityPoints = 16;

  ProcessModelKind process_model = ProcessModelKind::kGliderModel;
  // Kinematic process: velocity random walk, m/s^2/sqrt(Hz) (under water; the surface uses
  // surface_velocity_process_noise).
  double kinematic_velocity_process_noise = 0.01;

  // --- Process noise ---
  double gyro_noise_density = 5.0e-4;       // rad/s/sqrt(Hz): ARW (DS-000189 0.015 dps/rtHz, x2)
  double gyro_bias_random_walk = 2.0e-5;    // rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 1.0e-4;   // m/s^3/sqrt(Hz)
  double velocity_process_noise = 5.0e-4;   // m/s^2/sqrt(Hz): what the glider model leaves out
  // While the actuators hold still (and for maneuver_hold after they last moved) the model misses
  // less: no moving-mass acceleration (the filter takes it as zero), no pump transient.
  double steady_velocity_process_noise = 5.0e-4;  // m/s^2/sqrt(Hz)
  // Sway's, in both (the two above are surge's and heave's): an exact model needs more in sway
  // than in surge and heave (tests/estimator/sim_noise_model.yaml; docs/estimator.md).
  double sway_velocity_process_noise = 5.0e-4;    // m/s^2/sqrt(Hz)
  double maneuver_hold = 30.0;                     // s
  // Still: the moving mass slower than this and the ballast pumped slower than that between two
  // actuator readings (a reading noisier than these stays "moving", the safe side).
  double still_moving_mass_rate = 1.0e-4;          // m/s
  double still_ballast_rate = 1.0e-4;              // kg/s
  // At the surface (estimated depth < surface_depth) the model's forces hang on the submerged
  // fraction of the hull, which a few mm of depth error change by newtons, and the model there is
  // a simplification (heave-damping stand-in, added mass kept at its submerged value): more
  // velocity noise there (docs/estimator.md).
  double surface_velocity_process_noise = 1.0e-3;  // m/s^2/sqrt(Hz)
  double surface_depth = 0.5;                     // m
  // Outside the flow angles where the model's eq. 21-22 fits hold (|alpha| above stall_alpha, e.g.
  // a ROGUE sinking nose-down before it starts to glide) the model cannot say when the flow
  // attaches: more velocity noise there too.
  double stall_velocity_process_noise = 2.0e-3;    // m/s^2/sqrt(Hz)
  double stall_alpha = 0.4363323129985824;        // rad (25 deg, model::SteadyGlideOptions::alpha_max)
  // In the stall, under the surface layer and with the accelerometer healthy, integrate the
  // measured specific force for the velocity instead of the model (ProcessInput::inertial):
  // the model cannot say when the flow attaches, the accelerometer sees it (docs/estimator.md).
  bool stall_inertial = true;
  double inertial_velocity_noise = 0.01;          // m/s^2/sqrt(Hz): accelerometer noise, vibration, its bias
  // A sample whose implied acceleration (f - b_a + g R^T e3) is larger than this is not taken as
  // the input (a glider's hull accelerates by a few 0.1 m/s^2): that step flies the model, and the
  // accelerometer is fused and gated as usual, so a spike cannot kick the velocity.
  double inertial_max_accel = 1.0;                // m/s^2
  // The longest stretch flown on the accelerometer alone, from the moment the filter's own
  // velocity enters the stall; it re-arms only once that velocity has left the stall. Unaided, a
  // tilt error of 0.1 deg leaks 0.017 m/s^2 of gravity into the velocity, and a velocity gone wrong
  // looks stalled in turn: without this bound the mode can keep itself on and run away
  // (docs/estimator.md, "First surfacing", session 7). A real stall at the dive start lasts seconds.
  double inertial_max_time = 5.0;                 // s
  double position_process_noise = 1.0e-3;   // m/sqrt(s)
  double current_random_walk = 2.0e-4;      // m/s/sqrt(s)
  double buoyancy_random_walk = 2.0e-5;     // kg/sqrt(s)
  // Gyro left out (faulty): attitude driven by zero rate with this much extra noise.
  double gyro_fault_rate_noise = 0.02;      // rad/s/sqrt(Hz)

  // --- Measurement noise ---
  double accel_noise = 0.07;        // m/s^2 per sample (sensor ~0.014 + accelerations the model misses)
  double heading_noise = 0.035;     // rad per sample (2 deg: residual iron, tilt compensation)
  double depth_noise = 0.01;        // m per sample (MS5837-30BA 0.2 mbar RMS = 2 mm, + waves)
  double gps_velocity_noise = 0.1;  // m/s per fix
  // Through-water velocity while floating at rest (EstimatorInput::floating_at_rest), per axis,
  // one update per GPS fix: what the hull's own motion in small waves leaves of "at rest".
  double rest_velocity_noise = 0.01;  // m/s
  double gps_min_accuracy = 1.0;    // m: floor under the receiver's reported accuracy

  // --- Innovation gates (standard deviations) ---
  double accel_gate = 5.0;
  double mag_gate = 5.0;
  double depth_gate = 5.0;
  double gps_gate = 5.0;
  double attitude_gate = 5.0;
  double water_velocity_gate = 5.0;

  // --- Fault declaration (per sensor) ---
  int gate_failures_for_fault = 10;  // consecutive gate failures: declared faulty, left out
  int gps_gate_failures_for_fault = 3;
  int passes_for_recovery = 10;      // consecutive consistent samples while faulty: back in
  int frozen_repeats = 10;           // bit-identical samples in a row: frozen
  double imu_timeout = 0.5;          // s without an IMU sample: stopped
  double pressure_timeout = 2.0;     // s without a pressure sample: stopped
  // Pressure failing its gate this long while not frozen: the filter, not the sensor, has gone
  // wrong (PX4 EKF2 resets its height the same way): depth reset to the measurement.
  double depth_reset_after = 5.0;    // s
  // GPS declared faulty by its gate this long ago and its newest fix failing too: the filter's
  // north-east, not the receiver, has gone wrong (a glitch is over well within this), and it is
  // reset to the fix. Longer than one surface interval of short dives, so that a GPS off for a
  // whole surfacing is left out; a wrong filter is mended at the next surfacing or within this.
  double gps_reset_after = 120.0;    // s
  // A variance at its bound or a step undone (non-finite) this long: the filter has gone wrong,
  // and once afloat (by the pressure) with a fresh fix it starts again from its sensors.
  double reinit_after = 60.0;        // s
  // ... with a GPS fix at most this old (it is where the vehicle is now; no GPS ever: a tank).
  double reinit_fix_age = 5.0;       // s
  // Health: NIS / dof averaged (time constant nis_time_constant) above nis_high_ratio: unhealthy.
  double nis_time_constant = 30.0;   // s
  double nis_high_ratio = 4.0;

  // --- Magnetometer calibration: b_cal = soft_iron (b_raw - hard_iron) ---
  double declination = 0.0;                                     // rad, true = magnetic + declination
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();          // T, body axes
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();      // dimensionless

  // --- Water and gravity ---
  double water_density = 1025.0;     // kg/m^3, used when density_profile_size == 0
  std::array<DensityPoint, kMaxDensityPoints> density_profile{};  // sorted by depth
  int density_profile_size = 0;
  double surface_pressure = 101325.0;  // Pa, absolute
  double gravity = 9.80665;            // m/s^2

  // --- Variance clamps (1 sigma bounds per state group) ---
  double min_sigma = 1.0e-6;          // floor of every state's sigma (SI)
  double max_position_sigma = 1.0e4;  // m
  double max_attitude_sigma = 1.0;    // rad
  double max_velocity_sigma = 2.0;    // m/s
  double max_gyro_bias_sigma = 0.2;   // rad/s
  double max_accel_bias_sigma = 1.0;  // m/s^2
  double max_current_sigma = 2.0;     // m/s
  double max_buoyancy_sigma = 1.0;    // kg

  // --- Initial uncertainty ---
  double initial_position_sigma = 50.0;   // m horizontal, when no GPS fix came before start
  double initial_depth_sigma = 0.05;      // m
  double initial_tilt_sigma = 0.05;       // rad (roll, pitch from the accelerometer)
  double initial_heading_sigma = 0.1;     // rad
  double initial_velocity_sigma = 0.05;   // m/s (switched on floating: through-water speed ~0)
  double initial_gyro_bias_sigma = 0.01;  // rad/s
  double initial_accel_bias_sigma = 0.05; // m/s^2
  double initial_current_sigma = 0.2;     // m/s
  double initial_buoyancy_sigma = 0.05;   // kg

  // --- Timing ---
  double fusion_horizon = 0.2;   // s: the filter runs this far behind the tick (late samples)
  double max_step = 0.02;        // s: longest single prediction step

  // Throws std::invalid_argument naming the field on an unusable value.
  void validate() const;
  // Density at depth (profile interpolated, ends held) and the hydrostatic depth of an absolute
  // pressure (inverse of integrating rho g).
  double density_at(double depth) const;
  double depth_from_pressure(double pressure) const;
};

// Reads a YAML mapping; every key optional (default kept), unknown or duplicate keys refused,
// values range-checked. Errors throw std::invalid_argument "file:line: key: message".
EstimatorConfig parse_estimator_config(const YAML::Node& node, const std::string& file);

}  // namespace glider::estimator
