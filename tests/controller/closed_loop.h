#pragma once
// Closed loop on the model, no drivers: model::Plant driven by the Autopilot's setpoints, the
// NavState and the sensor status taken from the plant's truth. The controller runs every
// control_dt, the plant (RK4) every plant_dt. Faults are injected by a hook on each tick.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "controller/autopilot.h"
#include "controller/mission.h"
#include "model/plant.h"
#include "model/state.h"
#include "model/vehicle_params.h"

namespace glider::controller::sim {

inline model::VehicleParams vehicle(const std::string& name) {
  return model::load_vehicle_file(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/" + name + ".yaml");
}
inline std::string mission_path(const std::string& name) {
  return std::string(GLIDER_SOURCE_DIR) + "/tools/missions/" + name + ".yaml";
}

struct Sample {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double theta = 0.0, psi = 0.0;
  double xi = 0.0;  // glide path angle through the water (truth)
  double r_p1 = 0.0, m_b = 0.0, delta_r = 0.0;  // actuator positions (truth)
  ControllerOutput out;
};

struct ClosedLoopOptions {
  double plant_dt = 0.02;
  double control_dt = 0.1;
  double max_speed = 0.8;  // m/s the RK4 step must stay stable for
  Eigen::Vector3d current_ned = Eigen::Vector3d::Zero();  // uniform, flown by the plant (m/s NED)
  double start_depth = 1.0;
  double start_heading = 0.0;
  double density = 1025.0;  // kg/m^3
  // Gaussian noise on the estimate (1 sigma; fixed seed: the run is repeatable).
  double noise_angle = 0.0;       // rad, on phi theta psi
  double noise_depth = 0.0;       // m, on z (and the measured depth)
  double noise_depth_rate = 0.0;  // m/s
  double noise_velocity = 0.0;    // m/s, on each body velocity component
  unsigned seed = 1;
  // The vehicle the plant flies, when it differs from the one the autopilot knows (model error).
  const model::VehicleParams* plant_vehicle = nullptr;
};

class ClosedLoop {
 public:
  // Called on every tick after the input is built from truth and before the step: inject faults.
  using InputHook = std::function<void(double t, ControllerInput&)>;
  // Called after the step: change what the plant is commanded (a dead actuator holds its place).
  using CommandHook = std::function<void(double t, model::ActuatorCommands&)>;

  ClosedLoop(const model::VehicleParams& p, const Mission& m, const ClosedLoopOptions& o = {})
      : params_(p),
        opt_(o),
        plant_(o.plant_vehicle ? *o.plant_vehicle : p, environment(o), settings(o)),
        autopilot_(p, m),
        rng_(o.seed) {
    model::State s;
    s.position = {0.0, 0.0, o.start_depth};
    s.attitude = model::quaternion_from_euler(0.0, 0.0, o.start_heading);
    // Launched: the actuators already at the first dive's feed-forward.
    s.r_p = {m.legs.at(0).dive.r_p1, p.moving_mass.r_p2, p.moving_mass.r_p3};
    s.m_b = m.legs.at(0).dive.m_b;
    s.v = s.attitude.toRotationMatrix().transpose() * o.current_ned;  // drifting with the water
    plant_.set_state(s);
    cmd_ = {s.r_p.x(), s.m_b, 0.0};
  }

  ControllerInput input_from_truth() {
    const model::State& s = plant_.state();
    ControllerInput in;
    in.utime = static_cast<std::int64_t>(std::llround(plant_.time() * 1e6));
    const Eigen::Matrix3d R = s.attitude.toRotationMatrix();
    const Eigen::Vector3d c = plant_.environment().current(s.position.z());
    in.nav.utime = in.utime;
    in.nav.valid = in.nav.healthy = true;
    in.nav.position_ned = position();
    in.nav.euler = model::euler_from_quaternion(s.attitude);
    in.nav.velocity_body = s.v - R.transpose() * c;
    in.nav.omega_body = s.omega;
    in.nav.current_ne = c.head<2>();
    in.nav.depth_rate = (R * s.v).z();
    in.nav.water_density = plant_.environment().density(s.position.z());
    if (opt_.noise_angle > 0.0 || opt_.noise_depth > 0.0 || opt_.noise_depth_rate > 0.0 || opt_.noise_velocity > 0.0) {
      for (int i = 0; i < 3; ++i) in.nav.euler(i) += opt_.noise_angle * normal_(rng_);
      in.nav.position_ned.z() += opt_.noise_depth * normal_(rng_);
      in.nav.depth_rate += opt_.noise_depth_rate * normal_(rng_);
      for (int i = 0; i < 3; ++i) in.nav.velocity_body(i) += opt_.noise_velocity * normal_(rng_);
    }
    in.actuators.moving_mass = {s.r_p.x(), true, true};
    in.actuators.ballast_pump = {s.m_b, true, true};
    in.actuators.rudder = {s.delta_r, true, true};
    VehicleStatus& st = in.status;
    st.imu_stale = st.pressure_stale = false;
    st.depth_measured = in.nav.position_ned.z();
    st.depth_measured_valid = true;
    st.battery_voltage = 15.0;
    st.battery_valid = true;
    st.operator_link_age_us = 0;
    st.gps_fix = s.position.z() < 0.5;
    return in;
  }

  // Runs until `until` is true after a tick, or t_max (s). Returns false on a plant failure.
  bool run(double t_max, const std::function<bool(const Sample&)>& until = nullptr) {
    const int sub = static_cast<int>(std::lround(opt_.control_dt / opt_.plant_dt));
    while (plant_.time() < t_max) {
      ControllerInput in = input_from_truth();
      in.command = next_command_;
      next_command_ = OperatorCommand{};
      if (input_hook) input_hook(plant_.time(), in);
      const ControllerOutput out = autopilot_.step(in);
      cmd_ = {out.setpoints.r_p1, out.setpoints.m_b, out.setpoints.delta_r};
      // The power node's burn wire (the runtime sends drop_weight in the emergency broadcast).
      if (out.setpoints.drop_weight && drop_weight_fires) plant_.release_drop_weight();
      if (command_hook) command_hook(plant_.time(), cmd_);
      Sample smp;
      smp.t = plant_.time();
      const model::State& s = plant_.state();
      smp.position = position();
      const Eigen::Vector3d e = model::euler_from_quaternion(s.attitude);
      smp.theta = e.y();
      smp.psi = e.z();
      smp.r_p1 = s.r_p.x();
      smp.m_b = s.m_b;
      smp.delta_r = s.delta_r;
      const Eigen::Vector3d v_rel = s.attitude * (s.v - s.attitude.toRotationMatrix().transpose() *
                                                            plant_.environment().current(s.position.z()));
      smp.xi = std::atan2(-v_rel.z(), std::hypot(v_rel.x(), v_rel.y()));
      max_speed_seen = std::max(max_speed_seen, v_rel.norm());
      smp.out = out;
      for (int i = 0; i < out.n_events; ++i) events.push_back(out.events[static_cast<std::size_t>(i)]);
      if (record) samples.push_back(smp);
      last = smp;
      for (int k = 0; k < sub; ++k)
        if (plant_.step(opt_.plant_dt, cmd_) != model::StepStatus::kOk) return false;
      if (until && until(smp)) return true;
    }
    return true;
  }

  void command(OperatorCommandKind k) { next_command_.kind = k; }
  // Position over the ground (NED, m).
  Eigen::Vector3d position() const { return plant_.state().position; }
  model::Plant& plant() { return plant_; }
  Autopilot& autopilot() { return autopilot_; }

  InputHook input_hook;
  CommandHook command_hook;
  bool drop_weight_fires = true;  // false: the burn wire fails (the weight stays on)
  double max_speed_seen = 0.0;    // m/s through the water, over the run
  bool record = true;
  std::vector<Sample> samples;
  std::vector<SupervisorEvent> events;
  Sample last;

 private:
  static model::Environment environment(const ClosedLoopOptions& o) {
    model::Environment env;
    env.set_density(o.density);
    if (o.current_ned.norm() > 0.0) env.set_current(o.current_ned);
    return env;
  }
  static model::IntegratorSettings settings(const ClosedLoopOptions& o) {
    model::IntegratorSettings s;
    s.dt_max = o.plant_dt;
    s.max_speed = o.max_speed;
    return s;
  }

  model::VehicleParams params_;
  ClosedLoopOptions opt_;
  model::Plant plant_;
  Autopilot autopilot_;
  model::ActuatorCommands cmd_;
  OperatorCommand next_command_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace glider::controller::sim

namespace glider::controller::sim {

// Band, glide and heading errors of a yo leg flown (samples of one leg; the first `skip_yos` yos
// are the settling and are left out).
struct YoMetrics {
  std::vector<double> bottom_error;  // m, peak depth - dive_depth, per bottom turn
  std::vector<double> top_error;     // m, climb_depth - shallowest depth, per top turn
  double glide_rms = 0.0;            // rad, glide path angle minus the target, steady segments
  double heading_rms = 0.0;          // rad
  int yos = 0;
  double max_band_error() const {
    double m = 0.0;
    for (double e : bottom_error) m = std::max(m, std::abs(e));
    for (double e : top_error) m = std::max(m, std::abs(e));
    return m;
  }
  double band_rms() const {
    double s = 0.0;
    for (double e : bottom_error) s += e * e;
    for (double e : top_error) s += e * e;
    const std::size_t n = bottom_error.size() + top_error.size();
    return n ? std::sqrt(s / n) : 0.0;
  }
};

inline double wrap(double a) { return std::remainder(a, 2.0 * 3.14159265358979323846); }

inline YoMetrics evaluate(const std::vector<Sample>& s, const Leg& leg, bool has_heading, int skip_yos = 1,
                          double settle = 100.0) {
  YoMetrics m;
  // Turns: the extreme depth between one mode change and the next.
  std::size_t i = 1;
  int turn = 0;
  double t_skip = 1e300;
  while (i < s.size()) {
    const MissionMode a = s[i - 1].out.mission.mode, b = s[i].out.mission.mode;
    if (a != b && (b == MissionMode::kClimb || b == MissionMode::kDescend) &&
        (a == MissionMode::kClimb || a == MissionMode::kDescend)) {
      std::size_t j = i;
      double ext = s[i].position.z();
      while (j < s.size() && s[j].out.mission.mode == b) {
        ext = b == MissionMode::kClimb ? std::max(ext, s[j].position.z()) : std::min(ext, s[j].position.z());
        ++j;
      }
      // Yo k (0-based) has its bottom turn after k top turns and ends with top turn k + 1.
      const bool bottom = b == MissionMode::kClimb;
      if (bottom) {
        if (turn >= skip_yos) m.bottom_error.push_back(ext - leg.dive_depth);
      } else {
        ++turn;
        if (turn == skip_yos) t_skip = s[i].t;
        if (turn > skip_yos) m.top_error.push_back(leg.climb_depth - ext);
      }
    }
    ++i;
  }
  if (skip_yos == 0) t_skip = 0.0;
  double g2 = 0.0, h2 = 0.0;
  int n = 0;
  double t_change = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const MissionMode md = s[k].out.mission.mode;
    if (md != s[k - 1].out.mission.mode) t_change = s[k].t;
    if (md != MissionMode::kClimb && md != MissionMode::kDescend) continue;
    if (s[k].t < t_skip || s[k].t - t_change < settle) continue;
    const double xi_target = md == MissionMode::kDescend ? leg.dive.xi : leg.climb.xi;
    g2 += (s[k].xi - xi_target) * (s[k].xi - xi_target);
    const double he = has_heading ? wrap(s[k].psi - s[k].out.mission.target_heading) : 0.0;
    h2 += he * he;
    ++n;
  }
  m.glide_rms = n ? std::sqrt(g2 / n) : 0.0;
  m.heading_rms = n ? std::sqrt(h2 / n) : 0.0;
  m.yos = s.empty() ? 0 : s.back().out.mission.yo;
  return m;
}

}  // namespace glider::controller::sim
