#include "model/plant.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Eigenvalues>

namespace glider::model {
namespace {


// Flat-vector offsets.
constexpr int kPos = 0, kQuat = 3, kV = 7, kOmega = 10, kRp = 13, kRpDot = 16, kMb = 19, kDr = 20;

Eigen::Matrix3d hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// Inertia of a unit point mass at r about the origin: |r|^2 I - r r^T = -r^ r^.
Eigen::Matrix3d point_inertia(const Eigen::Vector3d& r) {
  return r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
}

// Inverse of a symmetric 3x3 S = [a b c; b d e; c e f] by its adjugate (itself symmetric):
// six cofactors, det = a A + b B + c C. (No pivoting: S is the Schur complement of a
// positive-definite mass matrix, itself positive definite.)
Eigen::Matrix3d inverse_symmetric3(double a, double b, double c, double d, double e, double f) {
  const double A = d * f - e * e, B = c * e - b * f, C = b * e - c * d;
  const double D = a * f - c * c, E = b * c - a * e, F = a * d - b * b;
  const double k = 1.0 / (a * A + b * B + c * C);
  Eigen::Matrix3d inv;
  inv << A * k, B * k, C * k,
         B * k, D * k, E * k,
         C * k, E * k, F * k;
  return inv;
}

// Proportional approach with a deadband and a symmetric rate limit. Outside the deadband the
// drive aims at its middle (|error| - deadband/2), so it enters the deadband in finite time and
// then stands still (a drive that only approached the edge would creep for ever).
double servo_rate(double error, double gain, double deadband, double rate_max) {
  const double mag = std::abs(error);
  if (mag <= deadband) return 0.0;
  return std::clamp(std::copysign(gain * (mag - 0.5 * deadband), error), -rate_max, rate_max);
}

// RK4 amplification factor R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24.
double rk4_gain(std::complex<double> z) {
  const std::complex<double> r = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
  return std::abs(r);
}

}  // namespace

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kUnstableStep: return "step above the RK4 stability limit";
    case StepStatus::kBadStep: return "bad step size";
    case StepStatus::kIntegratorFailed: return "adaptive integrator failed";
    case StepStatus::kNonFinite: return "state became non-finite";
  }
  return "unknown";
}

StateVector to_vector(const State& s) {
  StateVector x;
  x.segment<3>(kPos) = s.position;
  x(kQuat) = s.attitude.w();
  x(kQuat + 1) = s.attitude.x();
  x(kQuat + 2) = s.attitude.y();
  x(kQuat + 3) = s.attitude.z();
  x.segment<3>(kV) = s.v;
  x.segment<3>(kOmega) = s.omega;
  x.segment<3>(kRp) = s.r_p;
  x.segment<3>(kRpDot) = s.r_p_dot;
  x(kMb) = s.m_b;
  x(kDr) = s.delta_r;
  return x;
}

State from_vector(const StateVector& x) {
  State s;
  s.position = x.segment<3>(kPos);
  s.attitude = Eigen::Quaterniond(x(kQuat), x(kQuat + 1), x(kQuat + 2), x(kQuat + 3));
  const double n = s.attitude.norm();
  if (n > 0.0) s.attitude.coeffs() /= n;
  else s.attitude = Eigen::Quaterniond::Identity();
  s.v = x.segment<3>(kV);
  s.omega = x.segment<3>(kOmega);
  s.r_p = x.segment<3>(kRp);
  s.r_p_dot = x.segment<3>(kRpDot);
  s.m_b = x(kMb);
  s.delta_r = x(kDr);
  return s;
}

