#include "firmware/config/runtime_config.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "firmware/config/yaml_fields.h"

namespace glider::firmware {
namespace {

std::string folder_of(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : file.substr(0, slash);
}

std::string resolve(const std::string& base_file, const std::string& p) {
  if (p.empty() || p[0] == '/') return p;
  return folder_of(base_file) + "/" + p;
}

void read_loop(const YamlFields& f, LoopConfig& c) {
  f.only({"rate_hz", "watchdog_timeout_s", "realtime_priority", "io_realtime_priority", "lock_memory"});
  f.number("rate_hz", c.rate_hz, 1.0, 1000.0);
  f.number("watchdog_timeout_s", c.watchdog_timeout_s, 0.01, 60.0);
  f.integer("realtime_priority", c.realtime_priority, 0, 99);
  f.integer("io_realtime_priority", c.io_realtime_priority, 0, 99);
  f.boolean("lock_memory", c.lock_memory);
  if (c.watchdog_timeout_s < 2.0 / c.rate_hz)
    f.fail("watchdog_timeout_s", "must be at least two loop periods");
}

void read_sensors(const YamlFields& f, SensorsConfig& c) {
  f.only({"i2c_device", "imu_address", "pressure_address", "imu_rate_hz", "imu_mounting_deg",
          "imu_stale_after_s", "pressure_stale_after_s", "water_density", "surface_pressure"});
  f.text("i2c_device", c.i2c_device);
  f.integer("imu_address", c.imu_address, 0x68, 0x69);  // AD0 low/high (DS-000189)
  f.integer("pressure_address", c.pressure_address, 0x76, 0x76);  // fixed on the MS5837-30BA
  f.number("imu_rate_hz", c.imu_rate_hz, 10.0, 200.0);
  f.number("imu_stale_after_s", c.imu_stale_after_s, 0.005, 5.0);
  f.number("pressure_stale_after_s", c.pressure_stale_after_s, 0.02, 10.0);
  f.number("water_density", c.water_density, 990.0, 1050.0);
  f.number("surface_pressure", c.surface_pressure, 80000.0, 110000.0);
  if (f.has("imu_mounting_deg")) {
    YamlFields m(f.section("imu_mounting_deg"), f.file(), f.path("imu_mounting_deg"));
    m.only({"roll", "pitch", "yaw"});
    m.number("roll", c.imu_mounting_roll_deg, -180.0, 180.0);
    m.number("pitch", c.imu_mounting_pitch_deg, -90.0, 90.0);
    m.number("yaw", c.imu_mounting_yaw_deg, -180.0, 180.0);
  }
}

void read_telemetry(const YamlFields& f, TelemetryConfig& c, double loop_rate) {
  f.only({"lcm_url", "estimate_rate_hz", "sensor_rate_hz"});
  f.text("lcm_url", c.lcm_url);
  f.number("estimate_rate_hz", c.estimate_rate_hz, 0.1, loop_rate);
  f.number("sensor_rate_hz", c.sensor_rate_hz, 0.1, loop_rate);
  const auto scheme = c.lcm_url.substr(0, c.lcm_url.find("://"));
  if (scheme != "udpm" && scheme != "memq" && scheme != "file")
    f.fail("lcm_url", "scheme must be udpm://, memq:// or file://");
}

void read_log(const YamlFields& f, LogConfig& c, const std::string& file) {
  f.only({"folder", "name", "rotate_mb", "flush_interval_s", "enabled"});
  f.text("folder", c.folder);
  c.folder = resolve(file, c.folder);
  f.text("name", c.name);
  if (c.name.find('/') != std::string::npos) f.fail("name", "a file name, not a path");
  double mb = static_cast<double>(c.rotate_bytes) / (1 << 20);
  f.number("rotate_mb", mb, 1.0, 1e6);
  c.rotate_bytes = static_cast<std::int64_t>(mb * (1 << 20));
  f.number("flush_interval_s", c.flush_interval_s, 0.05, 5.0);
  f.boolean("enabled", c.enabled);
}

void read_security(const YamlFields& f, SecurityConfig& c, const std::string& file) {
  f.only({"key_file", "counter_file", "max_command_age_s"});
  f.text("key_file", c.key_file);
  c.key_file = resolve(file, c.key_file);
  f.text("counter_file", c.counter_file);
  c.counter_file = resolve(file, c.counter_file);
  f.number("max_command_age_s", c.max_command_age_s, 1.0, 7 * 86400.0);
}

void read_hil(const YamlFields& f, HilConfig& c) {
  f.only({"seed", "current_ne", "plant_dt_s", "start_depth", "gps_accuracy", "gps_velocity_accuracy", "plant"});
  std::int64_t seed = static_cast<std::int64_t>(c.seed);
  f.integer("seed", seed, 0, INT64_MAX);
  c.seed = static_cast<std::uint64_t>(seed);
  if (f.has("current_ne")) {
    const YAML::Node n = f.section("current_ne");
    if (!n.IsSequence() || n.size() != 2) f.fail("current_ne", "must be [north, east] in m/s");
    YAML::Node m;
    m["north"] = n[0];
    m["east"] = n[1];
    YamlFields cf(m, f.file(), f.path("current_ne"));
    cf.number("north", c.current_north, -2.0, 2.0);
    cf.number("east", c.current_east, -2.0, 2.0);
  }
  f.number("plant_dt_s", c.plant_dt_s, 0.001, 0.05);
  f.number("start_depth", c.start_depth, 0.0, 1000.0);
  f.number("gps_accuracy", c.gps_accuracy, 0.1, 100.0);
  f.number("gps_velocity_accuracy", c.gps_velocity_accuracy, 0.001, 10.0);
  std::string plant = c.external_plant ? "external" : "internal";
  f.choice("plant", plant, {"internal", "external"});
  c.external_plant = plant == "external";
}

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ConfigError(path + ": cannot read: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw ConfigError(path + ": not a regular file");
  if (static_cast<std::size_t>(st.st_size) > max_bytes)
    throw ConfigError(path + ": " + std::to_string(st.st_size) + " bytes, more than the " +
                      std::to_string(max_bytes) + " a config or mission file may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RuntimeConfig load_runtime_config(const std::string& path) {
  return parse_runtime_config(read_text_file(path), path);
}

RuntimeConfig parse_runtime_config(const std::string& text, const std::string& file) {
  RuntimeConfig c;
  c.file = file;
  c.text = text;
  const YAML::Node root = load_yaml_strict(text, file);
  if (!root.IsMap()) throw ConfigError(file + ": must be a mapping of sections");
  YamlFields top(root, file, "");
  top.only({"vehicle", "mission", "mode", "loop", "sensors", "can", "gps", "telemetry", "log",
            "security", "hil", "estimator"});
  if (!top.has("vehicle")) top.fail("vehicle", "missing: the vehicle file to fly");
  top.text("vehicle", c.vehicle_file);
  c.vehicle_file = resolve(file, c.vehicle_file);
  if (!top.has("mission")) top.fail("mission", "missing: the mission file to fly");
  top.text("mission", c.mission_file);
  c.mission_file = resolve(file, c.mission_file);
  std::string mode = "hil";
  top.choice("mode", mode, {"hw", "hil"});
  c.mode = mode == "hw" ? RunMode::kHardware : RunMode::kHil;
  read_loop(YamlFields(top.section("loop"), file, "loop"), c.loop);
  read_sensors(YamlFields(top.section("sensors"), file, "sensors"), c.sensors);
  {
    YamlFields f(top.section("can"), file, "can");
    f.only({"interface"});
    f.text("interface", c.can.interface);
  }
  {
    YamlFields f(top.section("gps"), file, "gps");
    f.only({"source", "host", "port"});
    f.choice("source", c.gps.source, {"gpsd", "none"});
    f.text("host", c.gps.host);
    f.text("port", c.gps.port);
  }
  read_telemetry(YamlFields(top.section("telemetry"), file, "telemetry"), c.telemetry, c.loop.rate_hz);
  read_log(YamlFields(top.section("log"), file, "log"), c.log, file);
  read_security(YamlFields(top.section("security"), file, "security"), c.security, file);
  read_hil(YamlFields(top.section("hil"), file, "hil"), c.hil);
  if (top.has("estimator")) {
    try {
      c.estimator = estimator::parse_estimator_config(top.section("estimator"), file);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  }
  // One sea for the whole runtime unless the estimator's section says otherwise.
  const YAML::Node est = top.section("estimator");
  if (!(est.IsMap() && (est["water_density"].IsDefined() || est["density_profile"].IsDefined())))
    c.estimator.water_density = c.sensors.water_density;
  try {
    c.estimator.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file + ": estimator: " + e.what());
  }
  return c;
}

}  // namespace glider::firmware
