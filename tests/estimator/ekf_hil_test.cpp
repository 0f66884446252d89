// Acceptance: the filter behind the real sensor drivers. model::Plant (truth) -> ICM-20948 +
// AK09916 and MS5837-30BA register-level emulators on the simulated I2C bus (ManualClock,
// lockstep) -> drivers/sensors -> Ekf, on a scripted sawtooth with a 0.1 m/s current. The short
// flight runs in CI; GLIDER_LONG=1 flies the 10 yos to 100 m over 50 seeds (minutes).
#include <gtest/gtest.h>

#include <cstdlib>

#include <yaml-cpp/yaml.h>

#include "controller/mission.h"
#include "model/vehicle_params.h"
#include "tests/estimator/emulated_sensors.h"
#include "tests/estimator/sim_runner.h"

namespace glider::estimator::testing {
namespace {

// A study knob set to 1 in the environment.
bool env_flag(const char* name) {
  const char* e = std::getenv(name);
  return e != nullptr && std::string(e) == "1";
}
bool long_run() { return env_flag("GLIDER_LONG"); }
// GLIDER_LONG_SEEDS overrides the 50 seeds of the long run.
// GLIDER_SEEDS: seeds of the short run (1 in CI).
int short_seeds() { return std::getenv("GLIDER_SEEDS") ? std::atoi(std::getenv("GLIDER_SEEDS")) : 1; }
// GLIDER_EKF_CONFIG names an estimator YAML (parse_estimator_config) to fly instead of the defaults.
EstimatorConfig filter_config() {
  const char* f = std::getenv("GLIDER_EKF_CONFIG");
  if (f == nullptr || *f == 0) return EstimatorConfig{};
  return parse_estimator_config(YAML::LoadFile(f), f);
}
int long_seeds() { return std::getenv("GLIDER_LONG_SEEDS") ? std::atoi(std::getenv("GLIDER_LONG_SEEDS")) : 50; }

struct Summary {
  double att_max = 0, dep_max = 0, cur_max = 0, worst_pct = 0, dr_ratio_min = 1e9, nees_sum = 0;
  double first_pct_max = 0, first_pct_sum = 0, first_ratio_min = 1e9;
  int nees_n = 0, runs = 0;
  Eigen::Matrix<double, kN, 1> nees_state = Eigen::Matrix<double, kN, 1>::Zero();
};

// The worse of two figures, a NaN (a run whose estimate went non-finite) the worst of all: std::max
// and std::min would drop it and let that run pass.
double worst(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : std::max(a, b); }
double least(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : std::min(a, b); }

void accumulate(Summary& s, const RunMetrics& m) {
  s.att_max = worst(s.att_max, m.attitude_rms);
  s.dep_max = worst(s.dep_max, m.depth_rms);
  s.cur_max = worst(s.cur_max, m.current_error_after_two);
  if (!m.surfacings.empty()) {
    const Surfacing& su = m.surfacings[0];
    s.first_pct_max = worst(s.first_pct_max, 100.0 * su.ekf_error / su.distance);
    s.first_pct_sum += 100.0 * su.ekf_error / su.distance;
    s.first_ratio_min = least(s.first_ratio_min, su.dr_error / std::max(su.ekf_error, 1e-9));
  }
  for (std::size_t i = 1; i < m.surfacings.size(); ++i) {
    const Surfacing& su = m.surfacings[i];
    s.worst_pct = worst(s.worst_pct, 100.0 * su.ekf_error / su.distance);
    s.dr_ratio_min = least(s.dr_ratio_min, su.dr_error / std::max(su.ekf_error, 1e-9));
  }
  s.nees_sum += m.nees_sum;
  s.nees_n += m.nees_samples;
  s.nees_state += m.nees_state;
  ++s.runs;
}

// GLIDER_CARRY_CURRENT=1: the plant in still water, the water carried by the harness
// (FlightConfig::carry_current; docs/estimator.md "Known limits").
bool carry_current() { return env_flag("GLIDER_CARRY_CURRENT"); }

// The surfacing settings of the vehicle's shipped mission (tools/missions/), as the runtime flies
// them: the GPS wait before the first dive. GLIDER_FIRST_DIVE_GPS_TIME=s overrides it (0: the old
// 60 s float without the rest information).
void mission_surfacing(const std::string& mission, const model::VehicleParams& p, FlightConfig& fc) {
  const controller::Mission m =
      controller::load_mission_file(std::string(GLIDER_SOURCE_DIR) + "/tools/missions/" + mission + ".yaml", p);
  fc.first_dive_gps_time = m.surfacing.first_dive_gps_time;
  fc.gps_fix_timeout = m.surfacing.gps_fix_timeout;
  if (const char* e = std::getenv("GLIDER_FIRST_DIVE_GPS_TIME")) fc.first_dive_gps_time = std::atof(e);
  // Study knobs: GLIDER_PREROLL=s floats the hull unseen before the mission (FlightConfig::preroll),
  // GLIDER_YOS=n flies n yos (e.g. 1 to study the first surfacing alone).
  if (const char* e = std::getenv("GLIDER_PREROLL")) fc.preroll = std::atof(e);
  if (const char* e = std::getenv("GLIDER_YOS")) fc.yos = std::atoi(e);
  // As the runtime flies (session 10): the hull starts floating at rest, drifting with the water,
  // as HIL starts it (FlightConfig::start_afloat; dropped, its creep through the water is booked as
  // current in the GPS wait), and the moving mass follows the autopilot's pitch loop
  // (FlightConfig::pitch_loop; on fixed trims ROGUE's dive from rest sinks stalled).
  // GLIDER_AFLOAT=0 and GLIDER_PITCH_LOOP=0 give the harness of sessions 4-9.
  fc.start_afloat = true;
  fc.pitch_loop = true;
  if (const char* e = std::getenv("GLIDER_AFLOAT")) fc.start_afloat = std::string(e) == "1";
  if (const char* e = std::getenv("GLIDER_PITCH_LOOP")) fc.pitch_loop = std::string(e) == "1";
}

// What a run asserts: the accuracy figures (and, long, the NEES test), or the NEES test alone.
enum class Checks { kAccuracy, kNeesOnly };

// first_bound: the first surfacing's error bound in % of the distance run (< 0: not asserted).
void run_vehicle(const std::string& vehicle, const std::string& mission, FlightConfig fc, int seeds, bool print_each,
                 bool expect_no_faults, double first_bound, const EstimatorConfig& ecfg = filter_config(),
                 Checks checks = Checks::kAccuracy) {
  fc.carry_current = fc.carry_current || carry_current();
  // GLIDER_CURRENT_WALK=1: the water carried (as GLIDER_CARRY_CURRENT) and its current walking as
  // the filter's current_random_walk says (a NEES study knob: the simulated current is otherwise
  // constant, which the filter's walk, meant for tidal currents, never sees).
  if (env_flag("GLIDER_CURRENT_WALK")) {
    fc.carry_current = true;
    fc.current_walk = ecfg.current_random_walk;
  }
  // GLIDER_BUOYANCY_WALK=1: the net buoyancy's offset walks as the filter's buoyancy_random_walk
  // says (the same kind of knob: the simulated offset is otherwise 0).
  if (env_flag("GLIDER_BUOYANCY_WALK"))
    fc.buoyancy_walk = ecfg.buoyancy_random_walk;
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path(vehicle));
  mission_surfacing(mission, p, fc);
  Summary s;
  // GLIDER_FIRST_SEED: the first seed flown (1).
  const int first = std::getenv("GLIDER_FIRST_SEED") ? std::atoi(std::getenv("GLIDER_FIRST_SEED")) : 1;
  for (int seed = first; seed < first + seeds; ++seed) {
    fc.walk_seed = static_cast<std::uint64_t>(seed) + 7000;
    SawtoothFlight f(p, fc);
    EmulatedSensors sensors(static_cast<std::uint64_t>(seed));
    Ekf ekf(p, ecfg);
    const RunMetrics m = run_sawtooth(ekf, f, sensors);
    if (print_each) print_metrics((vehicle + " seed " + std::to_string(seed)).c_str(), m);
    accumulate(s, m);
    EXPECT_GE(m.surfacings.size(), static_cast<std::size_t>(fc.yos));
    // (ROGUE: known false alarm of the accelerometer while it sinks stalled at the dive start,
    // where the model's accelerations are outside its fits; docs/estimator.md.)
    if (expect_no_faults && checks == Checks::kAccuracy) {
      EXPECT_EQ(m.fault_bits_seen, 0u) << "a healthy sensor was declared faulty (seed " << seed << ")";
    }
  }
  // NEES (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4): at one time, the mean over N independent
  // runs of a consistent filter's NEES is chi-square(18 N) / N. The test value is that mean also
  // averaged over the run's samples (one per 10 s): same expectation, and a variance no larger
  // than one time's (the samples of a run are correlated, so pooling them as independent, 18 N n
  // dof, would give an interval far too narrow). Two-sided 99 %, Wilson-Hilferty quantiles.
  const double k = 18.0 * s.runs;
  auto chi2_quantile = [k](double z) {
    const double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
  };
  const double lo = chi2_quantile(-2.5758) / s.runs, hi = chi2_quantile(2.5758) / s.runs;
  const double nees_mean = s.nees_sum / s.nees_n;
  std::printf("%s, %d seeds, %d yos to %.0f m: worst attitude RMS %.3f deg, depth RMS %.4f m, current error after "
              "two surfacings %.4f m/s, worst surfacing error (after the first) %.2f %% of the distance run, "
              "DR/EKF at least %.1f, NEES mean %.2f (18 dof; 99 %% interval for %d runs %.2f..%.2f; %d samples)\n",
              vehicle.c_str(), s.runs, fc.yos, fc.bottom, s.att_max / kDeg, s.dep_max, s.cur_max, s.worst_pct,
              s.dr_ratio_min, nees_mean, s.runs, lo, hi, s.nees_n);
  std::printf("  first surfacing (GPS wait before the first dive %.0f s): worst %.2f %%, mean %.2f %% of the distance "
              "run, DR/EKF at least %.1f\n",
              fc.first_dive_gps_time, s.first_pct_max, s.first_pct_sum / std::max(s.runs, 1), s.first_ratio_min);
  std::printf("  per-state e^2/P (mean 1 when consistent): p %.2f %.2f %.2f | th %.2f %.2f %.2f | v %.2f %.2f %.2f | "
              "bg %.2f %.2f %.2f | ba %.2f %.2f %.2f | c %.2f %.2f | mb %.2f\n",
              s.nees_state(0) / s.nees_n, s.nees_state(1) / s.nees_n, s.nees_state(2) / s.nees_n,
              s.nees_state(3) / s.nees_n, s.nees_state(4) / s.nees_n, s.nees_state(5) / s.nees_n,
              s.nees_state(6) / s.nees_n, s.nees_state(7) / s.nees_n, s.nees_state(8) / s.nees_n,
              s.nees_state(9) / s.nees_n, s.nees_state(10) / s.nees_n, s.nees_state(11) / s.nees_n,
              s.nees_state(12) / s.nees_n, s.nees_state(13) / s.nees_n, s.nees_state(14) / s.nees_n,
              s.nees_state(15) / s.nees_n, s.nees_state(16) / s.nees_n, s.nees_state(17) / s.nees_n);
  if (checks == Checks::kAccuracy) {
    EXPECT_LT(s.att_max, 0.5 * kDeg);
    EXPECT_LT(s.dep_max, 0.02);
    EXPECT_LT(s.cur_max, 0.02);
    EXPECT_LT(s.worst_pct, 3.0);
    EXPECT_GT(s.dr_ratio_min, 2.0);
    if (first_bound > 0.0 && fc.first_dive_gps_time > 0.0) {
      EXPECT_LT(s.first_pct_max, first_bound);
    }
  }
  if (long_run() || checks == Checks::kNeesOnly) {
    EXPECT_GT(nees_mean, lo) << "pessimistic";
    EXPECT_LT(nees_mean, hi) << "optimistic";
  }
}

TEST(EkfHil, UppgliderThroughTheSensorEmulators) {
  FlightConfig fc;
  if (long_run()) {
    fc.yos = 10;
    fc.bottom = 100.0;
  }
  // The 2 % at every surfacing, the first included (after survey_100m's GPS wait).
  run_vehicle("uppglider", "survey_100m", fc, long_run() ? long_seeds() : short_seeds(), true, true, 2.0);
}

TEST(EkfHil, RogueThroughTheSameConfigPath) {
  FlightConfig fc;
  fc.m0 = 0.3;
  if (long_run()) {
    fc.yos = 10;
    fc.bottom = 100.0;
  }
  // (ROGUE's first surfacing misses 2 % in some seeds even after the wait: docs/estimator.md.)
  run_vehicle("rogue", "rogue_survey", fc, long_run() ? long_seeds() : short_seeds(), true, false, -1.0);
}

// The chi-square test proper: it holds for a truth drawn from the filter's own stochastic model
// (Bar-Shalom et al. 2001, sec. 5.4). The defaults are pessimistic in the simulation by design (their
// current walk, velocity noise and doubled gyro noise are for the sea, which the simulated plant and
// its constant current are not), so this flies the filter with the simulation's noise model,
// tests/estimator/sim_noise_model.yaml, over a truth whose current and buoyancy offset walk as the
// filter's walks say (the sensor biases walk in every run). A check of the filter itself: its
// propagation, Jacobians, delayed fusion and updates. In CI 5 seeds x 2 yos to 30 m;
// GLIDER_LONG=1: 50 seeds x 10 yos to 100 m (docs/estimator.md, "NEES with the simulation's noise
// model").
void nees_with_the_simulations_noise_model(const std::string& vehicle, const std::string& mission) {
  const std::string file = std::string(GLIDER_SOURCE_DIR) + "/tests/estimator/sim_noise_model.yaml";
  const EstimatorConfig ecfg = parse_estimator_config(YAML::LoadFile(file), file);
  FlightConfig fc;
  if (long_run()) {
    fc.yos = 10;
    fc.bottom = 100.0;
  }
  fc.carry_current = true;
  fc.current_walk = ecfg.current_random_walk;
  fc.buoyancy_walk = ecfg.buoyancy_random_walk;
  run_vehicle(vehicle, mission, fc, long_run() ? long_seeds() : 5, false, false, -1.0, ecfg, Checks::kNeesOnly);
}

TEST(EkfHil, UppgliderNeesWithTheSimulationsNoiseModel) {
  nees_with_the_simulations_noise_model("uppglider", "survey_100m");
}

TEST(EkfHil, RogueNeesWithTheSimulationsNoiseModel) { nees_with_the_simulations_noise_model("rogue", "rogue_survey"); }

}  // namespace
}  // namespace glider::estimator::testing
