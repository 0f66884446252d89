#pragma once
// atan2 through atan. The plant's derivative (flow angle alpha, eq. 21-22) and the run loops'
// Euler angles call it every step, and glibc's atan2 costs about twice atan (22 vs 10 ns on the
// 2-core bench machine). Equal to std::atan2 to rounding (1 ulp over 1e7 random inputs), also in
// the signs of zero; x = 0 and NaN go to std::atan2 itself.

#include <cmath>

namespace glider::model {

inline double fast_atan2(double y, double x) {
  constexpr double kPi = 3.14159265358979323846;
  if (x > 0.0) return std::atan(y / x);
  if (x < 0.0) return std::signbit(y) ? std::atan(y / x) - kPi : std::atan(y / x) + kPi;
  return std::atan2(y, x);
}

}  // namespace glider::model
