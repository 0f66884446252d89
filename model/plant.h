#pragma once
// The plant: glider dynamics (paper eq. 1-11, Graver 2005 "controlled acceleration" form) +
// environment + actuators + integrator. This is what glider-sim and HIL run.
//
// Dynamics (body frame, origin at the CB). Hull + added mass is one rigid body with
// M = m_h I + M_f and J = J_h + J_f; the moving mass m_bar at r_p(t), trim mass m_w at r_w and
// ballast m_b(t) at r_b are point masses whose motion relative to the hull is prescribed by their
// actuators (r_p_ddot is an input; r_w, r_b fixed). The coupling forces u_bar, u_w, u_b are
// eliminated, which gives the 6x6 system
//   [ M + m_s I        -sum m_i r_i^   ] [v_dot    ]   [ F ]
//   [ sum m_i r_i^    J - sum m_i r_i^2 ] [omega_dot] = [ T ]
// (m_s = m_bar + m_w + m_b, r^ the cross-product matrix) with
//   F = (M v) x omega + F_hydro + (m_h - m_disp) g R^T k - sum m_i (c_i - g R^T k) - surface damping
//   T = (J omega) x omega + (M v) x v + T_hydro - sum m_i r_i x (c_i - g R^T k)
//   c_i = omega x v + omega x (omega x r_i) + 2 omega x r_i_dot + r_i_ddot.
// (M v) x v is the Munk moment. T_hydro is plant_hydro_wrench (model/hydrodynamics.h): eq. 22 +
// rudder, minus the added mass's Munk moment (M_f v_rel) x v_rel when the vehicle file says the
// static moment coefficients already contain it (hydro.static_moments_include_munk, CFD
// coefficients): the rigid-body terms above stay as they are, so with hydrodynamics off the
// Kirchhoff equations and their conservation laws are untouched by the switch. Ballast water is
// taken in/out at the tank's velocity (no jet thrust). Buoyancy and hydrodynamic forces are
// multiplied by the submerged fraction of the hull (Environment::submerged_fraction at the CB
// depth) and by rho(z) / nominal_density; the added
// mass is kept at its submerged value (a simplification at the surface). While the hull crosses
// the surface a heave damping (Environment::set_surface_heave_damping) stands in for wave radiation,
// spread over the hull's length: it damps the pitching of a floating hull too.
// In a current the rigid-body terms above keep the inertial v (they are Galilean-invariant) and
// the fluid's (added-mass) terms take the velocity through the water v_rel = v - v_c, v_c = R^T V_c
// (Fossen 2011, ch. 10, relative-velocity form): M v in P becomes m_h v + M_f v_rel, F gains
// -M_f (omega x v_c) (d/dt R^T V_c = -omega x v_c; M_f v_dot stays in the mass matrix) and the
// Munk moment is (M_f v_rel) x v_rel. A vehicle in a uniform current therefore flies exactly as in
// still water, carried along at V_c. The current is taken at the CB depth and its shear dV_c/dz
// is neglected (no vorticity term): exact only for a depth-uniform current. Eq. 21-22 use v_rel too.
// A drop weight (VehicleParams::drop_weight) is part of the hull until release_drop_weight():
// then it enters the point-mass sums as a fixed mass -m_d at r_d, and the buoyancy of its volume
// leaves with it (a moment about the CB, since it acted at r_d).
// Attitude is a unit quaternion, renormalised after every step.
// model/plant.cpp evaluates the point-mass sums above summed over the masses first (first moment
// c = sum m_i r_i, linear impulse P = (M + m_s I) v + omega x c) and solves the 6x6 system through
// its 3x3 Schur complement in closed form: the same equations in fewer operations. Const methods
// keep no mutable state.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/environment.h"
#include "model/hydrodynamics.h"
#include "model/integrators.h"
#include "model/state.h"
#include "model/vehicle_params.h"

