#pragma once
// The filter's process model: model/'s glider dynamics (model::Plant::accelerations, paper eq.
// 1-11 with eq. 21-22 hydrodynamics; the same code the simulator flies) in still water, so the
// body velocity it integrates is the velocity through the water (exact for a uniform, steady
// current: the water frame is then inertial). Driven by the measured actuator positions and the
// bias-corrected gyro. Position integrates R v + current. Allocation-free after construction.
#include <cmath>
#include <optional>

#include <Eigen/Core>

#include "estimator/estimator_config.h"
#include "estimator/nav_state.h"
#include "model/plant.h"
#include "model/vehicle_params.h"

namespace glider::estimator {

// What drives one prediction step.
struct ProcessInput {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  // rad/s, measured (bias not removed)
  bool gyro_ok = true;   // false: the gyro is left out; the attitude holds, with extra noise
  double r_p1 = 0.0;     // m
  double r_p1_dot = 0.0; // m/s
  double m_b = 0.0;      // kg, measured ballast (the state's offset is added)
  double delta_r = 0.0;  // rad
  bool maneuvering = true;  // the actuators moved within maneuver_hold (velocity noise: docs/estimator.md)
  // In the stall (EstimatorConfig::stall_inertial): the velocity integrates the measured specific
  // force (an INS's mechanization) instead of the glider model, whose eq. 21-22 fits do not hold
  // there and cannot time the flow's attachment. The accelerometer is then the input, not fused.
  bool inertial = false;
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();  // m/s^2, measured (bias not removed)
};

// Partial derivatives of the model's v_dot (body, m/s^2) at a state: columns are the body-frame
// attitude error, v, omega, the buoyancy offset and depth.
struct DynamicsJacobian {
  Eigen::Matrix3d d_theta = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_v = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_omega = Eigen::Matrix3d::Zero();
  Eigen::Vector3d d_mb = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_z = Eigen::Vector3d::Zero();
  Eigen::Matrix3d d_ba = Eigen::Matrix3d::Zero();  // accelerometer bias: zero, also in the inertial mode (jacobian())
};

class GliderProcess {
 public:
  // Throws std::invalid_argument when the vehicle is unusable (model::Plant's checks).
  GliderProcess(const model::VehicleParams& vehicle, const EstimatorConfig& config);
  // The kinematic process (config.process_model == kKinematic): no vehicle model, v_dot = 0 and
  // the velocity a random walk (kinematic_velocity_process_noise) held by a through-water velocity
  // measurement. Throws std::invalid_argument if the config asks for the glider model.
  explicit GliderProcess(const EstimatorConfig& config);
  bool kinematic() const { return !plant_.has_value(); }

  // Body angular rate the model sees: gyro - bias (0 when the gyro is left out).
  static Eigen::Vector3d omega(const NavState& x, const ProcessInput& u) {
    return u.gyro_ok ? Eigen::Vector3d(u.gyro - x.bg) : Eigen::Vector3d::Zero();
  }
  // Beyond the flow angles of the eq. 21-22 fits (|alpha| > stall_alpha by the state's velocity).
  bool stalled(const NavState& x) const { return std::abs(std::atan2(x.v.z(), x.v.x())) > cfg_.stall_alpha; }
  // The body's acceleration a measured specific force f implies, f - b_a + g R^T e3 (body axes).
  Eigen::Vector3d inertial_acceleration(const NavState& x, const Eigen::Vector3d& f) const {
    return f - x.ba + g_ * down_in_body(x.q);
  }
  // v_dot of the glider model (through-the-water velocity, body axes); with u.inertial, of the
  // measured specific force: f - b_a - omega x v + g R^T e3.
  Eigen::Vector3d v_dot(const NavState& x, const ProcessInput& u) const;
  // Its Jacobian. The model is double-only code, so it is differentiated here by forward
  // differences of the model's own function (steps in jacobian_steps); tested against central
  // differences in tests/estimator.
  void jacobian(const NavState& x, const ProcessInput& u, const Eigen::Vector3d& v_dot0, DynamicsJacobian& J) const;

  // One Euler step of dt (s): x <- f(x, u, dt). If F is given it receives the error-state
  // transition matrix built from J (analytic kinematics, the dynamics block from J).
  void propagate(NavState& x, const ProcessInput& u, double dt, const DynamicsJacobian& J,
                 const Eigen::Vector3d& v_dot, Covariance* F) const;
  // Discrete process noise of a step of dt (diagonal).
  void add_process_noise(Covariance& P, const NavState& x, const ProcessInput& u, double dt) const;

  double gravity() const { return g_; }
  const model::Plant& plant() const { return *plant_; }  // glider-model process only

 private:
  model::State model_state(const NavState& x, const ProcessInput& u, const Eigen::Vector3d& w) const;

  std::optional<model::Plant> plant_;  // empty: kinematic process
  EstimatorConfig cfg_;
  double g_;
  double r_p2_, r_p3_;
};

}  // namespace glider::estimator
