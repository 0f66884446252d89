#pragma once
// The runtime's configuration file (YAML; every key in docs/runtime.md). It names the vehicle
// file and the mission, the buses, the IMU mounting, rates, the LCM URL, the log folder and the
// command key. load_runtime_config refuses a bad file with "file:line: key: problem" before
// anything moves. Relative paths are taken from the config file's folder.
#include <cstdint>
#include <string>

#include "estimator/estimator_config.h"
#include "firmware/config/yaml_fields.h"  // ConfigError

namespace glider::firmware {

enum class RunMode { kHardware, kHil };

struct LoopConfig {
  double rate_hz = 50.0;
  double watchdog_timeout_s = 0.5;  // loop stalled this long: the watchdog takes the abort path
  std::int64_t realtime_priority = 50;     // SCHED_FIFO priority of the loop (0: do not ask)
  std::int64_t io_realtime_priority = 45;  // and of the sensor I/O thread
  bool lock_memory = true;                 // mlockall when permitted
};

struct SensorsConfig {
  std::string i2c_device = "/dev/i2c-1";
  std::int64_t imu_address = 0x68;
  std::int64_t pressure_address = 0x76;
  double imu_rate_hz = 100.0;
  double imu_mounting_roll_deg = 0.0;  // chip frame relative to the body, Z-Y-X
  double imu_mounting_pitch_deg = 0.0;
  double imu_mounting_yaw_deg = 0.0;
  double imu_stale_after_s = 0.05;
  double pressure_stale_after_s = 0.25;
  double water_density = 1025.0;         // kg/m^3, pressure -> depth for the supervisor
  double surface_pressure = 101325.0;    // Pa
};

struct CanConfig {
  std::string interface = "can0";  // node IDs are fixed by docs/can_protocol.md
};

struct GpsConfig {
  std::string source = "gpsd";  // gpsd | none (HIL always uses the simulated source)
  std::string host = "localhost";
  std::string port = "2947";
};

struct TelemetryConfig {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  double estimate_rate_hz = 10.0;  // GLIDER_ESTIMATE, GLIDER_ESTIMATOR_HEALTH, GLIDER_MISSION
  double sensor_rate_hz = 10.0;    // GLIDER_IMU, GLIDER_PRESSURE, GLIDER_ACTUATORS, GLIDER_TRUTH
};

struct LogConfig {
  std::string folder = "/var/log/gliderd";
  std::string name = "flight";                   // files <name>.lcmlog, <name>.1.lcmlog, ...
  std::int64_t rotate_bytes = 256LL << 20;       // start a new file past this size
  double flush_interval_s = 1.0;                 // fflush + fdatasync this often
  bool enabled = true;
};

struct SecurityConfig {
  std::string key_file = "/etc/gliderd/command.key";          // 32+ bytes, hex or raw
  std::string counter_file = "/var/lib/gliderd/command.counter";
  double max_command_age_s = 600.0;  // older (by the wall clock) than this: stale
};

struct HilConfig {
  std::uint64_t seed = 1;
  double current_north = 0.0;  // m/s
  double current_east = 0.0;
  double plant_dt_s = 0.01;    // plant integration step (RK4)
  double start_depth = 0.0;    // m
  double gps_accuracy = 3.0;   // m, 1 sigma of the simulated fixes
  double gps_velocity_accuracy = 0.05;  // m/s, 1 sigma of their velocity over ground (the order of a u-blox M8's)
  // The plant runs inside gliderd (internal), or in glider-plant, its own process, with the buses
  // carried over LCM on telemetry.lcm_url (external; real time only).
  bool external_plant = false;
};

struct RuntimeConfig {
  std::string file;          // where it was read from
  std::string text;          // its text (logged for replay)
  std::string vehicle_file;  // resolved path
  std::string mission_file;  // resolved path
  RunMode mode = RunMode::kHil;
  LoopConfig loop;
  SensorsConfig sensors;
  CanConfig can;
  GpsConfig gps;
  TelemetryConfig telemetry;
  LogConfig log;
  SecurityConfig security;
  HilConfig hil;
  estimator::EstimatorConfig estimator;
};

// Throws ConfigError (firmware/config/yaml_fields.h).
RuntimeConfig load_runtime_config(const std::string& path);
// text as if read from `file` (relative paths from its folder).
RuntimeConfig parse_runtime_config(const std::string& text, const std::string& file);

// Reads a whole regular file of at most max_bytes; throws ConfigError naming it otherwise.
std::string read_text_file(const std::string& path, std::size_t max_bytes = 4u << 20);

}  // namespace glider::firmware
