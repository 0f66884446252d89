#pragma once
// The inputs and outputs of the deterministic core of one tick (DESIGN.md, "The deterministic
// core of a tick"). Everything the core reads is in CoreInputs, so that the log of CoreInputs
// (GLIDER_TICK_INPUTS, firmware/telemetry/tick_codec.h) is all glider-replay needs.
#include <array>
#include <cstdint>

#include "controller/autopilot_io.h"
#include "estimator/estimator.h"

namespace glider::firmware {

// The mission mode's name, as telemetry and the HIL summary print it.
inline const char* mission_mode_name(controller::MissionMode m) {
  using M = controller::MissionMode;
  switch (m) {
    case M::kIdle: return "idle";
    case M::kDescend: return "descend";
    case M::kClimb: return "climb";
    case M::kSurface: return "surface";
    case M::kComplete: return "complete";
    case M::kAbort: return "abort";
  }
  return "?";
}

enum ActuatorIndex : int { kMovingMass = 0, kBallastPump = 1, kRudder = 2, kActuatorCount = 3 };

struct CoreInputs {
  std::int64_t utime = 0;  // us, tick time
  std::int64_t tick = 0;

  bool imu_new = false;
  estimator::ImuMeasurement imu;  // imu.valid: not stale, not frozen
  bool imu_stale = true;
  bool imu_frozen = false;

  bool pressure_new = false;
  estimator::PressureMeasurement pressure;
  bool pressure_stale = true;
  bool pressure_frozen = false;

  bool gps_new = false;
  estimator::GpsMeasurement gps;

  std::int64_t actuators_utime = 0;
  std::array<double, kActuatorCount> actuator_position{};  // r_p1 m, m_b kg, delta_r rad
  std::array<bool, kActuatorCount> actuator_valid{};
  std::array<bool, kActuatorCount> actuator_ok{};

  double battery_voltage = 0.0;  // V
  bool battery_valid = false;
  bool leak = false;
  std::uint32_t loop_overruns_in_row = 0;
  std::int64_t operator_link_age_us = -1;
  bool watchdog_abort = false;

  controller::OperatorCommand command;  // authenticated already; kNone on most ticks
};

struct CoreOutputs {
  std::int64_t utime = 0;
  std::int64_t tick = 0;
  controller::ControllerOutput control;
  estimator::Estimate estimate;
  estimator::EstimatorHealth nav_health;
};

}  // namespace glider::firmware