Plant::Plant(const VehicleParams& params, const Environment& env, const IntegratorSettings& settings,
             const ModelSwitches& switches)
    : params_(params), env_(env), settings_(settings), switches_(switches) {
  const AddedMass& a = params_.added_mass;
  if (a.reference != AddedMassReference::kCentreOfBuoyancy)
    throw std::invalid_argument("Plant: added mass must be given about the CB (use the vehicle-file loader)");
  M_ = Eigen::Vector3d(params_.m_h - a.X_udot, params_.m_h - a.Y_vdot, params_.m_h - a.Z_wdot).asDiagonal();
  // An inertia tensor is symmetric; the vehicle loader accepts J_h symmetric to rounding. Its
  // symmetric part (bit for bit J_h when J_h is symmetric) lets the mass-matrix solve use the
  // symmetry of the Schur complement.
  J_ = 0.5 * (params_.J_h + params_.J_h.transpose());
  J_.diagonal() -= Eigen::Vector3d(a.K_pdot, a.M_qdot, a.N_rdot);
  M_diag_ = M_.diagonal();
  Mf_diag_ = Eigen::Vector3d(-a.X_udot, -a.Y_vdot, -a.Z_wdot);
  I_b_ = point_inertia(params_.r_b);
  surface_pitch_arm2_ = params_.hull_length * params_.hull_length / 12.0;
  set_fixed_masses(false);
  if (!(params_.nominal_density > 0.0) || !(params_.displaced_mass > 0.0) || !(params_.hull_diameter > 0.0))
    throw std::invalid_argument("Plant: displaced_mass, nominal_density and hull_diameter must be > 0");
  const auto& mm = params_.moving_mass;
  if (!(mm.velocity_time_constant > 0.0) || !(mm.r_p1_max >= mm.r_p1_min))
    throw std::invalid_argument("Plant: moving-mass velocity_time_constant must be > 0 and r_p1_max >= r_p1_min");
  state_.r_p = Eigen::Vector3d(std::clamp(0.0, mm.r_p1_min, mm.r_p1_max), mm.r_p2, mm.r_p3);
  state_.m_b = std::clamp(0.0, params_.pump.m_b_min, params_.pump.m_b_max);
  const DropWeight& dw = params_.drop_weight;
  if (dw.present() && !(dw.mass < params_.m_h && dw.volume >= 0.0 &&
                        dw.volume * params_.nominal_density < params_.displaced_mass))
    throw std::invalid_argument("Plant: the drop weight must be lighter than the hull and displace less than it");
  if (!(settings_.max_speed > 0.0)) throw std::invalid_argument("Plant: IntegratorSettings.max_speed must be > 0");
  if (settings_.method == IntegratorMethod::kRk4 && !(settings_.dt_max > 0.0))
    throw std::invalid_argument("Plant: IntegratorSettings.dt_max must be > 0");
  // With the drop weight attached and (if it has one) released: the mass matrix must be positive
  // definite at the extremes of the internal-mass travel, and the RK4 step stable.
  stable_dt_at_max_speed_ = std::numeric_limits<double>::infinity();
  for (bool released : {true, false}) {
    if (released && !dw.present()) continue;
    set_fixed_masses(released);
    for (double rp1 : {mm.r_p1_min, mm.r_p1_max})
      for (double mb : {params_.pump.m_b_min, params_.pump.m_b_max}) {
        State s = state_;
        s.r_p.x() = rp1;
        s.m_b = mb;
        Eigen::Matrix<double, 6, 6> A = mass_matrix(s);
        Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(A);
        if (llt.info() != Eigen::Success)
          throw std::invalid_argument(std::string("Plant: the 6x6 mass matrix is not positive definite") +
                                      (released ? " with the drop weight released" : "") +
                                      " (check masses and m_b_min)");
      }
    if (settings_.method == IntegratorMethod::kRk4)
      stable_dt_at_max_speed_ = std::min(stable_dt_at_max_speed_, rk4_stable_dt(settings_.max_speed));
  }
  if (settings_.method == IntegratorMethod::kRk4) {
    if (settings_.dt_max > stable_dt_at_max_speed_) {
      std::ostringstream os;
      os << "Plant: RK4 step dt_max = " << settings_.dt_max << " s is unstable for vehicle '" << params_.name
         << "' at speeds up to " << settings_.max_speed << " m/s: the fastest mode needs dt <= "
         << stable_dt_at_max_speed_ << " s (lower dt, lower max_speed, or use kDormandPrince45)";
      throw std::invalid_argument(os.str());
    }
  }
  h_adaptive_ = settings_.adaptive.h_initial;
  last_cmd_ = {state_.r_p.x(), state_.m_b, state_.delta_r};
}

// The parts of the state eq. 1-11 read, viewed in place: no copy of the flat vector into a State.
struct Plant::Motion {
  double depth;    // z of the CB, m
  double m_b;      // kg
  double delta_r;  // rad
  Eigen::Map<const Eigen::Vector3d> v, omega, r_p, r_p_dot;
};

struct Plant::MassProperties {
  double m_s;              // m_bar + m_w + m_b, kg
  Eigen::Vector3d Mt_inv;  // diagonal of (M + m_s I)^-1, 1/kg (M is diagonal)
  Eigen::Vector3d c;       // first moment sum m_i r_i, kg m: the coupling block C = c^
  Eigen::Matrix3d Jt;      // J - sum m_i r_i^ r_i^, kg m^2 (symmetric)
  Eigen::Matrix3d S_inv;   // inverse of the Schur complement S = Jt + C Mt^-1 C (solve_mass_matrix)
};

