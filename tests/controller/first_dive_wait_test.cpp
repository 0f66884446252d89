// The GPS wait before the first dive (surfacing.first_dive_gps_time): the autopilot floats in
// surface trim until it has had that long of GPS fixes, says so in MissionStatus::first_dive_wait
// (the runtime tells the estimator, which learns the surface drift there), and then dives; a lost
// fix pauses the count; without any fix it goes after the fix timeout on top. Out of range refused.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "closed_loop.h"

namespace glider::controller {
namespace {

// survey_100m with its own wait (the shipped file's is 300 s) and fix timeout.
Mission survey(double wait, double timeout) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  Mission m = load_mission_file(sim::mission_path("survey_100m"), p);
  m.surfacing.first_dive_gps_time = wait;
  m.surfacing.gps_fix_timeout = timeout;
  return m;
}

// Times (s): at the surface (the closed loop launches heavy, at the dive's trim: it first comes up),
// the first tick in kDescend, the last with first_dive_wait; and the surface trim held meanwhile.
struct Wait {
  double arrive = -1.0, dive = -1.0, last_wait = -1.0;
  bool trim_held = true;
};

Wait fly(const Mission& m, const std::function<bool(double)>& fix_at) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  sim::ClosedLoop cl(p, m);
  cl.input_hook = [&](double t, ControllerInput& in) { in.status.gps_fix = fix_at(t); };
  cl.command(OperatorCommandKind::kStartMission);
  Wait w;
  EXPECT_TRUE(cl.run(2000.0, [&](const sim::Sample& s) {
    if (s.out.mission.at_surface && w.arrive < 0.0) w.arrive = s.t;
    if (s.out.mission.first_dive_wait) {
      w.last_wait = s.t;
      EXPECT_EQ(s.out.mission.mode, MissionMode::kSurface);
      w.trim_held = w.trim_held && s.out.setpoints.m_b == p.pump.m_b_min && s.out.setpoints.r_p1 == p.moving_mass.r_p1_min;
    }
    if (s.out.mission.mode == MissionMode::kDescend && w.dive < 0.0) w.dive = s.t;
    return w.dive >= 0.0;
  }));
  EXPECT_TRUE(cl.events.empty());
  return w;
}

// A fix once a second (the receiver's 1 Hz), on the whole seconds.
bool every_second(double t) { return std::fabs(t - std::round(t)) < 1e-6; }

TEST(FirstDiveWait, DivesAfterTheGpsTime) {
  const Wait w = fly(survey(120.0, 300.0), every_second);
  std::printf("wait 120 s, fixes at 1 Hz: at the surface %.2f s, last wait tick %.2f s, dive %.2f s\n", w.arrive,
              w.last_wait, w.dive);
  ASSERT_GT(w.arrive, 0.0);
  // The count runs from the first fix at the surface: 120 s of fix-to-fix intervals later it dives.
  EXPECT_NEAR(w.dive, std::ceil(w.arrive) + 120.0, 0.11);
  EXPECT_TRUE(w.trim_held);
  EXPECT_NEAR(w.last_wait, w.dive, 0.11);
}

TEST(FirstDiveWait, NoWaitDivesAtTheStart) {
  const Wait w = fly(survey(0.0, 300.0), every_second);
  EXPECT_LT(w.dive, 0.11);
  EXPECT_LT(w.last_wait, 0.0);
}

TEST(FirstDiveWait, ALostFixPausesTheCount) {
  // No fix between 30 s and 90 s: a gap over 5 s does not count.
  const Wait w = fly(survey(120.0, 300.0), [](double t) { return every_second(t) && (t < 30.0 || t >= 90.0); });
  ASSERT_LT(w.arrive, 29.0);
  EXPECT_NEAR(w.dive, std::ceil(w.arrive) + 120.0 + 61.0, 0.11);  // 29..90 s not counted
}

TEST(FirstDiveWait, WithoutAFixItGoesAfterTheTimeoutOnTop) {
  const Wait w = fly(survey(120.0, 200.0), [](double) { return false; });
  EXPECT_NEAR(w.dive, w.arrive + 320.0, 0.11);
}

TEST(FirstDiveWait, OutOfRangeRefused) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  std::string text;
  {
    std::ifstream f(sim::mission_path("survey_100m"));
    text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  const std::string key = "first_dive_gps_time: 300";
  ASSERT_NE(text.find(key), std::string::npos);
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find(key)), '\n');
  const std::string where = "m.yaml:" + std::to_string(line) + ": surfacing.first_dive_gps_time:";
  for (const char* bad : {"first_dive_gps_time: -1", "first_dive_gps_time: 3601", "first_dive_gps_time: soon"}) {
    std::string t = text;
    t.replace(t.find(key), key.size(), bad);
    try {
      parse_mission_yaml(t, "m.yaml", p);
      ADD_FAILURE() << bad << " was taken";
    } catch (const MissionError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace glider::controller
