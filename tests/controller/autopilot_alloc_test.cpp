// Autopilot::step() allocates nothing, throws nothing, and is deterministic (the replay needs the
// same outputs bit for bit from the same inputs). Allocations are counted by a replacement global
// operator new around a whole mission, aborts and bad inputs included.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "closed_loop.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// The replacement pair is matched (new is malloc, delete is free); GCC's heuristic cannot see it
// (-Wmismatched-new-delete at -O1, e.g. the sanitizer build).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace glider::controller {
namespace {

// The inputs of a closed-loop run (waypoint legs, aborts, bad values): recorded once.
std::vector<ControllerInput> recorded_inputs(const model::VehicleParams& p, const Mission& m) {
  sim::ClosedLoopOptions o;
  o.current_ned = {0.05, 0.1, 0.0};
  sim::ClosedLoop cl(p, m, o);
  std::vector<ControllerInput> inputs;
  inputs.reserve(40000);
  cl.record = false;
  cl.input_hook = [&](double t, ControllerInput& in) {
    if (t > 1500.0 && t < 1510.0) in.status.leak = true;  // an abort and its events
    if (t > 1200.0 && t < 1201.0) in.nav.euler.z() = std::numeric_limits<double>::quiet_NaN();
    if (t > 1300.0 && t < 1301.0) in.actuators.ballast_pump.valid = false;
    inputs.push_back(in);
  };
  cl.command(OperatorCommandKind::kStartMission);
  EXPECT_TRUE(cl.run(2500.0));
  return inputs;
}

bool same(const ControllerOutput& a, const ControllerOutput& b) {
  // Bitwise over the fields (the struct has padding: compare member by member).
  auto eq = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  bool ok = eq(a.setpoints.r_p1, b.setpoints.r_p1) && eq(a.setpoints.m_b, b.setpoints.m_b) &&
            eq(a.setpoints.delta_r, b.setpoints.delta_r) && a.setpoints.emergency_surface == b.setpoints.emergency_surface &&
            a.mission.mode == b.mission.mode && a.mission.leg == b.mission.leg && a.mission.yo == b.mission.yo &&
            eq(a.mission.target_heading, b.mission.target_heading) &&
            eq(a.mission.pump_volume_moved, b.mission.pump_volume_moved) && a.aborted == b.aborted &&
            a.abort_reason == b.abort_reason && a.n_events == b.n_events;
  for (int i = 0; ok && i < a.n_events; ++i)
    ok = a.events[static_cast<std::size_t>(i)].condition == b.events[static_cast<std::size_t>(i)].condition &&
         a.events[static_cast<std::size_t>(i)].utime == b.events[static_cast<std::size_t>(i)].utime;
  return ok;
}

TEST(AutopilotStep, TheCounterCounts) {
  g_allocations = 0;
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(10);
  g_counting = false;
  delete v;
  EXPECT_EQ(g_allocations.load(), 2);  // the vector and its buffer
}

TEST(AutopilotStep, AllocatesNothingAndIsDeterministic) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  const Mission m = load_mission_file(sim::mission_path("waypoint_box"), p);
  const std::vector<ControllerInput> inputs = recorded_inputs(p, m);
  ASSERT_GT(inputs.size(), 20000u);

  Autopilot a(p, m);
  Autopilot b(p, m);
  std::vector<ControllerOutput> out_a(inputs.size());
  g_allocations = 0;
  g_counting = true;
  bool aborted = false;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    out_a[i] = a.step(inputs[i]);
    aborted = aborted || out_a[i].aborted;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(aborted);  // the run went through the abort path too
  for (std::size_t i = 0; i < inputs.size(); ++i) ASSERT_TRUE(same(out_a[i], b.step(inputs[i]))) << "tick " << i;
}

TEST(AutopilotStep, SurvivesGarbageInputs) {
  const model::VehicleParams p = sim::vehicle("uppglider");
  const Mission m = load_mission_file(sim::mission_path("survey_100m"), p);
  Autopilot a(p, m);
  ControllerInput in;
  in.command.kind = OperatorCommandKind::kStartMission;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 2000; ++k) {
    in.utime = (k % 7 == 3) ? in.utime - 5000000 : in.utime + 100000;  // time going back too
    in.nav.valid = in.nav.healthy = k % 3 != 0;
    in.nav.position_ned = {nan, inf, (k % 5) * 30.0};
    in.nav.euler = {inf, nan, -inf};
    in.nav.depth_rate = k % 2 ? nan : 1e300;
    in.nav.water_density = k % 4 ? -1.0 : nan;
    in.actuators.ballast_pump = {nan, true, true};
    in.actuators.moving_mass = {inf, true, k % 2 == 0};
    in.status.depth_measured = k % 2 ? nan : 1e9;
    in.status.depth_measured_valid = k % 3 == 0;
    in.command.kind = static_cast<OperatorCommandKind>(k % 6);
    const ControllerOutput out = a.step(in);
    // Setpoints always inside the travel (or the held position of a dead actuator, here inf).
    EXPECT_TRUE(std::isfinite(out.setpoints.m_b) || !in.actuators.ballast_pump.ok);
    EXPECT_TRUE(std::isfinite(out.setpoints.delta_r));
    EXPECT_LE(std::abs(out.setpoints.delta_r), p.rudder.limit + 1e-12);
    if (std::isfinite(out.setpoints.m_b)) {
      EXPECT_GE(out.setpoints.m_b, p.pump.m_b_min - 1e-12);
      EXPECT_LE(out.setpoints.m_b, p.pump.m_b_max + 1e-12);
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace glider::controller
