// One closed-loop test per abort condition (issue 10): the condition is injected at a known time,
// the supervisor trips within its persistence (and not before), the event is logged, the abort
// takes the vehicle to the surface (also with the pump dead, and with the moving mass dead), and
// the latch holds until the vehicle is at the surface and the operator clears it.
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "closed_loop.h"

namespace glider::controller {
namespace {

constexpr double kTick = 0.1;  // s, the controller period of the harness

const model::VehicleParams& upp() {
  static const model::VehicleParams p = sim::vehicle("uppglider");
  return p;
}

// Yos between 5 and 40 m; every limit far away unless a test brings one in.
std::string mission_text(const std::string& abort_overrides = "") {
  std::string limits =
      "  max_depth: 45\n  max_dive_time: 5000\n  max_mission_time: 10000\n  stall_time: 60\n"
      "  min_battery_voltage: 13\n  max_loop_overruns: 10\n  operator_link_timeout: 0\n";
  // Override "key: value" lines.
  std::size_t pos = 0;
  while (pos < abort_overrides.size()) {
    const std::size_t end = abort_overrides.find('\n', pos);
    const std::string line = abort_overrides.substr(pos, end - pos);
    const std::string key = line.substr(0, line.find(':'));
    const std::size_t at = limits.find("  " + key + ":");
    if (at != std::string::npos) {
      limits.replace(at, limits.find('\n', at) - at, "  " + line);
    } else {
      limits += "  " + line + "\n";
    }
    pos = end == std::string::npos ? abort_overrides.size() : end + 1;
  }
  return "name: abort_test\nabort:\n" + limits +
         "legs:\n  - {dive_depth: 40, climb_depth: 5, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 0, yos: 3}\n";
}

struct AbortRun {
  double t_onset = -1.0;  // s: when the injected condition began to hold
  double t_trip = -1.0;   // s: the aborting event
  double t_surface = -1.0;  // s: the vehicle (truth) shallower than the surfacing depth after the trip
  SupervisorEvent event;  // the aborting event
  ControllerOutput at_surface;
  bool drop_weight_released = false;  // the plant's
  double depth_end = 0.0;  // m, truth at the end of the run
  double max_speed = 0.0;  // m/s through the water
};

// With the pump dead the abort drops the weight, and a vehicle that was light already comes up
// fast (the UPPGlider up to ~1.4 m/s): a finer plant step keeps RK4 stable at that speed.
sim::ClosedLoopOptions fast_ascent() {
  sim::ClosedLoopOptions o;
  o.plant_dt = 0.005;
  o.max_speed = 1.6;
  return o;
}

// Flies the mission with `inject` (returns true while the condition holds; it may edit the input),
// until the abort and then until the vehicle is at the surface.
AbortRun run_abort(const std::string& text, const std::function<bool(double, ControllerInput&)>& inject,
                   sim::ClosedLoop::CommandHook command_hook = nullptr, double t_max = 4000.0,
                   bool drop_weight_fires = true, const sim::ClosedLoopOptions& options = {}) {
  const Mission m = parse_mission_yaml(text, "abort_test.yaml", upp());
  sim::ClosedLoop cl(upp(), m, options);
  AbortRun r;
  cl.record = false;
  cl.drop_weight_fires = drop_weight_fires;
  cl.input_hook = [&](double t, ControllerInput& in) {
    if (inject(t, in) && r.t_onset < 0.0) r.t_onset = t;
  };
  cl.command_hook = std::move(command_hook);
  cl.command(OperatorCommandKind::kStartMission);
  EXPECT_TRUE(cl.run(t_max, [&](const sim::Sample& s) {
    for (int i = 0; i < s.out.n_events; ++i) {
      const SupervisorEvent& e = s.out.events[static_cast<std::size_t>(i)];
      if (e.aborting && r.t_trip < 0.0) {
        r.t_trip = s.t;
        r.event = e;
      }
    }
    if (r.t_trip >= 0.0 && s.position.z() < m.surfacing.depth) {
      r.t_surface = s.t;
      r.at_surface = s.out;
      return true;
    }
    return false;
  }));
  r.drop_weight_released = cl.plant().drop_weight_released();
  r.max_speed = cl.max_speed_seen;
  r.depth_end = cl.last.position.z();
  std::printf("onset %.1f s, trip %.1f s (%s), surface %.1f s\n", r.t_onset, r.t_trip, to_string(r.event.condition),
              r.t_surface);
  return r;
}

void expect_abort(const AbortRun& r, AbortCondition c, double persistence) {
  ASSERT_GE(r.t_onset, 0.0) << "the condition was never injected";
  ASSERT_GE(r.t_trip, 0.0) << "no abort";
  EXPECT_EQ(r.event.condition, c) << to_string(r.event.condition);
  EXPECT_TRUE(r.event.tripped);
  EXPECT_TRUE(r.event.aborting);
  // Within its persistence: not before it, and at the first tick after it.
  EXPECT_GE(r.t_trip - r.t_onset, persistence - 1e-6);
  EXPECT_LE(r.t_trip - r.t_onset, persistence + kTick + 1e-6);
  ASSERT_GE(r.t_surface, 0.0) << "the vehicle did not reach the surface";
  EXPECT_LT(r.t_surface - r.t_trip, 900.0);
  EXPECT_EQ(r.at_surface.mission.mode, MissionMode::kAbort);
  EXPECT_TRUE(r.at_surface.aborted);
  EXPECT_EQ(r.at_surface.abort_reason, c);
  EXPECT_TRUE(r.at_surface.setpoints.emergency_surface);
  EXPECT_DOUBLE_EQ(r.at_surface.setpoints.delta_r, 0.0);
}

// Injected from t0 on.
std::function<bool(double, ControllerInput&)> from(double t0, std::function<void(ControllerInput&)> f) {
  return [t0, f](double t, ControllerInput& in) {
    if (t < t0) return false;
    f(in);
    return true;
  };
}

TEST(Supervisor, DepthOverMax) {
  // The estimate reads 10 m shallow: the controller flies to 50 m; the pressure sensor sees 45 m.
  const AbortRun r = run_abort(mission_text(), [](double, ControllerInput& in) {
    in.nav.position_ned.z() -= 10.0;
    return in.status.depth_measured > 45.0;
  });
  expect_abort(r, AbortCondition::kDepthOverMax, 2.0);
  EXPECT_TRUE(r.event.uses_pump);
  EXPECT_TRUE(r.event.uses_moving_mass);
  EXPECT_DOUBLE_EQ(r.at_surface.setpoints.m_b, upp().pump.m_b_min);
  EXPECT_DOUBLE_EQ(r.at_surface.setpoints.r_p1, upp().moving_mass.r_p1_min);
}

TEST(Supervisor, DiveTimeOverMax) {
  // Submerged from the start (1 m is the surfacing depth).
  const AbortRun r = run_abort(mission_text("max_dive_time: 200"),
                               [](double, ControllerInput& in) { return in.status.depth_measured >= 1.0; });
  expect_abort(r, AbortCondition::kDiveTimeOverMax, 200.0);
}

TEST(Supervisor, MissionTimeOverMax) {
  const AbortRun r = run_abort(mission_text("max_mission_time: 250"), [](double, ControllerInput&) { return true; });
  expect_abort(r, AbortCondition::kMissionTimeOverMax, 250.0);
}

TEST(Supervisor, StalledOnTheBottom) {
  // A seabed at 30 m: while the vehicle is heavy it sits there (the dive band reaches 40 m).
  double t_bed = -1.0;
  const Mission m = parse_mission_yaml(mission_text(), "abort_test.yaml", upp());
  sim::ClosedLoop cl(upp(), m);
  cl.record = false;
  double t_trip = -1.0, t_surface = -1.0;
  SupervisorEvent ev;
  cl.command(OperatorCommandKind::kStartMission);
  ASSERT_TRUE(cl.run(3000.0, [&](const sim::Sample& s) {
    model::State st = cl.plant().state();
    if (st.position.z() >= 30.0 && cl.plant().net_buoyancy() > 0.0) {
      if (t_bed < 0.0) t_bed = s.t;
      st.position.z() = 30.0;
      st.v.setZero();
      st.omega.setZero();
      cl.plant().set_state(st);
    }
    for (int i = 0; i < s.out.n_events; ++i)
      if (s.out.events[static_cast<std::size_t>(i)].aborting && t_trip < 0.0) {
        t_trip = s.t;
        ev = s.out.events[static_cast<std::size_t>(i)];
      }
    if (t_trip >= 0.0 && s.position.z() < 1.0) t_surface = s.t;
    return t_surface >= 0.0;
  }));
  std::printf("bed %.1f s, trip %.1f s, surface %.1f s\n", t_bed, t_trip, t_surface);
  ASSERT_GE(t_bed, 0.0);
  EXPECT_EQ(ev.condition, AbortCondition::kStalled);
  // stall_time (60 s) after the depth last moved by 1 m, which was at most ~10 s before the bed.
  EXPECT_GE(t_trip - t_bed, 60.0 - 10.0);
  EXPECT_LE(t_trip - t_bed, 60.0 + kTick + 1e-6);
  EXPECT_GE(t_surface, 0.0);
}

TEST(Supervisor, Leak) {
  const AbortRun r = run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.leak = true; }));
  expect_abort(r, AbortCondition::kLeak, 1.0);
}

