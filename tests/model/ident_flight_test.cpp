// Flight-model identification (model/identification/flight_*.h): the force balance it rests on,
// recovery of known parameters from a synthetic log, a regression on real Slocum data (comet,
// Merckelbach et al. 2019's dataset III) against physical bounds, and refusal of bad input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <algorithm>

#include <gtest/gtest.h>

#include "model/identification/flight_fit.h"
#include "model/identification/flight_seawater.h"

namespace mi = glider::model::identification;

namespace {

const std::string kComet =
    std::string(GLIDER_SOURCE_DIR) + "/../shared/data/real-glider/slocum_comet_2016-06-23_ctd_flight.csv";

// Components of lift + drag + net buoyancy in a steady glide (N): both must vanish.
void force_sum(const mi::FlightParams& p, const mi::SteadyGlide& g, double theta, double fb, double rho,
               double& fx, double& fz) {
  const double gamma = theta + g.alpha;
  const double q = 0.5 * rho * p.S * g.U * g.U;
  const double lift = q * p.lift_slope() * g.alpha;
  const double drag = q * (p.C_D0 + p.C_D1() * g.alpha * g.alpha);
  fx = -std::cos(gamma) * drag + std::sin(gamma) * lift;
  fz = -std::cos(gamma) * lift - std::sin(gamma) * drag + fb;
}

// A synthetic yo log: pitch and ballast switch with the pump's and battery's finite rates at the
// turning depths, the density has a pycnocline; depth is integrated from the dynamic model's w.
// With `thermocline` the water cools from 16 to 5 deg C across 20 m (as on comet) and the log carries
// the temperature; the truth's alpha_T then acts.
mi::FlightSeries synthetic_log(const mi::FlightParams& truth, double pressure_noise_pa, unsigned seed,
                               bool thermocline = false) {
  mi::FlightSeries s;
  const double dt = 1.0, rho_top = 1005.0, rho_bottom = 1008.0;
  double z = 0.6, ballast = -200e-6, pitch = -0.45;
  bool diving = true;
  double t = 0.0, w = 0.0, u = 0.0;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, pressure_noise_pa);
  for (int k = 0; k < 4000; ++k) {
    if (diving && z > 38.0) diving = false;
    if (!diving && z < 2.0) diving = true;
    const double b_target = diving ? -200e-6 : 200e-6;
    const double th_target = diving ? -0.45 : 0.45;
    ballast += std::clamp(b_target - ballast, -42e-6 * dt, 42e-6 * dt);  // 42 cc/s pump
    pitch += std::clamp(th_target - pitch, -0.05 * dt, 0.05 * dt);
    const double rho = rho_top + (rho_bottom - rho_top) / (1.0 + std::exp(-(z - 20.0) / 3.0));
    const double temp = thermocline ? 16.0 - 11.0 / (1.0 + std::exp(-(z - 20.0) / 4.0)) : mi::kNaN;
    if (thermocline) s.temperature_degc.push_back(temp);
    s.time_s.push_back(t);
    s.pressure_pa.push_back(z * rho * mi::kGravity + noise(rng));
    s.pitch_rad.push_back(pitch);
    s.ballast_m3.push_back(ballast);
    s.density_kgm3.push_back(rho);
    s.speed_mps.push_back(std::hypot(u, w));
    // An independent integrator of the same force balance (explicit Euler, 20 sub-steps): the
    // glide relaxes with a time constant ~ m (1 + k) U / (2 D) ~ 10 s, so 50 ms steps are fine.
    for (int sub = 0; sub < 20; ++sub) {
      const double h = dt / 20.0;
      const double fb = mi::net_buoyancy(truth, z * rho * mi::kGravity, rho, ballast, temp);
      const double U2 = u * u + w * w;
      double fx = 0.0, fz = fb;
      if (U2 > 1e-12) {
        const double gamma = std::atan2(w, u);
        const double alpha = gamma - pitch;
        const double q = 0.5 * rho * truth.S * U2;
        const double lift = q * truth.lift_slope() * alpha;
        const double drag = q * (truth.C_D0 + truth.C_D1() * alpha * alpha);
        fx += -std::cos(gamma) * drag + std::sin(gamma) * lift;
        fz += -std::cos(gamma) * lift - std::sin(gamma) * drag;
      }
      const double c = std::cos(pitch), sn = std::sin(pitch);
      const double ax = (c * fx + sn * fz) / (truth.mass * (1.0 + truth.k1));
      const double az = (-sn * fx + c * fz) / (truth.mass * (1.0 + truth.k2));
      u += h * (c * ax - sn * az);
      w += h * (sn * ax + c * az);
      z -= h * w;
    }
    t += dt;
  }
  return s;
}

