#pragma once
// Measurement models h(x) and their analytic Jacobians H = dh/d(error state) (docs/estimator.md,
// "Measurements"). Attitude errors are body-frame rotation vectors: R_true = R (I + [dtheta]x).
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "estimator/nav_state.h"
#include "estimator/process_model.h"

namespace glider::estimator {

template <int M>
using MeasJacobian = Eigen::Matrix<double, M, kN>;

// Specific force at the CB (body): f = v_dot + omega x v - g R^T e3 + b_a. The water frame is
// inertial (uniform current), so the current drops out. v_dot is the model's.
inline Eigen::Vector3d accel_model(const NavState& x, const Eigen::Vector3d& w, const Eigen::Vector3d& v_dot,
                                   const DynamicsJacobian& J, double g, MeasJacobian<3>* H) {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const Eigen::Vector3d k_b = R.row(2).transpose();  // R^T e3
  if (H != nullptr) {
    H->setZero();
    H->block<3, 3>(0, kIdxTh) = J.d_theta - g * skew(k_b);
    H->block<3, 3>(0, kIdxV) = J.d_v + skew(w);
    H->block<3, 3>(0, kIdxBg) = -J.d_omega + skew(x.v);
    H->block<3, 3>(0, kIdxBa) = Eigen::Matrix3d::Identity();
    H->block<3, 1>(0, kIdxMb) = J.d_mb;
    H->block<3, 1>(0, kIdxP + 2) = J.d_z;
  }
  return v_dot + w.cross(x.v) - g * k_b + x.ba;
}

// Heading psi = atan2(R10, R00) of the ZYX angles.
inline double heading_model(const NavState& x, MeasJacobian<1>* H) {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const double r00 = R(0, 0), r10 = R(1, 0);
  if (H != nullptr) {
    H->setZero();
    // d R / d dtheta_k = R [e_k]x; its (0,0), (1,0) entries.
    const Eigen::Vector3d d00(0.0, -R(0, 2), R(0, 1));
    const Eigen::Vector3d d10(0.0, -R(1, 2), R(1, 1));
    const double den = r00 * r00 + r10 * r10;
    H->block<1, 3>(0, kIdxTh) = ((r00 * d10 - r10 * d00) / den).transpose();
  }
  return std::atan2(r10, r00);
}

// Magnetic heading of a calibrated body-frame field, tilt-compensated with the roll and pitch of
// q, plus the declination (true heading).
inline double heading_from_field(const Eigen::Vector3d& b, const Eigen::Quaterniond& q, double declination) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  // Level frame = Rz(psi)^T R: strip the heading off R, then rotate b into the level frame.
  const double psi = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d Rz_t = Eigen::AngleAxisd(-psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d bl = Rz_t * R * b;
  return std::atan2(-bl.y(), bl.x()) + declination;
}

// ZYX Euler angles (phi, theta, psi) of the attitude. A body-frame error dtheta moves them as a
// body rate would: d(euler) = T(phi, theta) dtheta, T the Euler-rate matrix (Fossen 2011, eq. 2.41).
// Singular at theta = +-90 deg (a glider does not pitch there).
inline Eigen::Vector3d euler_model(const NavState& x, MeasJacobian<3>* H) {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const double phi = std::atan2(R(2, 1), R(2, 2));
  const double theta = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  const double psi = std::atan2(R(1, 0), R(0, 0));
  if (H != nullptr) {
    const double sp = std::sin(phi), cp = std::cos(phi), ct = std::cos(theta), tt = std::tan(theta);
    Eigen::Matrix3d T;
    T << 1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, sp / ct, cp / ct;
    H->setZero();
    H->block<3, 3>(0, kIdxTh) = T;
  }
  return Eigen::Vector3d(phi, theta, psi);
}

// Velocity through the water in body axes: the state's v.
inline Eigen::Vector3d water_velocity_model(const NavState& x, MeasJacobian<3>* H) {
  if (H != nullptr) {
    H->setZero();
    H->block<3, 3>(0, kIdxV) = Eigen::Matrix3d::Identity();
  }
  return x.v;
}

// GPS velocity over ground (N, E) = (R v)_NE + current.
inline Eigen::Vector2d gps_velocity_model(const NavState& x, MeasJacobian<2>* H) {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  if (H != nullptr) {
    H->setZero();
    H->block<2, 3>(0, kIdxTh) = (-R * skew(x.v)).topRows<2>();
    H->block<2, 3>(0, kIdxV) = R.topRows<2>();
    H->block<2, 2>(0, kIdxC) = Eigen::Matrix2d::Identity();
  }
  return (R * x.v).head<2>() + x.c;
}

inline double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace glider::estimator