Plant::MassProperties Plant::mass_properties(const Eigen::Vector3d& r_p, double m_b) const {
  // r_p and m_b move in most steps of a flight, so this is rebuilt on every call (a cache keyed on
  // them missed most of the time). It depends on neither the forces nor the attitude, so it
  // runs alongside the hydrodynamics and keeps the division for S^-1 off their path.
  MassProperties mp;
  const double m_bar = params_.m_bar;
  mp.m_s = m_bar + m_fixed_ + m_b;
  const Eigen::Vector3d& Md = M_diag_;
  const Eigen::Vector3d d(1.0 / (Md.x() + mp.m_s), 1.0 / (Md.y() + mp.m_s), 1.0 / (Md.z() + mp.m_s));
  const Eigen::Vector3d c = m_bar * r_p + c_w_ + m_b * params_.r_b;
  mp.Mt_inv = d;
  mp.c = c;
  // S = Jt + c^ D c^ (D = diag(d)), upper triangle, with
  //   Jt = J_hw + m_bar (|r_p|^2 I - r_p r_p^T) + m_b I_b        (point_inertia),
  //   (c^ D c^)_ii = -(d_j c_k^2 + d_k c_j^2), (c^ D c^)_ij = d_k c_i c_j  ({i,j,k} = {0,1,2}).
  const double rr = r_p.squaredNorm();
  auto jt = [&](int i, int j) {
    return J_hw_(i, j) + m_bar * ((i == j ? rr : 0.0) - r_p(i) * r_p(j)) + m_b * I_b_(i, j);
  };
  const double j00 = jt(0, 0), j11 = jt(1, 1), j22 = jt(2, 2), j01 = jt(0, 1), j02 = jt(0, 2), j12 = jt(1, 2);
  mp.Jt << j00, j01, j02,
           j01, j11, j12,
           j02, j12, j22;
  mp.S_inv = inverse_symmetric3(j00 - (d(1) * c(2) * c(2) + d(2) * c(1) * c(1)), j01 + d(2) * c(0) * c(1),
                                j02 + d(1) * c(0) * c(2), j11 - (d(0) * c(2) * c(2) + d(2) * c(0) * c(0)),
                                j12 + d(0) * c(1) * c(2), j22 - (d(0) * c(1) * c(1) + d(1) * c(0) * c(0)));
  return mp;
}

Eigen::Matrix<double, 6, 6> Plant::mass_matrix(const State& s) const {
  // The 6x6 matrix the solve works with, assembled from the same blocks (mass_properties).
  const MassProperties mp = mass_properties(s.r_p, s.m_b);
  Eigen::Matrix<double, 6, 6> A;
  A.topLeftCorner<3, 3>() = (M_diag_.array() + mp.m_s).matrix().asDiagonal();
  A.topRightCorner<3, 3>() = -hat(mp.c);
  A.bottomLeftCorner<3, 3>() = hat(mp.c);
  A.bottomRightCorner<3, 3>() = mp.Jt;
  return A;
}

double Plant::buoyancy_scale(double z) const {
  return env_.density(z) / params_.nominal_density * env_.submerged_fraction(z, params_.hull_diameter);
}

void Plant::body_accelerations(const Motion& s, const Eigen::Matrix3d& R, const Eigen::Vector3d& r_p_ddot,
                               Eigen::Vector3d& v_dot, Eigen::Vector3d& omega_dot) const {
  const MassProperties mp = mass_properties(s.r_p, s.m_b);
  const double z = s.depth;
  const Eigen::Vector3d g_b = env_.gravity() * R.row(2).transpose();  // g R^T k
  const double frac = env_.submerged_fraction(z, params_.hull_diameter);
  const double scale = buoyancy_scale(z);
  const double m_buoy = displaced_mass_ * scale;
  const auto& v = s.v;
  const auto& w = s.omega;
  const Eigen::Vector3d Mv = M_diag_.cwiseProduct(v);

  // The point-mass sums of plant.h, summed over the masses first (eq. 11 in composite form):
  //   sum m_i c_i            = m_s w x v + w x (w x c) + m_bar a_p,
  //   sum m_i r_i x c_i      = c x (w x v) + w x (J_pts w) + m_bar r_p x a_p,
  // with c = sum m_i r_i, J_pts = -sum m_i r_i^ r_i^ (so J + J_pts = Jt) and a_p = 2 w x r_p_dot
  // + r_p_ddot the moving mass's motion relative to the hull (r_w, r_b are fixed). Hence, with
  // P = Mt v + w x c the linear impulse of hull, fluid and masses (-w x (w x c) = (w x c) x w),
  //   F = P x w + (m_h + m_s - m_buoy) g_b - m_bar a_p + F_hydro,
  //   T = (Jt w) x w + (M v) x v + c x (g_b - w x v) - m_bar r_p x a_p + T_hydro.
  // The same equations; one pass instead of three.
  const Eigen::Vector3d a_p = 2.0 * w.cross(s.r_p_dot) + r_p_ddot;
  const double m_net = params_.m_h + mp.m_s - m_buoy;
  Eigen::Vector3d F, T, v_rel;
  if (env_.still_water()) {
    // v_rel = v without waiting for R (the hydrodynamics need not follow the attitude).
    v_rel = v;
    const Eigen::Vector3d P = Mv + mp.m_s * v + w.cross(mp.c);
    F = P.cross(w) + m_net * g_b - params_.m_bar * a_p;
    T = (mp.Jt * w).cross(w) + Mv.cross(v) + mp.c.cross(g_b - w.cross(v)) - params_.m_bar * s.r_p.cross(a_p);
  } else {
    // In a uniform current V_c (Fossen 2011, ch. 10, relative-velocity form) the rigid-body terms
    // keep v and the fluid's take v_rel = v - v_c, v_c = R^T V_c: the fluid's impulse is M_f v_rel,
    // and d/dt(R^T V_c) = -w x v_c puts -M_f (w x v_c) on the right (M_f v_dot stays in the mass
    // matrix). The hull's m_h v x v vanishes, so the Munk moment is (M_f v_rel) x v_rel.
    const Eigen::Vector3d v_c = R.transpose() * env_.current(z);
    v_rel = v - v_c;
    const Eigen::Vector3d Mf_vrel = Mf_diag_.cwiseProduct(v_rel);
    const Eigen::Vector3d P = params_.m_h * v + Mf_vrel + mp.m_s * v + w.cross(mp.c);
    F = P.cross(w) + m_net * g_b - params_.m_bar * a_p - Mf_diag_.cwiseProduct(w.cross(v_c));
    T = (mp.Jt * w).cross(w) + Mf_vrel.cross(v_rel) + mp.c.cross(g_b - w.cross(v)) -
        params_.m_bar * s.r_p.cross(a_p);
  }

  // A released drop weight's volume no longer displaces water: its buoyancy (taken out of m_buoy)
  // acted at its position, so the remaining buoyancy has a moment about the CB.
  if (drop_weight_released_) T += scale * void_moment_.cross(g_b);

  if (switches_.hydrodynamics && frac > 0.0) {
    const Wrench h =
        plant_hydro_wrench(v_rel, w, s.delta_r, params_.hydro, params_.added_mass, scale, frac);
    F += h.force;
    T += h.moment;
  }
  if (env_.free_surface() && frac > 0.0 && frac < 1.0) {
    // Wave-radiation stand-in: damps the vertical (NED) velocity of the hull's sections while it
    // crosses the surface, spread evenly over its length L about the CB. A section at body x sinks
    // at k.(v + omega x x e1) (k = R^T e3): the force is -c k (k.v), and the moment, from the ends
    // moving through the surface as the hull pitches, -(c L^2 / 12) (e1 x k) (k.(omega x e1)),
    // dissipative (k.(omega x e1) = omega.(e1 x k)). Without it the model has no pitch damping at
    // rest (its rate damping goes as V^2) and a floating hull rocks for good.
    const Eigen::Vector3d k = R.row(2).transpose();
    const double c = env_.surface_heave_damping() * 4.0 * frac * (1.0 - frac);
    F += k * (-c * k.dot(v));
    const Eigen::Vector3d e1k = Eigen::Vector3d::UnitX().cross(k);
    T += e1k * (-c * surface_pitch_arm2_ * e1k.dot(w));
  }
  solve_mass_matrix(mp, F, T, v_dot, omega_dot);
}

