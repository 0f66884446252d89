// The drop weight (vehicle file: drop_weight; Plant::release_drop_weight). Laws: releasing it
// changes the net buoyancy by exactly its mass minus the water it displaced; afterwards the
// lighter vehicle still obeys the conservation laws (energy with gravity and buoyancy, Newton's
// second law for the linear momentum under the new net weight), which checks its mass, first
// moment, inertia and the buoyancy of its volume at its position together; and a vehicle whose
// pump died full heavy sinks until the weight goes and then rises to the surface.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "plant_test_util.h"

namespace glider::model {
namespace {

using testing::hold;
using testing::load;
using testing::tumbling_state;

std::string file_text(const std::string& name) {
  std::ifstream in(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/" + name + ".yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Environment deep_water(double rho, double g = 9.81) {
  Environment env;
  env.set_density(rho);
  env.set_free_surface(false);
  env.set_gravity(g);
  return env;
}

Plant plant_for(const VehicleParams& p, const Environment& env, bool hydrodynamics = true, double dt = 0.01) {
  IntegratorSettings is;
  is.dt_max = dt;
  return Plant(p, env, is, ModelSwitches{hydrodynamics});
}

// ---- the vehicle file ----------------------------------------------------------------------

TEST(DropWeight, ShippedVehiclesCarryOneThatOutweighsTheirPump) {
  for (const char* name : {"uppglider", "rogue"}) {
    SCOPED_TRACE(name);
    const VehicleParams p = load(name);
    ASSERT_TRUE(p.drop_weight.present());
    // Dropping it must make a vehicle whose pump died full heavy buoyant.
    const double lightening = p.drop_weight.mass - p.nominal_density * p.drop_weight.volume;
    const double heaviest = p.vehicle_mass(p.pump.m_b_max) - p.displaced_mass;
    EXPECT_GT(lightening, 1.3 * heaviest);
  }
}

std::string refused_key(const std::string& text) {
  try {
    parse_vehicle_yaml(text);
  } catch (const VehicleFileError& e) {
    return e.key();
  }
  return "(accepted)";
}

TEST(DropWeight, FileBlockIsOptionalAndStrict) {
  const std::string good = file_text("uppglider");
  const std::string mass_line = "  mass: {value: 1.0, unit: kg}\n  position: {value: [0.0, 0.0, 0.07], unit: m}\n";
  const size_t at = good.find(mass_line);
  ASSERT_NE(at, std::string::npos);
  auto with = [&](const std::string& replacement) {
    std::string t = good;
    t.replace(at, mass_line.size(), replacement);
    return t;
  };
  // Absent: none.
  std::string none = good;
  const size_t b = none.find("drop_weight:\n");
  const size_t e = none.find("\nballast:", b);
  ASSERT_NE(b, std::string::npos);
  none.erase(b, e + 1 - b);
  EXPECT_FALSE(parse_vehicle_yaml(none).drop_weight.present());
  // Present: every key required, none unknown, values in range.
  EXPECT_EQ(refused_key(with("  position: {value: [0.0, 0.0, 0.07], unit: m}\n")), "drop_weight.mass");
  EXPECT_EQ(refused_key(with(mass_line + "  colour: {value: 1, unit: kg}\n")), "drop_weight.colour");
  EXPECT_EQ(refused_key(with("  mass: {value: 9.0, unit: kg}\n  position: {value: [0.0, 0.0, 0.07], unit: m}\n")),
            "drop_weight.mass");  // heavier than the hull it is part of
  EXPECT_EQ(refused_key(with("  mass: {value: 0.0, unit: kg}\n  position: {value: [0.0, 0.0, 0.07], unit: m}\n")),
            "drop_weight.mass");
  EXPECT_EQ(refused_key(with("  mass: {value: 1.0, unit: kg}\n  position: {value: [0.0, 0.0, 0.2], unit: m}\n")),
            "drop_weight.position");  // outside the 7.7 cm hull radius
  std::string light = good;
  light.replace(light.find("volume: {value: 88.2, unit: cc}"), 31, "volume: {value: 1.2, unit: L}");
  EXPECT_EQ(refused_key(light), "drop_weight.volume");  // lighter than water
  std::string litres = good;
  litres.replace(litres.find("volume: {value: 88.2, unit: cc}"), 31, "volume: {value: 0.0882, unit: L}");
  EXPECT_NEAR(parse_vehicle_yaml(litres).drop_weight.volume, 88.2e-6, 1e-15);
}

// ---- the laws ------------------------------------------------------------------------------

TEST(DropWeight, ReleaseChangesTheNetBuoyancyByItsMassLessItsWater) {
  for (const char* name : {"uppglider", "rogue"}) {
    SCOPED_TRACE(name);
    const VehicleParams p = load(name);
    Plant plant = plant_for(p, deep_water(p.nominal_density));
    State s = tumbling_state(0.0, p.pump.m_b_max);
    plant.set_state(s);
    const double before = plant.net_buoyancy();
    const State state_before = plant.state();
    ASSERT_TRUE(plant.release_drop_weight());
    EXPECT_TRUE(plant.drop_weight_released());
    EXPECT_NEAR(before - plant.net_buoyancy(), p.drop_weight.mass - p.nominal_density * p.drop_weight.volume, 1e-12);
    // The weight lets go: the state itself does not jump.
    EXPECT_EQ(plant.state().v, state_before.v);
    EXPECT_EQ(plant.state().omega, state_before.omega);
    EXPECT_FALSE(plant.release_drop_weight());  // only once
  }
  VehicleParams none = load("uppglider");
  none.drop_weight = DropWeight{};
  Plant plant = plant_for(none, deep_water(none.nominal_density));
  EXPECT_FALSE(plant.release_drop_weight());
  EXPECT_FALSE(plant.drop_weight_released());
}

// Hydrodynamics off, constant density: after the release the vehicle tumbles with its new mass
// distribution; energy is conserved (gravity and buoyancy potential, the weight's buoyancy taken
// out at its position), and the linear momentum grows at the new net weight: dP/dt = m0 g k.
// What is left is RK4's error: it must fall by ~16 when the step is halved (at least 8 is asked);
// a term missing from the model would not fall.
struct LawResiduals {
  double energy = 0.0;    // J, max |E(t) - E(0)| over 5 s
  double momentum = 0.0;  // kg m/s, |P(5 s) - P(0) - m0 g k 5 s|
  double scale_energy = 0.0, scale_momentum = 0.0;
};

LawResiduals after_release(const VehicleParams& p, double dt) {
  constexpr double kG = 9.81;
  Plant plant = plant_for(p, deep_water(p.nominal_density, kG), false, dt);
  plant.set_state(tumbling_state(0.0, 0.5 * (p.pump.m_b_min + p.pump.m_b_max)));
  EXPECT_TRUE(plant.release_drop_weight());
  const double m0 = plant.net_buoyancy();
  EXPECT_GT(std::abs(m0), 0.3);  // far from neutral: gravity does work
  const double e0 = plant.kinetic_energy() + plant.potential_energy();
  const Eigen::Vector3d p0 = plant.linear_momentum_ned();
  const Eigen::Vector3d w0 = plant.state().omega;
  const int n = static_cast<int>(std::lround(5.0 / dt));
  const ActuatorCommands cmd = hold(plant.state());
  LawResiduals r;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(plant.step(dt, cmd), StepStatus::kOk);
    r.energy = std::max(r.energy, std::abs(plant.kinetic_energy() + plant.potential_energy() - e0));
  }
  EXPECT_GT((plant.state().omega - w0).norm(), 0.05);  // it does tumble
  const Eigen::Vector3d expected = p0 + Eigen::Vector3d(0.0, 0.0, m0 * kG * n * dt);
  r.momentum = (plant.linear_momentum_ned() - expected).norm();
  r.scale_energy = std::abs(e0) + std::abs(m0) * kG * std::abs(plant.state().position.z() - 40.0);
  r.scale_momentum = expected.norm();
  return r;
}

TEST(DropWeight, AfterReleaseEnergyIsConservedAndMomentumFollowsTheNewNetWeight) {
  for (const char* name : {"uppglider", "rogue"}) {
    SCOPED_TRACE(name);
    const VehicleParams p = load(name);
    const LawResiduals h = after_release(p, 0.005), h2 = after_release(p, 0.0025);
    std::printf("%s: energy residual %.3g J (dt 5 ms), %.3g J (2.5 ms) of %.3g J; momentum %.3g, %.3g of %.3g kg m/s\n",
                name, h.energy, h2.energy, h.scale_energy, h.momentum, h2.momentum, h.scale_momentum);
    EXPECT_LT(h.energy, 1e-6 * h.scale_energy);
    EXPECT_LT(h.momentum, 1e-6 * h.scale_momentum);
    EXPECT_LE(h2.energy, h.energy / 8.0);
    EXPECT_LE(h2.momentum, h.momentum / 8.0);
  }
}

// A dead pump full heavy, mass full aft (the supervisor's abort with the pump gone): the vehicle
// sinks; once the weight is released it rises to the surface.
TEST(DropWeight, AVehicleHeavyWithADeadPumpRisesAfterTheRelease) {
  for (const char* name : {"uppglider", "rogue"}) {
    SCOPED_TRACE(name);
    const VehicleParams p = load(name);
    Environment env;
    env.set_density(p.nominal_density);
    IntegratorSettings is;
    is.dt_max = 0.01;
    Plant plant(p, env, is);
    State s;
    s.position = {0.0, 0.0, 30.0};
    s.r_p = {p.moving_mass.r_p1_min, p.moving_mass.r_p2, p.moving_mass.r_p3};
    s.m_b = p.pump.m_b_max;
    plant.set_state(s);
    const ActuatorCommands cmd{p.moving_mass.r_p1_min, p.pump.m_b_max, 0.0};
    ASSERT_GT(plant.net_buoyancy(), 0.0);  // heavy
    for (int i = 0; i < 12000; ++i) ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);  // 120 s
    const double z_sunk = plant.state().position.z();
    EXPECT_GT(z_sunk, 35.0) << "it sinks with the weight on";
    ASSERT_TRUE(plant.release_drop_weight());
    EXPECT_LT(plant.net_buoyancy(), 0.0);
    double t = 0.0;
    while (plant.state().position.z() > 0.5 && t < 3000.0) {
      ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
      t += 0.01;
    }
    std::printf("%s: sank to %.1f m in 120 s; surfaced %.0f s after the release\n", name, z_sunk, t);
    EXPECT_LE(plant.state().position.z(), 0.5) << "it reached the surface";
  }
}

}  // namespace
}  // namespace glider::model
