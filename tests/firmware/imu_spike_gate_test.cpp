// The IMU spike gate: motion a glider can make passes untouched, a spike is left out sample by
// sample, a lasting change is taken after max_rejects samples; and a whole nominal HIL flight
// (dives, inflections, surfacing) loses no sample to it.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/runtime.h"
#include "firmware/io/imu_spike_gate.h"
#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

using V = std::array<double, 3>;

TEST(ImuSpikeGate, SmoothMotionPassesSpikesAreLeftOutLastingChangesTaken) {
  ImuSpikeGate g;
  const double dt = 0.02;  // the tick
  // A roll oscillation of 0.5 rad/s amplitude at 1 Hz (a glider at the surface in a swell): the
  // rate changes by at most 0.5 * 2 pi * 0.02 = 0.063 rad/s per sample.
  for (int k = 0; k < 500; ++k) {
    const double t = k * dt;
    ASSERT_TRUE(g.accept({0.5 * std::sin(2 * M_PI * t), 0.02, 0.0}, {0.0, 3.0 * std::sin(2 * M_PI * t), -9.81}));
  }
  EXPECT_EQ(g.rejected(), 0u);
  const V f{0.0, 0.0, -9.81};
  // A 0.3 s knock: 2 rad/s on one axis, 30 m/s^2 on another: every sample of it left out.
  for (int k = 0; k < 15; ++k) EXPECT_FALSE(g.accept({2.0, 0.02, 0.0}, {30.0, 0.0, -9.81}));
  EXPECT_EQ(g.rejected(), 15u);
  EXPECT_TRUE(g.accept({0.01, 0.02, 0.0}, f));  // after it, the motion again
  // A change that lasts (the vehicle really turning fast) is taken after max_rejects samples.
  int taken_after = -1;
  for (int k = 0; k < 100 && taken_after < 0; ++k)
    if (g.accept({0.0, 0.0, 1.0}, f)) taken_after = k;
  EXPECT_EQ(taken_after, ImuSpikeGateConfig{}.max_rejects);
  EXPECT_TRUE(g.accept({0.0, 0.0, 1.01}, f));
  // A NaN is never close to anything.
  EXPECT_FALSE(g.accept({std::nan(""), 0.0, 1.0}, f));
}

TEST(ImuSpikeGate, ANominalHilFlightLosesNoSample) {
  const std::string dir = testing::temp_dir("spikegate");
  RuntimeOptions o;
  o.lockstep = true;
  o.quiet = true;
  Runtime rt(testing::hil_config(dir, testing::test_lcm_url(43)), o);
  rt.begin();
  // 20 min simulated: the test mission's three yos to 30 m and its surfacing.
  for (int i = 0; i < 20 * 60 * 50; ++i) rt.lockstep_tick();
  rt.end();
  EXPECT_EQ(rt.imu_spikes_rejected(), 0u);
  EXPECT_FALSE(rt.last_outputs().control.aborted);
}

}  // namespace
}  // namespace glider::firmware
