#include "estimator/process_model.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace glider::estimator {
namespace {

model::Environment make_environment(const EstimatorConfig& c) {
  model::Environment env;  // still water: the model's velocity is the velocity through the water
  if (c.density_profile_size > 0) {
    std::vector<model::DensitySample> s;
    for (int i = 0; i < c.density_profile_size; ++i) {
      const DensityPoint& d = c.density_profile[static_cast<std::size_t>(i)];
      s.push_back({d.depth, d.density});
    }
    env.set_density_profile(s);
  } else {
    env.set_density(c.water_density);
  }
  env.set_gravity(c.gravity);
  env.set_surface_pressure(c.surface_pressure);
  return env;
}

model::IntegratorSettings settings() {
  // The filter never steps the plant (only accelerations()), so no RK4 step bound applies.
  model::IntegratorSettings s;
  s.method = model::IntegratorMethod::kDormandPrince45;
  return s;
}

// Forward-difference steps: ~sqrt(eps) times the variable's scale.
constexpr double kStepTheta = 1e-6;  // rad
constexpr double kStepV = 1e-6;      // m/s
constexpr double kStepOmega = 1e-6;  // rad/s
constexpr double kStepMb = 1e-6;     // kg
constexpr double kStepZ = 1e-5;      // m

}  // namespace

GliderProcess::GliderProcess(const model::VehicleParams& vehicle, const EstimatorConfig& config)
    : plant_(std::in_place, vehicle, make_environment(config), settings()),
      cfg_(config),
      g_(config.gravity),
      r_p2_(vehicle.moving_mass.r_p2),
      r_p3_(vehicle.moving_mass.r_p3) {
  if (config.process_model != ProcessModelKind::kGliderModel)
    throw std::invalid_argument("GliderProcess: a vehicle was given but process_model is kinematic");
}

GliderProcess::GliderProcess(const EstimatorConfig& config)
    : cfg_(config), g_(config.gravity), r_p2_(0.0), r_p3_(0.0) {
  if (config.process_model != ProcessModelKind::kKinematic)
    throw std::invalid_argument("GliderProcess: process_model glider_model needs a vehicle");
}

model::State GliderProcess::model_state(const NavState& x, const ProcessInput& u, const Eigen::Vector3d& w) const {
  model::State s;
  s.position = x.p;
  s.attitude = x.q;
  s.v = x.v;
  s.omega = w;
  s.r_p = Eigen::Vector3d(u.r_p1, r_p2_, r_p3_);
  s.r_p_dot = Eigen::Vector3d(u.r_p1_dot, 0.0, 0.0);
  s.m_b = u.m_b + x.mb;
  s.delta_r = u.delta_r;
  return s;
}

Eigen::Vector3d GliderProcess::v_dot(const NavState& x, const ProcessInput& u) const {
  if (!plant_) return Eigen::Vector3d::Zero();
  if (u.inertial) {
    return inertial_acceleration(x, u.specific_force) - omega(x, u).cross(x.v);
  }
  Eigen::Vector3d vd, wd;
  plant_->accelerations(model_state(x, u, omega(x, u)), Eigen::Vector3d::Zero(), vd, wd);
  return vd;
}

void GliderProcess::jacobian(const NavState& x, const ProcessInput& u, const Eigen::Vector3d& v_dot0,
                             DynamicsJacobian& J) const {
  if (!plant_) {
    J = DynamicsJacobian{};
    return;
  }
  const Eigen::Vector3d w0 = omega(x, u);
  if (u.inertial) {  // analytic: the inverse of measurement_models.h's accel_model
    J = DynamicsJacobian{};
    J.d_theta = g_ * skew(down_in_body(x.q));
    J.d_v = -skew(w0);
    J.d_omega = skew(x.v);
    // The bias's -I is left out on purpose (d_ba stays zero; its effect over the few seconds of a
    // stall is in inertial_velocity_noise): carried, it correlates the position with the bias,
    // and the next inflection, whose moving-mass acceleration the model leaves out, books that
    // misfit as bias and moves the position by metres (docs/estimator.md, session 6).
    return;
  }
  const model::State s0 = model_state(x, u, w0);
  Eigen::Vector3d vd, wd;
  auto eval = [&](const model::State& s) {
    plant_->accelerations(s, Eigen::Vector3d::Zero(), vd, wd);
    return vd;
  };
  for (int k = 0; k < 3; ++k) {
    model::State s = s0;
    s.attitude = (x.q * quat_exp(kStepTheta * Eigen::Vector3d::Unit(k))).normalized();
    J.d_theta.col(k) = (eval(s) - v_dot0) / kStepTheta;
    s = s0;
    s.v(k) += kStepV;
    J.d_v.col(k) = (eval(s) - v_dot0) / kStepV;
    s = s0;
    s.omega(k) += kStepOmega;
    J.d_omega.col(k) = (eval(s) - v_dot0) / kStepOmega;
  }
  model::State s = s0;
  s.m_b += kStepMb;
  J.d_mb = (eval(s) - v_dot0) / kStepMb;
  s = s0;
  s.position.z() += kStepZ;
  J.d_z = (eval(s) - v_dot0) / kStepZ;
  if (x.p.z() < cfg_.surface_depth) {
    // Floating: the forces hang on the submerged fraction, whose slope in depth jumps where the
    // hull goes under; a linearisation through it (and through the buoyancy offset, which sets the
    // float line) builds cross-covariances that are wrong once the hull is under. There the
    // filter does not linearise the model in depth and buoyancy (they still enter v_dot).
    J.d_z.setZero();
    J.d_mb.setZero();
  }
}