mi::FlightSeries load_comet() {
  std::ifstream f(kComet);
  if (!f) return {};
  const mi::CsvTable t = mi::parse_csv(f, kComet);
  mi::FlightSeries s;
  s.time_s = t.at("time_s", "comet");
  s.pressure_pa = t.at("pressure_pa", "comet");
  s.pitch_rad = t.at("pitch_corrected_rad", "comet");
  s.ballast_m3 = t.at("ballast_interp_cc", "comet");
  for (double& v : s.ballast_m3) v *= 1e-6;
  s.density_kgm3 = t.at("density_insitu_kgm3", "comet");
  s.speed_mps = t.at("speed_through_water_dvl_mps", "comet");
  return mi::clean_series(s);
}

}  // namespace

TEST(FlightModel, WingLiftSlopeAndInducedDragFromGeometry) {
  // Whicker & Fehlner with AR = 7, 43 deg sweep: a_w = 3.73/rad; C_D1 = a_w^2/(pi e AR) + 9.7 = 10.49,
  // the value Merckelbach et al. give for the Slocum (C_D1 = 10.5 in their example calibration).
  mi::FlightParams p;
  EXPECT_NEAR(p.a_w(), 3.734, 0.002);
  EXPECT_NEAR(p.C_D1(), 10.5, 0.02);
}

TEST(FlightModel, SteadyGlideBalancesForces) {
  mi::FlightParams p;
  for (double theta : {-0.6, -0.45, -0.3, 0.3, 0.45, 0.6}) {
    const double rho = 1010.0;
    const double fb = theta > 0 ? 2.0 : -2.0;  // N
    const mi::SteadyGlide g = mi::steady_glide(p, theta, fb, rho);
    ASSERT_TRUE(g.valid) << theta;
    double fx, fz;
    force_sum(p, g, theta, fb, rho, fx, fz);
    EXPECT_NEAR(fx, 0.0, 1e-9) << theta;
    EXPECT_NEAR(fz, 0.0, 1e-9) << theta;
    // The path is steeper than the hull: |gamma| > |theta|, alpha of the sign of theta.
    EXPECT_GT(g.alpha * theta, 0.0);
    EXPECT_NEAR(g.w, g.U * std::sin(theta + g.alpha), 1e-12);
  }
  // Heavy with the nose up, or a pitch too shallow to balance drag by lift: no glide.
  EXPECT_FALSE(mi::steady_glide(p, 0.4, -2.0, 1010.0).valid);
  EXPECT_FALSE(std::isfinite(mi::angle_of_attack(p, 0.02)));
}

TEST(FlightModel, DynamicModelSettlesOnTheSteadyGlide) {
  mi::FlightParams p;
  p.V_g = p.mass / 1008.0;
  mi::FlightSeries s;
  for (int k = 0; k < 600; ++k) {
    s.time_s.push_back(k);
    s.pressure_pa.push_back(2e5);
    s.pitch_rad.push_back(-0.45);
    s.ballast_m3.push_back(-200e-6);
    s.density_kgm3.push_back(1008.0);
    s.speed_mps.push_back(mi::kNaN);
  }
  s.pitch_rad[0] = 0.3;  // start from an unbalanced state: the restart's steady glide at +0.3 is invalid
  const auto dyn = mi::predict(p, s, mi::FlightModelKind::kDynamic);
  const mi::SteadyGlide g = mi::steady_glide(p, -0.45, mi::net_buoyancy(p, 2e5, 1008.0, -200e-6), 1008.0);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(dyn.w.back(), g.w, 1e-5);
  EXPECT_NEAR(dyn.U.back(), g.U, 1e-5);
}

