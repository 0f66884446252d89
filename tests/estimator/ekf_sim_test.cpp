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
  EXPECT_LT(m.attitude_rms, 0.5 * kDeg);
}

}  // namespace
}  // namespace glider::estimator::testing
