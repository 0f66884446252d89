// Floating at rest before the first dive (EstimatorInput::floating_at_rest, the autopilot's GPS
// wait): the through-water velocity is zero, so the GPS fixes' velocity and drift are the current.
// Law tested: the rest information can only add to what GPS alone gives (the current's sigma at the
// end of the wait is smaller with it), and the estimate stays inside its own 3 sigma with it.
#include <gtest/gtest.h>

#include "model/vehicle_params.h"
#include "tests/estimator/sim_runner.h"

namespace glider::estimator::testing {
namespace {

struct AtDiveStart {
  Eigen::Vector2d error = Eigen::Vector2d::Zero();  // m/s, estimate - truth
  Eigen::Vector2d sigma = Eigen::Vector2d::Zero();  // m/s
};

// Flies the 300 s wait of the shipped surveys and returns the current as the first dive starts.
AtDiveStart wait_and_look(const std::string& vehicle, std::uint64_t seed, bool tell_the_filter) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path(vehicle));
  FlightConfig fc;
  fc.first_dive_gps_time = 300.0;
  SawtoothFlight f(p, fc);
  ScriptedSensors s(seed);
  Ekf ekf(p, EstimatorConfig{});
  EstimatorInput in;
  AtDiveStart r;
  while (s.tick(f, in)) {
    if (!tell_the_filter) in.floating_at_rest = false;
    ekf.step(in);
    if (f.phase() == Phase::kDive) break;
  }
  EXPECT_EQ(f.phase(), Phase::kDive) << "the wait did not end";
  EXPECT_GT(f.time(), 300.0);
  r.error = ekf.state().c - f.current_ne();
  r.sigma = Eigen::Vector2d(std::sqrt(ekf.covariance()(kIdxC, kIdxC)), std::sqrt(ekf.covariance()(kIdxC + 1, kIdxC + 1)));
  return r;
}

TEST(EkfRest, TheWaitTeachesTheCurrent) {
  for (const char* vehicle : {"uppglider", "rogue"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const AtDiveStart with = wait_and_look(vehicle, seed, true), without = wait_and_look(vehicle, seed, false);
      std::printf("%s seed %d: current error at the dive start (%.4f, %.4f) m/s, sigma (%.4f, %.4f); GPS alone "
                  "(%.4f, %.4f), sigma (%.4f, %.4f)\n",
                  vehicle, static_cast<int>(seed), with.error.x(), with.error.y(), with.sigma.x(), with.sigma.y(),
                  without.error.x(), without.error.y(), without.sigma.x(), without.sigma.y());
      for (int k = 0; k < 2; ++k) {
        EXPECT_LT(with.sigma(k), without.sigma(k));
        EXPECT_LT(std::abs(with.error(k)), 3.0 * with.sigma(k)) << vehicle << " seed " << seed << " axis " << k;
      }
    }
  }
}

}  // namespace
}  // namespace glider::estimator::testing