void Plant::solve_mass_matrix(const MassProperties& mp, const Eigen::Vector3d& F, const Eigen::Vector3d& T,
                              Eigen::Vector3d& v_dot, Eigen::Vector3d& omega_dot) const {
  // [Mt  -C] [v_dot]   [F]     Mt = M + m_s I (diagonal), C = c^, Jt = J - sum m_i r_i^2.
  // [C   Jt] [w_dot] = [T]  -> v_dot = Mt^-1 (F + c x w_dot) from the first row, and in the
  // second the Schur complement S w_dot = T - c x (Mt^-1 F), S = Jt + C Mt^-1 C.
  const Eigen::Vector3d& d = mp.Mt_inv;
  omega_dot = mp.S_inv * (T - mp.c.cross(d.cwiseProduct(F)));
  v_dot = d.cwiseProduct(F + mp.c.cross(omega_dot));
}

void Plant::accelerations(const State& s, const Eigen::Vector3d& r_p_ddot, Eigen::Vector3d& v_dot,
                          Eigen::Vector3d& omega_dot) const {
  const Motion m{s.position.z(), s.m_b, s.delta_r, Eigen::Map<const Eigen::Vector3d>(s.v.data()),
                 Eigen::Map<const Eigen::Vector3d>(s.omega.data()), Eigen::Map<const Eigen::Vector3d>(s.r_p.data()),
                 Eigen::Map<const Eigen::Vector3d>(s.r_p_dot.data())};
  body_accelerations(m, s.attitude.normalized().toRotationMatrix(), r_p_ddot, v_dot, omega_dot);
}

