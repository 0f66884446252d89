// hydro.static_moments_include_munk: CFD moment coefficients already contain the Munk moment, so
// the plant must not add (M_f v) x v on top of them. Checked here as laws: the total moment in a
// steady flow (eq. 22 alone with the switch on, eq. 22 + Munk with it off), the conservation laws
// with hydrodynamics off whatever the switch, the solvers' equilibria as fixed points of the plant
// for both settings, and the lateral stability of the UPPGlider's straight glide.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "model/hydrodynamics.h"
#include "model/plant.h"
#include "model/steady_glide.h"
#include "model/steady_spiral.h"
#include "model/vehicle_params.h"
#include "plant_test_util.h"

namespace glider::model {
namespace {

using testing::tumbling_state;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string vehicle_path(const std::string& name) {
  return std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/" + name + ".yaml";
}
VehicleParams load(const std::string& name) { return load_vehicle_file(vehicle_path(name)); }

VehicleParams with_switch(VehicleParams p, bool include_munk) {
  p.hydro.static_moments_include_munk = include_munk;
  return p;
}

IntegratorSettings adaptive() {
  IntegratorSettings st;
  st.method = IntegratorMethod::kDormandPrince45;
  return st;
}

Environment still_water(double rho, double g = 9.81) {
  Environment env;
  env.set_density(rho);
  env.set_gravity(g);
  env.set_free_surface(false);
  return env;
}

// ---------------------------------------------------------------------------------------------
// The vehicle files say what their coefficients are.

TEST(MunkSwitch, VehicleFilesDeclareWhereTheirCoefficientsComeFrom) {
  EXPECT_TRUE(load("uppglider").hydro.static_moments_include_munk);  // Table 4: steady CFD runs
  EXPECT_FALSE(load("rogue").hydro.static_moments_include_munk);     // tank tests, Munk term separate
}

TEST(MunkSwitch, FileKeyIsRequiredAndMustBeABoolean) {
  std::ifstream in(vehicle_path("uppglider"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string good = ss.str();
  const std::string line = "  static_moments_include_munk: true\n";
  const size_t at = good.find(line);
  ASSERT_NE(at, std::string::npos);
  auto refused = [](const std::string& text) {
    try {
      parse_vehicle_yaml(text);
    } catch (const VehicleFileError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  std::string missing = good;
  missing.erase(at, line.size());
  EXPECT_EQ(refused(missing), "hydro.static_moments_include_munk");
  for (const char* bad : {"  static_moments_include_munk: maybe\n", "  static_moments_include_munk: 1.5\n",
                          "  static_moments_include_munk: {value: true, unit: kg}\n"}) {
    std::string text = good;
    text.replace(at, line.size(), bad);
    EXPECT_EQ(refused(text), "hydro.static_moments_include_munk") << bad;
  }
  std::string off = good;
  off.replace(at, line.size(), "  static_moments_include_munk: false\n");
  EXPECT_FALSE(parse_vehicle_yaml(off).hydro.static_moments_include_munk);
}

// ---------------------------------------------------------------------------------------------
// Total moment in a steady straight flow.
//
// A UPPGlider without internal masses, gravity off, omega = 0: the plant's equations reduce to
// M v_dot = F_hydro, J omega_dot = (M v) x v + T_hydro, so J omega_dot is the total moment on the
// body. The expected values are written out from the paper: eq. 22 in the flow frame rotated by
// R_BW, and the Munk moment of Table 3's added mass.

VehicleParams bare_uppglider(bool include_munk) {
  VehicleParams p = with_switch(load("uppglider"), include_munk);
  p.m_bar = 0.0;
  p.m_w = 0.0;
  p.pump.m_b_min = p.pump.m_b_max = 0.0;
  return p;
}

Eigen::Vector3d total_moment(const VehicleParams& p, const Environment& env, const Eigen::Vector3d& v) {
  Plant plant(p, env, adaptive());
  State s;
  s.position = {0.0, 0.0, 50.0};
  s.attitude = quaternion_from_euler(0.0, -0.3, 0.7);
  s.v = v;
  s.r_p = {0.0, p.moving_mass.r_p2, p.moving_mass.r_p3};
  plant.set_state(s);
  Eigen::Vector3d v_dot, omega_dot;
  plant.accelerations(plant.state(), Eigen::Vector3d::Zero(), v_dot, omega_dot);
  Eigen::Matrix3d J = p.J_h;
  J.diagonal() -= Eigen::Vector3d(p.added_mass.K_pdot, p.added_mass.M_qdot, p.added_mass.N_rdot);
  return J * omega_dot;
}

// Eq. 22 with omega = 0 and delta_r = 0: (K_MR beta, K_M0 + K_M alpha, K_MY beta) V^2 in the flow
// frame, rotated to the body by R_BW (x_w along the velocity).
Eigen::Vector3d eq22_moment(const HydroCoefficients& k, const Eigen::Vector3d& v) {
  const double V = v.norm();
  const double alpha = std::atan2(v.z(), v.x()), beta = std::asin(v.y() / V);
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix3d R_BW;
  R_BW << ca * cb, -ca * sb, -sa, sb, cb, 0.0, sa * cb, -sa * sb, ca;
  const Eigen::Vector3d flow(k.K_MR * beta, k.K_M0 + k.K_M * alpha, k.K_MY * beta);
  return R_BW * flow * V * V;
}

// (M_f v) x v with M_f = -diag(X_udot, Y_vdot, Z_wdot):
// ((M22 - M33) v w, (M33 - M11) u w, (M11 - M22) u v).
Eigen::Vector3d munk(const AddedMass& a, const Eigen::Vector3d& v) {
  const double M11 = -a.X_udot, M22 = -a.Y_vdot, M33 = -a.Z_wdot;
  return {(M22 - M33) * v.y() * v.z(), (M33 - M11) * v.x() * v.z(), (M11 - M22) * v.x() * v.y()};
}

Eigen::Vector3d flow_velocity(double V, double alpha, double beta) {
  return V * Eigen::Vector3d(std::cos(alpha) * std::cos(beta), std::sin(beta), std::sin(alpha) * std::cos(beta));
}

TEST(MunkSwitch, SwitchOnTotalMomentInASteadyFlowIsEq22) {
  const VehicleParams p = bare_uppglider(true);
  const Environment env = still_water(p.nominal_density, 0.0);
  for (const auto& ab : std::vector<Eigen::Vector2d>{{4.0, 3.0}, {-6.0, 2.0}, {2.0, -5.0}, {8.0, 0.0}}) {
    SCOPED_TRACE("alpha " + std::to_string(ab(0)) + " beta " + std::to_string(ab(1)));
    const Eigen::Vector3d v = flow_velocity(0.5, ab(0) * kDeg, ab(1) * kDeg);
    const Eigen::Vector3d expected = eq22_moment(p.hydro, v);
    const Eigen::Vector3d total = total_moment(p, env, v);
    EXPECT_LT((total - expected).norm(), 1e-12 * (1.0 + expected.norm()))
        << "total " << total.transpose() << " eq. 22 " << expected.transpose();
    // The Munk moment is not small here: the switch matters.
    EXPECT_GT(munk(p.added_mass, v).norm(), 0.05 * expected.norm());
  }
}

TEST(MunkSwitch, SwitchOffTotalMomentIsEq22PlusMunk) {
  const VehicleParams p = bare_uppglider(false);
  const Environment env = still_water(p.nominal_density, 0.0);
  for (const auto& ab : std::vector<Eigen::Vector2d>{{4.0, 3.0}, {-6.0, 2.0}, {2.0, -5.0}}) {
    SCOPED_TRACE("alpha " + std::to_string(ab(0)) + " beta " + std::to_string(ab(1)));
    const Eigen::Vector3d v = flow_velocity(0.5, ab(0) * kDeg, ab(1) * kDeg);
    const Eigen::Vector3d expected = eq22_moment(p.hydro, v) + munk(p.added_mass, v);
    const Eigen::Vector3d total = total_moment(p, env, v);
    EXPECT_LT((total - expected).norm(), 1e-12 * (1.0 + expected.norm()))
        << "total " << total.transpose() << " expected " << expected.transpose();
  }
}

// In a current the fluid's (added-mass) terms take the velocity through the water (model/plant.h),
// so the plant's own Munk moment is (M_f v_rel) x v_rel and the switch cancels it exactly: the
// total moment is eq. 22 of v_rel alone, the same as in still water at v = v_rel (Galilean
// invariance; the hull's m_h v x v vanishes whatever v).
TEST(MunkSwitch, InACurrentTheCancelledMunkMomentIsThatOfTheRelativeVelocity) {
  const VehicleParams p = bare_uppglider(true);
  const Eigen::Vector3d current(0.1, -0.15, 0.0);
  Environment env = still_water(p.nominal_density, 0.0);
  env.set_current(current);
  const Eigen::Vector3d v = flow_velocity(0.5, 4.0 * kDeg, 3.0 * kDeg);
  // Body attitude as in total_moment(): the current in body axes.
  const Eigen::Matrix3d R = quaternion_from_euler(0.0, -0.3, 0.7).toRotationMatrix();
  const Eigen::Vector3d v_rel = v - R.transpose() * current;
  const Eigen::Vector3d expected = eq22_moment(p.hydro, v_rel);
  const Eigen::Vector3d total = total_moment(p, env, v);
  EXPECT_LT((total - expected).norm(), 1e-12 * (1.0 + expected.norm()))
      << "total " << total.transpose() << " eq. 22 of v_rel " << expected.transpose();
  const Eigen::Vector3d still = total_moment(p, still_water(p.nominal_density, 0.0), v_rel);
  EXPECT_LT((total - still).norm(), 1e-12 * (1.0 + still.norm()));
  // Switch off: eq. 22 plus the Munk moment of v_rel (not of the inertial v).
  const VehicleParams off = bare_uppglider(false);
  const Eigen::Vector3d total_off = total_moment(off, env, v);
  const Eigen::Vector3d expected_off = eq22_moment(off.hydro, v_rel) + munk(off.added_mass, v_rel);
  EXPECT_LT((total_off - expected_off).norm(), 1e-12 * (1.0 + expected_off.norm()));
  // The current matters here: the inertial v's Munk moment is far from v_rel's.
  EXPECT_GT((munk(p.added_mass, v) - munk(p.added_mass, v_rel)).norm(), 0.05 * expected.norm());
}

// ---------------------------------------------------------------------------------------------
// Hydrodynamics off: the Kirchhoff equations and their conservation laws do not see the switch.

Plant conservative_plant(bool include_munk, double g) {
  const VehicleParams p = with_switch(load("uppglider"), include_munk);
  IntegratorSettings is;
  is.dt_max = 0.01;
  return Plant(p, still_water(1030.0, g), is, ModelSwitches{false});
}

TEST(MunkSwitch, ConservationLawsWithHydrodynamicsOffHoldForBothSettings) {
  for (bool include_munk : {false, true}) {
    SCOPED_TRACE(include_munk ? "switch on" : "switch off");
    {  // Neutral buoyancy, masses fixed: linear momentum.
      Plant plant = conservative_plant(include_munk, 9.81);
      plant.set_state(tumbling_state(0.1, 0.0));
      ASSERT_NEAR(plant.net_buoyancy(), 0.0, 1e-12);
      const Eigen::Vector3d p0 = plant.linear_momentum_ned();
      const ActuatorCommands cmd{0.1, 0.0, 0.0};
      for (int i = 0; i < 2000; ++i) ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
      EXPECT_GT((plant.state().omega - tumbling_state(0.1, 0.0).omega).norm(), 0.1);  // it tumbles
      EXPECT_LT((plant.linear_momentum_ned() - p0).norm(), 1e-8 * p0.norm());
    }
    {  // Gravity off, heavy: linear and angular momentum.
      Plant plant = conservative_plant(include_munk, 0.0);
      plant.set_state(tumbling_state(0.1, 0.3));
      const Eigen::Vector3d p0 = plant.linear_momentum_ned();
      const Eigen::Vector3d h0 = plant.angular_momentum_ned();
      const ActuatorCommands cmd{0.1, 0.3, 0.0};
      for (int i = 0; i < 2000; ++i) ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
      EXPECT_LT((plant.linear_momentum_ned() - p0).norm(), 1e-8 * p0.norm());
      EXPECT_LT((plant.angular_momentum_ned() - h0).norm(), 1e-8 * h0.norm());
    }
    {  // Gravity on, heavy, masses fixed: kinetic + potential energy to integrator accuracy.
      Plant plant = conservative_plant(include_munk, 9.81);
      plant.set_state(tumbling_state(0.15, 0.3));
      const double e0 = plant.kinetic_energy() + plant.potential_energy();
      const ActuatorCommands cmd{0.15, 0.3, 0.0};
      double worst = 0.0, traded = 0.0;
      for (int i = 0; i < 2000; ++i) {
        ASSERT_EQ(plant.step(0.01, cmd), StepStatus::kOk);
        worst = std::max(worst, std::abs(plant.kinetic_energy() + plant.potential_energy() - e0));
        traded = std::max(traded, plant.kinetic_energy());
      }
      EXPECT_GT(plant.kinetic_energy(), 1.0);  // it did sink and speed up: energy was traded
      EXPECT_LT(worst, 1e-5 * traded);  // RK4 at dt 0.01 s (Conservation.EnergyToIntegratorAccuracy...)
    }
  }
}

// Stronger: with hydrodynamics off the switch changes nothing at all (the Munk term of the rigid
// body is never touched), so the two runs agree to the last bit.
TEST(MunkSwitch, WithHydrodynamicsOffTheSwitchChangesNothing) {
  Plant off = conservative_plant(false, 9.81);
  Plant on = conservative_plant(true, 9.81);
  off.set_state(tumbling_state(-0.1, 0.2));
  on.set_state(tumbling_state(-0.1, 0.2));
  const ActuatorCommands cmd{0.2, -0.3, 0.1};
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(off.step(0.01, cmd), StepStatus::kOk);
    ASSERT_EQ(on.step(0.01, cmd), StepStatus::kOk);
  }
  EXPECT_EQ(to_vector(off.state()), to_vector(on.state()));
}

// ---------------------------------------------------------------------------------------------
// The solvers follow the switch: their equilibria are fixed points of the plant either way.

TEST(MunkSwitch, SteadyGlideIsAFixedPointForBothSettings) {
  for (const std::string name : {"uppglider", "rogue"}) {
    for (bool include_munk : {false, true}) {
      // Travel widened: with the switch off the Munk pitch moment (M_33 - M_11) u w needs the moving
      // mass beyond the UPPGlider's +-0.3 m, and the plant would clamp it (no longer the solved glide).
      VehicleParams p = with_switch(load(name), include_munk);
      p.moving_mass.r_p1_min = -2.0;
      p.moving_mass.r_p1_max = 2.0;
      for (double xi_deg : {-30.0, 35.0}) {
        SCOPED_TRACE(name + (include_munk ? " on" : " off") + " xi " + std::to_string(xi_deg));
        const SteadyGlide g = solve_steady_glide(p, xi_deg * kDeg, 0.35);
        Plant plant(p, still_water(p.nominal_density), adaptive());
        plant.set_state(steady_glide_state(p, g, Eigen::Vector3d(0, 0, 50.0)));
        const StateVector d = plant.derivative();
        EXPECT_LT(d.segment<3>(7).norm(), 1e-9) << d.transpose();
        EXPECT_LT(d.segment<3>(10).norm(), 1e-9) << d.transpose();
      }
    }
  }
}

// The Munk pitch moment (m_f3 - m_f1) u w is what the switch removes from the pitch balance: the
// two settings need moving-mass positions that differ by exactly that moment over m_bar g cos(theta).
TEST(MunkSwitch, PitchBalanceDropsTheMunkPitchMoment) {
  const VehicleParams on = with_switch(load("uppglider"), true), off = with_switch(load("uppglider"), false);
  const SteadyGlide a = solve_steady_glide(on, -30.0 * kDeg, 0.4);
  const SteadyGlide b = solve_steady_glide(off, -30.0 * kDeg, 0.4);
  EXPECT_DOUBLE_EQ(a.alpha, b.alpha);
  EXPECT_DOUBLE_EQ(a.m0, b.m0);
  const double munk_pitch = munk(on.added_mass, Eigen::Vector3d(a.u, 0.0, a.w)).y();
  EXPECT_GT(munk_pitch, 0.0);  // nose-up at positive alpha: the Munk moment destabilises pitch
  EXPECT_NEAR(b.r_p1 - a.r_p1, munk_pitch / (on.m_bar * 9.81 * std::cos(a.theta)), 1e-12);
}

TEST(MunkSwitch, SteadySpiralIsAFixedPointForBothSettings) {
  for (bool include_munk : {false, true}) {
    SCOPED_TRACE(include_munk ? "switch on" : "switch off");
    VehicleParams p = with_switch(load("uppglider"), include_munk);
    p.hydro.K_SF_delta = -5.0;  // a physical rudder (0.01 m^2, 0.5 m aft)
    p.hydro.K_N_delta = 2.5;
    Plant plant(p, still_water(p.nominal_density), adaptive());
    const SteadySpiral sp = solve_steady_spiral(plant, {0.02, 0.3, 20.0 * kDeg});
    plant.set_state(steady_spiral_state(p, sp, Eigen::Vector3d(0, 0, 50.0)));
    const StateVector d = plant.derivative();
    EXPECT_LT(d.segment<3>(7).norm(), 1e-9) << d.transpose();
    EXPECT_LT(d.segment<3>(10).norm(), 1e-9) << d.transpose();
    EXPECT_GT(std::abs(sp.turn_rate), 1e-3);
  }
}

// ---------------------------------------------------------------------------------------------
// Lateral-directional stability of the straight glide.
//
// The plant is linearised (central differences of Plant::derivative) about the solved glide in
// the states x = (u, v, w, p, q, r, phi, theta) (position and heading do not enter the dynamics in
// uniform still water). For a vehicle symmetric about its x-z plane flying wings level the
// lateral states (v, p, r, phi) decouple from the longitudinal ones: checked, then the
// eigenvalues of the lateral block decide.

using Mat8 = Eigen::Matrix<double, 8, 8>;
using Vec8 = Eigen::Matrix<double, 8, 1>;

Vec8 reduced_derivative(const Plant& plant, const State& base, const Vec8& x) {
  State s = base;
  s.v = x.head<3>();
  s.omega = x.segment<3>(3);
  const double phi = x(6), theta = x(7);
  s.attitude = quaternion_from_euler(phi, theta, 0.0);
  const ActuatorCommands hold{s.r_p.x(), s.m_b, s.delta_r};
  const StateVector d = plant.derivative(0.0, to_vector(s), hold);
  const double p = x(3), q = x(4), r = x(5);
  Vec8 out;
  out.head<3>() = d.segment<3>(7);
  out.segment<3>(3) = d.segment<3>(10);
  out(6) = p + std::tan(theta) * (q * std::sin(phi) + r * std::cos(phi));  // ZYX Euler kinematics
  out(7) = q * std::cos(phi) - r * std::sin(phi);
  return out;
}

struct LateralModes {
  double max_real = 0.0;  // largest real part of the lateral eigenvalues, 1/s
  double coupling = 0.0;  // size of the lateral/longitudinal cross blocks relative to the Jacobian
};

LateralModes lateral_modes(const VehicleParams& p, double xi_deg, double V) {
  const SteadyGlide g = solve_steady_glide(p, xi_deg * kDeg, V);
  EXPECT_TRUE(g.r_p1_within_travel && g.m_b_within_pump) << g.r_p1 << " " << g.m_b;
  Plant plant(p, still_water(p.nominal_density), adaptive());
  const State base = steady_glide_state(p, g, Eigen::Vector3d(0, 0, 50.0));
  Vec8 x0;
  x0 << base.v, base.omega, 0.0, g.theta;
  EXPECT_LT(reduced_derivative(plant, base, x0).norm(), 1e-9);  // an equilibrium
  Mat8 A;
  for (int i = 0; i < 8; ++i) {
    const double h = 1e-6;
    Vec8 xp = x0, xm = x0;
    xp(i) += h;
    xm(i) -= h;
    A.col(i) = (reduced_derivative(plant, base, xp) - reduced_derivative(plant, base, xm)) / (2.0 * h);
  }
  const int lat[4] = {1, 3, 5, 6}, lon[4] = {0, 2, 4, 7};
  Eigen::Matrix4d L;
  double cross = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      L(i, j) = A(lat[i], lat[j]);
      cross = std::max({cross, std::abs(A(lat[i], lon[j])), std::abs(A(lon[i], lat[j]))});
    }
  LateralModes m;
  m.coupling = cross / A.cwiseAbs().maxCoeff();
  const Eigen::Vector4cd lambda = Eigen::EigenSolver<Eigen::Matrix4d>(L, false).eigenvalues();
  m.max_real = lambda.real().maxCoeff();
  return m;
}

TEST(MunkSwitch, UppgliderStraightGlideIsLaterallyStableWithTheSwitchOn) {
  const VehicleParams p = load("uppglider");
  ASSERT_TRUE(p.hydro.static_moments_include_munk);
  for (const auto& c : std::vector<Eigen::Vector2d>{{-30.0, 0.5}, {-25.0, 0.3}, {30.0, 0.4}}) {
    SCOPED_TRACE("xi " + std::to_string(c(0)) + " V " + std::to_string(c(1)));
    const LateralModes m = lateral_modes(p, c(0), c(1));
    EXPECT_LT(m.coupling, 1e-6);
    EXPECT_LT(m.max_real, 0.0);
  }
}

}  // namespace
}  // namespace glider::model
