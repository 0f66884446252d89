#pragma once
// The sensor half of HIL for estimator tests: the plant's truth -> register-level ICM-20948 +
// AK09916 and MS5837-30BA emulators (datasheet noise, seeded biases) on a simulated I2C bus in
// lockstep with a ManualClock -> the real drivers (drivers/sensors) -> EstimatorInput. The IMU
// is mounted face up (roll = pi): truth goes in through ImuMounting::to_chip and the driver turns
// it back. GPS is the truth plus noise when the antenna is out (no emulator for it here).
#include <array>
#include <deque>
#include <random>

#include "drivers/clock.h"
#include "drivers/sensors/icm20948.h"
#include "drivers/sensors/imu_mounting.h"
#include "drivers/sensors/ms5837.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/icm20948_emulator.h"
#include "drivers/sim/ms5837_emulator.h"
#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {

class EmulatedSensors {
 public:
  explicit EmulatedSensors(std::uint64_t seed, const SensorNoise& n = {})
      : n_(n),
        rng_(seed),
        mounting_(drivers::imu_mounting_from_rpy(M_PI, 0.0, 0.0)),
        clock_(1000000),
        bus_(clock_, drivers::I2cLatencyProfile::for_bridge(drivers::I2cBridge::kNative), seed),
        icm_chip_(icm_config(seed, n, rng_)),
        ms_chip_(ms_config(seed)),
        imu_(bus_, clock_, imu_config(mounting_)),
        baro_(bus_, clock_, baro_config()) {
    bus_.attach(drivers::icm20948::kAddressLow, icm_chip_);
    bus_.attach(drivers::kMs5837Address, ms_chip_);
    // Chip-axis biases as the body sees them.
    const auto gb = mounting_.to_body(chip_gyro_bias_), ab = mounting_.to_body(chip_accel_bias_);
    gyro_bias_ = Eigen::Vector3d(gb[0], gb[1], gb[2]);
    accel_bias_ = Eigen::Vector3d(ab[0], ab[1], ab[2]);
  }

  bool tick(SawtoothFlight& f, EstimatorInput& in) {
    in = EstimatorInput{};
    for (int k = 0; k < 2; ++k) {
      if (!f.step()) return false;
      const double sq = std::sqrt(f.config().plant_dt);
      for (int i = 0; i < 3; ++i) {
        gyro_drift_(i) += n_.gyro_bias_walk * sq * gauss();
        accel_drift_(i) += n_.accel_bias_walk * sq * gauss();
      }
      NavState x = f.truth_nav();
      x.bg = gyro_bias_ + gyro_drift_;
      x.ba = accel_bias_ + accel_drift_;
      truth_.record(ScriptedSensors::to_us(f.time()) + t0_, x);
      feed_truth(f);
      run_drivers(ScriptedSensors::to_us(f.time()) + t0_);
    }
    in.utime = clock_.now_us();
    const drivers::ImuSample& s = imu_.latest();
    if (imu_.health().samples > 0 && s.utime != last_imu_) {
      last_imu_ = s.utime;
      in.imu_new = true;
      in.imu.utime = s.utime;
      in.imu.angular_rate = Eigen::Vector3d(s.angular_rate_rad_s[0], s.angular_rate_rad_s[1], s.angular_rate_rad_s[2]);
      in.imu.specific_force = Eigen::Vector3d(s.specific_force_m_s2[0], s.specific_force_m_s2[1], s.specific_force_m_s2[2]);
      in.imu.magnetic_field = Eigen::Vector3d(s.magnetic_field_t[0], s.magnetic_field_t[1], s.magnetic_field_t[2]);
      in.imu.mag_fresh = s.mag_fresh;
    }
    const drivers::PressureSample& p = baro_.sample();
    if (baro_.health().samples > 0 && p.utime != last_p_) {
      last_p_ = p.utime;
      in.pressure_new = true;
      in.pressure.utime = p.utime;
      in.pressure.pressure = p.pressure_pa;
      in.pressure.temperature = p.temperature_degc;
    }
    gps_.tick(f, n_, tick_ % 50 == 0, in.utime, [this] { return gauss(); }, in);
    in.floating_at_rest = f.first_dive_wait();
    in.actuators = harness_actuators(f, in.utime);
    ++tick_;
    return true;
  }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const TruthHistory& truth() const { return truth_; }
  const drivers::Icm20948& imu() const { return imu_; }
  const drivers::Ms5837& baro() const { return baro_; }
  // Flight time (s) -> the sensors' clock (us): the emulated clock starts at 1 s.
  std::int64_t clock_offset_us() const { return t0_; }

