#pragma once
// A fault scenario for HIL (the reliability campaign, issue 13): a list of faults, each of a kind,
// applied at at_s seconds after the start of the run and removed duration_s later (0: never).
//
//   faults:
//     - {kind: leak, at_s: 200, duration_s: 0, params: {probe: 1}}
//     - {kind: i2c_nack_burst, at_s: 50, duration_s: 0.5, params: {device: pressure}}
//
// Each kind acts at the bus, emulator or plant-truth level, so the real drivers meet it
// (docs/fault_campaign.md lists the kinds, their parameters and what the runtime should do).
// Parsing is strict: unknown kinds or keys, values out of range, and a fault that means nothing in
// the mode (cpu_hog in lockstep) are refused with ConfigError "file:line: key: problem".
#include <cstdint>
#include <string>
#include <vector>

namespace glider::firmware {

enum class FaultKind {
  kLeak,             // power-node leak probe wet                          params: probe (0..1)
  kPressureStop,     // the MS5837 stops answering (NACKs every transfer)
  kImuStop,          // the ICM-20948 stops answering
  kImuFreeze,        // IMU SDA stuck: every byte reads `value` (frozen data)   params: value (0..255)
  kI2cNackBurst,     // NACK burst on one device                          params: device, count
  kI2cHung,          // the whole I2C bus hangs (every transfer times out)
  kI2cBitFlips,      // bit errors on the I2C bus                          params: probability
  kPressureSpike,    // the sea pressure the MS5837 sees jumps             params: delta_pa
  kImuSpike,         // angular rate and specific force jump               params: gyro_rad_s, accel_m_s2
  kMagBad,           // a field offset at the magnetometer (a magnet nearby)  params: field_t
  kCanBusOff,        // the runtime's CAN port corrupts all it sends: bus-off, recover, bus-off ...
  kCanDisconnect,    // the runtime's CAN cable is cut
  kActuatorStall,    // an actuator mechanism jams                         params: node
  kActuatorSilent,   // an actuator node stops answering (and hearing)     params: node
  kBatterySag,       // the pack voltage sags                              params: volts
  kMalformedCommand, // undecodable bytes on GLIDER_COMMAND                params: per_step
  kForgedCommand,    // an abort signed with the wrong key
  kReplayedCommand,  // a valid (harmless) clear-abort, then the same bytes again
  kWallClockJump,    // a valid command whose time is off by jump_s (the wall clock jumped)  params: jump_s
  kCpuHog,           // real time only: threads that spin                  params: threads
  kPromBad,          // the MS5837 answers a bad PROM (at start: at_s 0)    params: mode (crc | zeros)
};

const char* to_string(FaultKind k);
// Every kind, in the order above (for the campaign's --list and the tests).
const std::vector<FaultKind>& all_fault_kinds();

// Which actuator node or I2C device a fault targets.
enum class FaultTarget { kNone, kMovingMass, kBallastPump, kRudder, kImu, kPressure };

struct Fault {
  FaultKind kind = FaultKind::kLeak;
  double at_s = 0.0;        // [s] after the start of the run
  double duration_s = 0.0;  // [s] 0: to the end of the run
  FaultTarget target = FaultTarget::kNone;
  double value = 0.0;       // the kind's main parameter in SI (Pa, rad/s, T, V, s, probability)
  double value2 = 0.0;      // a second one (imu_spike: accel m/s^2)
  int count = 0;            // probe, count, per_step, threads, stuck byte, PROM mode (0 crc, 1 zeros)
  int line = 0;             // in the scenario file, for messages
};

struct FaultPlan {
  std::string file;
  std::vector<Fault> faults;
};

// Throws ConfigError naming file, line and key. lockstep: refuse kinds that mean nothing there.
FaultPlan parse_fault_plan(const std::string& yaml_text, const std::string& file, bool lockstep);
FaultPlan load_fault_plan(const std::string& file, bool lockstep);

}  // namespace glider::firmware
