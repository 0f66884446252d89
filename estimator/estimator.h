#pragma once
// The navigation filter's boundary: what the runtime's core (firmware/) hands it each tick and what
// it gives back. The filter behind it is a model-aided EKF whose process model is model/'s glider
// dynamics (docs/estimator.md). Values in, values out: time is only the utime given (us, the
// sensor clock's base); nothing here reads a clock, allocates after construction or throws after
// construction. The same inputs in the same order give bit-identical outputs (replay).
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/vehicle_params.h"

namespace glider::estimator {

// One IMU sample in body axes (the driver has applied the mounting), SI.
struct ImuMeasurement {
  std::int64_t utime = 0;                                    // us, sample time
  Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();    // rad/s
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();  // m/s^2 (at rest level: (0, 0, -g))
  Eigen::Vector3d magnetic_field = Eigen::Vector3d::Zero();  // T
  bool mag_fresh = false;  // a new magnetometer measurement came with this sample
  bool valid = true;       // false: the runtime judged the sample bad (stale, frozen, saturated)
};

// One compensated pressure sample.
struct PressureMeasurement {
  std::int64_t utime = 0;    // us, sample time
  double pressure = 0.0;     // Pa, absolute
  double temperature = 0.0;  // deg C
  bool valid = true;
};

// One GPS fix (surfaced only), already in the local tangent plane of the mission origin
// (model/geodesy.h).
struct GpsMeasurement {
  std::int64_t utime = 0;                                // us, time of the fix
  Eigen::Vector2d north_east = Eigen::Vector2d::Zero();  // m
  Eigen::Vector2d velocity_ne = Eigen::Vector2d::Zero(); // m/s over ground
  double horizontal_accuracy = 5.0;                      // m, 1 sigma
  bool velocity_valid = false;
  bool valid = true;
};

// Attitude from an attitude source other than the filter's own IMU (e.g. a vehicle's AHRS as
// logged: the real-log replay), ZYX Euler angles (phi roll, theta pitch, psi true heading), with
// the 1-sigma noise of each angle.
struct AttitudeMeasurement {
  std::int64_t utime = 0;                             // us, sample time
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();    // rad
  Eigen::Vector3d sigma = Eigen::Vector3d::Constant(0.02);  // rad
  bool valid = true;
};

// Velocity through the water in body axes (u v w): a DVL's water track, or a flight model's speed
// through water and angle of attack. 1-sigma per axis.
struct WaterVelocityMeasurement {
  std::int64_t utime = 0;                              // us, sample time
  Eigen::Vector3d v_body = Eigen::Vector3d::Zero();    // m/s
  Eigen::Vector3d sigma = Eigen::Vector3d::Constant(0.03);  // m/s
  bool valid = true;
};

// The actuator positions as measured (CAN status frames), in the model's units.
struct ActuatorMeasurement {
  std::int64_t utime = 0;
  double r_p1 = 0.0;     // m
  double m_b = 0.0;      // kg (> 0 heavy)
  double delta_r = 0.0;  // rad
  bool valid = false;
};

// What the filter gets each tick. A *_new flag says the sample was not given before; a sample
// older than the filter's time is fused at its own time (delayed-fusion horizon), never as new.
struct EstimatorInput {
  std::int64_t utime = 0;  // us, tick time: the estimate is brought up to it
  bool imu_new = false;
  ImuMeasurement imu;
  bool pressure_new = false;
  PressureMeasurement pressure;
  bool gps_new = false;
  GpsMeasurement gps;
  bool attitude_new = false;
  AttitudeMeasurement attitude;
  bool water_velocity_new = false;
  WaterVelocityMeasurement water_velocity;
  ActuatorMeasurement actuators;
  // The vehicle floats at rest in the water, held in surface trim (the autopilot's GPS wait before
  // its first dive, MissionStatus::first_dive_wait): its velocity through the water is zero, so a
  // GPS fix's velocity is the current. Fused as a zero-velocity update with each fix of that time.
  bool floating_at_rest = false;
};

constexpr int kMaxStates = 32;

struct Estimate {
  std::int64_t utime = 0;
  bool initialised = false;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();          // m, CB, mission origin
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();    // body -> NED
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();                 // rad, phi theta psi (ZYX)
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();         // m/s, through the water (u v w)
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();            // rad/s (p q r), bias removed
  Eigen::Vector2d current_ne = Eigen::Vector2d::Zero();            // m/s, horizontal water current
  double depth_rate = 0.0;                                         // m/s, > 0 descending
  double buoyancy_offset = 0.0;                                    // kg, net-buoyancy offset (> 0 heavy)
  int n_states = 0;
  std::array<double, kMaxStates> covariance_diagonal{};            // SI of each state
};

// Sensors the health tracks, one bit each in fault_bits.
// kAttitude and kWaterVelocity come last: the published health message carries the first five.
enum class EstimatorSensor : int { kGyro = 0, kAccel, kMag, kPressure, kGps, kAttitude, kWaterVelocity, kCount };

struct EstimatorHealth {
  bool healthy = false;             // false: covariance past its bound, NIS high, or not initialised
  std::uint32_t fault_bits = 0;     // 1 << EstimatorSensor: declared faulty and left out
  std::uint32_t rejected_bits = 0;  // 1 << EstimatorSensor: failed its gate this tick
  std::array<double, static_cast<int>(EstimatorSensor::kCount)> test_ratio{};  // innovation / gate
  std::array<double, static_cast<int>(EstimatorSensor::kCount)> nis{};         // newest NIS
  bool covariance_bound_exceeded = false;
  bool nis_high = false;
  std::uint32_t skipped_updates = 0;  // innovation variance not positive (since start)
  std::uint32_t late_samples = 0;     // older than the fusion horizon: dropped, never fused as new
  std::uint32_t buffer_overflows = 0; // sample buffers full: dropped
  std::uint32_t invalid_samples = 0;  // marked invalid by the runtime: not used
  std::uint32_t depth_resets = 0;     // depth reset to the pressure after a long gate failure
  std::uint32_t position_resets = 0;  // north-east reset to GPS after its long gate failure
  std::uint32_t reinitialisations = 0;  // started again afloat after reinit_after gone wrong
  double inertial_time = 0.0;         // s flown on the accelerometer in the stall (since start)
  // Steps whose state or covariance came out non-finite: undone (the last finite state and
  // covariance held over the step, its samples lost) and the filter unhealthy for the step.
  std::uint32_t numeric_failures = 0;
};

struct EstimatorConfig;  // estimator/estimator_config.h: noises, gates, bounds, declination, ...

}  // namespace glider::estimator
