#pragma once
// The filter's nominal state and its error state (docs/estimator.md, "State"). The attitude error
// is a rotation vector in body axes: R_true = R exp([dtheta]x) (multiplicative update); every
// other error is additive.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace glider::estimator {

// Error-state layout.
constexpr int kIdxP = 0;    // position NED of the CB, m (3)
constexpr int kIdxTh = 3;   // attitude error, body axes, rad (3)
constexpr int kIdxV = 6;    // body velocity through the water (u v w), m/s (3)
constexpr int kIdxBg = 9;   // gyro bias, rad/s (3)
constexpr int kIdxBa = 12;  // accelerometer bias, m/s^2 (3)
constexpr int kIdxC = 15;   // horizontal water current (N, E), m/s (2)
constexpr int kIdxMb = 17;  // net-buoyancy offset, kg (> 0 heavy) (1)
constexpr int kN = 18;

using ErrorVector = Eigen::Matrix<double, kN, 1>;
using Covariance = Eigen::Matrix<double, kN, kN>;

struct NavState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double mb = 0.0;
};

inline bool all_finite(const NavState& x) {
  return x.p.allFinite() && x.q.coeffs().allFinite() && x.v.allFinite() && x.bg.allFinite() && x.ba.allFinite() &&
         x.c.allFinite() && std::isfinite(x.mb);
}

inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// The NED down axis in body axes, R^T e3 (gravity's direction as the body sees it).
inline Eigen::Vector3d down_in_body(const Eigen::Quaterniond& q) { return q.toRotationMatrix().row(2).transpose(); }

// Exp of a rotation vector as a unit quaternion (second-order series near 0).
inline Eigen::Quaterniond quat_exp(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-8) {
    Eigen::Quaterniond q(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
    return q.normalized();
  }
  const Eigen::Vector3d ax = phi / a;
  const double s = std::sin(0.5 * a);
  return Eigen::Quaterniond(std::cos(0.5 * a), s * ax.x(), s * ax.y(), s * ax.z());
}

// Rotation vector of a unit quaternion (inverse of quat_exp, shortest rotation).
inline Eigen::Vector3d quat_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(s, q.w()) * v / s;
}

// x (+) dx.
inline NavState inject(const NavState& x, const ErrorVector& dx) {
  NavState y = x;
  y.p += dx.segment<3>(kIdxP);
  y.q = (x.q * quat_exp(dx.segment<3>(kIdxTh))).normalized();
  y.v += dx.segment<3>(kIdxV);
  y.bg += dx.segment<3>(kIdxBg);
  y.ba += dx.segment<3>(kIdxBa);
  y.c += dx.segment<2>(kIdxC);
  y.mb += dx(kIdxMb);
  return y;
}

// b (-) a: the error that takes a to b.
inline ErrorVector difference(const NavState& b, const NavState& a) {
  ErrorVector d;
  d.segment<3>(kIdxP) = b.p - a.p;
  d.segment<3>(kIdxTh) = quat_log(a.q.conjugate() * b.q);
  d.segment<3>(kIdxV) = b.v - a.v;
  d.segment<3>(kIdxBg) = b.bg - a.bg;
  d.segment<3>(kIdxBa) = b.ba - a.ba;
  d.segment<2>(kIdxC) = b.c - a.c;
  d(kIdxMb) = b.mb - a.mb;
  return d;
}

}  // namespace glider::estimator
