#pragma once
// Test helpers for the estimator: a scripted sawtooth flown by model::Plant (the truth: bang-bang
// on true depth with the steady-glide controls of model::solve_steady_glide_for_buoyancy), and a
// message-level sensor source with datasheet noise and seeded biases (ICM-20948 DS-000189,
// MS5837-30BA), the GPS from the truth plus noise when the antenna is out, delivered late.
// The emulator chain (registers, drivers) is in emulated_sensors.h.
#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "controller/control_laws.h"
#include "controller/mission.h"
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
  double surface_time = 60.0;        // s at the surface between dives (and before the first, unless:)
  // The mission's surfacing.first_dive_gps_time (controller/mission.h): before the first dive the
  // vehicle floats until it has had this long of GPS fixes, as the autopilot counts them (0: it
  // waits surface_time), or gps_fix_timeout on top without fixes. The filter is told it floats at
  // rest (EstimatorInput::floating_at_rest) during that wait.
  double first_dive_gps_time = 0.0;
  double gps_fix_timeout = 300.0;
  // s the hull floats in surface trim, unseen, before the mission clock starts: a glider is put
  // in the water minutes before its mission, so it starts at its floating equilibrium, not with
  // the settling of a hull dropped at z = 0.05 m (whose slow creep through the water, decaying as
  // 1/t under quadratic drag, the rest fusion would book as current). 0: start at z = 0.05 m.
  double preroll = 0.0;
  // true: the hull starts floating at rest in its surface (climb) trim, drifting with the water
  // (model::Plant::set_floating_at_rest), as the runtime's HIL starts; false (the CI harness):
  // dropped level at z = 0.05 m at rest in the water, where it settles and creeps. Afloat, ROGUE
  // floats level and its first dive sinks level, stalled (docs/estimator.md, "First surfacing").
  bool start_afloat = false;
  // true: in dives and climbs the moving mass follows the runtime's pitch loop
  // (controller::PitchControl on the true pitch: feed-forward from the steady glide, PI feedback
  // after controller::kGlideSettleTime), as the autopilot flies; false: the steady glide's trim, fixed.
  bool pitch_loop = false;
  int yos = 2;
  Eigen::Vector3d current{0.0, 0.1, 0.0};  // m/s NED
  double psi0 = 20.0 * kDeg;         // initial heading
  double rudder = 0.0;               // rad, during the 1st, 3rd, ... dive (a heading change)
  double gravity = 9.80665;
  double density = 1025.0;           // kg/m^3 (the filter's default water_density)
  double plant_dt = 0.01;            // s
  // true: the plant flies in still water and the harness carries the water (exact for a uniform,
  // steady current); false: model::Plant's own current (see env()).
  bool carry_current = false;
  // With carry_current: the carried water's horizontal current also walks, as the filter's
  // current_random_walk models it (m/s/sqrt(s); 0: constant), seeded by walk_seed.
  double current_walk = 0.0;
  // The net buoyancy's offset from what the pump reports walks (kg/sqrt(s); 0: none), as the
  // filter's buoyancy_random_walk models the sea's density, trim and compressibility drift; the
  // sensors report the pump's m_b less the offset (buoyancy_offset()). Seeded by walk_seed.
  double buoyancy_walk = 0.0;
  std::uint64_t walk_seed = 0;
};

enum class Phase { kSurface, kDive, kClimb, kDone };

