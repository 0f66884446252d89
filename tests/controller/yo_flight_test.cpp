// Closed loop on the model (no drivers): 10-yo missions fly their depth bands within 2 m, their
// glide angle within 2 deg and their heading within 5 deg (RMS after the first yo, the settling),
// in still water and in a 0.1 m/s cross current, on the UPPGlider and on ROGUE (issue 10).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "closed_loop.h"

namespace glider::controller {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Flight {
  sim::YoMetrics metrics;
  double max_depth = 0.0;
  double heading_drift_rms = 0.0;  // rad, psi minus the start heading (vehicles without a heading)
  MissionMode final_mode = MissionMode::kIdle;
  int events = 0;
  double t_end = 0.0;
};

Flight fly(const std::string& vehicle, const std::string& mission, const sim::ClosedLoopOptions& o,
           double settle) {
  const model::VehicleParams p = sim::vehicle(vehicle);
  const Mission m = load_mission_file(sim::mission_path(mission), p);
  sim::ClosedLoop cl(p, m, o);
  cl.command(OperatorCommandKind::kStartMission);
  EXPECT_TRUE(cl.run(30000, [](const sim::Sample& s) { return s.out.mission.mode == MissionMode::kComplete; }));
  Flight f;
  f.metrics = sim::evaluate(cl.samples, m.legs[0], m.legs[0].has_heading, 1, settle);
  double d2 = 0.0;
  int n = 0;
  for (const sim::Sample& s : cl.samples) {
    f.max_depth = std::max(f.max_depth, s.position.z());
    if (s.out.mission.mode != MissionMode::kDescend && s.out.mission.mode != MissionMode::kClimb) continue;
    d2 += sim::wrap(s.psi - o.start_heading) * sim::wrap(s.psi - o.start_heading);
    ++n;
  }
  f.heading_drift_rms = n ? std::sqrt(d2 / n) : 0.0;
  f.final_mode = cl.last.out.mission.mode;
  f.events = static_cast<int>(cl.events.size());
  f.t_end = cl.last.t;
  std::printf("%s %s current %.2f: yos %d, band error max %.2f m rms %.2f m, glide rms %.2f deg, heading rms %.2f deg, "
              "drift rms %.2f deg, max depth %.2f m, %.0f s\n",
              vehicle.c_str(), mission.c_str(), o.current_ned.norm(), f.metrics.yos, f.metrics.max_band_error(),
              f.metrics.band_rms(), f.metrics.glide_rms / kDeg, f.metrics.heading_rms / kDeg,
              f.heading_drift_rms / kDeg, f.max_depth, f.t_end);
  return f;
}

void expect_requirements(const Flight& f, double rated_depth) {
  EXPECT_EQ(f.final_mode, MissionMode::kComplete);
  EXPECT_EQ(f.metrics.yos, 10);
  EXPECT_EQ(f.metrics.bottom_error.size(), 9u);  // yos 2-10
  EXPECT_EQ(f.metrics.top_error.size(), 8u);     // tops of yos 2-9 (yo 10 ends by surfacing)
  EXPECT_LE(f.metrics.max_band_error(), 2.0);
  EXPECT_LE(f.metrics.glide_rms, 2.0 * kDeg);
  EXPECT_LE(f.metrics.heading_rms, 5.0 * kDeg);
  EXPECT_LT(f.max_depth, rated_depth);
  EXPECT_EQ(f.events, 0);  // the supervisor never tripped
}

// The UPPGlider's survey: bands 5-95 m, 25 deg, heading east (north-going current is across it).
TEST(YoFlight, UppgliderSurveyStillWater) {
  expect_requirements(fly("uppglider", "survey_100m", {}, 100.0), 100.0);
}

TEST(YoFlight, UppgliderSurveyCrossCurrent) {
  sim::ClosedLoopOptions o;
  o.current_ned = {0.1, 0.0, 0.0};
  expect_requirements(fly("uppglider", "survey_100m", o, 100.0), 100.0);
}

TEST(YoFlight, UppgliderSurveyWithNavigationNoise) {
  sim::ClosedLoopOptions o;
  o.current_ned = {0.1, 0.0, 0.0};
  o.noise_angle = 0.5 * kDeg;
  o.noise_depth = 0.05;
  o.noise_depth_rate = 0.01;
  o.noise_velocity = 0.01;
  expect_requirements(fly("uppglider", "survey_100m", o, 100.0), 100.0);
}

// Model error: the real vehicle is 50 g heavier and its trim lead 3 mm further forward than the
// vehicle file says. The buoyancy bias learnt at the inflections and the pitch integral take it up.
TEST(YoFlight, UppgliderSurveyWithModelError) {
  model::VehicleParams real = sim::vehicle("uppglider");
  real.displaced_mass -= 0.05;
  real.r_w.x() += 0.003;
  sim::ClosedLoopOptions o;
  o.current_ned = {0.1, 0.0, 0.0};
  o.plant_vehicle = &real;
  expect_requirements(fly("uppglider", "survey_100m", o, 100.0), 100.0);
}

// ROGUE in its 10 m tank (fresh water, its nominal density): bands 2-8 m at 35 deg. It has no
// rudder effect, so no heading is commanded: the heading must simply not wander (a cross current
// cannot turn it).
TEST(YoFlight, RogueSurveyStillWater) {
  sim::ClosedLoopOptions o;
  o.density = 1000.0;
  const Flight f = fly("rogue", "rogue_survey", o, 20.0);
  expect_requirements(f, 10.0);
  EXPECT_LE(f.heading_drift_rms, 5.0 * kDeg);
}

TEST(YoFlight, RogueSurveyCrossCurrent) {
  sim::ClosedLoopOptions o;
  o.density = 1000.0;
  o.current_ned = {0.0, 0.1, 0.0};  // across its northward heading
  const Flight f = fly("rogue", "rogue_survey", o, 20.0);
  expect_requirements(f, 10.0);
  EXPECT_LE(f.heading_drift_rms, 5.0 * kDeg);
}

}  // namespace
}  // namespace glider::controller
