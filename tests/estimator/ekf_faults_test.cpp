// Sensor faults, one test each (issue 9): a frozen gyro, a pressure spike, a stuck magnetometer,
// a GPS jump of 500 m. Each must be detected (fault or rejection bit), left out (the estimate does
// not follow it) and the estimate must stay inside its own 3-sigma bounds.
#include <gtest/gtest.h>

#include <functional>

#include "estimator/ekf.h"
#include "estimator/measurement_models.h"
#include "model/state.h"
#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {
namespace {

constexpr std::uint32_t bit(EstimatorSensor s) { return 1u << static_cast<int>(s); }

struct Tick {
  double t;
  const EstimatorInput& in;
  const Ekf& ekf;
  const SawtoothFlight& f;
};

// Flies `fc`, lets `corrupt` alter each input before the filter sees it, calls `check` after.
void fly(const FlightConfig& fc, std::uint64_t seed, double t_end, const std::function<void(double, EstimatorInput&)>& corrupt,
         const std::function<void(const Tick&)>& check, const EstimatorConfig& cfg = {}) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("uppglider"));
  SawtoothFlight f(p, fc);
  ScriptedSensors s(seed);
  Ekf ekf(p, cfg);
  EstimatorInput in;
  while (f.time() < t_end && s.tick(f, in)) {
    corrupt(f.time(), in);
    ekf.step(in);
    check({f.time(), in, ekf, f});
  }
}

double attitude_sigma(const Ekf& e) {
  const auto& d = e.estimate().covariance_diagonal;
  return std::sqrt(d[kIdxTh] + d[kIdxTh + 1] + d[kIdxTh + 2]);
}

TEST(EkfFaults, FrozenGyroIsDeclaredLeftOutAndAttitudeStaysInBounds) {
  FlightConfig fc;
  fc.rudder = 8.0 * kDeg;  // turning while the gyro is frozen
  Eigen::Vector3d frozen = Eigen::Vector3d::Zero();
  bool have = false;
  double detected_at = -1, max_err = 0, max_ratio = 0;
  bool cleared = false;
  fly(fc, 21, 300.0,
      [&](double t, EstimatorInput& in) {
        if (t >= 120.0 && t < 220.0) {
          if (!have) frozen = in.imu.angular_rate, have = true;
          in.imu.angular_rate = frozen;
        }
      },
      [&](const Tick& k) {
        const bool fault = k.ekf.health().fault_bits & bit(EstimatorSensor::kGyro);
        if (k.t >= 120.0 && k.t < 220.0) {
          if (fault && detected_at < 0) detected_at = k.t;
          const double err = attitude_error(k.ekf.estimate().attitude, k.f.plant().state().attitude);
          max_err = std::max(max_err, err);
          max_ratio = std::max(max_ratio, err / (3.0 * attitude_sigma(k.ekf)));
        }
        if (k.t > 240.0 && !fault) cleared = true;
      });
  std::printf("frozen gyro: detected %.2f s after the freeze, max attitude error %.3f deg (%.2f of 3 sigma)\n",
              detected_at - 120.0, max_err / kDeg, max_ratio);
  ASSERT_GT(detected_at, 0.0);
  EXPECT_LT(detected_at - 120.0, 0.5);
  EXPECT_LT(max_ratio, 1.0);
  EXPECT_LT(max_err, 2.0 * kDeg);
  EXPECT_TRUE(cleared) << "the gyro came back but stayed declared faulty";
}

