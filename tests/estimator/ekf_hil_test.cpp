// Acceptance: the filter behind the real sensor drivers. model::Plant (truth) -> ICM-20948 +
// AK09916 and MS5837-30BA register-level emulators on the simulated I2C bus (ManualClock,
// lockstep) -> drivers/sensors -> Ekf, on a scripted sawtooth with a 0.1 m/s current. The short
// flight runs in CI; GLIDER_LONG=1 flies the 10 yos to 100 m over 50 seeds (minutes).
#include <gtest/gtest.h>

#include <cstdlib>

#include "model/vehicle_params.h"
#include "tests/estimator/emulated_sensors.h"
#include "tests/estimator/sim_runner.h"

namespace glider::estimator::testing {
namespace {

bool long_run() { return std::getenv("GLIDER_LONG") != nullptr && std::string(std::getenv("GLIDER_LONG")) == "1"; }
// GLIDER_LONG_SEEDS overrides the 50 seeds of the long run.
int long_seeds() { return std::getenv("GLIDER_LONG_SEEDS") ? std::atoi(std::getenv("GLIDER_LONG_SEEDS")) : 50; }

struct Summary {
  double att_max = 0, dep_max = 0, cur_max = 0, worst_pct = 0, dr_ratio_min = 1e9, nees_sum = 0;
  int nees_n = 0, runs = 0;
};

void accumulate(Summary& s, const RunMetrics& m) {
  s.att_max = std::max(s.att_max, m.attitude_rms);
  s.dep_max = std::max(s.dep_max, m.depth_rms);
  s.cur_max = std::max(s.cur_max, m.current_error_after_two);
  for (std::size_t i = 1; i < m.surfacings.size(); ++i) {
    const Surfacing& su = m.surfacings[i];
    s.worst_pct = std::max(s.worst_pct, 100.0 * su.ekf_error / su.distance);
    s.dr_ratio_min = std::min(s.dr_ratio_min, su.dr_error / std::max(su.ekf_error, 1e-9));
  }
  s.nees_sum += m.nees_sum;
  s.nees_n += m.nees_samples;
  ++s.runs;
}

void run_vehicle(const std::string& vehicle, const FlightConfig& fc, int seeds, bool print_each, bool expect_no_faults) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path(vehicle));
  Summary s;
  for (int seed = 1; seed <= seeds; ++seed) {
    SawtoothFlight f(p, fc);
    EmulatedSensors sensors(static_cast<std::uint64_t>(seed));
    Ekf ekf(p, EstimatorConfig{});
    const RunMetrics m = run_sawtooth(ekf, f, sensors);
    if (print_each) print_metrics((vehicle + " seed " + std::to_string(seed)).c_str(), m);
    accumulate(s, m);
    EXPECT_GE(m.surfacings.size(), static_cast<std::size_t>(fc.yos));
    // (ROGUE: known false alarm of the accelerometer while it sinks stalled at the dive start,
    // where the model's accelerations are outside its fits; docs/estimator.md.)
    if (expect_no_faults) {
      EXPECT_EQ(m.fault_bits_seen, 0u) << "a healthy sensor was declared faulty (seed " << seed << ")";
    }
  }
  // NEES: the sum over all samples is chi-square with 18 n dof; its two-sided 99 % interval is
  // within 18 n +- 2.58 sqrt(36 n).
  const double dof = 18.0 * s.nees_n;
  const double lo = dof - 2.58 * std::sqrt(2.0 * dof), hi = dof + 2.58 * std::sqrt(2.0 * dof);
  std::printf("%s, %d seeds, %d yos to %.0f m: worst attitude RMS %.3f deg, depth RMS %.4f m, current error after "
              "two surfacings %.4f m/s, worst surfacing error (after the first) %.2f %% of the distance run, "
              "DR/EKF at least %.1f, NEES mean %.2f (18 dof; 99 %% interval of the mean %.2f..%.2f, %d samples)\n",
              vehicle.c_str(), s.runs, fc.yos, fc.bottom, s.att_max / kDeg, s.dep_max, s.cur_max, s.worst_pct,
              s.dr_ratio_min, s.nees_sum / s.nees_n, lo / s.nees_n, hi / s.nees_n, s.nees_n);
  EXPECT_LT(s.att_max, 0.5 * kDeg);
  EXPECT_LT(s.dep_max, 0.02);
  EXPECT_LT(s.cur_max, 0.02);
  EXPECT_LT(s.worst_pct, 3.0);
  EXPECT_GT(s.dr_ratio_min, 2.0);
  if (long_run()) {
    EXPECT_GT(s.nees_sum, lo);
    EXPECT_LT(s.nees_sum, hi);
  }
}

TEST(EkfHil, UppgliderThroughTheSensorEmulators) {
  FlightConfig fc;
  if (long_run()) {
    fc.yos = 10;
    fc.bottom = 100.0;
  }
  run_vehicle("uppglider", fc, long_run() ? long_seeds() : 1, !long_run(), true);
}

TEST(EkfHil, RogueThroughTheSameConfigPath) {
  FlightConfig fc;
  fc.m0 = 0.3;
  if (long_run()) {
    fc.yos = 10;
    fc.bottom = 100.0;
  }
  run_vehicle("rogue", fc, long_run() ? long_seeds() : 1, !long_run(), false);
}

}  // namespace
}  // namespace glider::estimator::testing
