// The whole chain in lockstep HIL: the ballast pump jams while the UPPGlider dives heavy, the
// supervisor aborts with the pump dead and asks for the drop weight, the runtime sends it in the
// CAN emergency broadcast, the power node emulator fires the burn wire, the HIL world releases the
// weight in the plant, and the vehicle comes up to the surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

#include "firmware/app/runtime.h"
#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

TEST(DropWeightHil, PumpJammedHeavyInADiveDropsTheWeightAndSurfaces) {
  const std::string dir = testing::temp_dir("dropweight");
  const std::string plan = dir + "/faults.yaml";
  std::ofstream(plan) << "faults:\n  - {kind: actuator_stall, at_s: 60, params: {node: ballast_pump}}\n";
  RuntimeOptions o;
  o.lockstep = true;
  o.quiet = true;
  o.faults_file = plan;
  Runtime rt(testing::hil_config(dir, testing::test_lcm_url(41)), o);
  rt.begin();
  ASSERT_NE(rt.world(), nullptr);
  const model::Plant& plant = rt.world()->plant();
  bool aborted = false, released = false, surfaced = false;
  double m0_at_fault = 0.0, max_depth = 0.0, t_release = -1.0, t_surface = -1.0;
  controller::AbortCondition reason = controller::AbortCondition::kNone;
  const int ticks = 2000 * 50;  // 2000 s at 50 Hz
  for (int i = 0; i < ticks && !surfaced; ++i) {
    rt.lockstep_tick();
    const double t = static_cast<double>(rt.ticks()) / 50.0;
    if (std::abs(t - 60.0) < 0.01) m0_at_fault = plant.net_buoyancy();
    max_depth = std::max(max_depth, plant.state().position.z());
    const auto& c = rt.last_outputs().control;
    if (c.aborted && !aborted) {
      aborted = true;
      reason = c.abort_reason;
    }
    if (plant.drop_weight_released() && !released) {
      released = true;
      t_release = t;
    }
    if (released && plant.state().position.z() < 1.0) {
      surfaced = true;
      t_surface = t;
    }
  }
  rt.end();
  std::printf("net buoyancy at the jam %.3f kg, abort (%s), weight released at %.1f s, deepest %.1f m, surface at "
              "%.1f s\n",
              m0_at_fault, controller::to_string(reason), t_release, max_depth, t_surface);
  EXPECT_GT(m0_at_fault, 0.05) << "the pump jammed with the vehicle heavy";
  ASSERT_TRUE(aborted);
  EXPECT_EQ(reason, controller::AbortCondition::kActuatorFault);
  EXPECT_TRUE(released) << "the weight never left the plant";
  EXPECT_TRUE(surfaced) << "the vehicle did not reach the surface";
  EXPECT_LT(max_depth, 40.0);  // it did not sink through the mission's depth limit first
}

}  // namespace
}  // namespace glider::firmware
