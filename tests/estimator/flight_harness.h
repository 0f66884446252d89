#pragma once
// Test helpers for the estimator: a scripted sawtooth flown by model::Plant (the truth: bang-bang
// on true depth with the steady-glide controls of model::solve_steady_glide_for_buoyancy), and a
// message-level sensor source with datasheet noise and seeded biases (ICM-20948 DS-000189,
// MS5837-30BA), the GPS from the truth plus noise when the antenna is out, delivered late.
// The emulator chain (registers, drivers) is in emulated_sensors.h.
#include <cmath>
#include <deque>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/estimator.h"
#include "estimator/nav_state.h"
#include "model/environment.h"
#include "model/plant.h"
#include "model/steady_glide.h"
#include "model/vehicle_params.h"

namespace glider::estimator::testing {

constexpr double kDeg = M_PI / 180.0;

inline std::string vehicle_path(const std::string& name) {
  return std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/" + name + ".yaml";
}

struct FlightConfig {
  double m0 = 0.3;                   // kg, |net buoyancy| in dive and climb
  double xi = 25.0 * kDeg;           // glide path angle magnitude
  double bottom = 30.0;              // m, dive -> climb
  double surface_time = 60.0;        // s at the surface between dives
  int yos = 2;
  Eigen::Vector3d current{0.0, 0.1, 0.0};  // m/s NED
  double psi0 = 20.0 * kDeg;         // initial heading
  double rudder = 0.0;               // rad, during dives of odd number (a heading change)
  double gravity = 9.80665;
  double density = 1025.0;           // kg/m^3 (the filter's default water_density)
  double plant_dt = 0.01;            // s
};

enum class Phase { kSurface, kDive, kClimb, kDone };

class SawtoothFlight {
 public:
  SawtoothFlight(const model::VehicleParams& p, const FlightConfig& c)
      : cfg_(c), plant_(p, env(c), settings(c)) {
    model::SteadyGlideOptions o;
    o.density = c.density;
    o.gravity = c.gravity;
    dive_ = model::solve_steady_glide_for_buoyancy(p, -c.xi, c.m0, o);
    climb_ = model::solve_steady_glide_for_buoyancy(p, c.xi, c.m0, o);
    model::State s = plant_.state();
    s.position = Eigen::Vector3d(0.0, 0.0, 0.05);
    s.attitude = model::quaternion_from_euler(0.0, 0.0, c.psi0);
    s.v = plant_.state().attitude.toRotationMatrix().transpose() * c.current;
    s.r_p.x() = climb_.r_p1;
    s.m_b = climb_.m_b;
    s.v = s.attitude.toRotationMatrix().transpose() * c.current;  // drifting with the water
    plant_.set_state(s);
  }
  static model::Environment env(const FlightConfig& c) {
    model::Environment e;
    e.set_current(c.current);
    e.set_gravity(c.gravity);
    e.set_density(c.density);
    return e;
  }
  static model::IntegratorSettings settings(const FlightConfig& c) {
    model::IntegratorSettings s;
    s.dt_max = c.plant_dt;
    return s;
  }
  model::ActuatorCommands commands() const {
    switch (phase_) {
      case Phase::kDive: return {dive_.r_p1, dive_.m_b, (yo_ % 2 == 1) ? cfg_.rudder : 0.0};
      default: return {climb_.r_p1, climb_.m_b, 0.0};
    }
  }
  // One plant step; returns false when the mission is over.
  bool step() {
    const double z = plant_.state().position.z();
    phase_time_ += cfg_.plant_dt;
    switch (phase_) {
      case Phase::kSurface:
        if (phase_time_ >= cfg_.surface_time) {
          if (yo_ >= cfg_.yos) {
            phase_ = Phase::kDone;
            return false;
          }
          set(Phase::kDive);
          dive_start_ = plant_.state().position.head<2>();
        }
        break;
      case Phase::kDive:
        if (z >= cfg_.bottom) set(Phase::kClimb);
        break;
      case Phase::kClimb:
        if (z <= 0.3) {
          ++yo_;
          set(Phase::kSurface);
        }
        break;
      case Phase::kDone: return false;
    }
    plant_.step(cfg_.plant_dt, commands());
    return true;
  }
  // The GPS antenna is out of the water.
  bool antenna_out() const { return plant_.state().position.z() < 0.25; }
  Phase phase() const { return phase_; }
  int yo() const { return yo_; }
  const model::Plant& plant() const { return plant_; }
  double time() const { return plant_.time(); }
  const model::SteadyGlide& dive() const { return dive_; }
  const model::SteadyGlide& climb() const { return climb_; }
  Eigen::Vector2d dive_start() const { return dive_start_; }
  const FlightConfig& config() const { return cfg_; }
  // Truth in the filter's terms (velocity through the water; biases set by the sensor source).
  NavState truth_nav() const {
    const model::State& s = plant_.state();
    NavState x;
    x.p = s.position;
    x.q = s.attitude;
    x.v = s.v - s.attitude.toRotationMatrix().transpose() * plant_.environment().current(s.position.z());
    x.c = plant_.environment().current(s.position.z()).head<2>();
    return x;
  }

