#include "model/hydrodynamics.h"

#include <algorithm>
#include <cmath>

#include "model/fast_atan2.h"

namespace glider::model {

namespace {

// The flow angles of the paper (section 4.2); inline so that hydro_body_wrench, four times per RK4
// step, keeps them in registers.
inline FlowAngles angles(const Eigen::Vector3d& v) {
  FlowAngles f;
  f.V = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  if (f.V < 1e-9) return FlowAngles{};
  f.alpha = fast_atan2(v.z(), v.x());  // alpha = atan(V3 / V1) for flow from ahead, as the paper writes
  f.beta = std::asin(std::clamp(v.y() * (1.0 / f.V), -1.0, 1.0));
  return f;
}

}  // namespace

FlowAngles flow_angles(const Eigen::Vector3d& v) { return angles(v); }

Eigen::Matrix3d flow_to_body(double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix3d R;
  R << ca * cb, -ca * sb, -sa,
       sb, cb, 0.0,
       sa * cb, -sa * sb, ca;
  return R;
}

double angle_weight(double angle, double limit) {
  constexpr double kHalfPi = 1.5707963267948966;
  const double ax = std::abs(angle);
  if (ax <= limit) return 1.0;
  if (ax >= kHalfPi) return 0.0;
  return 0.5 * (1.0 + std::cos(2.0 * kHalfPi * (ax - limit) / (kHalfPi - limit)));
}

namespace {

// Eq. 21-22 term by term (hydro_terms); inline so that hydro_body_wrench, which runs four times per
// RK4 step, keeps the terms in registers.
inline HydroTerms terms(const FlowAngles& f, const Eigen::Vector3d& w, double delta_r, const HydroCoefficients& k,
                        double scale) {
  const double V2 = f.V * f.V * scale;
  const double wa = angle_weight(f.alpha, k.angle_linear_limit);
  const double wb = angle_weight(f.beta, k.angle_linear_limit);
  const double a = f.alpha * wa;
  const double b = f.beta * wb;
  const double w0 = wa * wb;
  HydroTerms t;
  t.alpha_e = a;
  t.beta_e = b;
  t.weight = w0;
  t.drag = std::max(k.K_D0 + k.K_D * a * a, k.drag_coefficient_floor) * V2;
  t.side_force = (k.K_beta * b + w0 * k.K_SF_delta * delta_r) * V2;
  t.lift = (w0 * k.K_L0 + k.K_alpha * a) * V2;
  t.damping = Eigen::Vector3d(k.K_p * w.x() * V2, k.K_q * w.y() * V2, k.K_r * w.z() * V2);
  t.roll = k.K_MR * b * V2 + t.damping.x();
  t.pitch = (w0 * k.K_M0 + k.K_M * a) * V2 + t.damping.y();
  t.yaw = (k.K_MY * b + w0 * k.K_N_delta * delta_r) * V2 + t.damping.z();
  return t;
}

}  // namespace

HydroTerms hydro_terms(const FlowAngles& f, const Eigen::Vector3d& w, double delta_r,
                       const HydroCoefficients& k, double scale) {
  return terms(f, w, delta_r, k, scale);
}

Wrench flow_frame_wrench(const HydroTerms& t) {
  Wrench out;
  out.force = Eigen::Vector3d(-t.drag, t.side_force, -t.lift);
  out.moment = Eigen::Vector3d(t.roll, t.pitch, t.yaw);
  return out;
}

Wrench hydro_body_wrench(const Eigen::Vector3d& v_rel, const Eigen::Vector3d& omega, double delta_r,
                         const HydroCoefficients& k, double scale) {
  // hydro_terms and flow_frame_wrench in one pass: the V of flow_angles also serves R_BW, and R_BW
  // is applied element by element (no 3x3 matrix through memory).
  const double u = v_rel.x(), v = v_rel.y(), w = v_rel.z();
  const FlowAngles f = angles(v_rel);
  if (f.V < 1e-9) return Wrench{};  // no flow: every term of eq. 21-22 has a factor V^2 = 0
  const double inv_V = 1.0 / f.V;
  const HydroTerms t = terms(f, omega, delta_r, k, scale);
  // R_BW from the velocity components (no trigonometry): cos(a)cos(b) = u/V, sin(b) = v/V,
  // sin(a)cos(b) = w/V, cos(b) = sqrt(u^2 + w^2)/V. Straight up or down the flow angle alpha is
  // undefined and atan2 has chosen one.
  double ca, sa, cb, sb;
  const double h = std::sqrt(u * u + w * w);
  if (h < 1e-12 * f.V) {
    ca = std::cos(f.alpha), sa = std::sin(f.alpha), cb = std::cos(f.beta), sb = std::sin(f.beta);
  } else {
    const double inv_h = 1.0 / h;
    ca = u * inv_h, sa = w * inv_h, cb = h * inv_V, sb = v * inv_V;
  }
  // R_BW = [ca cb, -ca sb, -sa; sb, cb, 0; sa cb, -sa sb, ca] (flow_to_body) applied to
  // F_w = (-D, SF, -L) and to the moment without the body-axis damping.
  auto rotate = [&](double x, double y, double z) {
    return Eigen::Vector3d(ca * cb * x - ca * sb * y - sa * z, sb * x + cb * y, sa * cb * x - sa * sb * y + ca * z);
  };
  Wrench out;
  out.force = rotate(-t.drag, t.side_force, -t.lift);
  if (k.rate_damping_frame == RateDampingFrame::kBody) {
    out.moment = rotate(t.roll - t.damping.x(), t.pitch - t.damping.y(), t.yaw - t.damping.z()) + t.damping;
  } else if (t.weight == 1.0) {
    out.moment = rotate(t.roll, t.pitch, t.yaw);  // within the linear limit: R_BW (T1, T2, T3)
  } else {
    // Beyond the limit the damping turns with the tapered angles only (hydrodynamics.h).
    const Eigen::Vector3d d = flow_to_body(t.alpha_e, t.beta_e) * t.damping;
    out.moment = rotate(t.roll - t.damping.x(), t.pitch - t.damping.y(), t.yaw - t.damping.z()) + d;
  }
  return out;
}

Eigen::Vector3d munk_moment(const Eigen::Vector3d& v, const AddedMass& a) {
  const double M11 = -a.X_udot, M22 = -a.Y_vdot, M33 = -a.Z_wdot;
  return {(M22 - M33) * v.y() * v.z(), (M33 - M11) * v.x() * v.z(), (M11 - M22) * v.x() * v.y()};
}

Wrench plant_hydro_wrench(const Eigen::Vector3d& v_rel, const Eigen::Vector3d& omega, double delta_r,
                          const HydroCoefficients& k, const AddedMass& added_mass, double scale,
                          double munk_scale) {
  Wrench out = hydro_body_wrench(v_rel, omega, delta_r, k, scale);
  if (k.static_moments_include_munk) out.moment -= munk_scale * munk_moment(v_rel, added_mass);
  return out;
}

}  // namespace glider::model
