#include "firmware/telemetry/truth_msg.h"

#include <algorithm>
#include <cmath>

namespace glider::firmware {

void fill_truth_msg(const model::State& x, const Eigen::Vector3d& current_ned, std::int64_t utime,
                    glider_msgs::vehicle_state_t& s) {
  const Eigen::Vector3d v = x.v - x.attitude.toRotationMatrix().transpose() * current_ned;
  s.utime = utime;
  for (int i = 0; i < 3; ++i) {
    s.position_ned[i] = x.position[i];
    s.velocity_body[i] = v[i];
    s.omega_body[i] = x.omega[i];
    s.r_p[i] = x.r_p[i];
  }
  s.quaternion[0] = x.attitude.w();
  s.quaternion[1] = x.attitude.x();
  s.quaternion[2] = x.attitude.y();
  s.quaternion[3] = x.attitude.z();
  const Eigen::Vector3d e = model::euler_from_quaternion(x.attitude);
  for (int i = 0; i < 3; ++i) s.euler[i] = e[i];
  s.m_b = x.m_b;
  s.delta_r = x.delta_r;
  s.speed = v.norm();
  s.alpha = std::atan2(v.z(), v.x());  // paper: atan(V3 / V1)
  s.beta = s.speed > 0.0 ? std::asin(std::clamp(v.y() / s.speed, -1.0, 1.0)) : 0.0;
}

}  // namespace glider::firmware