class SawtoothFlight {
 public:
  SawtoothFlight(const SawtoothFlight&) = delete;  // pitch_ points at params_
  SawtoothFlight& operator=(const SawtoothFlight&) = delete;
  SawtoothFlight(const model::VehicleParams& p, const FlightConfig& c)
      : cfg_(c), plant_(p, env(c), settings(c)), params_(p), pitch_(params_), walk_rng_(c.walk_seed) {
    model::SteadyGlideOptions o;
    o.density = c.density;
    o.gravity = c.gravity;
    dive_ = model::solve_steady_glide_for_buoyancy(p, -c.xi, c.m0, o);
    climb_ = model::solve_steady_glide_for_buoyancy(p, c.xi, c.m0, o);
    dive_sp_ = setpoint(p, dive_);
    climb_sp_ = setpoint(p, climb_);
    model::State s = plant_.state();
    s.position = Eigen::Vector3d(0.0, 0.0, 0.05);
    s.attitude = model::quaternion_from_euler(0.0, 0.0, c.psi0);
    s.r_p.x() = climb_.r_p1;
    s.m_b = climb_.m_b;
    // At rest in the water (drifting with it).
    s.v = c.carry_current ? Eigen::Vector3d::Zero() : Eigen::Vector3d(s.attitude.toRotationMatrix().transpose() * c.current);
    plant_.set_state(s);
    if (c.start_afloat && !plant_.set_floating_at_rest(c.psi0)) throw std::runtime_error("the climb trim does not float");
    if (c.preroll > 0.0) {
      model::Plant settle = plant_;
      for (double t = 0.0; t < c.preroll; t += c.plant_dt) settle.step(c.plant_dt, commands());
      model::State e = settle.state();
      e.position.head<2>().setZero();
      plant_.set_state(e);
    }
  }
  // carry_current: the plant flies in still water and the harness carries the water; for a
  // uniform, steady current the water frame is inertial, so this is exact. model::Plant's own
  // current enters its hydrodynamics through the relative velocity but its added-mass terms through
  // the velocity over ground: with 0.1 m/s of current a hull floating at rest yaws +-8 deg and
  // surges at up to 0.035 m/s through the water, a motion no still-water model follows.
  static model::Environment env(const FlightConfig& c) {
    model::Environment e;
    if (!c.carry_current) e.set_current(c.current);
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
      case Phase::kDive:
        return {cfg_.pitch_loop ? r_p1_cmd_ : dive_.r_p1, dive_.m_b + mb_walk_, (yo_ % 2 == 0) ? cfg_.rudder : 0.0};
      case Phase::kClimb: return {cfg_.pitch_loop ? r_p1_cmd_ : climb_.r_p1, climb_.m_b + mb_walk_, 0.0};
      default: return {climb_.r_p1, climb_.m_b + mb_walk_, 0.0};
    }
  }
  // One plant step; returns false when the mission is over.
  bool step() {
    const double z = plant_.state().position.z();
    phase_time_ += cfg_.plant_dt;
    switch (phase_) {
      case Phase::kSurface:
        if (first_dive_wait() ? gps_time_ >= cfg_.first_dive_gps_time ||
                                    phase_time_ >= cfg_.gps_fix_timeout + cfg_.first_dive_gps_time
                              : phase_time_ >= cfg_.surface_time) {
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
    if (cfg_.pitch_loop && (phase_ == Phase::kDive || phase_ == Phase::kClimb)) {
      const controller::GlideSetpoint& g = phase_ == Phase::kDive ? dive_sp_ : climb_sp_;
      const double theta = model::euler_from_quaternion(plant_.state().attitude).y();
      const bool settled = phase_time_ > controller::kGlideSettleTime;
      r_p1_cmd_ = pitch_.step(g, settled ? g.theta : theta, theta, cfg_.plant_dt, settled);
    }
    plant_.step(cfg_.plant_dt, commands());
    if (cfg_.carry_current && cfg_.current_walk > 0.0) {
      carried_ += current_ne() * cfg_.plant_dt;
      const double sq = cfg_.current_walk * std::sqrt(cfg_.plant_dt);
      walk_ += sq * Eigen::Vector2d(walk_normal_(walk_rng_), walk_normal_(walk_rng_));
    }
    if (cfg_.buoyancy_walk > 0.0) mb_walk_ += cfg_.buoyancy_walk * std::sqrt(cfg_.plant_dt) * walk_normal_(walk_rng_);
    return true;
  }
  // A GPS fix reached the vehicle at time t (s): counted as the autopilot counts them
  // (controller/autopilot.cpp: fix-to-fix intervals up to 5 s).
  void gps_fix(double t) {
    if (!first_dive_wait()) return;
    if (last_fix_ >= 0.0 && t - last_fix_ <= 5.0) gps_time_ += t - last_fix_;
    last_fix_ = t;
  }
  // At the surface before the first dive, in the mission's GPS wait.
  bool first_dive_wait() const { return phase_ == Phase::kSurface && yo_ == 0 && cfg_.first_dive_gps_time > 0.0; }
  // Truth over ground: the plant's still-water position carried by the current.
  Eigen::Vector3d position() const {
    if (cfg_.carry_current && cfg_.current_walk > 0.0)
      return plant_.state().position + Eigen::Vector3d(carried_.x(), carried_.y(), 0.0);
    return cfg_.carry_current ? Eigen::Vector3d(plant_.state().position + cfg_.current * plant_.time())
                              : plant_.state().position;
  }
  Eigen::Vector2d ground_velocity_ne() const {
    const model::State& s = plant_.state();
    return (s.attitude * s.v).head<2>() + (cfg_.carry_current ? current_ne() : Eigen::Vector2d::Zero());
  }
  Eigen::Vector2d current_ne() const { return Eigen::Vector2d(cfg_.current.head<2>()) + walk_; }
  // The pump's m_b less this is what its sensor reports (FlightConfig::buoyancy_walk): the truth of
  // the filter's buoyancy offset (its plant flies u.m_b + mb).
  double buoyancy_offset() const { return mb_walk_; }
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
    x.p = position();
    x.q = s.attitude;
    x.v = cfg_.carry_current ? s.v : Eigen::Vector3d(s.v - s.attitude.toRotationMatrix().transpose() * cfg_.current);
    x.c = current_ne();
    x.mb = mb_walk_;
    return x;
  }

 private:
  void set(Phase p) {
    phase_ = p;
    phase_time_ = 0.0;
    pitch_.reset();
  }
  // The autopilot's setpoint for a steady glide (controller/mission.h): the trim and the pitch loop's
  // gain, as the mission loader takes them.
  static controller::GlideSetpoint setpoint(const model::VehicleParams& p, const model::SteadyGlide& g) {
    controller::GlideSetpoint s;
    s.theta = g.theta;
    s.m_b = g.m_b;
    s.r_p1 = g.r_p1;
    s.pitch_per_r_p1 = controller::pitch_per_r_p1(p, g.m0, g.r_p1);
    return s;
  }
  FlightConfig cfg_;
  model::Plant plant_;
  model::VehicleParams params_;
  controller::PitchControl pitch_;
  model::SteadyGlide dive_, climb_;
  controller::GlideSetpoint dive_sp_, climb_sp_;
  double r_p1_cmd_ = 0.0;
  Phase phase_ = Phase::kSurface;
  double phase_time_ = 0.0;
  int yo_ = 0;
  double gps_time_ = 0.0, last_fix_ = -1.0;  // the first-dive GPS wait
  // The carried water's walk (FlightConfig::current_walk) and the displacement it carried.
  std::mt19937_64 walk_rng_;
  std::normal_distribution<double> walk_normal_;
  Eigen::Vector2d walk_ = Eigen::Vector2d::Zero(), carried_ = Eigen::Vector2d::Zero();
  double mb_walk_ = 0.0;  // kg (FlightConfig::buoyancy_walk)
  Eigen::Vector2d dive_start_ = Eigen::Vector2d::Zero();
};

