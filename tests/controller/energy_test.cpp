// Energy per yo (pump volume, moving-mass travel, rudder travel) of the autopilot against a
// bang-bang baseline that only switches full dive / full climb at the bands, in the same run
// (vehicle, water, mission, start, heading law). Goal (issue 10): at least 30 % less pump volume at
// the same band error. The baseline is flown twice: switching at the band edges, and switching early
// by its own measured overshoot (so that it turns at the band edges like the autopilot).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "closed_loop.h"
#include "controller/control_laws.h"

namespace glider::controller {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// Full ballast flies faster than the autopilot's glides: RK4 at 0.01 s is stable to 1.19 m/s
// (docs/simulation.md). Both runs use it.
constexpr double kPlantDt = 0.01;
constexpr double kMaxSpeed = 1.15;

struct PerYo {
  double pump = 0.0;     // kg of ballast moved
  double mass = 0.0;     // m of moving-mass travel
  double rudder = 0.0;   // rad of rudder travel
  double band_rms = 0.0; // m
  double band_max = 0.0; // m
  double mean_bottom = 0.0, mean_top = 0.0;  // m, signed overshoots
  double seconds = 0.0;  // s per yo
};

// Per yo over yos 2-9 (from the first to the ninth top turn): actuator travel from the truth.
PerYo per_yo(const std::vector<sim::Sample>& s, const Leg& leg) {
  std::vector<std::size_t> tops;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i - 1].out.mission.mode == MissionMode::kClimb && s[i].out.mission.mode == MissionMode::kDescend)
      tops.push_back(i);
  PerYo r;
  EXPECT_GE(tops.size(), 9u);
  if (tops.size() < 9) return r;
  const std::size_t a = tops[0], b = tops[8];
  for (std::size_t i = a + 1; i <= b; ++i) {
    r.pump += std::abs(s[i].m_b - s[i - 1].m_b);
    r.mass += std::abs(s[i].r_p1 - s[i - 1].r_p1);
    r.rudder += std::abs(s[i].delta_r - s[i - 1].delta_r);
  }
  const double n = 8.0;
  r.pump /= n;
  r.mass /= n;
  r.rudder /= n;
  r.seconds = (s[b].t - s[a].t) / n;
  const std::vector<sim::Sample> window(s.begin() + static_cast<long>(a) - 1, s.begin() + static_cast<long>(b) + 2);
  const sim::YoMetrics m = sim::evaluate(window, leg, true, 0);
  r.band_rms = m.band_rms();
  r.band_max = m.max_band_error();
  for (double e : m.bottom_error) r.mean_bottom += e / m.bottom_error.size();
  for (double e : m.top_error) r.mean_top += e / std::max<std::size_t>(m.top_error.size(), 1);
  return r;
}

void print(const char* name, const PerYo& r) {
  std::printf("%-34s pump %.3f kg (%.2f L) | moving mass %.3f m | rudder %.1f deg | band rms %.2f m max %.2f m | "
              "%.0f s per yo\n",
              name, r.pump, r.pump / 1.025, r.mass, r.rudder / kDeg, r.band_rms, r.band_max, r.seconds);
}

