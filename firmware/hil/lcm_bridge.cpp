#include "firmware/hil/lcm_bridge.h"

#include <algorithm>
#include <random>

namespace glider::firmware::hil_bridge {

std::int32_t random_client_id() {
  std::random_device rd;
  std::uniform_int_distribution<std::int32_t> d(1, INT32_MAX);
  return d(rd);
}

void to_msg(const drivers::CanFrame& f, std::int32_t sender, std::int64_t utime, glider_msgs::hil_can_frame_t& m) {
  m.utime = utime;
  m.sender = sender;
  m.id = static_cast<std::int32_t>(f.id);
  m.extended = f.extended;
  m.rtr = f.rtr;
  m.dlc = static_cast<std::int8_t>(f.dlc);
  std::copy(f.data.begin(), f.data.end(), m.data);
}

bool from_msg(const glider_msgs::hil_can_frame_t& m, drivers::CanFrame& f) {
  if (m.id < 0 || m.dlc < 0) return false;
  f = {};
  f.id = static_cast<std::uint32_t>(m.id);
  f.extended = m.extended;
  f.rtr = m.rtr;
  f.dlc = static_cast<std::uint8_t>(m.dlc);
  std::copy(m.data, m.data + 8, f.data.begin());
  return drivers::is_valid(f);
}

}  // namespace glider::firmware::hil_bridge
