#pragma once
// The safety supervisor: independent of guidance and control, it overrides them. Each condition is
// (test, persistence, action); every condition's action is the abort (docs/controller.md, the table):
// ballast to full positive buoyancy (m_b_min), moving mass to full climb (r_p1_min, nose up), rudder
// neutral, the CAN emergency broadcast. A dead pump or moving mass (feedback ok = false) is left
// out and the events say which actuators the abort uses. The abort latches until the vehicle is at
// the surface and an (authenticated) kClearAbort arrives with no condition holding.
// It reads the measured depth (pressure sensor) first and the estimate only when that is invalid.
// step() allocates nothing and never throws.
#include <array>
#include <cstdint>

#include "controller/autopilot_io.h"
#include "controller/mission.h"
#include "model/vehicle_params.h"

namespace glider::controller {

// What the supervisor is told about the mission (it does not look inside the controller).
struct SupervisorContext {
  bool mission_running = false;   // started and not complete
  bool should_move = false;       // descending or climbing (not at the surface, not in an inflection)
  std::int64_t mission_start_utime = 0;
};

class Supervisor {
 public:
  Supervisor(const model::VehicleParams& vehicle, const Mission& mission);
  void set_mission(const Mission& mission);  // new limits; the latch and timers are kept

  // Checks every condition at in.utime; appends trip / clear / abort events to out.
  void step(const ControllerInput& in, const SupervisorContext& ctx, ControllerOutput& out);

  bool aborted() const { return aborted_; }
  AbortCondition reason() const { return reason_; }
  // The abort's setpoints with what is left of the actuators.
  ActuatorSetpoints abort_setpoints(const ActuatorsFeedback& fb) const;
  bool surfaced() const { return surfaced_; }
  bool condition_active(AbortCondition c) const { return state_[static_cast<int>(c)].active; }
  // Depth the supervisor trusts (m): the pressure sensor's, else the estimate's; < -1e8 if none.
  double depth() const { return depth_; }

 private:
  struct ConditionState {
    std::int64_t since_utime = -1;  // when the raw test started to hold; -1: not holding
    bool active = false;            // tripped (persisted) and not yet cleared
  };
  // Runs one condition: raw test and its persistence (s). Emits events; starts the abort.
  void check(AbortCondition c, bool holds, double persistence_s, const ControllerInput& in, ControllerOutput& out);
  void emit(ControllerOutput& out, const SupervisorEvent& e) const;

  const model::VehicleParams* vehicle_;
  AbortLimits limits_;
  double surface_depth_ = 1.0;
  std::array<ConditionState, static_cast<int>(AbortCondition::kCount)> state_{};
  bool aborted_ = false;
  AbortCondition reason_ = AbortCondition::kNone;
  bool uses_pump_ = true;
  bool uses_moving_mass_ = true;
  bool surfaced_ = true;
  double depth_ = 0.0;
  std::int64_t submerged_since_ = -1;  // utime the vehicle left the surface; -1 at the surface
  std::int64_t stall_ref_utime_ = -1;  // stall window: start time and depth
  double stall_ref_depth_ = 0.0;
  bool operator_abort_ = false;
};

}  // namespace glider::controller
