#include "model/state.h"

#include <algorithm>
#include <cmath>

#include "model/fast_atan2.h"

namespace glider::model {

Eigen::Vector3d euler_from_quaternion(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double s = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
  const double theta = std::asin(s);
  double phi, psi;
  if (std::abs(s) > 1.0 - 1e-12) {
    // Gimbal lock: only phi -/+ psi is defined; put it all in psi.
    phi = 0.0;
    const Eigen::Matrix3d R = q.toRotationMatrix();
    psi = std::atan2(-R(0, 1), R(1, 1));
  } else {
    phi = fast_atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    psi = fast_atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  }
  return {phi, theta, psi};
}

Eigen::Quaterniond quaternion_from_euler(double phi, double theta, double psi) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()));
}

}  // namespace glider::model