 private:
  void set(Phase p) {
    phase_ = p;
    phase_time_ = 0.0;
  }
  FlightConfig cfg_;
  model::Plant plant_;
  model::SteadyGlide dive_, climb_;
  Phase phase_ = Phase::kSurface;
  double phase_time_ = 0.0;
  int yo_ = 0;
  Eigen::Vector2d dive_start_ = Eigen::Vector2d::Zero();
};

struct SensorNoise {
  double gyro_sigma = 0.015 * kDeg * std::sqrt(34.0);     // DS-000189 0.015 dps/rtHz over ~34 Hz NBW
  double accel_sigma = 230e-6 * 9.80665 * std::sqrt(34.0);  // 230 ug/rtHz over ~34 Hz
  double mag_sigma = 0.3e-6;                              // T per axis (AK09916 0.15 uT/LSB, ~2 LSB)
  double pressure_sigma = 20.0;                           // Pa (MS5837-30BA 0.2 mbar at OSR 8192)
  double gyro_bias_sigma = 0.3 * kDeg;                    // rad/s, per seed (after start-up calibration)
  double accel_bias_sigma = 0.02;                         // m/s^2, per seed (after calibration, ~2 mg)
  double gps_sigma = 3.0;                                 // m
  double gps_velocity_sigma = 0.05;                       // m/s
  std::int64_t gps_latency_us = 100000;
};

// Message-level sensors on the truth, one EstimatorInput per 50 Hz tick (two plant steps).
class ScriptedSensors {
 public:
  ScriptedSensors(std::uint64_t seed, const SensorNoise& n = {}) : n_(n), rng_(seed) {
    for (int k = 0; k < 3; ++k) {
      gyro_bias_(k) = n.gyro_bias_sigma * gauss();
      accel_bias_(k) = n.accel_bias_sigma * gauss();
    }
  }
  double gauss() { return normal_(rng_); }
  Eigen::Vector3d gauss3(double s) { return s * Eigen::Vector3d(gauss(), gauss(), gauss()); }

  // Advances the flight by one tick (20 ms) and fills `in`. Returns false at the end.
  bool tick(SawtoothFlight& f, EstimatorInput& in) {
    if (!f.step()) return false;
    // Samples at the middle of the tick (10 ms before the tick time).
    const model::SensorTruth t = f.plant().truth();
    const model::State& s = f.plant().state();
    const std::int64_t t_sample = to_us(f.time());
    if (!f.step()) return false;
    in = EstimatorInput{};
    in.utime = to_us(f.time());
    in.imu_new = true;
    in.imu.utime = t_sample;
    in.imu.angular_rate = t.angular_rate + gyro_bias_ + gauss3(n_.gyro_sigma);
    in.imu.specific_force = t.specific_force + accel_bias_ + gauss3(n_.accel_sigma);
    in.imu.magnetic_field = t.magnetic_field + gauss3(n_.mag_sigma);
    in.imu.mag_fresh = true;
    if ((tick_ & 1) == 0) {
      in.pressure_new = true;
      in.pressure.utime = t_sample;
      in.pressure.pressure = t.pressure + n_.pressure_sigma * gauss();
      in.pressure.temperature = t.temperature;
    }
    if (f.antenna_out() && tick_ % 50 == 0) {
      GpsMeasurement g;
      g.utime = t_sample;
      g.north_east = s.position.head<2>() + n_.gps_sigma * Eigen::Vector2d(gauss(), gauss());
      g.velocity_ne = (s.attitude * s.v).head<2>() + n_.gps_velocity_sigma * Eigen::Vector2d(gauss(), gauss());
      g.velocity_valid = true;
      g.horizontal_accuracy = n_.gps_sigma;
      gps_pending_.push_back(g);
    }
    if (!gps_pending_.empty() && gps_pending_.front().utime + n_.gps_latency_us <= in.utime) {
      in.gps_new = true;
      in.gps = gps_pending_.front();
      gps_pending_.pop_front();
    }
    in.actuators.utime = in.utime;
    in.actuators.r_p1 = s.r_p.x();
    in.actuators.m_b = s.m_b;
    in.actuators.delta_r = s.delta_r;
    in.actuators.valid = true;
    ++tick_;
    return true;
  }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  static std::int64_t to_us(double t) { return static_cast<std::int64_t>(std::llround(t * 1e6)); }

 private:
  SensorNoise n_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  std::deque<GpsMeasurement> gps_pending_;
  long tick_ = 0;
};

// Attitude error angle between two body -> NED quaternions, rad.
inline double attitude_error(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return quat_log(a.conjugate() * b).norm();
}

}  // namespace glider::estimator::testing