TEST(FlightFit, RecoversKnownParametersFromSyntheticLog) {
  mi::FlightParams truth;
  truth.mass = 52.0;
  truth.V_g = 52.0 / 1006.5;
  truth.C_D0 = 0.21;
  truth.epsilon = 7e-10;
  const mi::FlightSeries s = mi::clean_series(synthetic_log(truth, 20.0, 7));
  const mi::FlightDerived d = mi::derive(s);
  mi::FlightParams start = truth;
  start.C_D0 = 0.15;
  start.V_g = 52.0 / 1006.5 - 30e-6;
  start.epsilon = 3e-10;
  mi::FlightFitOptions opt;
  opt.parameters = {"C_D0", "V_g", "epsilon"};
  const double split = mi::split_time_at_fraction(s, d, 0.5);
  const mi::FitReport r = mi::fit_flight_model(s, d, start, split, opt);
  EXPECT_TRUE(r.converged);
  for (const auto& [name, want, got] : {std::tuple{"C_D0", truth.C_D0, r.params.C_D0},
                                        std::tuple{"V_g", truth.V_g, r.params.V_g},
                                        std::tuple{"epsilon", truth.epsilon, r.params.epsilon}}) {
    // 4 standard errors, plus 1% for the synthetic log holding its inputs over each 1 s step
    // where the fit interpolates them linearly.
    const double se = r.standard_error.at(name);
    EXPECT_GT(se, 0.0) << name;
    EXPECT_LT(std::fabs(got - want), 4.0 * se + 1e-2 * std::fabs(want)) << name << " got " << got << " se " << se;
  }
  EXPECT_NEAR(r.params.C_D0, truth.C_D0, 0.01);
  EXPECT_NEAR(r.params.V_g, truth.V_g, 2e-6);  // 2 cc of 0.052 m^3
  // With the true model the speed through water is predicted to well under a cm/s.
  EXPECT_LT(r.U_validation.rms, 0.005);
}

// The hull's thermal expansion (alpha_T, as the Seaglider basestation's therm_expan): recovered from
// a log through a thermocline with the compressibility known; and with alpha_T left out, the
// compressibility absorbs it (cooling with depth looks like compression): what a fitted epsilon far
// above the hull's stands in for in stratified water.
TEST(FlightFit, RecoversHullThermalExpansionAndEpsilonAbsorbsItWhenLeftOut) {
  mi::FlightParams truth;
  truth.mass = 52.0;
  truth.V_g = 52.0 / 1006.5;
  truth.C_D0 = 0.21;
  truth.epsilon = 5e-10;
  truth.alpha_T = 4e-5;
  truth.T_ref = 10.0;
  const mi::FlightSeries s = mi::clean_series(synthetic_log(truth, 20.0, 11, true));
  const mi::FlightDerived d = mi::derive(s);
  mi::FlightParams start = truth;
  start.C_D0 = 0.15;
  start.V_g = truth.V_g - 30e-6;
  start.alpha_T = 0.0;
  mi::FlightFitOptions opt;
  opt.parameters = {"C_D0", "V_g", "alpha_T"};
  const double split = mi::split_time_at_fraction(s, d, 0.5);
  const mi::FitReport r = mi::fit_flight_model(s, d, start, split, opt);
  EXPECT_TRUE(r.converged);
  const double se = r.standard_error.at("alpha_T");
  EXPECT_LT(std::fabs(r.params.alpha_T - truth.alpha_T), 4.0 * se + 0.01 * truth.alpha_T)
      << r.params.alpha_T << " se " << se;
  EXPECT_LT(se, 0.25 * truth.alpha_T);
  // Without alpha_T: epsilon takes the cooling. 11 K of 4e-5 /K against ~4e5 Pa is ~1.1e-9 /Pa.
  mi::FlightParams start2 = start;
  start2.alpha_T = 0.0;
  opt.parameters = {"C_D0", "V_g", "epsilon"};
  const mi::FitReport r2 = mi::fit_flight_model(s, d, start2, split, opt);
  EXPECT_GT(r2.params.epsilon, truth.epsilon + 4.0 * r2.standard_error.at("epsilon")) << r2.params.epsilon;
  // The excess is the cooling per pascal over the yo, alpha_T dT/dP ~ 4e-5 * 11 K / (38 m of water),
  // to a factor of 2 (the thermocline is not linear in depth).
  const double per_pa = truth.alpha_T * 11.0 / (38.0 * 1006.5 * mi::kGravity);
  EXPECT_GT(r2.params.epsilon - truth.epsilon, 0.5 * per_pa) << r2.params.epsilon;
  EXPECT_LT(r2.params.epsilon - truth.epsilon, 2.0 * per_pa) << r2.params.epsilon;
  // And w alone can hardly tell the two apart through a monotone thermocline.
  EXPECT_LT(std::fabs(r2.w_validation.rms - r.w_validation.rms), 0.0005);
  std::printf("alpha_T fit %.3g +- %.2g; epsilon instead %.3g (truth %.3g, excess %.3g against %.3g); w val %.3f vs %.3f cm/s\n",
              r.params.alpha_T, se, r2.params.epsilon, truth.epsilon, r2.params.epsilon - truth.epsilon, per_pa,
              100 * r.w_validation.rms, 100 * r2.w_validation.rms);
}