TEST(EkfFaults, PressureSpikeIsRejectedAndDepthStaysInBounds) {
  int spiked = 0, rejected = 0;
  bool lone_rejected = false;
  double max_err = 0, max_ratio = 0;
  bool declared = false, cleared = false;
  fly(FlightConfig{}, 22, 260.0,
      [&](double t, EstimatorInput& in) {
        // One lone spike at 100 s, then a burst of 2 s at 150 s: +0.5 m (5 kPa).
        const bool lone = t >= 100.0 && t < 100.04, burst = t >= 150.0 && t < 152.0;
        if (in.pressure_new && (lone || burst)) {
          in.pressure.pressure += 5000.0;
          ++spiked;
        }
      },
      [&](const Tick& k) {
        const EstimatorHealth& h = k.ekf.health();
        if (h.rejected_bits & bit(EstimatorSensor::kPressure)) {
          ++rejected;
          if (k.t < 101.0) lone_rejected = true;
        }
        if (h.fault_bits & bit(EstimatorSensor::kPressure)) declared = true;
        if (k.t > 100.0 && k.t < 160.0) {
          const double err = std::abs(k.ekf.estimate().position_ned.z() - k.f.plant().state().position.z());
          max_err = std::max(max_err, err);
          max_ratio = std::max(max_ratio, err / (3.0 * std::sqrt(k.ekf.estimate().covariance_diagonal[kIdxP + 2])));
        }
        if (k.t > 158.0 && !(h.fault_bits & bit(EstimatorSensor::kPressure))) cleared = true;
      });
  std::printf("pressure spike: %d of %d spiked samples rejected, max depth error %.4f m (%.2f of 3 sigma)\n",
              rejected, spiked, max_err, max_ratio);
  // Rejections are flagged at the tick a sample is fused (behind the horizon), one sample a tick.
  EXPECT_TRUE(lone_rejected);
  EXPECT_EQ(rejected, spiked);
  EXPECT_TRUE(declared) << "a 2 s burst should declare the sensor faulty";
  EXPECT_TRUE(cleared) << "the sensor came back but stayed declared faulty";
  EXPECT_LT(max_err, 0.05);
  EXPECT_LT(max_ratio, 1.0);
}

TEST(EkfFaults, StuckMagnetometerIsDeclaredAndHeadingStaysInBounds) {
  FlightConfig fc;
  fc.rudder = 20.0 * kDeg;  // the heading changes while the field reads the same
  Eigen::Vector3d stuck = Eigen::Vector3d::Zero();
  bool have = false;
  double detected_at = -1, max_err = 0, max_ratio = 0, turn = 0, psi0 = 0;
  fly(fc, 23, 260.0,
      [&](double t, EstimatorInput& in) {
        if (t >= 120.0 && in.imu.mag_fresh) {
          if (!have) stuck = in.imu.magnetic_field, have = true;
          in.imu.magnetic_field = stuck;
        }
      },
      [&](const Tick& k) {
        if (k.t < 120.0) {
          psi0 = model::euler_from_quaternion(k.f.plant().state().attitude).z();
          return;
        }
        if ((k.ekf.health().fault_bits & bit(EstimatorSensor::kMag)) && detected_at < 0) detected_at = k.t;
        const Eigen::Vector3d e_true = model::euler_from_quaternion(k.f.plant().state().attitude);
        turn = std::max(turn, std::abs(wrap_pi(e_true.z() - psi0)));
        const double err = std::abs(wrap_pi(k.ekf.estimate().euler.z() - e_true.z()));
        max_err = std::max(max_err, err);
        max_ratio = std::max(max_ratio, err / (3.0 * attitude_sigma(k.ekf)));
      });
  std::printf("stuck magnetometer: detected %.2f s after, heading turned %.1f deg, max heading error %.3f deg "
              "(%.2f of 3 sigma)\n", detected_at - 120.0, turn / kDeg, max_err / kDeg, max_ratio);
  ASSERT_GT(detected_at, 0.0);
  EXPECT_LT(detected_at - 120.0, 0.5);
  EXPECT_GT(turn, 10.0 * kDeg) << "the test needs the heading to change";
  EXPECT_LT(max_err, 2.0 * kDeg);
  EXPECT_LT(max_ratio, 1.0);
}

