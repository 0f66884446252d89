// The waypoint box (tools/missions/waypoint_box.yaml, 200 m legs) in a 0.1 m/s current: the
// vehicle passes within 10 % of the leg length (20 m) of each waypoint and ends within it of the
// last, steering against NavState::current_ne (issue 10). The current correction keeps the track
// closer to the straight legs than plain pursuit of the bearing does.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "closed_loop.h"

namespace glider::controller {
namespace {

struct BoxRun {
  std::vector<double> closest;  // m, per waypoint
  double end_distance = 0.0;    // m, from the last waypoint at the end
  double max_cross_track = 0.0; // m, from the straight leg being flown
  MissionMode final_mode = MissionMode::kIdle;
  int final_waypoint = 0;
};

std::string file_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

BoxRun fly_box(const Eigen::Vector2d& current, bool correction) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  std::string text = file_text(sim::mission_path("waypoint_box"));
  if (!correction) text.replace(text.find("current_correction: true"), 24, "current_correction: false");
  const Mission m = parse_mission_yaml(text, "waypoint_box.yaml", p);
  sim::ClosedLoopOptions o;
  o.current_ned = {current.x(), current.y(), 0.0};
  sim::ClosedLoop cl(p, m, o);
  cl.command(OperatorCommandKind::kStartMission);
  EXPECT_TRUE(cl.run(8000.0, [](const sim::Sample& s) { return s.out.mission.mode == MissionMode::kComplete; }));
  const std::vector<Waypoint>& wp = m.legs[0].waypoints;
  BoxRun r;
  r.closest.assign(wp.size(), 1e9);
  for (const sim::Sample& s : cl.samples) {
    const Eigen::Vector2d pos = s.position.head<2>();
    // Waypoint k counts from when it is the one flown to (the last one is the start point).
    for (std::size_t k = 0; k < wp.size(); ++k)
      if (static_cast<std::size_t>(s.out.mission.waypoint) >= k || s.out.mission.mode == MissionMode::kSurface ||
          s.out.mission.mode == MissionMode::kComplete)
        r.closest[k] = std::min(r.closest[k], (wp[k].north_east - pos).norm());
    if (s.out.mission.mode != MissionMode::kDescend && s.out.mission.mode != MissionMode::kClimb) continue;
    const int k = s.out.mission.waypoint;
    const Eigen::Vector2d a = k == 0 ? Eigen::Vector2d::Zero() : wp[static_cast<std::size_t>(k - 1)].north_east;
    const Eigen::Vector2d b = wp[static_cast<std::size_t>(k)].north_east;
    const Eigen::Vector2d d = (b - a).normalized();
    const double along = (pos - a).dot(d);
    // Away from the corners (the turn itself is not a track error).
    if (along > 40.0 && along < (b - a).norm() - 10.0)
      r.max_cross_track = std::max(r.max_cross_track, std::abs(d.x() * (pos - a).y() - d.y() * (pos - a).x()));
  }
  r.end_distance = (wp.back().north_east - cl.last.position.head<2>()).norm();
  r.final_mode = cl.last.out.mission.mode;
  r.final_waypoint = cl.last.out.mission.waypoint;
  std::printf("current (%.2f, %.2f) m/s, correction %s: closest %.1f %.1f %.1f %.1f m, end %.1f m, max cross-track %.1f m,"
              " %.0f s\n",
              current.x(), current.y(), correction ? "on" : "off", r.closest[0], r.closest[1], r.closest[2],
              r.closest[3], r.end_distance, r.max_cross_track, cl.last.t);
  return r;
}

void expect_box(const BoxRun& r) {
  const double tolerance = 0.1 * 200.0;  // 10 % of the leg length
  EXPECT_EQ(r.final_mode, MissionMode::kComplete);
  EXPECT_EQ(r.final_waypoint, 3);
  for (double d : r.closest) EXPECT_LE(d, tolerance);
  EXPECT_LE(r.end_distance, tolerance);
}

TEST(WaypointBox, StillWater) { expect_box(fly_box({0.0, 0.0}, true)); }

TEST(WaypointBox, EastwardCurrent) {
  const BoxRun on = fly_box({0.0, 0.1}, true);
  expect_box(on);
  const BoxRun off = fly_box({0.0, 0.1}, false);
  EXPECT_LT(on.max_cross_track, off.max_cross_track);
}

TEST(WaypointBox, NorthwardCurrent) {
  const BoxRun on = fly_box({0.1, 0.0}, true);
  expect_box(on);
  const BoxRun off = fly_box({0.1, 0.0}, false);
  EXPECT_LT(on.max_cross_track, off.max_cross_track);
}

}  // namespace
}  // namespace glider::controller