TEST(Supervisor, PressureStale) {
  const AbortRun r =
      run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.pressure_stale = true; }));
  expect_abort(r, AbortCondition::kPressureStale, 5.0);
}

TEST(Supervisor, PressureInvalid) {
  const AbortRun r =
      run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.depth_measured_valid = false; }));
  expect_abort(r, AbortCondition::kPressureStale, 5.0);
}

TEST(Supervisor, ImuStale) {
  const AbortRun r = run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.imu_stale = true; }));
  expect_abort(r, AbortCondition::kImuStale, 5.0);
}

TEST(Supervisor, EstimatorUnhealthy) {
  const AbortRun r = run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.nav.healthy = false; }));
  expect_abort(r, AbortCondition::kEstimatorUnhealthy, 30.0);
}

TEST(Supervisor, RudderFault) {
  const AbortRun r = run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.actuators.rudder.ok = false; }));
  expect_abort(r, AbortCondition::kActuatorFault, 5.0);
  EXPECT_TRUE(r.event.uses_pump);
  EXPECT_TRUE(r.event.uses_moving_mass);
}

TEST(Supervisor, BatteryLow) {
  const AbortRun r =
      run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.battery_voltage = 12.0; }));
  expect_abort(r, AbortCondition::kBatteryLow, 10.0);
}