void Plant::derivative_impl(const StateVector& x, const ActuatorCommands& cmd, const ExternalRates* ext,
                            StateVector& xdot) const {
  // Works on the flat vector in place. The RK4 stages see a quaternion slightly off unit length:
  // its direction q / |q| gives R and the attitude kinematics (as from_vector would).
  double qw = x(kQuat), qx = x(kQuat + 1), qy = x(kQuat + 2), qz = x(kQuat + 3);
  const double n2 = qw * qw + qx * qx + qy * qy + qz * qz;
  if (n2 > 0.0) {
    const double inv_n = 1.0 / std::sqrt(n2);
    qw *= inv_n;
    qx *= inv_n;
    qy *= inv_n;
    qz *= inv_n;
  } else {
    qw = 1.0;
    qx = qy = qz = 0.0;
  }
  const Eigen::Matrix3d R = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  const Motion s{x(kPos + 2), x(kMb), x(kDr), Eigen::Map<const Eigen::Vector3d>(x.data() + kV),
                 Eigen::Map<const Eigen::Vector3d>(x.data() + kOmega), Eigen::Map<const Eigen::Vector3d>(x.data() + kRp),
                 Eigen::Map<const Eigen::Vector3d>(x.data() + kRpDot)};
  xdot.segment<3>(kPos) = R * s.v;
  const double p = s.omega.x(), q = s.omega.y(), r = s.omega.z();
  xdot(kQuat) = -0.5 * (qx * p + qy * q + qz * r);
  xdot(kQuat + 1) = 0.5 * (qw * p + qy * r - qz * q);
  xdot(kQuat + 2) = 0.5 * (qw * q + qz * p - qx * r);
  xdot(kQuat + 3) = 0.5 * (qw * r + qx * q - qy * p);

  Eigen::Vector3d r_p_ddot = Eigen::Vector3d::Zero();
  double m_b_dot = 0.0, delta_dot = 0.0;
  if (ext != nullptr) {
    m_b_dot = ext->m_b_dot;
    delta_dot = ext->delta_r_dot;
  } else {
    const auto& mm = params_.moving_mass;
    const double target = std::clamp(cmd.r_p1, mm.r_p1_min, mm.r_p1_max);
    const double v_des = servo_rate(target - s.r_p.x(), mm.position_gain, mm.deadband, mm.rate_max);
    r_p_ddot.x() = (v_des - s.r_p_dot.x()) / mm.velocity_time_constant;
    const auto& pu = params_.pump;
    const double depth = std::max(0.0, s.depth);
    double rate = pu.rate_surface;
    if (pu.max_depth > 0.0) {
      const double f = std::min(1.0, depth / pu.max_depth);
      rate = pu.rate_surface + f * (pu.rate_at_max_depth - pu.rate_surface);
    }
    m_b_dot = servo_rate(std::clamp(cmd.m_b, pu.m_b_min, pu.m_b_max) - s.m_b, pu.gain, pu.deadband, rate);
    const auto& ru = params_.rudder;
    delta_dot = servo_rate(std::clamp(cmd.delta_r, -ru.limit, ru.limit) - s.delta_r, ru.gain, ru.deadband,
                           ru.rate_max);
  }
  xdot.segment<3>(kRp) = s.r_p_dot;
  xdot.segment<3>(kRpDot) = r_p_ddot;
  xdot(kMb) = m_b_dot;
  xdot(kDr) = delta_dot;

  Eigen::Vector3d v_dot, omega_dot;
  body_accelerations(s, R, r_p_ddot, v_dot, omega_dot);
  xdot.segment<3>(kV) = v_dot;
  xdot.segment<3>(kOmega) = omega_dot;
}

StateVector Plant::derivative(double, const StateVector& x, const ActuatorCommands& cmd) const {
  StateVector xdot;
  derivative_impl(x, cmd, nullptr, xdot);
  return xdot;
}

StateVector Plant::derivative() const {
  const ActuatorCommands hold{state_.r_p.x(), state_.m_b, state_.delta_r};
  return derivative(t_, to_vector(state_), hold);
}

void Plant::set_state(const State& s) {
  state_ = s;
  const double n = state_.attitude.norm();
  state_.attitude = n > 0.0 ? Eigen::Quaterniond(state_.attitude.coeffs() / n) : Eigen::Quaterniond::Identity();
  clamp_actuators(state_);
}

void Plant::clamp_actuators(State& s) const {
  const auto& mm = params_.moving_mass;
  s.r_p.y() = mm.r_p2;
  s.r_p.z() = mm.r_p3;
  s.r_p_dot.y() = 0.0;
  s.r_p_dot.z() = 0.0;
  if (s.r_p.x() < mm.r_p1_min) {
    s.r_p.x() = mm.r_p1_min;
    s.r_p_dot.x() = std::max(0.0, s.r_p_dot.x());
  } else if (s.r_p.x() > mm.r_p1_max) {
    s.r_p.x() = mm.r_p1_max;
    s.r_p_dot.x() = std::min(0.0, s.r_p_dot.x());
  }
  s.m_b = std::clamp(s.m_b, params_.pump.m_b_min, params_.pump.m_b_max);
  s.delta_r = std::clamp(s.delta_r, -params_.rudder.limit, params_.rudder.limit);
}

StepStatus Plant::check_dt(double dt) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) return StepStatus::kBadStep;
  if (settings_.method != IntegratorMethod::kRk4) return StepStatus::kOk;
  if (dt > settings_.dt_max * (1.0 + 1e-12)) return StepStatus::kUnstableStep;
  // Above the configured speed the damping rates grow (at most) with V^2.
  const double V = env_.still_water() ? state_.v.norm()
                                      : (state_.v - state_.attitude.toRotationMatrix().transpose() *
                                                        env_.current(state_.position.z()))
                                            .norm();
  if (V > settings_.max_speed) {
    const double ratio = settings_.max_speed / V;
    if (dt > stable_dt_at_max_speed_ * ratio * ratio) return StepStatus::kUnstableStep;
  }
  return StepStatus::kOk;
}

