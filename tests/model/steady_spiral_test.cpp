// Steady spiral solver: the equilibrium is a fixed point of the plant with omega along gravity,
// the simulated path is the helix it predicts (radius V_h / turn rate), signs and mirror symmetry.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "model/steady_glide.h"
#include "model/steady_spiral.h"

namespace glider::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// The UPPGlider as its vehicle file has it: Table 4 with the Munk moment inside the static
// moments (static_moments_include_munk), and a physical rudder (0.01 m^2, side force 0.57 m aft of
// the CB, behind Table 4's lateral neutral point at 0.49 m: model/vehicles/uppglider.yaml).
VehicleParams uppglider() {
  return load_vehicle_file(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/uppglider.yaml");
}

// The other setting of the switch: the Munk moment of eq. 11 added on top of Table 4. With the
// sway added mass of 22.5 kg its yaw part (M_11 - M_22) u v = -21.7 u v nearly cancels K_MY = 20.8,
// so this vehicle is close to directionally neutral: the solver and the plant must agree on it too.
VehicleParams munk_counted_twice_uppglider() {
  VehicleParams p = uppglider();
  p.hydro.static_moments_include_munk = false;
  return p;
}

Plant make_plant(const VehicleParams& p) {
  Environment env;
  env.set_density(p.nominal_density);
  IntegratorSettings st;
  st.method = IntegratorMethod::kDormandPrince45;
  return Plant(p, env, st);
}

// Controls of a dive: moving mass forward, heavy, rudder to starboard.
const SpiralControls kDive{0.02, 0.3, 20.0 * kDeg};

TEST(SteadySpiral, EquilibriumIsAFixedPointWithOmegaAlongGravity) {
 for (const VehicleParams& p : std::vector<VehicleParams>{uppglider(), munk_counted_twice_uppglider()}) {
  SCOPED_TRACE(p.hydro.static_moments_include_munk ? "Munk in Table 4" : "Munk counted twice");
  Plant plant = make_plant(p);
  const SteadySpiral sp = solve_steady_spiral(plant, kDive);
  EXPECT_LT(sp.residual, 1e-10);
  plant.set_state(steady_spiral_state(p, sp, Eigen::Vector3d(0, 0, 50.0), 1.0));
  const StateVector d = plant.derivative();
  EXPECT_LT(d.segment<3>(7).norm(), 1e-9) << d.transpose();   // v_dot
  EXPECT_LT(d.segment<3>(10).norm(), 1e-9) << d.transpose();  // omega_dot
  EXPECT_LT(d.segment<8>(13).norm(), 1e-12);                  // internal masses still
  // omega is parallel to R^T e_z: the vehicle turns about the vertical only.
  const Eigen::Vector3d k_body = plant.state().attitude.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(sp.omega.cross(k_body).norm(), 1e-12);
  EXPECT_NEAR(sp.omega.dot(k_body), sp.turn_rate, 1e-12);
  // The descent rate and horizontal speed of the position derivative.
  EXPECT_NEAR(d(2), sp.vertical_speed, 1e-12);
  EXPECT_NEAR(d.head<2>().norm(), sp.horizontal_speed, 1e-12);
  EXPECT_NEAR(sp.V, sp.v.norm(), 1e-12);
  EXPECT_GT(std::abs(sp.turn_rate), 1e-3);
 }
}

// Starboard rudder turns to starboard; it banks the vehicle and the spiral descends.
TEST(SteadySpiral, RudderToStarboardTurnsToStarboard) {
  Plant plant = make_plant(uppglider());
  const SteadySpiral sp = solve_steady_spiral(plant, kDive);
  EXPECT_GT(sp.turn_rate, 0.0);
  EXPECT_GT(sp.vertical_speed, 0.0);
  EXPECT_LT(sp.xi, 0.0);
  EXPECT_TRUE(std::isfinite(sp.radius));
  EXPECT_NEAR(sp.radius, sp.horizontal_speed / sp.turn_rate, 1e-12);
}

// Rudder +d and -d give mirrored spirals (the vehicle is symmetric about its x-z plane).
TEST(SteadySpiral, OppositeRudderMirrorsTheSpiral) {
  Plant plant = make_plant(uppglider());
  SpiralControls neg = kDive;
  neg.delta_r = -kDive.delta_r;
  const SteadySpiral a = solve_steady_spiral(plant, kDive);
  const SteadySpiral b = solve_steady_spiral(plant, neg);
  EXPECT_NEAR(b.turn_rate, -a.turn_rate, 1e-9);
  EXPECT_NEAR(b.phi, -a.phi, 1e-9);
  EXPECT_NEAR(b.beta, -a.beta, 1e-9);
  EXPECT_NEAR(b.theta, a.theta, 1e-9);
  EXPECT_NEAR(b.alpha, a.alpha, 1e-9);
  EXPECT_NEAR(b.V, a.V, 1e-9);
  EXPECT_NEAR(b.radius, a.radius, 1e-6);
}

// With the rudder centred the spiral is the wings-level steady glide.
TEST(SteadySpiral, ZeroRudderIsTheSteadyGlide) {
  const VehicleParams p = uppglider();
  Plant plant = make_plant(p);
  SpiralControls c = kDive;
  c.delta_r = 0.0;
  const SteadySpiral sp = solve_steady_spiral(plant, c);
  const SteadyGlide g = solve_glide_from_controls(p, net_buoyancy_of_ballast(p, c.m_b), c.r_p1);
  EXPECT_NEAR(sp.turn_rate, 0.0, 1e-12);
  EXPECT_NEAR(sp.phi, 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(sp.radius));
  EXPECT_NEAR(sp.theta, g.theta, 1e-9);
  EXPECT_NEAR(sp.alpha, g.alpha, 1e-9);
  EXPECT_NEAR(sp.V, g.V, 1e-9);
}

// Flown by the plant for one full turn, the path is the predicted helix: the horizontal track is
// a circle of radius V_h / turn_rate, and it comes back to its start heading after 2 pi / rate.
TEST(SteadySpiral, SimulatedPathIsTheHelix) {
 for (const VehicleParams& p : std::vector<VehicleParams>{uppglider(), munk_counted_twice_uppglider()}) {
  SCOPED_TRACE(p.hydro.static_moments_include_munk ? "Munk in Table 4" : "Munk counted twice");
  Plant plant = make_plant(p);
  const SteadySpiral sp = solve_steady_spiral(plant, kDive);
  plant.set_state(steady_spiral_state(p, sp, Eigen::Vector3d(0, 0, 50.0), 0.0));
  const double period = 2.0 * kPi / std::abs(sp.turn_rate);
  const int n = 2000;
  const double dt = period / n;
  const ActuatorCommands hold{sp.controls.r_p1, sp.controls.m_b, sp.controls.delta_r};
  std::vector<Eigen::Vector2d> track;
  for (int i = 0; i < n; ++i) {
    track.push_back(plant.state().position.head<2>());
    ASSERT_EQ(plant.step(dt, hold), StepStatus::kOk);
  }
  // Uniform samples over exactly one revolution: their mean is the centre.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& q : track) centre += q;
  centre /= n;
  double r_min = 1e9, r_max = 0.0;
  for (const auto& q : track) {
    r_min = std::min(r_min, (q - centre).norm());
    r_max = std::max(r_max, (q - centre).norm());
  }
  EXPECT_NEAR(r_min, sp.radius, 1e-4 * sp.radius);
  EXPECT_NEAR(r_max, sp.radius, 1e-4 * sp.radius);
  // Started heading north: a turn to starboard (rate > 0) has its centre to the east, to port west.
  EXPECT_GT(centre.y() * sp.turn_rate, 0.0);
  const Eigen::Vector3d eul = euler_from_quaternion(plant.state().attitude);
  EXPECT_NEAR(std::remainder(eul(2), 2.0 * kPi), 0.0, 1e-4);
  EXPECT_NEAR(eul(0), sp.phi, 1e-6);
  EXPECT_NEAR(plant.state().position.z() - 50.0, sp.vertical_speed * period, 1e-4 * sp.vertical_speed * period);
 }
}

// Started on the wings-level glide with the rudder commanded over, the plant settles on the spiral.
TEST(SteadySpiral, SimulationFromTheGlideSettlesOnTheSpiral) {
  const VehicleParams p = uppglider();
  IntegratorSettings st;
  st.method = IntegratorMethod::kRk4;  // no step-size error at an equilibrium
  st.dt_max = 0.02;
  st.max_speed = 0.8;  // the spiral flies at < 0.6 m/s
  Plant plant(p, [&] { Environment e; e.set_density(p.nominal_density); return e; }(), st);
  const SteadyGlide g = solve_glide_from_controls(p, net_buoyancy_of_ballast(p, kDive.m_b), kDive.r_p1);
  // The water is uniform (constant density, no bottom): the descent changes nothing.
  plant.set_state(steady_glide_state(p, g, Eigen::Vector3d(0, 0, 100.0)));
  const ActuatorCommands cmd{kDive.r_p1, kDive.m_b, kDive.delta_r};
  for (int i = 0; i < 40000; ++i) ASSERT_EQ(plant.step(0.02, cmd), StepStatus::kOk);
  const State& s = plant.state();
  // The rudder servo stops inside its deadband: the spiral flown is that of the angle it holds.
  EXPECT_NEAR(s.delta_r, kDive.delta_r, p.rudder.deadband + 1e-9);
  const SteadySpiral sp = solve_steady_spiral(plant, {s.r_p.x(), s.m_b, s.delta_r});
  const Eigen::Vector3d eul = euler_from_quaternion(s.attitude);
  EXPECT_NEAR(eul(0), sp.phi, 0.001 * kDeg);
  EXPECT_NEAR(eul(1), sp.theta, 0.001 * kDeg);
  EXPECT_NEAR(s.v.norm(), sp.V, 1e-6);
  EXPECT_LT((s.omega - sp.omega).norm(), 1e-7);
  EXPECT_LT((s.v - sp.v).norm(), 1e-6);
}

TEST(SteadySpiral, RefusesControlsWithoutASteadyGlide) {
  Plant plant = make_plant(uppglider());
  // m_b chosen so that the vehicle is exactly neutral: no glide to seed from.
  const VehicleParams p = uppglider();
  SpiralControls c{0.0, p.displaced_mass - (p.m_h + p.m_bar + p.m_w), 10.0 * kDeg};
  EXPECT_THROW(solve_steady_spiral(plant, c), SteadySpiralError);
  Environment moving;
  moving.set_current(Eigen::Vector3d(0.1, 0.0, 0.0));
  IntegratorSettings st;
  st.method = IntegratorMethod::kDormandPrince45;
  Plant in_current(p, moving, st);
  EXPECT_THROW(solve_steady_spiral(in_current, kDive), SteadySpiralError);
}

}  // namespace
}  // namespace glider::model

