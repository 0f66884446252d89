// Plant::set_floating_at_rest: the static float of a vehicle in surface trim (eq. 11 at rest: the
// centre of mass below the CB, the submerged fraction carrying the weight, drifting with the
// water). Laws checked, on both shipped vehicles:
//   - it is an equilibrium: the state derivative vanishes;
//   - it holds: an hour from it the hull is where the water took it and still in the water;
//   - it is stable: tipped, the hull rocks about it and no further;
//   - a heavy vehicle has no float (refused, state untouched).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "model/vehicle_params.h"
#include "plant_test_util.h"

namespace glider::model {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const Eigen::Vector3d kCurrent(0.1, -0.05, 0.0);  // NED, m/s

Environment sea() {
  Environment e;
  e.set_current(kCurrent);
  return e;
}

IntegratorSettings settings() {
  IntegratorSettings s;
  s.dt_max = 0.01;
  return s;
}

// Surface trim: the moving mass aft and the pump empty (the autopilot's, controller/autopilot.cpp).
State surface_trim(const VehicleParams& p) {
  State s;
  s.r_p = {p.moving_mass.r_p1_min, p.moving_mass.r_p2, p.moving_mass.r_p3};
  s.m_b = p.pump.m_b_min;
  return s;
}

double through_water_speed(const Plant& plant) {
  const State& s = plant.state();
  return (s.v - s.attitude.toRotationMatrix().transpose() * plant.environment().current(s.position.z())).norm();
}

class Floating : public ::testing::TestWithParam<const char*> {};

TEST_P(Floating, IsAStableEquilibriumThatHolds) {
  const VehicleParams p = testing::load(GetParam());
  Plant plant(p, sea(), settings());
  plant.set_state(surface_trim(p));
  ASSERT_TRUE(plant.set_floating_at_rest(0.7));
  const State eq = plant.state();
  const Eigen::Vector3d e = euler_from_quaternion(eq.attitude);
  std::printf("%s floats at CB depth %.4f m, pitch %.3f deg, roll %.3f deg\n", GetParam(), eq.position.z(), e.y() / kDeg,
              e.x() / kDeg);
  EXPECT_GT(e.y(), 0.0);  // moving mass aft: nose up
  EXPECT_NEAR(e.z(), 0.7, 1e-12);
  EXPECT_LT(std::abs(eq.position.z()), 0.5 * p.hull_diameter);  // crosses the surface

  // Equilibrium: the body accelerations and rates vanish, the position moves with the water.
  const StateVector d = plant.derivative();
  const State ds = from_vector(d);
  EXPECT_LT(ds.v.norm(), 1e-9);
  EXPECT_LT(ds.omega.norm(), 1e-9);
  EXPECT_LT((ds.position - kCurrent).norm(), 1e-12);

  // It holds for an hour: carried by the water, still through it, at the same depth and attitude.
  Plant held = plant;
  for (int i = 0; i < 360000; ++i) ASSERT_EQ(held.step(0.01, testing::hold(eq)), StepStatus::kOk);
  EXPECT_LT((held.state().position - eq.position - kCurrent * 3600.0).norm(), 1e-6);
  EXPECT_LT(through_water_speed(held), 1e-9);
  EXPECT_LT(held.state().attitude.angularDistance(eq.attitude), 1e-9);

  // Stable: tipped 2 deg nose up it rocks about the float, no further (the model has no pitch
  // damping at rest: its rate damping goes as V^2 and the surface stand-in damps heave only).
  State tipped = eq;
  tipped.attitude = quaternion_from_euler(e.x(), e.y() + 2.0 * kDeg, e.z());
  Plant rock(p, sea(), settings());
  rock.set_state(tipped);
  double lo = 1e9, hi = -1e9, sum = 0.0;
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(rock.step(0.01, testing::hold(eq)), StepStatus::kOk);
    const double theta = euler_from_quaternion(rock.state().attitude).y();
    lo = std::min(lo, theta);
    hi = std::max(hi, theta);
    sum += theta;
  }
  std::printf("  tipped 2 deg: pitch %.3f..%.3f deg over 600 s, mean %.3f\n", lo / kDeg, hi / kDeg, sum / n / kDeg);
  EXPECT_GT(lo, e.y() - 2.2 * kDeg);
  EXPECT_LT(hi, e.y() + 2.2 * kDeg);
  EXPECT_NEAR(sum / n, e.y(), 0.3 * kDeg);
}

TEST_P(Floating, HeavyVehicleHasNoFloat) {
  const VehicleParams p = testing::load(GetParam());
  Plant plant(p, sea(), settings());
  State heavy = surface_trim(p);
  heavy.m_b = p.pump.m_b_max;
  heavy.position = {1.0, 2.0, 3.0};
  plant.set_state(heavy);
  if (plant.net_buoyancy() <= 0.0) GTEST_SKIP() << "the full pump does not make it heavy";
  EXPECT_FALSE(plant.set_floating_at_rest(0.0));
  EXPECT_EQ(plant.state().position, heavy.position);
}

INSTANTIATE_TEST_SUITE_P(Vehicles, Floating, ::testing::Values("uppglider", "rogue"));

}  // namespace
}  // namespace glider::model
