#pragma once
// A plausibility gate on the IMU samples, before the estimator: a glider turns and accelerates
// slowly (angular accelerations well under 1 rad/s^2 in flight), so a gyro or accelerometer sample
// that jumps from the last accepted one by more than a hull can do in one sample period is a
// knock on the hull or a glitch, not motion. Such a sample is left out; the estimator then
// propagates on the last gyro it took. The gyro is the filter's process input, so a spike let
// through is integrated into the attitude (a 0.9 rad/s spike of 0.17 s is 9 deg), and the filter
// then blames the accelerometer and magnetometer for disagreeing with it. A jump that persists is a
// real change (a wave at the surface, a collision): after max_rejects samples in a row it is
// taken and becomes the new reference. Allocation-free; deterministic (the log holds its verdict).
#include <array>
#include <cmath>
#include <cstdint>

namespace glider::firmware {

struct ImuSpikeGateConfig {
  double gyro_jump_rad_s = 0.35;  // per sample and axis (at 50 Hz: 17 rad/s^2)
  double accel_jump_m_s2 = 10.0;  // per sample and axis (1 g)
  int max_rejects = 25;           // in a row (0.5 s at 50 Hz), then the new level is taken
};

class ImuSpikeGate {
 public:
  explicit ImuSpikeGate(const ImuSpikeGateConfig& config = {}) : c_(config) {}

  // True when the sample is taken.
  bool accept(const std::array<double, 3>& gyro, const std::array<double, 3>& accel) {
    bool jump = false;
    for (int i = 0; i < 3 && have_; ++i)
      jump = jump || !(std::abs(gyro[i] - gyro_[i]) <= c_.gyro_jump_rad_s) ||
             !(std::abs(accel[i] - accel_[i]) <= c_.accel_jump_m_s2);
    if (jump && ++in_row_ <= c_.max_rejects) {
      ++rejected_;
      return false;
    }
    have_ = true;
    in_row_ = 0;
    gyro_ = gyro;
    accel_ = accel;
    return true;
  }
  std::uint64_t rejected() const { return rejected_; }

 private:
  ImuSpikeGateConfig c_;
  bool have_ = false;
  int in_row_ = 0;
  std::array<double, 3> gyro_{}, accel_{};
  std::uint64_t rejected_ = 0;
};

}  // namespace glider::firmware
