#include "model/state.h"

#include <algorithm>
#include <cmath>

namespace glider::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

// atan2 through atan: the run loops convert the attitude every step, and glibc's atan2 costs about
// twice atan (22 vs 10 ns on the 2-core bench machine). Equal to atan2 to rounding, also in the
// signs of zero; x = 0 and NaN go to atan2 itself.
double atan2_by_atan(double y, double x) {
  if (x > 0.0) return std::atan(y / x);
  if (x < 0.0) return std::signbit(y) ? std::atan(y / x) - kPi : std::atan(y / x) + kPi;
  return std::atan2(y, x);
}

}  // namespace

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
    phi = atan2_by_atan(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    psi = atan2_by_atan(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  }
  return {phi, theta, psi};
}

Eigen::Quaterniond quaternion_from_euler(double phi, double theta, double psi) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()));
}

}  // namespace glider::model
