#include "firmware/hil/lcm_bridge.h"

#include <random>

namespace glider::firmware::hil_bridge {

std::int32_t random_client_id() {
  std::random_device rd;
  std::uniform_int_distribution<std::int32_t> d(1, INT32_MAX);
  return d(rd);
}

}  // namespace glider::firmware::hil_bridge