// The truth at the plant steps, keyed by the sensors' clock (us), for NEES at the filter's own
// (delayed) time: position and velocity interpolated between the bracketing steps.
class TruthHistory {
 public:
  void record(std::int64_t utime, const NavState& x) {
    hist_.emplace_back(utime, x);
    while (hist_.size() > 100) hist_.pop_front();
  }
  bool at(std::int64_t utime, NavState& out) const {
    for (std::size_t i = 1; i < hist_.size(); ++i) {
      const auto& [ta, a] = hist_[i - 1];
      const auto& [tb, b] = hist_[i];
      if (utime < ta || utime > tb) continue;
      const double s = tb > ta ? static_cast<double>(utime - ta) / static_cast<double>(tb - ta) : 0.0;
      out = s < 0.5 ? a : b;
      out.p = a.p + s * (b.p - a.p);
      out.v = a.v + s * (b.v - a.v);
      out.q = a.q.slerp(s, b.q);
      return true;
    }
    return false;
  }

 private:
  std::deque<std::pair<std::int64_t, NavState>> hist_;
};

struct SensorNoise {
  double gyro_sigma = 0.015 * kDeg * std::sqrt(34.0);     // DS-000189 0.015 dps/rtHz over ~34 Hz NBW
  double accel_sigma = 230e-6 * 9.80665 * std::sqrt(34.0);  // 230 ug/rtHz over ~34 Hz
  double mag_sigma = 0.3e-6;                              // T per axis (AK09916 0.15 uT/LSB, ~2 LSB)
  double pressure_sigma = 20.0;                           // Pa (MS5837-30BA 0.2 mbar at OSR 8192)
  double gyro_bias_sigma = 0.3 * kDeg;                    // rad/s, per seed (after start-up calibration)
  double accel_bias_sigma = 0.02;                         // m/s^2, per seed (after calibration, ~2 mg)
  // In-run bias drift as a random walk (per sqrt(s)): the chip's biases move with temperature and
  // time (DS-000189: ZRO +-0.05 dps/degC, accel offset +-0.8 mg/degC over a dive through the
  // thermocline). The emulators hold their biases constant; the emulated-sensor source adds this.
  double gyro_bias_walk = 2.0e-5;                         // rad/s/sqrt(s)
  double accel_bias_walk = 1.0e-4;                        // m/s^2/sqrt(s)
  double gps_sigma = 3.0;                                 // m
  double gps_velocity_sigma = 0.05;                       // m/s
  std::int64_t gps_latency_us = 100000;
};