TEST(Supervisor, LoopOverrunsInARow) {
  const AbortRun r =
      run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.loop_overruns_in_row = 10; }));
  expect_abort(r, AbortCondition::kLoopOverruns, 0.0);
}

TEST(Supervisor, OperatorLinkSilent) {
  // The mission demands a link every 300 s; nothing is heard after t = 100 s.
  const AbortRun r = run_abort(mission_text("operator_link_timeout: 300"), [](double t, ControllerInput& in) {
    in.status.operator_link_age_us = t < 100.0 ? 0 : static_cast<std::int64_t>(std::llround((t - 100.0) * 1e6));
    return t > 400.0 + 1e-9;  // silent past its limit from here
  });
  expect_abort(r, AbortCondition::kOperatorLinkSilent, 0.0);
}

TEST(Supervisor, OperatorAbort) {
  bool sent = false;
  const AbortRun r = run_abort(mission_text(), [&](double t, ControllerInput& in) {
    if (t >= 300.0 && !sent) {
      in.command.kind = OperatorCommandKind::kAbort;
      sent = true;
    }
    return sent;
  });
  expect_abort(r, AbortCondition::kOperatorAbort, 0.0);
}

TEST(Supervisor, Watchdog) {
  const AbortRun r =
      run_abort(mission_text(), from(300.0, [](ControllerInput& in) { in.status.watchdog_abort = true; }));
  expect_abort(r, AbortCondition::kWatchdog, 0.0);
}

// The pump dies in a climb (the vehicle light): the abort uses the moving mass alone and says so.
TEST(Supervisor, PumpDeadUsesTheMovingMass) {
  double stuck = 0.0;
  bool dead = false;
  const AbortRun r = run_abort(
      mission_text(),
      [&](double t, ControllerInput& in) {
        if (!dead && t > 300.0 && in.nav.depth_rate < -0.1) dead = true;  // climbing
        if (dead) in.actuators.ballast_pump.ok = false;
        return dead;
      },
      [&](double, model::ActuatorCommands& cmd) {
        if (!dead) {
          stuck = cmd.m_b;
        } else {
          cmd.m_b = stuck;
        }
      },
      4000.0, true, fast_ascent());
  std::printf("max speed %.2f m/s\n", r.max_speed);
  expect_abort(r, AbortCondition::kActuatorFault, 5.0);
  EXPECT_FALSE(r.event.uses_pump);
  EXPECT_TRUE(r.event.uses_moving_mass);
  EXPECT_DOUBLE_EQ(r.at_surface.setpoints.r_p1, upp().moving_mass.r_p1_min);
}