namespace glider::model {

// Optional switches for the conservation-law tests (defaults are the full model).
struct ModelSwitches {
  bool hydrodynamics = true;  // viscous forces and moments of eq. 21-22 and rudder
};

struct IntegratorSettings {
  IntegratorMethod method = IntegratorMethod::kRk4;
  // RK4: the largest step the caller will use (s). The constructor refuses it (std::invalid_argument)
  // when it is above rk4_stable_dt(max_speed). step() refuses larger steps too.
  double dt_max = 0.01;
  // The highest speed through the water (m/s) the stability bound must hold for.
  double max_speed = 1.0;
  AdaptiveSettings adaptive;  // for kDormandPrince45
};

// Physical truth for the HIL sensor emulators, at the CB.
struct SensorTruth {
  double pressure = 0.0;                                         // absolute, Pa
  double temperature = 0.0;                                      // water, deg C
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();      // body, m/s^2 (a - g; at rest -g up: (0,0,-9.81) level)
  Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();        // body, rad/s
  Eigen::Vector3d magnetic_field = Eigen::Vector3d::Zero();      // body, T
  double depth = 0.0;                                            // m (z of the CB)
};

enum class StepStatus {
  kOk,
  kUnstableStep,      // dt above the RK4 stability limit at the current or configured speed: not stepped
  kBadStep,           // dt <= 0 or not finite: not stepped
  kIntegratorFailed,  // adaptive integrator hit h_min or max_steps: state left at the last good value
  kNonFinite          // the state became NaN/inf: state restored to its value before the step
};
const char* to_string(StepStatus s);

// Flat state vector used by the integrators: position(3) quaternion(4: w x y z) v(3) omega(3)
// r_p(3) r_p_dot(3) m_b(1) delta_r(1).
using StateVector = Eigen::Matrix<double, 21, 1>;
StateVector to_vector(const State& s);
State from_vector(const StateVector& x);  // normalises the quaternion

class Plant {
 public:
  // Throws std::invalid_argument on an unusable configuration (non-positive-definite mass matrix,
  // bad settings, RK4 dt_max above the stable limit: the message gives the limit).
  Plant(const VehicleParams& params, const Environment& env, const IntegratorSettings& settings,
        const ModelSwitches& switches = {});

  // Advance by dt with the actuators following `cmd` through their dynamics (rate limits, travel
  // limits, deadbands, depth-dependent pump rate). Allocation-free; never throws.
  StepStatus step(double dt, const ActuatorCommands& cmd);
  // Advance by dt with the actuator positions given from outside (HIL: emulated CAN nodes).
  // r_p1, m_b and delta_r move linearly from their current values to the given ones over dt
  // (clamped to the travel limits); the moving-mass velocity change at the start of the step is
  // applied as an impulse that conserves the momentum of the whole system.
  StepStatus step_with_actuators(double dt, double r_p1, double m_b, double delta_r);

  const State& state() const { return state_; }
  void set_state(const State& s);  // normalises the quaternion; clamps r_p1, m_b, delta_r to limits
  double time() const { return t_; }
  void set_time(double t) { t_ = t; }
  SensorTruth truth() const;

  // Time derivative of the flat state at (t, x) with the actuators driven by `cmd`.
  StateVector derivative(double t, const StateVector& x, const ActuatorCommands& cmd) const;
  // Derivative of the current state with the actuators holding their present positions
  // (commands = current actuator positions): ~0 at an equilibrium.
  StateVector derivative() const;

  // Body velocity and angular acceleration only (v_dot, omega_dot) of a State with given
  // internal-mass acceleration and ballast rate: for solvers and the estimator.
  void accelerations(const State& s, const Eigen::Vector3d& r_p_ddot, Eigen::Vector3d& v_dot,
                     Eigen::Vector3d& omega_dot) const;

  // Largest stable RK4 step at speed V through the water (s), from the fastest damping modes:
  // max over rotational axes of |K| V^2 (Minv)_ii, translational |dF/dv| (Minv)_ii and the
  // actuator time constants, with |lambda| dt <= kRk4RealStabilityLimit.
  double rk4_stable_dt(double speed) const;
  // Its fastest eigenvalue estimate |lambda| (1/s) at speed V.
  double fastest_mode(double speed) const;

  // Energy of body + fluid + internal masses (kinetic, J) and gravitational + buoyancy potential
  // (J, z down); linear momentum (NED, kg m/s) and angular momentum about the NED origin (kg m^2/s)
  // of the same system (Kirchhoff impulse). For the conservation-law tests.
  double kinetic_energy() const;
  double potential_energy() const;
  Eigen::Vector3d linear_momentum_ned() const;
  Eigen::Vector3d angular_momentum_ned() const;

  const VehicleParams& params() const { return params_; }
  const Environment& environment() const { return env_; }
  const IntegratorSettings& settings() const { return settings_; }
  // Net buoyancy m0 = m_v - m (kg) at the current ballast (> 0 heavy), without a released drop
  // weight's mass and displaced water.
  double net_buoyancy() const;

