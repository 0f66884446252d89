// ROGUE's first dive from true rest (issue 9; docs/estimator.md "First surfacing", session 6): the
// hull sinks stalled until its flow attaches at about 0.9 m, where the surge jumps from 0.08 to
// 0.25 m/s in a second. The glider model cannot time that; the filter flies the accelerometer
// through the stall (EstimatorConfig::stall_inertial). Through the sensor emulators, the harness
// started at the floating equilibrium (FlightConfig::preroll). GLIDER_STALL_INERTIAL=0 flies the
// old mode, which loses seeds 3-5 here (a study knob, not on in CI).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "estimator/ekf.h"
#include "tests/estimator/emulated_sensors.h"
#include "tests/estimator/sim_runner.h"

namespace glider::estimator::testing {
namespace {

// GLIDER_INERTIAL_MAX_TIME=s overrides EstimatorConfig::inertial_max_time (a study knob too).
EstimatorConfig stall_config() {
  EstimatorConfig c;
  if (const char* e = std::getenv("GLIDER_STALL_INERTIAL")) c.stall_inertial = std::string(e) != "0";
  if (const char* e = std::getenv("GLIDER_INERTIAL_MAX_TIME")) c.inertial_max_time = std::atof(e);
  return c;
}

FlightConfig from_rest() {
  FlightConfig fc;
  fc.m0 = 0.3;
  fc.bottom = 30.0;
  fc.yos = 1;
  fc.preroll = 600.0;
  fc.first_dive_gps_time = 300.0;  // tools/missions/rogue_survey.yaml
  return fc;
}

TEST(EkfStall, RogueFirstDiveFromTrueRestKeepsTheFilter) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("rogue"));
  for (int seed = 3; seed <= 5; ++seed) {
    const FlightConfig fc = from_rest();
    SawtoothFlight f(p, fc);
    EmulatedSensors sensors(static_cast<std::uint64_t>(seed));
    Ekf ekf(p, stall_config());
    const RunMetrics m = run_sawtooth(ekf, f, sensors);
    print_metrics(("rogue from rest, seed " + std::to_string(seed)).c_str(), m);
    ASSERT_EQ(m.surfacings.size(), 1u);
    EXPECT_TRUE(m.always_healthy_after_init) << "seed " << seed;
    EXPECT_EQ(m.fault_bits_seen, 0u) << "seed " << seed;
    EXPECT_LT(m.surfacings[0].ekf_error, 0.02 * m.surfacings[0].distance) << "seed " << seed;
    EXPECT_LT(m.depth_rms, 0.02) << "seed " << seed;
  }
}

// The same first dive to 30 m, from the CI harness's start (dropped, no preroll) after a 600 s GPS wait.
FlightConfig after_a_long_wait() {
  FlightConfig fc = from_rest();
  fc.preroll = 0.0;
  fc.first_dive_gps_time = 600.0;
  return fc;
}

// The inertial mode is bounded in time (EstimatorConfig::inertial_max_time). Found with a 600 s GPS
// wait, seed 29, the CI harness's start (session 7): the hull's flow attached at 0.6 m while the
// filter, its pitch 0.3 deg off in the pitch-over, integrated the surge down instead of up; its own
// velocity then looked stalled, which kept the mode on, and the unaided velocity ran away (sway 7
// m/s in 150 s, the state non-finite at 775 s). Bounded at 10 or 20 s the model takes over too late
// (lost: 105 % of the distance); at 3 or 5 s it holds (1.35-1.40 %); unbounded, or without the
// mode, lost. The three seeds from rest above fly it for 2.3-2.4 s. (Since the surface damps the
// floating hull's pitching, session 9, this seed holds unbounded too; the runaway of an unbounded
// mode is flown in the test below.)
TEST(EkfStall, InertialModeIsBoundedInTime) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("rogue"));
  SawtoothFlight f(p, after_a_long_wait());
  EmulatedSensors sensors(29);
  const EstimatorConfig c = stall_config();
  Ekf ekf(p, c);
  const RunMetrics m = run_sawtooth(ekf, f, sensors);
  print_metrics("rogue, 600 s wait, seed 29", m);
  ASSERT_EQ(m.surfacings.size(), 1u);
  EXPECT_TRUE(m.always_healthy_after_init);
  EXPECT_EQ(m.fault_bits_seen, 0u);
  EXPECT_LT(m.surfacings[0].ekf_error, 0.02 * m.surfacings[0].distance);
  EXPECT_LT(m.depth_rms, 0.02);
  EXPECT_GT(m.inertial_time, 0.0);  // the stall was flown on the accelerometer, for a while
}