// The pump dies in a dive with the vehicle heavy: the moving mass alone cannot lift it, so the
// abort also drops the weight (the power node's burn wire), and the vehicle surfaces. With the
// weight held on (a failed burn wire) the same run never comes up: the weight is what saves it.
TEST(Supervisor, PumpDeadWhileHeavyDropsTheWeightAndSurfaces) {
  auto run = [](bool fires) {
    double stuck = 0.0;
    bool dead = false;
    return run_abort(
        mission_text(),
        [&](double t, ControllerInput& in) {
          if (!dead && t > 300.0 && in.nav.depth_rate > 0.1 && in.nav.position_ned.z() > 20.0) dead = true;  // diving
          if (dead) in.actuators.ballast_pump.ok = false;
          return dead;
        },
        [&](double, model::ActuatorCommands& cmd) {
          if (!dead) {
            stuck = cmd.m_b;
          } else {
            cmd.m_b = stuck;
            EXPECT_GT(stuck, 0.05);  // it really was stuck heavy
          }
        },
        4000.0, fires, fast_ascent());
  };
  const AbortRun r = run(true);
  expect_abort(r, AbortCondition::kActuatorFault, 5.0);
  EXPECT_FALSE(r.event.uses_pump);
  EXPECT_TRUE(r.at_surface.setpoints.drop_weight);
  EXPECT_TRUE(r.drop_weight_released);
  std::printf("max speed %.2f m/s\n", r.max_speed);
  const AbortRun held = run(false);
  EXPECT_LT(held.t_surface, 0.0) << "without the drop weight the heavy vehicle surfaced anyway";
  EXPECT_GT(held.depth_end, 40.0);
  std::printf("weight held on: %.1f m deep after 4000 s\n", held.depth_end);
}

// The moving mass dies in a dive (forward, nose down): the abort uses the pump alone.
TEST(Supervisor, MovingMassDeadUsesThePump) {
  double stuck = 0.0;
  bool dead = false;
  const AbortRun r = run_abort(
      mission_text(),
      [&](double t, ControllerInput& in) {
        if (!dead && t > 100.0 && in.nav.depth_rate > 0.1) dead = true;  // diving
        if (dead) in.actuators.moving_mass.ok = false;
        return dead;
      },
      [&](double, model::ActuatorCommands& cmd) {
        if (!dead) {
          stuck = cmd.r_p1;
        } else {
          cmd.r_p1 = stuck;
        }
      });
  expect_abort(r, AbortCondition::kActuatorFault, 5.0);
  EXPECT_TRUE(r.event.uses_pump);
  EXPECT_FALSE(r.event.uses_moving_mass);
  EXPECT_DOUBLE_EQ(r.at_surface.setpoints.m_b, upp().pump.m_b_min);
  EXPECT_GT(stuck, 0.05);  // it really was stuck forward (nose down)
}

// The latch: a clear under water is ignored; at the surface with the condition gone it clears (and
// logs it), with the condition still holding it is refused.
TEST(Supervisor, AbortLatchesUntilSurfacedAndCleared) {
  const Mission m = parse_mission_yaml(mission_text(), "abort_test.yaml", upp());
  sim::ClosedLoop cl(upp(), m);
  bool leak = false;
  cl.input_hook = [&](double, ControllerInput& in) { in.status.leak = leak; };
  cl.command(OperatorCommandKind::kStartMission);
  ASSERT_TRUE(cl.run(200.0));
  leak = true;
  ASSERT_TRUE(cl.run(210.0));
  ASSERT_TRUE(cl.last.out.aborted);
  leak = false;  // the leak sensor dries: the condition clears, the abort stays latched
  ASSERT_TRUE(cl.run(215.0));
  cl.command(OperatorCommandKind::kClearAbort);  // under water: ignored
  ASSERT_TRUE(cl.run(216.0));
  EXPECT_TRUE(cl.last.out.aborted);
  EXPECT_EQ(cl.last.out.mission.mode, MissionMode::kAbort);
  ASSERT_TRUE(cl.run(2000.0, [](const sim::Sample& s) { return s.position.z() < 0.5; }));
  leak = true;  // at the surface, the leak again: the clear is refused
  ASSERT_TRUE(cl.run(cl.last.t + 5.0));
  cl.command(OperatorCommandKind::kClearAbort);
  ASSERT_TRUE(cl.run(cl.last.t + 1.0));
  EXPECT_TRUE(cl.last.out.aborted);
  leak = false;
  ASSERT_TRUE(cl.run(cl.last.t + 1.0));
  const std::size_t before = cl.events.size();
  cl.command(OperatorCommandKind::kClearAbort);
  ASSERT_TRUE(cl.run(cl.last.t + 1.0));
  EXPECT_FALSE(cl.last.out.aborted);
  EXPECT_EQ(cl.last.out.mission.mode, MissionMode::kIdle);
  bool cleared = false;
  for (std::size_t i = before; i < cl.events.size(); ++i) cleared = cleared || cl.events[i].abort_cleared;
  EXPECT_TRUE(cleared);
  // Trips and clears of the leak were all logged: trip, clear, trip, clear.
  int leak_events = 0;
  for (const SupervisorEvent& e : cl.events) leak_events += e.condition == AbortCondition::kLeak && !e.abort_cleared;
  EXPECT_EQ(leak_events, 4);
}

}  // namespace
}  // namespace glider::controller
