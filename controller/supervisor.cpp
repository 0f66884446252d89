#include "controller/supervisor.h"

#include <algorithm>
#include <cmath>

namespace glider::controller {
namespace {
constexpr double kNoDepth = -1e9;
}

const char* to_string(AbortCondition c) {
  switch (c) {
    case AbortCondition::kNone: return "none";
    case AbortCondition::kDepthOverMax: return "depth_over_max";
    case AbortCondition::kDiveTimeOverMax: return "dive_time_over_max";
    case AbortCondition::kMissionTimeOverMax: return "mission_time_over_max";
    case AbortCondition::kStalled: return "stalled";
    case AbortCondition::kLeak: return "leak";
    case AbortCondition::kPressureStale: return "pressure_stale";
    case AbortCondition::kImuStale: return "imu_stale";
    case AbortCondition::kEstimatorUnhealthy: return "estimator_unhealthy";
    case AbortCondition::kActuatorFault: return "actuator_fault";
    case AbortCondition::kBatteryLow: return "battery_low";
    case AbortCondition::kLoopOverruns: return "loop_overruns";
    case AbortCondition::kOperatorLinkSilent: return "operator_link_silent";
    case AbortCondition::kOperatorAbort: return "operator_abort";
    case AbortCondition::kWatchdog: return "watchdog";
    case AbortCondition::kCount: break;
  }
  return "unknown";
}

Supervisor::Supervisor(const model::VehicleParams& vehicle, const Mission& mission) : vehicle_(&vehicle) {
  set_mission(mission);
}

void Supervisor::set_mission(const Mission& mission) {
  limits_ = mission.abort;
  surface_depth_ = mission.surfacing.depth;
}

void Supervisor::emit(ControllerOutput& out, const SupervisorEvent& e) const {
  if (out.n_events < kMaxEventsPerTick) {
    out.events[static_cast<std::size_t>(out.n_events++)] = e;
  } else {
    ++out.events_dropped;
  }
}

void Supervisor::check(AbortCondition c, bool holds, double persistence_s, const ControllerInput& in,
                       ControllerOutput& out) {
  ConditionState& s = state_[static_cast<int>(c)];
  if (!holds) {
    s.since_utime = -1;
    if (s.active) {
      s.active = false;
      SupervisorEvent e;
      e.utime = in.utime;
      e.condition = c;
      e.tripped = false;
      e.uses_pump = uses_pump_;
      e.uses_moving_mass = uses_moving_mass_;
      emit(out, e);
    }
    return;
  }
  if (s.since_utime < 0) s.since_utime = in.utime;
  if (s.active) return;
  if (static_cast<double>(in.utime - s.since_utime) * 1e-6 + 1e-9 < persistence_s) return;
  s.active = true;
  SupervisorEvent e;
  e.utime = in.utime;
  e.condition = c;
  e.tripped = true;
  e.uses_pump = uses_pump_;
  e.uses_moving_mass = uses_moving_mass_;
  if (!aborted_) {
    aborted_ = true;
    reason_ = c;
    e.aborting = true;
  }
  emit(out, e);
}

void Supervisor::step(const ControllerInput& in, const SupervisorContext& ctx, ControllerOutput& out) {
  const VehicleStatus& st = in.status;
  const ActuatorsFeedback& fb = in.actuators;
  uses_pump_ = fb.ballast_pump.ok;
  uses_moving_mass_ = fb.moving_mass.ok;

  // Depth: the pressure sensor is independent of the estimator; the estimate stands in for it.
  if (st.depth_measured_valid && std::isfinite(st.depth_measured)) {
    depth_ = st.depth_measured;
  } else if (in.nav.valid && std::isfinite(in.nav.position_ned.z())) {
    depth_ = in.nav.position_ned.z();
  } else {
    depth_ = kNoDepth;
  }
  const bool have_depth = depth_ > kNoDepth;
  surfaced_ = have_depth && depth_ < surface_depth_;
  if (!have_depth || surfaced_) {
    submerged_since_ = -1;
  } else if (submerged_since_ < 0) {
    submerged_since_ = in.utime;
  }

  if (in.command.kind == OperatorCommandKind::kAbort) operator_abort_ = true;

  // Stall: depth changes by less than stall_depth_change within stall_time while it should move.
  bool stalled = false;
  if (ctx.should_move && have_depth) {
    if (stall_ref_utime_ < 0 || std::abs(depth_ - stall_ref_depth_) >= limits_.stall_depth_change) {
      stall_ref_utime_ = in.utime;
      stall_ref_depth_ = depth_;
    }
    stalled = static_cast<double>(in.utime - stall_ref_utime_) * 1e-6 >= limits_.stall_time;
  } else {
    stall_ref_utime_ = -1;
  }

  const double dive_time = submerged_since_ < 0 ? 0.0 : static_cast<double>(in.utime - submerged_since_) * 1e-6;
  const double mission_time =
      ctx.mission_running ? static_cast<double>(in.utime - ctx.mission_start_utime) * 1e-6 : 0.0;
  const bool actuator_fault = !fb.moving_mass.ok || !fb.ballast_pump.ok || !fb.rudder.ok;
  bool link_silent = false;
  if (ctx.mission_running && limits_.operator_link_timeout > 0.0) {
    const double age = st.operator_link_age_us < 0 ? mission_time : static_cast<double>(st.operator_link_age_us) * 1e-6;
    link_silent = age > limits_.operator_link_timeout;
  }

  check(AbortCondition::kDepthOverMax, have_depth && depth_ > limits_.max_depth, limits_.depth_persistence, in, out);
  check(AbortCondition::kDiveTimeOverMax, dive_time > limits_.max_dive_time, 0.0, in, out);
  check(AbortCondition::kMissionTimeOverMax, mission_time > limits_.max_mission_time, 0.0, in, out);
  check(AbortCondition::kStalled, stalled, 0.0, in, out);  // the window is its persistence
  check(AbortCondition::kLeak, st.leak, limits_.leak_persistence, in, out);
  check(AbortCondition::kPressureStale, st.pressure_stale || st.pressure_faulty || !st.depth_measured_valid,
        limits_.sensor_stale_persistence, in, out);
  check(AbortCondition::kImuStale, st.imu_stale || st.imu_faulty, limits_.sensor_stale_persistence, in, out);
  check(AbortCondition::kEstimatorUnhealthy, !in.nav.valid || !in.nav.healthy, limits_.estimator_persistence, in, out);
  check(AbortCondition::kActuatorFault, actuator_fault, limits_.actuator_persistence, in, out);
  check(AbortCondition::kBatteryLow, st.battery_valid && st.battery_voltage < limits_.min_battery_voltage,
        limits_.battery_persistence, in, out);
  check(AbortCondition::kLoopOverruns,
        st.loop_overruns_in_row >= static_cast<std::uint32_t>(limits_.max_loop_overruns), 0.0, in, out);
  check(AbortCondition::kOperatorLinkSilent, link_silent, 0.0, in, out);
  check(AbortCondition::kOperatorAbort, operator_abort_, 0.0, in, out);
  check(AbortCondition::kWatchdog, st.watchdog_abort, 0.0, in, out);

  // The latch: cleared only at the surface, by the operator, with nothing holding any more.
  if (aborted_ && in.command.kind == OperatorCommandKind::kClearAbort && surfaced_) {
    operator_abort_ = false;
    state_[static_cast<int>(AbortCondition::kOperatorAbort)].active = false;
    state_[static_cast<int>(AbortCondition::kOperatorAbort)].since_utime = -1;
    bool any = false;
    for (const ConditionState& s : state_) any = any || s.active;
    if (!any) {
      SupervisorEvent e;
      e.utime = in.utime;
      e.condition = reason_;
      e.tripped = false;
      e.abort_cleared = true;
      e.uses_pump = uses_pump_;
      e.uses_moving_mass = uses_moving_mass_;
      emit(out, e);
      aborted_ = false;
      reason_ = AbortCondition::kNone;
    }
  }
  out.aborted = aborted_;
  out.abort_reason = reason_;
}

ActuatorSetpoints Supervisor::abort_setpoints(const ActuatorsFeedback& fb) const {
  ActuatorSetpoints sp;
  const model::VehicleParams& p = *vehicle_;
  // A dead actuator is held where it is (commanding it cannot help; it must not surprise it when
  // it comes back).
  auto held = [](const ActuatorFeedback& a, double lo, double hi, double abort_value) {
    if (a.ok || !a.valid || !std::isfinite(a.position)) return abort_value;
    return std::clamp(a.position, lo, hi);
  };
  sp.m_b = held(fb.ballast_pump, p.pump.m_b_min, p.pump.m_b_max, p.pump.m_b_min);
  sp.r_p1 = held(fb.moving_mass, p.moving_mass.r_p1_min, p.moving_mass.r_p1_max, p.moving_mass.r_p1_min);
  sp.delta_r = 0.0;
  sp.emergency_surface = true;
  // A dead pump leaves the vehicle as heavy as it was: only the drop weight brings it up then.
  sp.drop_weight = !fb.ballast_pump.ok;
  return sp;
}

}  // namespace glider::controller
