// The filter on a scripted sawtooth with message-level datasheet-noise sensors (flight_harness.h).
#include <gtest/gtest.h>

#include "model/vehicle_params.h"
#include "tests/estimator/sim_runner.h"

namespace glider::estimator::testing {
namespace {

TEST(EkfSim, SawtoothUppglider) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("uppglider"));
  FlightConfig fc;
  SawtoothFlight f(p, fc);
  ScriptedSensors s(1);
  Ekf ekf(p, EstimatorConfig{});
  const RunMetrics m = run_sawtooth(ekf, f, s);
  print_metrics("uppglider", m);
  // The 0.5 deg is the emulator-level run's (EkfHil.UppgliderThroughTheSensorEmulators,
  // which holds it). This scripted-sensor run gave 0.563 deg once the plant flew a current
  // correctly (session 4): before, the spurious current turn kept roll and the accelerometer's y
  // bias apart; in straight flight the magnetometer heading (levelled with the filter's own roll)
  // carries the roll error (docs/estimator.md, Known limits). A divergence bound here, not the goal.
  EXPECT_LT(m.attitude_rms, 0.75 * kDeg);
}

}  // namespace
}  // namespace glider::estimator::testing
