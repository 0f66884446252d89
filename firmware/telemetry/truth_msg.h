#pragma once
// The plant's state as GLIDER_TRUTH carries it (vehicle_state_t): what gliderd publishes in HIL
// and glider-plant publishes beside an external gliderd. The velocity is through the water (the
// message's unit), so the current at the vehicle's depth is taken off the plant's inertial one.
#include <cstdint>

#include <Eigen/Core>

#include "glider_msgs/vehicle_state_t.hpp"
#include "model/state.h"

namespace glider::firmware {

void fill_truth_msg(const model::State& x, const Eigen::Vector3d& current_ned, std::int64_t utime,
                    glider_msgs::vehicle_state_t& s);

}  // namespace glider::firmware