// The baseline: full dive (m_b_max, r_p1_max) until dive_depth - early_bottom, then full climb
// (m_b_min, r_p1_min) until climb_depth + early_top; the autopilot's heading law and schedule.
std::vector<sim::Sample> bang_bang(const model::VehicleParams& p, const Mission& m, double early_bottom,
                                   double early_top) {
  const Leg& leg = m.legs[0];
  model::Environment env;
  env.set_density(1025.0);
  model::IntegratorSettings settings;
  settings.dt_max = kPlantDt;
  settings.max_speed = kMaxSpeed;
  model::Plant plant(p, env, settings);
  model::State s0;
  s0.position = {0.0, 0.0, 1.0};
  s0.r_p = {p.moving_mass.r_p1_max, p.moving_mass.r_p2, p.moving_mass.r_p3};
  s0.m_b = p.pump.m_b_max;
  plant.set_state(s0);
  HeadingControl heading(p);
  bool descending = true;
  int tops = 0;
  std::vector<sim::Sample> out;
  model::ActuatorCommands cmd{p.moving_mass.r_p1_max, p.pump.m_b_max, 0.0};
  while (tops < 10 && plant.time() < 20000.0) {
    const model::State& s = plant.state();
    const Eigen::Vector3d e = model::euler_from_quaternion(s.attitude);
    const double z = s.position.z();
    if (descending && z >= leg.dive_depth - early_bottom) descending = false;
    if (!descending && z <= leg.climb_depth + early_top) {
      descending = true;
      ++tops;
    }
    cmd.m_b = descending ? p.pump.m_b_max : p.pump.m_b_min;
    cmd.r_p1 = descending ? p.moving_mass.r_p1_max : p.moving_mass.r_p1_min;
    const double w = (s.attitude * s.v).z();
    const bool steady = descending ? (e.y() < -5.0 * kDeg && w > 0.02) : (e.y() > 5.0 * kDeg && w < -0.02);
    const double psi_dot = (s.omega.y() * std::sin(e.x()) + s.omega.z() * std::cos(e.x())) / std::cos(e.y());
    const double b = descending ? leg.dive.turn_rate_per_rudder : leg.climb.turn_rate_per_rudder;
    cmd.delta_r = steady ? heading.step(leg.heading, e.z(), psi_dot, b, 0.1) : heading.hold(0.1);
    sim::Sample smp;
    smp.t = plant.time();
    smp.position = s.position;
    smp.theta = e.y();
    smp.psi = e.z();
    smp.r_p1 = s.r_p.x();
    smp.m_b = s.m_b;
    smp.delta_r = s.delta_r;
    const Eigen::Vector3d v = s.attitude * s.v;
    smp.xi = std::atan2(-v.z(), std::hypot(v.x(), v.y()));
    smp.out.mission.mode = descending ? MissionMode::kDescend : MissionMode::kClimb;
    smp.out.mission.target_heading = leg.heading;
    out.push_back(smp);
    for (int k = 0; k < 10; ++k) {
      const model::StepStatus st = plant.step(kPlantDt, cmd);
      EXPECT_EQ(st, model::StepStatus::kOk);
      if (st != model::StepStatus::kOk) return out;
    }
  }
  return out;
}

TEST(Energy, AutopilotAgainstBangBang) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  const Mission m = load_mission_file(sim::mission_path("survey_100m"), p);
  const Leg& leg = m.legs[0];

  sim::ClosedLoopOptions o;
  o.plant_dt = kPlantDt;
  o.max_speed = kMaxSpeed;
  sim::ClosedLoop cl(p, m, o);
  cl.command(OperatorCommandKind::kStartMission);
  ASSERT_TRUE(cl.run(20000.0, [](const sim::Sample& s) { return s.out.mission.mode == MissionMode::kComplete; }));
  const PerYo ours = per_yo(cl.samples, leg);
  // The autopilot's own counters (from the actuator feedback) agree with the truth over the run.
  double pump_truth = 0.0;
  for (std::size_t i = 1; i < cl.samples.size(); ++i) pump_truth += std::abs(cl.samples[i].m_b - cl.samples[i - 1].m_b);
  EXPECT_NEAR(cl.last.out.mission.pump_volume_moved, pump_truth, 0.01 * pump_truth + 1e-3);

  const PerYo at_bands = per_yo(bang_bang(p, m, 0.0, 0.0), leg);
  const PerYo tuned = per_yo(bang_bang(p, m, at_bands.mean_bottom, at_bands.mean_top), leg);
  print("autopilot", ours);
  print("bang-bang, switching at the bands", at_bands);
  print("bang-bang, switching early", tuned);

  // The tuned baseline turns at the band edges about as well as the autopilot (same band error).
  EXPECT_LE(tuned.band_rms, 2.0);
  // Goal: >= 30 % less pump volume per yo than the baseline at the same band error.
  EXPECT_LE(ours.pump, 0.7 * tuned.pump);
  EXPECT_LE(ours.pump, 0.7 * at_bands.pump);
  EXPECT_LE(ours.band_max, 2.0);
  // No chatter: the moving mass travels little more than its two inflection moves per yo.
  EXPECT_LE(ours.mass, 1.2 * 2.0 * std::abs(leg.dive.r_p1 - leg.climb.r_p1));
}

}  // namespace
}  // namespace glider::controller