StepStatus Plant::integrate(double dt, const ActuatorCommands& cmd, const ExternalRates* ext) {
  StateVector x = to_vector(state_);
  auto f = [this, &cmd, ext](double, const StateVector& xi, StateVector& xd) {
    derivative_impl(xi, cmd, ext, xd);
  };
  StepStatus status = StepStatus::kOk;
  if (settings_.method == IntegratorMethod::kRk4) {
    rk4_step(f, t_, x, dt);
  } else {
    const AdaptiveResult res = dopri45_integrate(f, t_, x, dt, h_adaptive_, settings_.adaptive);
    if (!res.ok) status = StepStatus::kIntegratorFailed;
  }
  // x - x is 0 in every finite component and NaN in an infinite or NaN one, so its sum is NaN
  // exactly when x is not finite (a fifth of allFinite's instructions). state_ still holds the
  // value before the step.
  if (std::isnan((x - x).sum())) return StepStatus::kNonFinite;
  if (status != StepStatus::kOk) return status;
  state_ = from_vector(x);
  clamp_actuators(state_);
  t_ += dt;
  return StepStatus::kOk;
}

StepStatus Plant::step(double dt, const ActuatorCommands& cmd) {
  const StepStatus st = check_dt(dt);
  if (st != StepStatus::kOk) return st;
  last_cmd_ = cmd;
  has_ext_ = false;
  const StepStatus s = integrate(dt, cmd, nullptr);
  // The drive's brake: once the moving mass is inside its deadband and has (all but) stopped, it
  // stops exactly (its speed would otherwise only decay exponentially and never hold still).
  const auto& mm = params_.moving_mass;
  const double target = std::clamp(cmd.r_p1, mm.r_p1_min, mm.r_p1_max);
  if (s == StepStatus::kOk && std::abs(target - state_.r_p.x()) <= mm.deadband &&
      std::abs(state_.r_p_dot.x()) < 1e-9)
    state_.r_p_dot.x() = 0.0;
  return s;
}

StepStatus Plant::step_with_actuators(double dt, double r_p1, double m_b, double delta_r) {
  const StepStatus st = check_dt(dt);
  if (st != StepStatus::kOk) return st;
  const auto& mm = params_.moving_mass;
  const double rp_target = std::clamp(r_p1, mm.r_p1_min, mm.r_p1_max);
  const double mb_target = std::clamp(m_b, params_.pump.m_b_min, params_.pump.m_b_max);
  const double dr_target = std::clamp(delta_r, -params_.rudder.limit, params_.rudder.limit);
  // Velocity change of the moving mass at the start of the step: an internal impulse, so the
  // momentum (P, Pi in the body frame) of the whole system is unchanged.
  const double rp_dot_new = (rp_target - state_.r_p.x()) / dt;
  const Eigen::Vector3d d_rp_dot(rp_dot_new - state_.r_p_dot.x(), 0.0, 0.0);
  if (d_rp_dot.x() != 0.0 && params_.m_bar != 0.0) {
    Eigen::Matrix<double, 6, 1> impulse;
    impulse << params_.m_bar * d_rp_dot, params_.m_bar * state_.r_p.cross(d_rp_dot);
    Eigen::Vector3d dv, dw;
    solve_mass_matrix(mass_properties(state_.r_p, state_.m_b), -impulse.head<3>(), -impulse.tail<3>(), dv, dw);
    state_.v += dv;
    state_.omega += dw;
  }
  state_.r_p_dot = Eigen::Vector3d(rp_dot_new, 0.0, 0.0);
  ext_ = ExternalRates{(mb_target - state_.m_b) / dt, (dr_target - state_.delta_r) / dt};
  has_ext_ = true;
  last_cmd_ = {rp_target, mb_target, dr_target};
  const StepStatus s = integrate(dt, last_cmd_, &ext_);
  if (s == StepStatus::kOk) {
    state_.r_p.x() = rp_target;
    state_.m_b = mb_target;
    state_.delta_r = dr_target;
  }
  return s;
}

SensorTruth Plant::truth() const {
  SensorTruth out;
  const Eigen::Matrix3d R = state_.attitude.toRotationMatrix();
  StateVector xdot;
  derivative_impl(to_vector(state_), last_cmd_, has_ext_ ? &ext_ : nullptr, xdot);
  const Eigen::Vector3d v_dot = xdot.segment<3>(kV);
  const Eigen::Vector3d a_body = v_dot + state_.omega.cross(state_.v);
  const double z = state_.position.z();
  out.depth = z;
  out.pressure = env_.pressure(z);
  out.temperature = env_.temperature(z);
  out.specific_force = a_body - env_.gravity() * R.transpose().col(2);
  out.angular_rate = state_.omega;
  out.magnetic_field = R.transpose() * env_.magnetic_field();
  return out;
}