TEST(FlightFit, CometValidatesAgainstDepthRateAndDvl) {
  const mi::FlightSeries s = load_comet();
  if (s.size() == 0) GTEST_SKIP() << "comet data not found at " << kComet;
  const mi::FlightDerived d = mi::derive(s);
  const double split = mi::split_time_at_fraction(s, d, 0.5);
  mi::FlightFitOptions opt;
  opt.parameters = {"C_D0", "V_g"};
  mi::FlightParams start;  // Slocum defaults of Merckelbach et al.; comet weighs ~70 kg
  start.mass = 70.0;
  start.V_g = 70.0 / 1005.5;
  const mi::FitReport r = mi::fit_flight_model(s, d, start, split, opt);
  ASSERT_GE(r.fit_cycles, 4);
  ASSERT_GE(r.validation_cycles, 4);
  // Physically plausible: C_D0 near 0.15 as Merckelbach et al. (2019) found for Slocums; the
  // vehicle within the pump's +-233 cc (0.23 kg) of neutral at the log's density.
  EXPECT_GT(r.params.C_D0, 0.10);
  EXPECT_LT(r.params.C_D0, 0.25);
  EXPECT_LT(std::fabs(1005.5 * r.params.V_g - r.params.mass), 0.233);
  // Skill on the held-back cycles: the w misfit is a small fraction of w itself and below a
  // constant-rate model's; U within 10% of the ~0.33 m/s glide speed of the DVL, bias < 1 cm/s.
  double w2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (r.validation_mask[i]) { w2 += d.w_meas[i] * d.w_meas[i]; ++n; }
  }
  const double w_rms = std::sqrt(w2 / static_cast<double>(n));
  EXPECT_LT(r.w_validation.rms, 0.2 * w_rms);
  EXPECT_LT(r.w_validation.rms, r.w_validation_no_skill.rms);
  EXPECT_LT(std::fabs(r.w_validation.bias), 0.005);
  EXPECT_GE(r.U_validation.n, 500u);
  EXPECT_LT(r.U_validation.rms, 0.033);
  EXPECT_LT(std::fabs(r.U_validation.bias), 0.01);
  // The steady-state model of the same fit misses the inflection transients: worse on both.
  mi::FlightFitOptions steady = opt;
  steady.model = mi::FlightModelKind::kSteady;
  const mi::FitReport rs = mi::fit_flight_model(s, d, start, split, steady);
  EXPECT_LT(r.w_validation.rms, rs.w_validation.rms);
  EXPECT_LT(r.U_validation.rms, rs.U_validation.rms);
}

TEST(FlightLog, RefusesBadInput) {
  std::istringstream empty("");
  EXPECT_THROW(mi::parse_csv(empty, "empty.csv"), std::runtime_error);
  std::istringstream header_only("time_s,pressure_pa\n");
  EXPECT_THROW(mi::parse_csv(header_only, "h.csv"), std::runtime_error);
  std::istringstream text("time_s,pressure_pa\n1,abc\n");
  try {
    mi::parse_csv(text, "t.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pressure_pa"), std::string::npos) << e.what();
  }
  std::istringstream ok("time_s,pressure_pa\n1,2\n");
  const mi::CsvTable t = mi::parse_csv(ok, "ok.csv");
  try {
    t.at("pitch_rad", "ok.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("column 'pitch_rad' missing"), std::string::npos) << e.what();
  }
  // A log that never dives.
  mi::FlightSeries flat;
  for (int k = 0; k < 100; ++k) {
    flat.time_s.push_back(k);
    flat.pressure_pa.push_back(5000.0);
    flat.pitch_rad.push_back(0.0);
    flat.ballast_m3.push_back(0.0);
    flat.density_kgm3.push_back(1025.0);
  }
  try {
    mi::clean_series(flat);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no dives"), std::string::npos) << e.what();
  }
  mi::FlightParams p;
  const mi::FlightSeries s = mi::clean_series(synthetic_log(p, 0.0, 1));
  const mi::FlightDerived d = mi::derive(s);
  mi::FlightFitOptions bad;
  bad.parameters = {"C_D0", "wingspan"};
  EXPECT_THROW(mi::fit_flight_model(s, d, p, mi::split_time_at_fraction(s, d, 0.5), bad), std::runtime_error);
  EXPECT_THROW(mi::split_time_at_fraction(s, d, 1.5), std::runtime_error);
}

