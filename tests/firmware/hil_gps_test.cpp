// The HIL world's GPS: the fixes a receiver would give of the simulated hull, position and
// velocity over ground. A hull floating at rest drifts with the water, so the fixes' velocity is
// the current; their scatter is the configured accuracy; under water there are none.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/clock.h"
#include "firmware/config/yaml_fields.h"
#include "firmware/hil/hil_world.h"
#include "model/vehicle_params.h"
#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

struct Fixes {
  std::vector<estimator::GpsMeasurement> fixes;
  int polls = 0;
};

// The test config with its hil section replaced.
RuntimeConfig config_with(const std::string& hil_section) {
  const std::string dir = testing::temp_dir("hilgps");
  testing::write_key(dir);
  std::string text = testing::hil_config_text(dir, testing::test_lcm_url());
  const std::size_t at = text.find("\nhil:");
  if (at == std::string::npos) std::abort();
  text = text.substr(0, at + 1) + hil_section;
  return parse_runtime_config(text, dir + "/gliderd.yaml");
}

Fixes fly(const std::string& hil_section, double seconds) {
  const RuntimeConfig config = config_with(hil_section);
  const model::VehicleParams vehicle = model::load_vehicle_file(config.vehicle_file);
  drivers::ManualClock clock(0);
  HilWorld world(clock, vehicle, config);
  Fixes out;
  for (std::int64_t t = 0; t <= static_cast<std::int64_t>(seconds * 1e6); t += 100000) {  // 10 Hz
    clock.set_us(t);
    world.advance_to(t);
    ++out.polls;
    const HilGpsFix f = world.gps(t);
    if (f.valid) out.fixes.push_back(f.fix);
  }
  return out;
}

TEST(HilGps, AfloatTheFixesVelocityIsTheCurrentWithTheConfiguredScatter) {
  const double sigma_v = 0.05;
  const Fixes r = fly("hil: {seed: 5, current_ne: [0.1, -0.05], gps_accuracy: 3, gps_velocity_accuracy: 0.05}\n", 300.0);
  // One a second.
  ASSERT_GE(r.fixes.size(), 299u);
  ASSERT_LE(r.fixes.size(), 301u);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& f : r.fixes) {
    ASSERT_TRUE(f.velocity_valid);
    mean += f.velocity_ne;
  }
  const double n = static_cast<double>(r.fixes.size());
  mean /= n;
  // 5 sigma of the mean of n fixes.
  const double tol = 5.0 * sigma_v / std::sqrt(n);
  EXPECT_NEAR(mean.x(), 0.1, tol);
  EXPECT_NEAR(mean.y(), -0.05, tol);
  Eigen::Vector2d ss = Eigen::Vector2d::Zero();
  for (const auto& f : r.fixes) ss += (f.velocity_ne - mean).cwiseAbs2();
  for (int k = 0; k < 2; ++k) {
    const double sd = std::sqrt(ss(k) / (n - 1.0));
    // The sample sd of n normal draws has a relative sd of 1/sqrt(2n) (4 % here): +-20 % is 5 of it.
    EXPECT_GT(sd, 0.8 * sigma_v);
    EXPECT_LT(sd, 1.2 * sigma_v);
  }
  // The positions drift with the water too: 300 s at (0.1, -0.05) m/s.
  const Eigen::Vector2d run = r.fixes.back().north_east - r.fixes.front().north_east;
  const double t = static_cast<double>(r.fixes.back().utime - r.fixes.front().utime) * 1e-6;
  EXPECT_NEAR(run.x(), 0.1 * t, 5.0 * 3.0 * std::sqrt(2.0));
  EXPECT_NEAR(run.y(), -0.05 * t, 5.0 * 3.0 * std::sqrt(2.0));
}

TEST(HilGps, UnderWaterThereAreNoFixes) {
  const Fixes r = fly("hil: {seed: 5, current_ne: [0.1, 0.0], start_depth: 20}\n", 30.0);
  EXPECT_GT(r.polls, 290);
  EXPECT_TRUE(r.fixes.empty());
}

TEST(HilGps, TheVelocityAccuracyIsAConfigKeyWithARange) {
  EXPECT_EQ(config_with("hil: {gps_velocity_accuracy: 0.2}\n").hil.gps_velocity_accuracy, 0.2);
  EXPECT_THROW(config_with("hil: {gps_velocity_accuracy: 0}\n"), ConfigError);
  EXPECT_THROW(config_with("hil: {gps_velocity_accuracy: oops}\n"), ConfigError);
}

}  // namespace
}  // namespace glider::firmware