double Plant::fastest_mode(double V) const {
  const Eigen::Matrix<double, 6, 6> Ainv = mass_matrix(state_).inverse();
  const HydroCoefficients& k = params_.hydro;
  const double rho_ratio = env_.density(0.0) / params_.nominal_density;
  double lam = 0.0;
  if (switches_.hydrodynamics) {
    const double V2 = V * V * rho_ratio;
    lam = std::max({lam, std::abs(k.K_p) * V2 * Ainv(3, 3), std::abs(k.K_q) * V2 * Ainv(4, 4),
                    std::abs(k.K_r) * V2 * Ainv(5, 5)});
    const double V1 = V * rho_ratio;
    lam = std::max({lam, 2.0 * std::abs(k.K_D0) * V1 * Ainv(0, 0),
                    (std::abs(k.K_beta) + std::abs(k.K_D0)) * V1 * Ainv(1, 1),
                    (std::abs(k.K_alpha) + std::abs(k.K_D0)) * V1 * Ainv(2, 2)});
  }
  if (env_.free_surface()) {
    lam = std::max({lam, env_.surface_heave_damping() * Ainv(2, 2),
                    env_.surface_heave_damping() * surface_pitch_arm2_ * std::max(Ainv(4, 4), Ainv(5, 5))});
  }
  const auto& mm = params_.moving_mass;
  lam = std::max({lam, 1.0 / mm.velocity_time_constant, mm.position_gain, params_.pump.gain, params_.rudder.gain});
  return lam;
}

double Plant::rk4_stable_dt(double V) const {
  // Eigenvalues of the numerically linearised dynamics in straight, level flight at speed V
  // (actuators holding), then the largest dt with |R_RK4(lambda dt)| <= 1 for all of them.
  State s = state_;
  s.position = Eigen::Vector3d(0.0, 0.0, 10.0 + params_.hull_diameter);
  s.attitude = Eigen::Quaterniond::Identity();
  s.v = Eigen::Vector3d(V, 0.0, 0.0);
  s.omega.setZero();
  s.r_p_dot.setZero();
  const ActuatorCommands hold{s.r_p.x(), s.m_b, s.delta_r};
  const StateVector x0 = to_vector(s);
  // Attitude enters through (phi, theta, psi) perturbations (the quaternion has one redundant
  // direction); the rest are the flat-state components.
  Eigen::MatrixXd Jac = Eigen::MatrixXd::Zero(21, 21);
  StateVector fp, fm;
  for (int i = 0; i < 21; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(i)));
    StateVector xp = x0, xm = x0;
    xp(i) += h;
    xm(i) -= h;
    derivative_impl(xp, hold, nullptr, fp);
    derivative_impl(xm, hold, nullptr, fm);
    Jac.col(i) = (fp - fm) / (2.0 * h);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(Jac, false);
  const Eigen::VectorXcd lambda = es.eigenvalues();
  double lo = 0.0, hi = 10.0 * kRk4RealStabilityLimit / std::max(fastest_mode(V), 1e-9);
  auto stable = [&](double dt) {
    for (int i = 0; i < lambda.size(); ++i) {
      // Only damped modes bound the step: neutral (position, heading) and physically unstable
      // modes (e.g. the Munk moment's yaw divergence when the coefficients do not contain it)
      // grow in the true solution too.
      if (lambda(i).real() >= -1e-9) continue;
      if (rk4_gain(lambda(i) * dt) > 1.0 + 1e-9) return false;
    }
    return true;
  };
  if (stable(hi)) return hi;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

double Plant::kinetic_energy() const {
  const State& s = state_;
  double T = 0.5 * s.v.dot(M_ * s.v) + 0.5 * s.omega.dot(J_ * s.omega);
  auto pm = [&](double m, const Eigen::Vector3d& r, const Eigen::Vector3d& r_dot) {
    T += 0.5 * m * (s.v + s.omega.cross(r) + r_dot).squaredNorm();
  };
  pm(params_.m_bar, s.r_p, s.r_p_dot);
  pm(params_.m_w, params_.r_w, Eigen::Vector3d::Zero());
  pm(s.m_b, params_.r_b, Eigen::Vector3d::Zero());
  if (drop_weight_released_) pm(-params_.drop_weight.mass, params_.drop_weight.position, Eigen::Vector3d::Zero());
  return T;
}

double Plant::potential_energy() const {
  const State& s = state_;
  const Eigen::Matrix3d R = s.attitude.toRotationMatrix();
  const double g = env_.gravity();
  const double z = s.position.z();
  const double rho_ratio = env_.density(z) / params_.nominal_density;
  const double m_buoy = displaced_mass_ * rho_ratio;
  double U = -g * (params_.m_h - m_buoy) * z;
  auto pm = [&](double m, const Eigen::Vector3d& r) { U -= g * m * (z + R.row(2).dot(r)); };
  pm(params_.m_bar, s.r_p);
  pm(params_.m_w, params_.r_w);
  pm(s.m_b, params_.r_b);
  if (drop_weight_released_) {
    pm(-params_.drop_weight.mass, params_.drop_weight.position);
    U -= g * rho_ratio * R.row(2).dot(void_moment_);  // the missing buoyancy acted at r_d, not at the CB
  }
  return U;
}