TEST(Seawater, UnescoCheckValues) {
  // PSS-78: conductivity ratio 1 at 15 degC (IPTS-68), 0 dbar is S = 35 by definition.
  EXPECT_NEAR(mi::practical_salinity(4.2914, 15.0 / 1.00024, 0.0), 35.0, 1e-6);
  // UNESCO Tech. Pap. Mar. Sci. 44 check values of EOS-80 (t in IPTS-68, p in bar).
  EXPECT_NEAR(mi::density_eos80(0.0, 5.0 / 1.00024, 0.0), 999.96675, 1e-4);
  EXPECT_NEAR(mi::density_eos80(35.0, 5.0 / 1.00024, 0.0), 1027.67547, 1e-4);
  EXPECT_NEAR(mi::density_eos80(35.0, 25.0 / 1.00024, 1000e5), 1062.53817, 1e-4);
}

TEST(Seawater, CometDensityFromCtdMatchesTheAuthorsTeos10) {
  std::ifstream f(kComet);
  if (!f) GTEST_SKIP() << "comet data not found";
  const mi::CsvTable t = mi::parse_csv(f, kComet);
  const auto& P = t.at("pressure_pa", "comet");
  const auto& T = t.at("temperature_degc", "comet");
  const auto& C = t.at("conductivity_spm", "comet");
  const auto& rho = t.at("density_insitu_kgm3", "comet");
  // The author's TEOS-10 density with the Baltic absolute-salinity anomaly: EOS-80 differs from it by
  // a near-constant ~0.05 kg/m^3 (absorbed by V_g in a fit), not by the 1-3 kg/m^3 of the pycnocline.
  for (std::size_t i = 0; i < P.size(); i += 97) {
    const double r = mi::density_eos80(mi::practical_salinity(C[i], T[i], P[i]), T[i], P[i]);
    EXPECT_NEAR(r, rho[i], 0.1) << "row " << i;
  }
}

TEST(FlightFit, SeagliderCompressibilityMatchesItsBasestationCalibration) {
  // Another glider through the same code: Seaglider SG542, 14 dives to 1000 m. Its basestation's
  // regression gave abs_compress = 4.18e-6 per dbar (vehicle_parameters_from_files.json), i.e.
  // epsilon = 4.18e-10 /Pa; the hull compressibility is well identified by 1000 m dives.
  const std::string path =
      std::string(GLIDER_SOURCE_DIR) + "/../shared/data/real-glider/seaglider_sg542_2016_dives304-317.csv";
  std::ifstream f(path);
  if (!f) GTEST_SKIP() << "Seaglider data not found at " << path;
  const mi::CsvTable t = mi::parse_csv(f, path);
  mi::FlightSeries s;
  s.time_s = t.at("time_s", "sg542");
  s.pressure_pa = t.at("pressure_pa", "sg542");
  s.pitch_rad = t.at("pitch_rad", "sg542");
  s.ballast_m3 = t.at("vbd_cc", "sg542");
  for (double& v : s.ballast_m3) v *= 1e-6;
  s.density_kgm3 = t.at("density_insitu_kgm3", "sg542");
  s = mi::clean_series(s);
  const mi::FlightDerived d = mi::derive(s);
  mi::FlightParams start;
  start.mass = 53.125;  // sg_cal_mass
  start.V_g = 53.125 / 1028.7;
  mi::FlightFitOptions opt;
  opt.parameters = {"C_D0", "V_g", "epsilon"};
  opt.fit_min_depth_m = 20.0;
  const mi::FitReport r = mi::fit_flight_model(s, d, start, mi::split_time_at_fraction(s, d, 0.5), opt);
  EXPECT_NEAR(r.params.epsilon, 4.18e-10, 0.2 * 4.18e-10);
  EXPECT_LT(r.w_validation.rms, 0.5 * r.w_validation_no_skill.rms);
}
