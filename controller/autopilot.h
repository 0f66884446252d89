#pragma once
// The autopilot: the mission's state machine (idle, descend, inflect, climb, surface), the pitch,
// buoyancy and heading laws (controller/control_laws.h), and the safety supervisor
// (controller/supervisor.h), which overrides them. One step() per tick of the runtime's core.
// step() never throws, never allocates, and is deterministic: its output depends only on the
// inputs given since construction (time is ControllerInput::utime).
#include "controller/autopilot_io.h"
#include "controller/control_laws.h"
#include "controller/mission.h"
#include "controller/supervisor.h"
#include "model/vehicle_params.h"

namespace glider::controller {

class Autopilot {
 public:
  Autopilot(const model::VehicleParams& vehicle, const Mission& mission);
  ControllerOutput step(const ControllerInput& in);
  // A new mission (outside the tick: copies it). The mission restarts idle; a latched abort stays.
  void load_mission(const Mission& m);
  const Mission& mission() const { return mission_; }
  const Supervisor& supervisor() const { return supervisor_; }

 private:
  void start(std::int64_t utime);
  // The first dive, or the GPS wait before it (surfacing.first_dive_gps_time).
  void begin(const ControllerInput& in);
  // kSurface before the first dive: counts the time with GPS; dives once it is long enough.
  void first_dive_wait(const ControllerInput& in);
  void reset_flight();
  // Whether the vehicle may leave the surface: the sensors and actuators the flight and the
  // supervisor need are there, and the estimate is valid and healthy.
  bool ready_to_dive(const ControllerInput& in) const;
  void enter_descend(const ControllerInput& in);
  void enter_climb(const ControllerInput& in);
  void enter_surface();
  void next_leg(const ControllerInput& in);
  bool leg_done(std::int64_t utime) const;
  double ballast_for(const GlideSetpoint& g, double density) const;
  double heading_target(const ControllerInput& in, double horizontal);
  void count_energy(const ActuatorsFeedback& fb);
  // Guidance and control of one tick in kDescend / kClimb; false when it changed the leg and must
  // run again for the new one.
  bool fly(const ControllerInput& in, double dt, ControllerOutput& out);

  model::VehicleParams vehicle_;
  Mission mission_;
  Supervisor supervisor_;
  PitchControl pitch_dive_;
  PitchControl pitch_climb_;
  HeadingControl heading_;
  InflectionPlanner planner_;

  MissionMode mode_ = MissionMode::kIdle;
  bool started_once_ = false;
  std::int64_t last_utime_ = 0;
  bool have_last_ = false;
  std::int64_t start_utime_ = 0;
  std::int64_t leg_start_utime_ = 0;
  std::int64_t phase_start_utime_ = 0;
  std::int64_t surface_arrival_utime_ = -1;
  bool gps_fix_seen_ = false;
  bool first_dive_wait_ = false;      // kSurface is the wait before the first dive
  double gps_time_ = 0.0;             // s of GPS fixes counted in that wait
  std::int64_t last_fix_utime_ = -1;  // the newest fix of that wait
  int leg_ = 0;
  int yo_in_leg_ = 0;
  int yos_ = 0;
  int waypoint_ = 0;
  bool waypoints_done_ = false;

  // The phase flown.
  double m_b_cmd_ = 0.0;
  double buoyancy_bias_ = 0.0;   // kg, learned at inflections from the speed
  double glide_trim_[2] = {0.0, 0.0};  // rad added to the pitch target, dive / climb
  double speed_sum_ = 0.0;
  int speed_n_ = 0;
  bool turning_ = false;         // between the switch and the reversed vertical speed
  double switch_depth_ = 0.0;
  double predicted_overshoot_ = 0.0;
  double extreme_depth_ = 0.0;
  double last_heading_target_ = 0.0;

  // Energy counters (from the measured actuator positions).
  MissionStatus counters_;
  ActuatorsFeedback last_fb_;
  bool have_fb_ = false;
};

}  // namespace glider::controller