Eigen::Vector3d Plant::linear_momentum_ned() const {
  const State& s = state_;
  Eigen::Vector3d P = M_ * s.v;
  auto pm = [&](double m, const Eigen::Vector3d& r, const Eigen::Vector3d& r_dot) {
    P += m * (s.v + s.omega.cross(r) + r_dot);
  };
  pm(params_.m_bar, s.r_p, s.r_p_dot);
  pm(params_.m_w, params_.r_w, Eigen::Vector3d::Zero());
  pm(s.m_b, params_.r_b, Eigen::Vector3d::Zero());
  if (drop_weight_released_) pm(-params_.drop_weight.mass, params_.drop_weight.position, Eigen::Vector3d::Zero());
  return s.attitude.toRotationMatrix() * P;
}

Eigen::Vector3d Plant::angular_momentum_ned() const {
  const State& s = state_;
  Eigen::Vector3d Pi = J_ * s.omega;
  auto pm = [&](double m, const Eigen::Vector3d& r, const Eigen::Vector3d& r_dot) {
    Pi += m * r.cross(s.v + s.omega.cross(r) + r_dot);
  };
  pm(params_.m_bar, s.r_p, s.r_p_dot);
  pm(params_.m_w, params_.r_w, Eigen::Vector3d::Zero());
  pm(s.m_b, params_.r_b, Eigen::Vector3d::Zero());
  if (drop_weight_released_) pm(-params_.drop_weight.mass, params_.drop_weight.position, Eigen::Vector3d::Zero());
  return s.attitude.toRotationMatrix() * Pi + s.position.cross(linear_momentum_ned());
}

double Plant::net_buoyancy() const {
  return params_.vehicle_mass(state_.m_b) - (drop_weight_released_ ? params_.drop_weight.mass : 0.0) -
         displaced_mass_;
}

bool Plant::set_floating_at_rest(double psi) {
  const MassProperties mp = mass_properties(state_.r_p, state_.m_b);
  const double weight = params_.m_h + mp.m_s;  // m_net = 0: the buoyancy carries it
  const double D = params_.hull_diameter;
  auto buoyancy = [&](double z) { return displaced_mass_ * buoyancy_scale(z); };  // kg
  // The submerged fraction rises with the CB depth from 0 (at -D/2) to 1 (at D/2).
  double lo = -0.5 * D, hi = 0.5 * D;
  if (!std::isfinite(psi) || buoyancy(hi) < weight) return false;  // heavy even fully submerged
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (buoyancy(mid) < weight ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  // Moment at rest: (c + s void) x g R^T k = 0, s = buoyancy_scale(z) the released weight's lost share.
  const Eigen::Vector3d c = mp.c + (drop_weight_released_ ? buoyancy_scale(z) : 0.0) * void_moment_;
  if (!(c.z() > 0.0)) return false;  // no mass moment below the CB: no stable attitude
  // g R^T k along c: (-sin theta, sin phi cos theta, cos phi cos theta) = c / |c|.
  const Eigen::Vector3d u = c.normalized();
  State s = state_;
  s.attitude = quaternion_from_euler(std::atan2(u.y(), u.z()), std::asin(std::clamp(-u.x(), -1.0, 1.0)), psi);
  s.position.z() = z;
  s.v = s.attitude.toRotationMatrix().transpose() * env_.current(z);
  s.omega.setZero();
  s.r_p_dot.setZero();
  set_state(s);
  return true;
}

void Plant::set_fixed_masses(bool released) {
  // A released drop weight is the hull minus a point mass: a point mass of -m_d at r_d added to the
  // fixed trim mass (every point-mass term is linear in the mass), and its volume's buoyancy gone.
  drop_weight_released_ = released;
  const DropWeight& dw = params_.drop_weight;
  m_fixed_ = params_.m_w;
  c_w_ = params_.m_w * params_.r_w;
  J_hw_ = J_ + params_.m_w * point_inertia(params_.r_w);
  displaced_mass_ = params_.displaced_mass;
  void_moment_.setZero();
  if (released) {
    m_fixed_ -= dw.mass;
    c_w_ -= dw.mass * dw.position;
    J_hw_ -= dw.mass * point_inertia(dw.position);
    const double m_void = dw.volume * params_.nominal_density;
    displaced_mass_ -= m_void;
    void_moment_ = m_void * dw.position;
  }
}

bool Plant::release_drop_weight() {
  if (!params_.drop_weight.present() || drop_weight_released_) return false;
  // The weight simply lets go: the rest of the vehicle keeps its velocity (the weight carries its
  // own momentum away), so the state is unchanged and only the mass properties move.
  set_fixed_masses(true);
  return true;
}

}  // namespace glider::model
