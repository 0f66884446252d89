#pragma once
// The controller's boundary: what the runtime's core (firmware/) hands guidance, control and the
// safety supervisor each tick, and what they give back. No I/O, no clocks: time is the utime given.
// Nothing here allocates or throws after construction.
#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace glider::controller {

// The navigation solution as the controller sees it (filled by firmware/ from the estimator).
struct NavState {
  std::int64_t utime = 0;
  bool valid = false;    // the estimator is initialised
  bool healthy = false;  // the estimator says its estimate can be trusted
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();   // m (z = depth of the CB)
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();          // rad, phi theta psi
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();  // m/s through the water
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();     // rad/s
  Eigen::Vector2d current_ne = Eigen::Vector2d::Zero();     // m/s
  double depth_rate = 0.0;                                  // m/s, > 0 descending
  double water_density = 0.0;  // kg/m^3 at the vehicle; 0: unknown (the vehicle's nominal density)
  double altitude = -1.0;      // m above the bottom (altimeter); < 0: unknown
};

// One actuator as measured, in the model's units (r_p1 m, m_b kg, delta_r rad).
struct ActuatorFeedback {
  double position = 0.0;
  bool valid = false;  // a fresh status with a valid position
  bool ok = false;     // healthy: fresh status and heartbeat, no fault
};

struct ActuatorsFeedback {
  ActuatorFeedback moving_mass;   // r_p1, m
  ActuatorFeedback ballast_pump;  // m_b, kg
  ActuatorFeedback rudder;        // delta_r, rad
};

// Everything else the supervisor watches, from the drivers and the runtime.
struct VehicleStatus {
  bool imu_stale = true;
  bool imu_faulty = false;        // frozen or implausible (drivers / runtime)
  bool pressure_stale = true;
  bool pressure_faulty = false;   // invalid samples persist, frozen
  double depth_measured = 0.0;    // m, from the pressure sensor (independent of the estimator)
  bool depth_measured_valid = false;
  bool leak = false;
  double battery_voltage = 0.0;   // V
  bool battery_valid = false;
  std::uint32_t loop_overruns_in_row = 0;
  std::int64_t operator_link_age_us = -1;  // since the last authenticated command; -1 never
  bool gps_fix = false;
  bool watchdog_abort = false;    // the runtime's loop watchdog asks for the abort path
};

enum class OperatorCommandKind : std::int32_t {
  kNone = 0,
  kStartMission = 1,
  kAbort = 2,
  kClearAbort = 3,
  kSetParameter = 4,
  kLoadMission = 5,  // the runtime parses the file outside the tick and calls Autopilot::load_mission
};

// An operator command that has already passed authentication (firmware/ checks MAC and counter).
struct OperatorCommand {
  OperatorCommandKind kind = OperatorCommandKind::kNone;
  std::array<char, 64> name{};  // kSetParameter: parameter name (NUL-terminated)
  double value = 0.0;           // kSetParameter: its value (SI)
};

struct ControllerInput {
  std::int64_t utime = 0;
  NavState nav;
  ActuatorsFeedback actuators;
  VehicleStatus status;
  OperatorCommand command;  // kNone on most ticks
};

struct ActuatorSetpoints {
  double r_p1 = 0.0;     // m
  double m_b = 0.0;      // kg (> 0 heavy)
  double delta_r = 0.0;  // rad
  bool emergency_surface = false;  // send the CAN emergency broadcast (all nodes to their safe state)
  // With emergency_surface: the power node also fires the drop-weight release. The last resort
  // when the pump cannot make the vehicle buoyant.
  bool drop_weight = false;
};

enum class MissionMode : std::int32_t {
  kIdle = 0,      // waiting for a start command (actuators at surface trim)
  kDescend = 1,
  kClimb = 2,
  kSurface = 3,   // at the surface: GPS fix wait, surface interval (and the wait before the first dive)
  kComplete = 4,
  kAbort = 5,     // supervisor abort: latched until surfaced and cleared
};

struct MissionStatus {
  MissionMode mode = MissionMode::kIdle;
  std::int32_t leg = 0;
  std::int32_t yo = 0;              // yos completed
  double target_depth = 0.0;        // m, the band edge flown to
  double target_pitch = 0.0;        // rad
  double target_heading = 0.0;      // rad
  double target_glide_angle = 0.0;  // rad
  // Energy counters since start (for the battery budget).
  double pump_volume_moved = 0.0;    // kg of ballast moved, absolute sum
  double moving_mass_travel = 0.0;   // m, absolute sum
  double rudder_travel = 0.0;        // rad, absolute sum
  bool at_surface = false;           // kSurface: shallower than the mission's surfacing depth
  std::int32_t waypoint = 0;         // index of the waypoint flown to (waypoint legs)
  double elapsed = 0.0;              // s since the mission started
  // At the surface before the first dive, waiting for surfacing.first_dive_gps_time of GPS: the
  // vehicle floats at rest in surface trim (the runtime tells the estimator: it learns the drift).
  bool first_dive_wait = false;
};

// Supervisor conditions, each with its own persistence and action (docs/controller.md).
enum class AbortCondition : std::int32_t {
  kNone = 0,
  kDepthOverMax,
  kDiveTimeOverMax,
  kMissionTimeOverMax,
  kStalled,
  kLeak,
  kPressureStale,
  kImuStale,
  kEstimatorUnhealthy,
  kActuatorFault,
  kBatteryLow,
  kLoopOverruns,
  kOperatorLinkSilent,
  kOperatorAbort,
  kWatchdog,
  kCount
};
const char* to_string(AbortCondition c);

struct SupervisorEvent {
  std::int64_t utime = 0;
  AbortCondition condition = AbortCondition::kNone;
  bool tripped = true;   // false: cleared
  bool aborting = false; // this event started the abort
  // Which actuators the abort could use (a dead pump or moving mass is left out).
  bool uses_pump = true;
  bool uses_moving_mass = true;
  bool abort_cleared = false;  // the latched abort was cleared (surfaced + kClearAbort)
};

constexpr int kMaxEventsPerTick = 8;

struct ControllerOutput {
  ActuatorSetpoints setpoints;
  MissionStatus mission;
  bool aborted = false;
  AbortCondition abort_reason = AbortCondition::kNone;
  int n_events = 0;
  std::array<SupervisorEvent, kMaxEventsPerTick> events{};
  std::int32_t events_dropped = 0;  // events of this tick beyond kMaxEventsPerTick
};

}  // namespace glider::controller
