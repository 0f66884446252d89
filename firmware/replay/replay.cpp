#include "firmware/replay/replay.h"

#include <lcm/lcm-cpp.hpp>
#include <sys/stat.h>

#include <cstring>
#include <memory>
#include <stdexcept>

#include "controller/mission.h"
#include "firmware/config/runtime_config.h"
#include "firmware/core/tick_core.h"
#include "firmware/telemetry/lcm_decode.h"
#include "firmware/telemetry/tick_codec.h"
#include "glider_msgs/run_config_t.hpp"
#include "model/vehicle_params.h"

namespace glider::firmware {
namespace {

bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

struct Core {
  model::VehicleParams vehicle;
  std::unique_ptr<TickCore> core;
};

Core build_core(const glider_msgs::run_config_t& rc) {
  Core c;
  RuntimeConfig config = parse_runtime_config(rc.config_yaml, rc.config_name);
  c.vehicle = model::parse_vehicle_yaml(rc.vehicle_yaml);
  controller::Mission mission = controller::parse_mission_yaml(rc.mission_yaml, rc.mission_name, c.vehicle);
  CoreConfig k;
  k.water_density = config.sensors.water_density;
  k.surface_pressure = config.sensors.surface_pressure;
  c.core = std::make_unique<TickCore>(c.vehicle, config.estimator, mission, k);
  return c;
}

// Names the first field of tick_outputs_t whose value differs (for the report).
std::string first_field_difference(const glider_msgs::tick_outputs_t& a, const glider_msgs::tick_outputs_t& b) {
  auto same = [](const void* x, const void* y, std::size_t n) { return std::memcmp(x, y, n) == 0; };
  if (!same(a.setpoint, b.setpoint, sizeof a.setpoint)) return "setpoint";
  if (a.emergency_surface != b.emergency_surface) return "emergency_surface";
  if (!same(a.position_ned, b.position_ned, sizeof a.position_ned)) return "position_ned";
  if (!same(a.quaternion, b.quaternion, sizeof a.quaternion)) return "quaternion";
  if (!same(a.velocity_body, b.velocity_body, sizeof a.velocity_body)) return "velocity_body";
  if (!same(a.omega_body, b.omega_body, sizeof a.omega_body)) return "omega_body";
  if (!same(a.current_ne, b.current_ne, sizeof a.current_ne)) return "current_ne";
  if (a.covariance_diagonal != b.covariance_diagonal) return "covariance_diagonal";
  if (a.mode != b.mode || a.leg != b.leg || a.yo != b.yo) return "mission state";
  if (a.aborted != b.aborted || a.abort_reason != b.abort_reason) return "abort";
  return "another field";
}

}  // namespace

std::vector<std::string> run_log_files(const std::string& path) {
  struct stat st {};
  std::string first = path;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    first = path + "/run.lcmlog";
    if (!exists(first)) first = path + "/flight.lcmlog";
  }
  if (!exists(first)) throw std::runtime_error(path + ": no flight log there");
  std::vector<std::string> files{first};
  const std::string suffix = ".lcmlog";
  if (first.size() > suffix.size() && first.compare(first.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string stem = first.substr(0, first.size() - suffix.size());
    for (int i = 1;; ++i) {
      const std::string p = stem + "." + std::to_string(i) + suffix;
      if (!exists(p)) break;
      files.push_back(p);
    }
  }
  return files;
}

ReplayResult replay_logs(const std::vector<std::string>& files) {
  ReplayResult r;
  Core core;
  glider_msgs::run_config_t latest_config;
  bool have_config = false;
  bool pending = false;
  glider_msgs::tick_outputs_t replayed;
  std::vector<std::uint8_t> mine;
  for (const std::string& f : files) {
    lcm::LogFile log(f, "r");
    if (!log.good()) throw std::runtime_error(f + ": cannot open as an LCM log");
    while (const lcm::LogEvent* e = log.readNextEvent()) {
      if (e->channel == "GLIDER_RUN_CONFIG") {
        glider_msgs::run_config_t rc;
        if (!decode_exactly(rc, e->data, e->datalen)) continue;
        latest_config = rc;
        if (!have_config) {
          core = build_core(rc);  // a rotated part repeats the header: build once
          have_config = true;
        }
      } else if (e->channel == "GLIDER_TICK_INPUTS") {
        if (!have_config) throw std::runtime_error(f + ": tick inputs before the run configuration");
        glider_msgs::tick_inputs_t m;
        CoreInputs in;
        if (!decode_exactly(m, e->data, e->datalen) || !from_msg(m, in)) continue;
        if (pending) ++r.unmatched;
        if (in.command.kind == controller::OperatorCommandKind::kLoadMission)
          core.core->load_mission(
              controller::parse_mission_yaml(latest_config.mission_yaml, latest_config.mission_name, core.vehicle));
        to_msg(core.core->step(in), replayed);
        pending = true;
        ++r.ticks;
      } else if (e->channel == "GLIDER_TICK_OUTPUTS" && pending) {
        pending = false;
        mine.resize(static_cast<std::size_t>(replayed.getEncodedSize()));
        replayed.encode(mine.data(), 0, static_cast<int>(mine.size()));
        const bool same = mine.size() == static_cast<std::size_t>(e->datalen) &&
                          std::memcmp(mine.data(), e->data, mine.size()) == 0;
        if (same) {
          ++r.identical;
        } else {
          ++r.different;
          if (r.first_difference_tick < 0) {
            glider_msgs::tick_outputs_t logged;
            decode_exactly(logged, e->data, e->datalen);
            r.first_difference_tick = replayed.tick;
            r.first_difference = first_field_difference(replayed, logged);
          }
        }
      }
    }
  }
  if (pending) ++r.unmatched;
  if (!have_config) throw std::runtime_error("no GLIDER_RUN_CONFIG in the log: not a gliderd flight log");
  return r;
}

}  // namespace glider::firmware
