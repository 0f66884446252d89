// The plant's step path allocates nothing (it runs inside the HIL tick): counted with a
// replacement global operator new.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "plant_test_util.h"

namespace {
std::atomic<long> g_allocations{0};
}

// The replacement pair is matched (new is malloc, delete is free); GCC's heuristic cannot see it
// (-Wmismatched-new-delete at -O1, e.g. the sanitizer build).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace glider::model {
namespace {

TEST(Allocation, StepAndTruthAllocateNothing) {
  const VehicleParams p = testing::load("uppglider");
  Environment env;
  env.set_density_profile({{0.0, 1022.0}, {50.0, 1026.0}, {200.0, 1028.0}});
  env.set_current_profile({{0.0, {0.1, 0.0, 0.0}}, {30.0, {0.0, 0.05, 0.0}}});
  IntegratorSettings rk4;
  Plant plant(p, env, rk4);
  IntegratorSettings dp;
  dp.method = IntegratorMethod::kDormandPrince45;
  Plant plant_dp(p, env, dp);
  Plant plant_hil(p, env, rk4);
  State s;
  s.position = {0.0, 0.0, 5.0};
  plant.set_state(s);
  plant_dp.set_state(s);
  plant_hil.set_state(s);
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const ActuatorCommands cmd{(i / 500) % 2 ? -0.3 : 0.3, (i / 700) % 2 ? -0.5 : 0.5, 0.2};
    ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
    ASSERT_EQ(plant_hil.step_with_actuators(0.01, 1e-4 * i, 1e-4 * i, 0.1), StepStatus::kOk);
    ASSERT_EQ(plant_dp.step(0.01, cmd), StepStatus::kOk);
    sink += plant.truth().pressure + plant_hil.truth().pressure + plant.derivative().norm();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace glider::model