void GliderProcess::propagate(NavState& x, const ProcessInput& u, double dt, const DynamicsJacobian& J,
                              const Eigen::Vector3d& v_dot, Covariance* F) const {
  const Eigen::Vector3d w = omega(x, u);
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const Eigen::Quaterniond dq = quat_exp(w * dt);
  if (F != nullptr) {
    Covariance& f = *F;
    f.setIdentity();
    f.block<3, 3>(kIdxP, kIdxTh) = -R * skew(x.v) * dt;
    f.block<3, 3>(kIdxP, kIdxV) = R * dt;
    f.block<2, 2>(kIdxP, kIdxC) = Eigen::Matrix2d::Identity() * dt;
    f.block<3, 3>(kIdxTh, kIdxTh) = dq.toRotationMatrix().transpose();
    f.block<3, 3>(kIdxV, kIdxTh) = J.d_theta * dt;
    f.block<3, 3>(kIdxV, kIdxV) += J.d_v * dt;
    f.block<3, 1>(kIdxV, kIdxMb) = J.d_mb * dt;
    f.block<3, 1>(kIdxV, kIdxP + 2) = J.d_z * dt;
    f.block<3, 3>(kIdxV, kIdxBa) = J.d_ba * dt;
    if (u.gyro_ok) {
      // -J_r(omega dt) dt, J_r to first order: the bias enters through Exp((omega - b) dt).
      f.block<3, 3>(kIdxTh, kIdxBg) = -(Eigen::Matrix3d::Identity() - 0.5 * skew(w * dt)) * dt;
      f.block<3, 3>(kIdxV, kIdxBg) = -J.d_omega * dt;
    }
  }
  x.p += (R * x.v + Eigen::Vector3d(x.c.x(), x.c.y(), 0.0)) * dt;
  x.q = (x.q * dq).normalized();
  x.v += v_dot * dt;
}

void GliderProcess::add_process_noise(Covariance& P, const NavState& x, const ProcessInput& u, double dt) const {
  const EstimatorConfig& c = cfg_;
  const double g2 = u.gyro_ok ? c.gyro_noise_density * c.gyro_noise_density
                              : c.gyro_fault_rate_noise * c.gyro_fault_rate_noise;
  auto add = [&](int i, int n, double density) {
    for (int k = 0; k < n; ++k) P(i + k, i + k) += density * density * dt;
  };
  add(kIdxP, 3, c.position_process_noise);
  for (int k = 0; k < 3; ++k) P(kIdxTh + k, kIdxTh + k) += g2 * dt;
  double v_noise = u.maneuvering ? c.velocity_process_noise : c.steady_velocity_process_noise;
  double sway_noise = c.sway_velocity_process_noise;
  if (x.p.z() < c.surface_depth) v_noise = sway_noise = c.surface_velocity_process_noise;
  else if (!plant_) v_noise = sway_noise = c.kinematic_velocity_process_noise;
  else if (u.inertial) v_noise = sway_noise = c.inertial_velocity_noise;
  else if (stalled(x)) v_noise = sway_noise = c.stall_velocity_process_noise;
  add(kIdxV, 1, v_noise);
  add(kIdxV + 1, 1, sway_noise);
  add(kIdxV + 2, 1, v_noise);
  add(kIdxBg, 3, c.gyro_bias_random_walk);
  add(kIdxBa, 3, c.accel_bias_random_walk);
  add(kIdxC, 2, c.current_random_walk);
  add(kIdxMb, 1, c.buoyancy_random_walk);
}

}  // namespace glider::estimator