 private:
  double gauss() { return normal_(rng_); }
  drivers::Icm20948EmulatorConfig icm_config(std::uint64_t seed, const SensorNoise& n, std::mt19937_64& rng) {
    drivers::Icm20948EmulatorConfig c;
    c.seed = seed;
    c.noise = true;
    c.mag_noise_t = n.mag_sigma;
    for (int k = 0; k < 3; ++k) {
      chip_gyro_bias_[static_cast<std::size_t>(k)] = n.gyro_bias_sigma * normal_(rng);
      chip_accel_bias_[static_cast<std::size_t>(k)] = n.accel_bias_sigma * normal_(rng);
    }
    c.gyro_bias_rad_s = chip_gyro_bias_;
    c.accel_bias_m_s2 = chip_accel_bias_;
    return c;
  }
  static drivers::Ms5837EmulatorConfig ms_config(std::uint64_t seed) {
    drivers::Ms5837EmulatorConfig c;
    c.seed = seed + 1000;
    return c;
  }
  static drivers::Icm20948Config imu_config(const drivers::ImuMounting& m) {
    drivers::Icm20948Config c;
    c.mounting = m;
    return c;
  }
  static drivers::Ms5837Config baro_config() {
    drivers::Ms5837Config c;
    c.osr = drivers::Ms5837Osr::k8192;
    return c;
  }
  void feed_truth(const SawtoothFlight& f) {
    const model::SensorTruth t = f.plant().truth();
    const Eigen::Vector3d w = t.angular_rate + gyro_drift_, sf = t.specific_force + accel_drift_;
    drivers::ImuTruth it;
    it.angular_rate_rad_s = mounting_.to_chip({w.x(), w.y(), w.z()});
    it.specific_force_m_s2 = mounting_.to_chip({sf.x(), sf.y(), sf.z()});
    it.magnetic_field_t = mounting_.to_chip({t.magnetic_field.x(), t.magnetic_field.y(), t.magnetic_field.z()});
    it.temperature_degc = t.temperature;
    icm_chip_.set_truth(it);
    ms_chip_.set_truth(t.pressure, t.temperature);
  }
  // Lockstep, as firmware/SensorIo schedules them: the IMU read once per 10 ms period (its driver
  // is always ready in its read state), the MS5837 state machine stepped whenever it is due.
  void run_drivers(std::int64_t t_end) {
    for (int guard = 0; guard < 200; ++guard) {
      const std::int64_t now = clock_.now_us();
      if (now >= t_end) break;
      const std::int64_t imu_due = std::max(imu_.next_due_us(), next_imu_us_);
      const std::int64_t next = std::min(imu_due, baro_.next_due_us());
      if (next >= t_end) break;
      if (next > now) clock_.set_us(next);
      if (imu_due <= clock_.now_us()) {
        if (imu_.poll() > 0) next_imu_us_ = imu_due + 10000;
      }
      if (baro_.next_due_us() <= clock_.now_us()) baro_.poll();
    }
    if (clock_.now_us() < t_end) clock_.set_us(t_end);
  }

  SensorNoise n_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::array<double, 3> chip_gyro_bias_{}, chip_accel_bias_{};
  drivers::ImuMounting mounting_;
  drivers::ManualClock clock_;
  drivers::I2cSimBus bus_;
  drivers::Icm20948Emulator icm_chip_;
  drivers::Ms5837Emulator ms_chip_;
  drivers::Icm20948 imu_;
  drivers::Ms5837 baro_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_drift_ = Eigen::Vector3d::Zero(), accel_drift_ = Eigen::Vector3d::Zero();  // body, walks
  std::int64_t t0_ = 1000000;
  std::int64_t next_imu_us_ = 0;
  std::int64_t last_imu_ = -1, last_p_ = -1;
  TruthHistory truth_;
  HarnessGps gps_;
  long tick_ = 0;
};

}  // namespace glider::estimator::testing