  // The static floating equilibrium of state() at heading psi (rad), its mechanisms where they
  // are: the centre of mass below the CB (c x g R^T k = 0, eq. 11 at rest), the CB at the depth
  // where the submerged fraction carries the weight, drifting with the water (v = R^T V_c,
  // omega = 0, mechanisms still). False, state untouched, when the vehicle is heavy (it sinks: no
  // float) or its mass moment is zero or above the CB (no stable attitude). A glider is put in
  // the water in surface trim and floats so before its mission: a start from rest at another
  // attitude settles through a creep that quadratic drag damps only as 1/t (docs/runtime.md).
  bool set_floating_at_rest(double psi);

  // Releases the drop weight (VehicleParams::drop_weight): its mass, first moment and inertia leave
  // the vehicle, and the buoyancy of its volume (which acted at its position). The state is
  // unchanged (the weight carries its own momentum away). Returns false, doing nothing, when the
  // vehicle has none or it is already gone. Allocation-free; never throws.
  bool release_drop_weight();
  bool drop_weight_released() const { return drop_weight_released_; }

 private:
  struct ExternalRates {
    double m_b_dot = 0.0;
    double delta_r_dot = 0.0;
  };
  // The parts of the state the rigid-body equations read, viewed in place (flat vector or State).
  struct Motion;
  // Hull + fluid + internal masses at one (r_p, m_b): the blocks of the 6x6 mass matrix.
  struct MassProperties;
  Eigen::Matrix<double, 6, 6> mass_matrix(const State& s) const;
  MassProperties mass_properties(const Eigen::Vector3d& r_p, double m_b) const;
  // What the displaced mass (at the nominal density, fully submerged) weighs at CB depth z: the
  // water's density over the nominal times the submerged fraction.
  double buoyancy_scale(double z) const;
  void body_accelerations(const Motion& s, const Eigen::Matrix3d& R, const Eigen::Vector3d& r_p_ddot,
                          Eigen::Vector3d& v_dot, Eigen::Vector3d& omega_dot) const;
  void solve_mass_matrix(const MassProperties& mp, const Eigen::Vector3d& F, const Eigen::Vector3d& T,
                         Eigen::Vector3d& v_dot, Eigen::Vector3d& omega_dot) const;
  // x and xdot must be different vectors.
  void derivative_impl(const StateVector& x, const ActuatorCommands& cmd, const ExternalRates* ext,
                       StateVector& xdot) const;
  StepStatus check_dt(double dt) const;
  StepStatus integrate(double dt, const ActuatorCommands& cmd, const ExternalRates* ext);
  void clamp_actuators(State& s) const;
  // The fixed point masses (trim mass, and minus a released drop weight) and the displacement.
  void set_fixed_masses(bool drop_weight_released);

  VehicleParams params_;
  Environment env_;
  IntegratorSettings settings_;
  ModelSwitches switches_;
  Eigen::Matrix3d M_;         // m_h I + M_f (diagonal)
  Eigen::Vector3d M_diag_;    // its diagonal
  Eigen::Vector3d Mf_diag_;   // M_f = diag(-X_udot, -Y_vdot, -Z_wdot): the fluid's part
  Eigen::Matrix3d J_;         // J_h + J_f
  Eigen::Matrix3d J_hw_;      // J plus the fixed point masses' inertia -m_w r_w^ r_w^ (+ m_d r_d^ r_d^ released)
  Eigen::Matrix3d I_b_;       // -r_b^ r_b^: the ballast's point inertia per kg (fixed position)
  Eigen::Vector3d c_w_;       // m_w r_w (- m_d r_d released): the fixed point masses' first moment
  double m_fixed_ = 0.0;      // m_w (- m_d released), kg
  double displaced_mass_ = 0.0;  // displaced_mass (- rho_nominal V_d released), kg
  Eigen::Vector3d void_moment_ = Eigen::Vector3d::Zero();  // rho_nominal V_d r_d once released, kg m
  double surface_pitch_arm2_ = 0.0;  // L^2 / 12: the surface damping's moment arm squared, m^2
  bool drop_weight_released_ = false;
  State state_;
  double t_ = 0.0;
  double h_adaptive_ = 0.0;
  double stable_dt_at_max_speed_ = 0.0;
  ActuatorCommands last_cmd_;
  ExternalRates ext_;
  bool has_ext_ = false;
};

}  // namespace glider::model
