// Conservation laws of the rigid body + fluid + internal masses (issue 3 acceptance):
// hydrodynamics off, no free surface. These check the coupling terms of eq. 11, not numbers.
#include <cstdio>
#include <cmath>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "plant_test_util.h"

namespace glider::model {
namespace {

using testing::hold;
using testing::load;
using testing::tumbling_state;

Environment deep_water(double g) {
  Environment env;
  env.set_density(1030.0);
  env.set_free_surface(false);
  env.set_gravity(g);
  return env;
}

Plant make_plant(const VehicleParams& p, double g, double dt = 0.01) {
  IntegratorSettings is;
  is.dt_max = dt;
  return Plant(p, deep_water(g), is, ModelSwitches{false});
}

TEST(Conservation, LinearMomentumWithNeutralBuoyancyAndFixedMasses) {
  const VehicleParams p = load("uppglider");
  Plant plant = make_plant(p, 9.81);
  plant.set_state(tumbling_state(0.1, 0.0));  // m_b = 0: neutral (m_v = m = 15 kg)
  ASSERT_NEAR(plant.net_buoyancy(), 0.0, 1e-12);
  const Eigen::Vector3d p0 = plant.linear_momentum_ned();
  const ActuatorCommands cmd = hold(plant.state());
  for (int i = 0; i < 2000; ++i) ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
  // The vehicle does tumble (gravity torque on the offset masses), yet p stays.
  EXPECT_GT((plant.state().omega - tumbling_state(0.1, 0.0).omega).norm(), 0.1);
  EXPECT_LT((plant.linear_momentum_ned() - p0).norm(), 1e-8 * p0.norm());
}

TEST(Conservation, AngularMomentumWithoutGravity) {
  const VehicleParams p = load("uppglider");
  Plant plant = make_plant(p, 0.0);
  plant.set_state(tumbling_state(0.1, 0.3));
  const Eigen::Vector3d p0 = plant.linear_momentum_ned();
  const Eigen::Vector3d h0 = plant.angular_momentum_ned();
  const ActuatorCommands cmd = hold(plant.state());
  for (int i = 0; i < 2000; ++i) ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
  EXPECT_LT((plant.linear_momentum_ned() - p0).norm(), 1e-8 * p0.norm());
  EXPECT_LT((plant.angular_momentum_ned() - h0).norm(), 1e-8 * h0.norm());
}

// The moving mass driven by its actuator is an internal force: with gravity off, both momenta
// are still conserved while it travels (this checks the u_bar coupling with r_p_ddot != 0).
TEST(Conservation, MomentaWhileTheMovingMassTravels) {
  const VehicleParams p = load("uppglider");
  Plant plant = make_plant(p, 0.0);
  plant.set_state(tumbling_state(-0.2, 0.0));
  const Eigen::Vector3d p0 = plant.linear_momentum_ned();
  const Eigen::Vector3d h0 = plant.angular_momentum_ned();
  ActuatorCommands cmd = hold(plant.state());
  cmd.r_p1 = 0.25;
  for (int i = 0; i < 1500; ++i) ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
  EXPECT_NEAR(plant.state().r_p.x(), 0.25, 0.002);  // it did travel
  EXPECT_LT((plant.linear_momentum_ned() - p0).norm(), 1e-7 * p0.norm());
  EXPECT_LT((plant.angular_momentum_ned() - h0).norm(), 1e-7 * h0.norm());
}

// Same with the actuator positions given from outside (HIL stepping).
TEST(Conservation, MomentaWithExternallyDrivenActuators) {
  const VehicleParams p = load("uppglider");
  Plant plant = make_plant(p, 0.0);
  plant.set_state(tumbling_state(-0.2, 0.0));
  const Eigen::Vector3d p0 = plant.linear_momentum_ned();
  const Eigen::Vector3d h0 = plant.angular_momentum_ned();
  for (int i = 0; i < 1000; ++i) {
    const double rp = -0.2 + 0.4 * std::min(1.0, i / 500.0);
    ASSERT_EQ(plant.step_with_actuators(0.01, rp, 0.0, 0.0), StepStatus::kOk);
  }
  EXPECT_NEAR(plant.state().r_p.x(), 0.2, 1e-12);
  EXPECT_LT((plant.linear_momentum_ned() - p0).norm(), 1e-7 * p0.norm());
  EXPECT_LT((plant.angular_momentum_ned() - h0).norm(), 1e-7 * h0.norm());
}

struct EnergyDrift {
  double worst = 0.0;  // J, largest |E(t) - E(0)|
  double traded = 0.0; // J, largest kinetic energy reached (all of it came from potential energy)
};

EnergyDrift energy_drift(double dt, double duration) {
  const VehicleParams p = load("uppglider");
  Plant plant = make_plant(p, 9.81, dt);
  plant.set_state(tumbling_state(0.15, 0.3));  // heavy: it sinks and accelerates, energy is traded
  const double e0 = plant.kinetic_energy() + plant.potential_energy();
  const ActuatorCommands cmd = hold(plant.state());
  const int n = static_cast<int>(std::lround(duration / dt));
  EnergyDrift d;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(plant.step(dt, cmd), StepStatus::kOk);
    d.worst = std::max(d.worst, std::abs(plant.kinetic_energy() + plant.potential_energy() - e0));
    d.traded = std::max(d.traded, plant.kinetic_energy());
  }
  return d;
}

TEST(Conservation, EnergyToIntegratorAccuracyShrinkingAsDt4) {
  const EnergyDrift coarse = energy_drift(0.02, 20.0);
  const EnergyDrift fine = energy_drift(0.01, 20.0);
  // The vehicle sinks and tumbles (kinetic energy grows to tens of J); the energy error is tiny
  // against the energy traded, and halving dt divides it by 2^4 (RK4's global order) to 2^5 (for
  // oscillatory motion RK4's energy error per step is O(h^6): |R(i w h)|^2 = 1 - (w h)^6 / 72). A
  // coupling error that is not conservative would leave a drift that does not shrink with dt.
  EXPECT_GT(coarse.traded, 10.0);
  EXPECT_LT(coarse.worst, 1e-4 * coarse.traded);
  EXPECT_GT(fine.worst, 0.0);
  const double ratio = coarse.worst / fine.worst;
  EXPECT_GT(ratio, 12.0) << "coarse " << coarse.worst << " fine " << fine.worst;
  EXPECT_LT(ratio, 34.0) << "coarse " << coarse.worst << " fine " << fine.worst;
  std::printf("energy drift over 20 s: dt 0.02 s %.3e J, dt 0.01 s %.3e J (ratio %.1f), kinetic energy up to %.1f J\n",
              coarse.worst, fine.worst, ratio, coarse.traded);
}

}  // namespace
}  // namespace glider::model
