// Plant::set_floating_at_rest: the static float of a vehicle in surface trim (eq. 11 at rest: the
// centre of mass below the CB, the submerged fraction carrying the weight, drifting with the
// water). Laws checked, on both shipped vehicles:
//   - it is an equilibrium: the state derivative vanishes;
//   - it holds: an hour from it the hull is where the water took it and still in the water;
//   - it is stable and damped: tipped, the hull comes back to it, its pitching never growing;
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

  // Stable and damped: tipped 2 deg nose up, it comes back (the surface's damping, spread along
  // the hull, dissipates the pitching: the largest excursion of each minute never grows), and rests
  // at the float again.
  State tipped = eq;
  tipped.attitude = quaternion_from_euler(e.x(), e.y() + 2.0 * kDeg, e.z());
  Plant rock(p, sea(), settings());
  rock.set_state(tipped);
  double previous = 2.0 * kDeg + 1e-12, window = 0.0, creep_half_way = 0.0;
  for (int i = 1; i <= 60000; ++i) {
    ASSERT_EQ(rock.step(0.01, testing::hold(eq)), StepStatus::kOk);
    if (i == 30000) creep_half_way = through_water_speed(rock);
    window = std::max(window, std::abs(euler_from_quaternion(rock.state().attitude).y() - e.y()));
    if (i % 6000 == 0) {
      EXPECT_LE(window, previous) << "the pitching grew in the minute to " << i / 100 << " s";
      previous = window;
      window = 0.0;
    }
  }
  const double left = euler_from_quaternion(rock.state().attitude).y() - e.y();
  // The rocking leaves a creep through the water (~1 mm/s), which the quadratic drag takes down
  // only slowly (as 1/t, time constant ~1 h at that speed).
  std::printf("  tipped 2 deg: %.5f deg off the float after 600 s, creep %.2e m/s (%.2e at 300 s)\n", left / kDeg,
              through_water_speed(rock), creep_half_way);
  EXPECT_LT(std::abs(left), 0.01 * kDeg);
  EXPECT_LT(through_water_speed(rock), creep_half_way);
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