TEST(EkfFaults, GpsJumpOf500mIsRejectedAndPositionStaysInBounds) {
  // The jump comes at the second surfacing (the first calibrates the current).
  int surfacing = 0;
  Phase last = Phase::kSurface;
  double max_err = 0, max_ratio = 0;
  bool declared = false;
  int fixes = 0;
  fly(FlightConfig{}, 24, 900.0,
      [&](double, EstimatorInput& in) {
        if (surfacing == 2 && in.gps_new) {
          in.gps.north_east.x() += 500.0;
          ++fixes;
        }
      },
      [&](const Tick& k) {
        if (k.f.phase() == Phase::kSurface && last == Phase::kClimb) ++surfacing;
        last = k.f.phase();
        if (surfacing < 2) return;
        if (k.ekf.health().fault_bits & bit(EstimatorSensor::kGps)) declared = true;
        const double err = (k.ekf.estimate().position_ned.head<2>() - k.f.position().head<2>()).norm();
        const auto& d = k.ekf.estimate().covariance_diagonal;
        max_err = std::max(max_err, err);
        max_ratio = std::max(max_ratio, err / (3.0 * std::sqrt(d[kIdxP] + d[kIdxP + 1])));
      });
  std::printf("GPS jump: %d jumped fixes, declared %d, max position error %.2f m (%.2f of 3 sigma)\n", fixes,
              declared, max_err, max_ratio);
  ASSERT_GT(fixes, 10);
  EXPECT_TRUE(declared);
  EXPECT_LT(max_err, 20.0);
  EXPECT_LT(max_ratio, 1.0);
}

// The other side of the gate: a filter whose north-east is 500 m off (as after a dive in a current
// it had wrong) meets fixes that all disagree with it, surfacing after surfacing. It must not
// leave the GPS out for good: gps_reset_after past the GPS's declaration, a fix that fails too
// resets the position to it. Flown as the fixes moved 500 m from the second surfacing on (the same
// innovations); the error is taken against the fixes' frame, truth + 500 m.
struct OffFilterRun {
  bool declared = false;
  double err_end = 0.0;  // m, against truth + 500 m north, at the end
  std::uint32_t resets = 0;
  bool gps_faulty_at_end = false;
};

OffFilterRun fly_off_filter(double gps_reset_after) {
  FlightConfig fc;
  fc.yos = 3;
  EstimatorConfig cfg;
  cfg.gps_reset_after = gps_reset_after;
  int surfacing = 0;
  Phase last = Phase::kSurface;
  OffFilterRun r;
  fly(fc, 24, 1400.0,
      [&](double, EstimatorInput& in) {
        if (surfacing >= 2 && in.gps_new) in.gps.north_east.x() += 500.0;
      },
      [&](const Tick& k) {
        if (k.f.phase() == Phase::kSurface && last == Phase::kClimb) ++surfacing;
        last = k.f.phase();
        if (surfacing < 2) return;
        if (k.ekf.health().fault_bits & bit(EstimatorSensor::kGps)) r.declared = true;
        r.err_end = (k.ekf.estimate().position_ned.head<2>() - (k.f.position().head<2>() + Eigen::Vector2d(500.0, 0.0))).norm();
        r.resets = k.ekf.health().position_resets;
        r.gps_faulty_at_end = (k.ekf.health().fault_bits & bit(EstimatorSensor::kGps)) != 0;
      },
      cfg);
  EXPECT_EQ(surfacing, 3) << "the flight must reach its third surfacing";
  return r;
}

TEST(EkfFaults, FilterOffBy500mIsResetToTheGpsAfterGpsResetAfter) {
  const OffFilterRun with = fly_off_filter(EstimatorConfig{}.gps_reset_after);
  const OffFilterRun without = fly_off_filter(86400.0);
  std::printf("filter 500 m off: declared %d, resets %u, error at the end %.2f m, GPS faulty at the end %d "
              "(never reset: resets %u, error %.1f m, GPS faulty %d)\n",
              with.declared, with.resets, with.err_end, with.gps_faulty_at_end, without.resets, without.err_end,
              without.gps_faulty_at_end);
  EXPECT_TRUE(with.declared);  // left out at first, as a jump is
  EXPECT_EQ(with.resets, 1u);
  EXPECT_LT(with.err_end, 10.0);
  EXPECT_FALSE(with.gps_faulty_at_end);
  // Without the reset the GPS would stay out and the position 500 m off for good.
  EXPECT_EQ(without.resets, 0u);
  EXPECT_TRUE(without.gps_faulty_at_end);
  EXPECT_GT(without.err_end, 400.0);
}

}  // namespace
}  // namespace glider::estimator::testing