namespace glider::model {
namespace {

// The solver follows hydro.rate_damping_frame: in each frame its spiral is a fixed point of the
// plant in that frame, and the two spirals differ (by (R_BW - I) times the damping, a few percent).
TEST(SteadySpiral, FollowsTheRateDampingFrame) {
  double rate[2] = {0.0, 0.0};
  int i = 0;
  for (RateDampingFrame f : {RateDampingFrame::kFlow, RateDampingFrame::kBody}) {
    VehicleParams p = load_vehicle_file(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/uppglider.yaml");
    p.hydro.rate_damping_frame = f;
    Environment env;
    env.set_density(p.nominal_density);
    IntegratorSettings st;
    st.method = IntegratorMethod::kDormandPrince45;
    Plant plant(p, env, st);
    const SteadySpiral sp = solve_steady_spiral(plant, {0.02, 0.3, 20.0 * 3.14159265358979323846 / 180.0});
    plant.set_state(steady_spiral_state(p, sp, Eigen::Vector3d(0, 0, 50.0), 0.0));
    const StateVector d = plant.derivative();
    EXPECT_LT(d.segment<6>(7).norm(), 1e-9);
    rate[i++] = sp.turn_rate;
  }
  EXPECT_GT(std::abs(rate[0] - rate[1]), 0.01 * std::abs(rate[1]));
}

}  // namespace
}  // namespace glider::model