// The GPS of both sensor sources: while the antenna is out, a fix when fix_due (once a second) from
// the truth plus noise, delivered gps_latency_us late (the filter fuses it at its own time).
class HarnessGps {
 public:
  template <class Gauss>
  void tick(SawtoothFlight& f, const SensorNoise& n, bool fix_due, std::int64_t t_sample, Gauss&& gauss,
            EstimatorInput& in) {
    if (f.antenna_out() && fix_due) {
      GpsMeasurement g;
      g.utime = t_sample;
      g.north_east = f.position().head<2>() + n.gps_sigma * Eigen::Vector2d(gauss(), gauss());
      g.velocity_ne = f.ground_velocity_ne() + n.gps_velocity_sigma * Eigen::Vector2d(gauss(), gauss());
      g.velocity_valid = true;
      g.horizontal_accuracy = n.gps_sigma;
      pending_.push_back(g);
    }
    if (!pending_.empty() && pending_.front().utime + n.gps_latency_us <= in.utime) {
      in.gps_new = true;
      in.gps = pending_.front();
      pending_.pop_front();
      f.gps_fix(f.time());
    }
  }

 private:
  std::deque<GpsMeasurement> pending_;
};

// The actuator feedback as the drivers report it: the pump's m_b less the truth's buoyancy offset
// (FlightConfig::buoyancy_walk).
inline ActuatorMeasurement harness_actuators(const SawtoothFlight& f, std::int64_t utime) {
  const model::State& s = f.plant().state();
  return {utime, s.r_p.x(), s.m_b - f.buoyancy_offset(), s.delta_r, true};
}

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
    record(f);
    // Samples at the middle of the tick (10 ms before the tick time).
    const model::SensorTruth t = f.plant().truth();
    const std::int64_t t_sample = to_us(f.time());
    if (!f.step()) return false;
    record(f);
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
    gps_.tick(f, n_, tick_ % 50 == 0, t_sample, [this] { return gauss(); }, in);
    in.floating_at_rest = f.first_dive_wait();
    in.actuators = harness_actuators(f, in.utime);
    ++tick_;
    return true;
  }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const TruthHistory& truth() const { return truth_; }
  static std::int64_t to_us(double t) { return static_cast<std::int64_t>(std::llround(t * 1e6)); }

 private:
  SensorNoise n_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  void record(const SawtoothFlight& f) {
    NavState x = f.truth_nav();
    x.bg = gyro_bias_;
    x.ba = accel_bias_;
    truth_.record(to_us(f.time()), x);
  }
  HarnessGps gps_;
  TruthHistory truth_;
  long tick_ = 0;
};

// Attitude error angle between two body -> NED quaternions, rad.
inline double attitude_error(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return quat_log(a.conjugate() * b).norm();
}

}  // namespace glider::estimator::testing
