// The shipped missions fly as their files say: the HIL demo starts by itself (autostart), floats
// for its GPS wait, flies three yos to ~30 m and surfaces inside 30 min simulated; the surface
// test waits for the GPS fix and its surface interval between legs; the Section 5 pattern turns
// onto each leg's heading.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "closed_loop.h"

namespace glider::controller {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(ShippedMissions, DemoStartsByItselfAndSurfacesWithin30Minutes) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  const Mission m = load_mission_file(sim::mission_path("demo"), p);
  sim::ClosedLoop cl(p, m);  // no start command: autostart
  // The estimator initialises for the first 20 s: the mission waits for it.
  cl.input_hook = [](double t, ControllerInput& in) { in.nav.valid = in.nav.healthy = t >= 20.0; };
  ASSERT_TRUE(cl.run(19.9));
  EXPECT_EQ(cl.last.out.mission.mode, MissionMode::kIdle);
  ASSERT_TRUE(cl.run(1800.0, [](const sim::Sample& s) { return s.out.mission.mode == MissionMode::kComplete; }));
  double max_depth = 0.0;
  for (const sim::Sample& s : cl.samples) max_depth = std::max(max_depth, s.position.z());
  std::printf("demo: complete at %.0f s, %d yos, max depth %.2f m, pump %.2f kg\n", cl.last.t, cl.last.out.mission.yo,
              max_depth, cl.last.out.mission.pump_volume_moved);
  EXPECT_EQ(cl.last.out.mission.mode, MissionMode::kComplete);
  EXPECT_LT(cl.last.t, 1800.0);
  EXPECT_NEAR(cl.last.t - cl.last.out.mission.elapsed, 20.0, 0.11);  // started when the estimate was
  EXPECT_EQ(cl.last.out.mission.yo, 3);
  EXPECT_NEAR(max_depth, 30.0, 2.0);
  EXPECT_LT(cl.last.position.z(), 1.0);
  EXPECT_TRUE(cl.events.empty());
}

TEST(ShippedMissions, SurfaceTestWaitsForTheFixAndTheInterval) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  const Mission m = load_mission_file(sim::mission_path("surface_test"), p);
  sim::ClosedLoop cl(p, m);
  // The GPS gets its fix only 150 s after the vehicle is up.
  double t_up = -1.0;
  cl.input_hook = [&](double t, ControllerInput& in) {
    const bool up = in.nav.position_ned.z() < 0.5;
    if (up && t_up < 0.0) t_up = t;
    if (!up) t_up = -1.0;
    in.status.gps_fix = up && t - t_up >= 150.0;
  };
  cl.command(OperatorCommandKind::kStartMission);
  ASSERT_TRUE(cl.run(3000.0, [](const sim::Sample& s) { return s.out.mission.mode == MissionMode::kComplete; }));
  // The surface period between the legs: from reaching the surfacing depth to the next descent.
  double arrive = -1.0, leave = -1.0;
  for (std::size_t i = 1; i < cl.samples.size(); ++i) {
    const MissionStatus& a = cl.samples[i - 1].out.mission;
    const MissionStatus& b = cl.samples[i].out.mission;
    if (!a.at_surface && b.at_surface && arrive < 0.0) arrive = cl.samples[i].t;
    if (a.mode == MissionMode::kSurface && b.mode == MissionMode::kDescend) leave = cl.samples[i].t;
  }
  std::printf("surface test: at the surface %.1f s, left %.1f s (%.1f s), complete %.0f s\n", arrive, leave,
              leave - arrive, cl.last.t);
  ASSERT_GE(arrive, 0.0);
  ASSERT_GE(leave, 0.0);
  // Leaves once the fix is in (150 s after the hull reached 0.5 m, after it crossed 1 m) and the
  // 120 s interval has passed: not before 150 s.
  EXPECT_GE(leave - arrive, 150.0);
  EXPECT_LE(leave - arrive, 150.0 + 60.0);
  EXPECT_EQ(cl.last.out.mission.mode, MissionMode::kComplete);
  EXPECT_EQ(cl.last.out.mission.yo, 2);
  EXPECT_TRUE(cl.events.empty());
}

TEST(ShippedMissions, PaperSection5PatternTurnsOntoEachHeading) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  const Mission m = load_mission_file(sim::mission_path("paper_section5"), p);
  sim::ClosedLoopOptions o;
  o.plant_dt = 0.01;  // its glides reach 0.67 m/s
  o.max_speed = 1.15;
  sim::ClosedLoop cl(p, m, o);
  cl.command(OperatorCommandKind::kStartMission);
  ASSERT_TRUE(cl.run(4000.0, [](const sim::Sample& s) { return s.out.mission.mode == MissionMode::kComplete; }));
  EXPECT_EQ(cl.last.out.mission.mode, MissionMode::kComplete);
  EXPECT_EQ(cl.last.out.mission.yo, 8);
  // At the end of each leg the heading is within 5 deg of the leg's.
  for (std::size_t i = 1; i < cl.samples.size(); ++i) {
    const MissionStatus& a = cl.samples[i - 1].out.mission;
    if (cl.samples[i].out.mission.leg != a.leg || (a.mode == MissionMode::kClimb && cl.samples[i].out.mission.mode ==
                                                                                        MissionMode::kSurface)) {
      const double want = m.legs[static_cast<std::size_t>(a.leg)].heading;
      const double err = sim::wrap(cl.samples[i - 1].psi - want);
      std::printf("leg %d ends at %.0f s: heading %.1f deg (want %.1f)\n", a.leg, cl.samples[i].t,
                  cl.samples[i - 1].psi / kDeg, want / kDeg);
      EXPECT_LT(std::abs(err), 5.0 * kDeg) << "leg " << a.leg;
    }
  }
  EXPECT_TRUE(cl.events.empty());
}

}  // namespace
}  // namespace glider::controller