// A filter driven far outside the model's fits publishes no NaN: the step is undone, counted and
// unhealthy (EstimatorHealth::numeric_failures), and the supervisor acts on that. The run: ROGUE
// afloat in its climb trim (level, FlightConfig::start_afloat), whose dive sinks level, stalled,
// flown with the inertial mode unbounded (session 6's): seed 12's velocity runs away under water
// (13 m/s at the surfacing) and at the surface the state goes non-finite (v_dot inf - inf). (Session 7 found the same with seed 29 of the dropped
// start; since the surface damps the floating hull's pitching, that run holds.)
TEST(EkfStall, ADivergedFilterPublishesNoNaNAndStartsAgainAfloat) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("rogue"));
  FlightConfig fc = after_a_long_wait();
  fc.start_afloat = true;
  fc.surface_time = 180.0;  // afloat after the dive longer than reinit_after
  SawtoothFlight f(p, fc);
  EmulatedSensors sensors(12);
  EstimatorConfig c;
  c.inertial_max_time = 3600.0;  // the unbounded mode of session 6
  Ekf ekf(p, c);
  EstimatorInput in;
  bool all_finite_out = true, unhealthy_seen = false;
  bool dived = false;  // until it is back at the surface
  while (sensors.tick(f, in)) {
    dived = dived || f.phase() != Phase::kSurface;
    if (dived && f.phase() == Phase::kSurface) break;
    ekf.step(in);
    const Estimate& e = ekf.estimate();
    if (!e.initialised) continue;
    all_finite_out = all_finite_out && e.position_ned.allFinite() && e.velocity_body.allFinite() &&
                     e.attitude.coeffs().allFinite() && e.current_ne.allFinite() && std::isfinite(e.buoyancy_offset);
    unhealthy_seen = unhealthy_seen || !ekf.health().healthy;
  }
  std::printf("run away under water: %u numeric failures undone, unhealthy seen %d, |v| %.1f m/s\n",
              ekf.health().numeric_failures, unhealthy_seen, ekf.estimate().velocity_body.norm());
  EXPECT_TRUE(all_finite_out);
  EXPECT_TRUE(unhealthy_seen);
  EXPECT_FALSE(ekf.health().healthy);
  EXPECT_EQ(ekf.health().reinitialisations, 0u);  // under water it stays as it is

  // Afloat again (the flight climbs back and floats 180 s with GPS), the filter starts again from
  // its sensors (EstimatorConfig::reinit_after) and is healthy and where the fixes say.
  double pos_err = NAN, att_err = NAN;
  bool healthy_end = false;
  while (sensors.tick(f, in)) {
    ekf.step(in);
    const Estimate& e = ekf.estimate();
    all_finite_out = all_finite_out && e.position_ned.allFinite() && e.attitude.coeffs().allFinite();
    healthy_end = ekf.health().healthy;
    pos_err = (e.position_ned.head<2>() - f.position().head<2>()).norm();
    att_err = Eigen::AngleAxisd(e.attitude.conjugate() * f.truth_nav().q).angle();
  }
  std::printf("afloat again at %.0f s: %u numeric failures undone, %u re-initialisation(s), healthy %d, position error "
              "%.2f m, attitude error %.2f deg\n",
              f.time(), ekf.health().numeric_failures, ekf.health().reinitialisations, healthy_end, pos_err, att_err / kDeg);
  EXPECT_GT(ekf.health().numeric_failures, 0u);  // it did go non-finite (else this test tests nothing)
  EXPECT_EQ(ekf.health().reinitialisations, 1u);
  EXPECT_TRUE(healthy_end);
  EXPECT_TRUE(all_finite_out);
  EXPECT_LT(pos_err, 10.0);
  EXPECT_LT(att_err, 2.0 * kDeg);
}

// In the stall the accelerometer is the velocity's input and is not gated; a spike there must not
// reach the velocity (EstimatorConfig::inertial_max_accel): the step flies the model and the spike
// is fused, and rejected, as a measurement.
// Largest velocity error (m/s) from the first dive start to 400 s, with `spikes` samples of +20
// m/s^2 surge while the hull sinks stalled at 0.6-0.85 m (seed 3, ROGUE from rest).
double max_velocity_error_with_spikes(int spikes, int* spiked, bool* healthy) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("rogue"));
  SawtoothFlight f(p, from_rest());
  EmulatedSensors sensors(3);
  Ekf ekf(p, stall_config());
  EstimatorInput in;
  *spiked = 0;
  double max_v_err = 0.0;
  while (f.time() < 400.0 && sensors.tick(f, in)) {
    const double z = f.plant().state().position.z();
    if (f.phase() == Phase::kDive && z > 0.6 && z < 0.85 && in.imu_new && *spiked < spikes) {
      in.imu.specific_force.x() += 20.0;
      ++*spiked;
    }
    ekf.step(in);
    const Estimate& e = ekf.estimate();
    if (f.phase() == Phase::kDive && e.initialised)
      max_v_err = std::max(max_v_err, (e.velocity_body - f.truth_nav().v).norm());
  }
  *healthy = ekf.health().healthy;
  return max_v_err;
}

TEST(EkfStall, AccelerometerSpikeInTheStallDoesNotKickTheVelocity) {
  int n0 = 0, n5 = 0;
  bool h0 = false, h5 = false;
  const double clean = max_velocity_error_with_spikes(0, &n0, &h0);
  const double spiked = max_velocity_error_with_spikes(5, &n5, &h5);
  std::printf("accelerometer spike in the stall: %d samples; max velocity error in the dive to 400 s %.4f m/s "
              "without, %.4f m/s with\n", n5, clean, spiked);
  EXPECT_EQ(n5, 5);
  // 20 m/s^2 for 5 samples taken as the input would add metres per second.
  EXPECT_LT(spiked, clean + 0.01);
  EXPECT_TRUE(h0);
  EXPECT_TRUE(h5);
}

}  // namespace
}  // namespace glider::estimator::testing
