#pragma once
// What one tick hands the telemetry thread: the core's inputs and outputs and the extras only
// telemetry needs (raw readings, loop timing, HIL truth). Copied into a preallocated ring slot.
#include <cstdint>

#include "firmware/core/core_io.h"
#include "model/state.h"

namespace glider::firmware {

struct LoopTiming {
  double lateness = 0.0;  // s, wake-up after the absolute deadline
  double compute = 0.0;   // s, the whole tick (HIL: including the plant)
  double core = 0.0;      // s, the core's step alone
  bool overrun = false;
  std::uint32_t overruns_in_row = 0;
  std::int64_t overruns = 0;
  bool realtime = false;
  bool memory_locked = false;
};

// A HIL fault applied or removed during the tick (fault injection only).
struct FaultEventRecord {
  std::int64_t utime = 0;
  std::int32_t index = 0;  // in the scenario
  std::int32_t kind = 0;   // FaultKind
  bool applied = false;
};

struct TickRecord {
  CoreInputs in;
  CoreOutputs out;
  LoopTiming timing;
  // Raw telemetry.
  double imu_temperature = 0.0;          // degC
  std::int32_t imu_errors = 0;
  double depth_measured = 0.0;           // m
  std::int32_t pressure_errors = 0;
  double actuator_command[3] = {};       // r_p1 m, m_b kg, delta_r rad
  std::int32_t actuator_faults[3] = {};
  double actuator_current[3] = {};       // A
  double battery_current = 0.0;          // A
  // HIL only.
  bool has_truth = false;
  model::State truth;
  double gps_lat_deg = 0.0;
  double gps_lon_deg = 0.0;
  FaultEventRecord fault_events[4];
  std::int32_t n_fault_events = 0;
};

}  // namespace glider::firmware
