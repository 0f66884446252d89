// glider-plant: the simulated plant of HIL as its own process, for a gliderd run as deployed
// (config hil.plant: external). Both read the same config:
//   glider-plant --config firmware/config/hil.yaml &
//   gliderd --config firmware/config/hil.yaml --hil --external-plant
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>

#include "firmware/app/runtime.h"
#include "firmware/config/runtime_config.h"
#include "firmware/hil/plant_server.h"

int main(int argc, char** argv) {
  using namespace glider::firmware;
  CLI::App app{"glider-plant: the simulated UPPGlider plant and its buses, served over LCM to gliderd"};
  std::string config_file, lcm_url, mission_file;
  double duration_s = 0.0;
  bool quiet = false;
  app.add_option("-c,--config", config_file, "runtime config (YAML), the one gliderd reads")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides telemetry.lcm_url)");
  app.add_option("--mission", mission_file, "mission file: its origin places the GPS fixes (overrides the config's)")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration_s, "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 30.0 * 86400.0));
  app.add_flag("--quiet", quiet, "no counters at the end");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    RuntimeConfig config = load_runtime_config(config_file);
    if (!lcm_url.empty()) config.telemetry.lcm_url = lcm_url;
    if (!mission_file.empty()) config.mission_file = mission_file;
    const glider::model::VehicleParams vehicle = load_vehicle(config);
    const LoadedMission mission = load_mission(config, vehicle);
    // Without a mission origin the fixes sit about (0 N, 0 E); gliderd then takes its first fix as
    // the origin, as on the vehicle.
    PlantServer server(config, vehicle, mission.mission.has_origin ? mission.mission.origin : glider::model::GeoOrigin{});
    std::signal(SIGINT, [](int) { PlantServer::request_stop(); });
    std::signal(SIGTERM, [](int) { PlantServer::request_stop(); });
    std::fprintf(stderr, "glider-plant: serving %s on %s\n", config.vehicle_file.c_str(),
                 config.telemetry.lcm_url.c_str());
    const int rc = server.run(duration_s);
    if (!quiet) {
      const PlantServerCounters& c = server.counters();
      std::printf("glider-plant: %.1f s simulated; I2C requests %llu (refused %llu), CAN to nodes %llu, from "
                  "nodes %llu (refused %llu), GPS fixes %llu, plant errors %llu\n",
                  server.world().plant().time(), static_cast<unsigned long long>(c.i2c_requests),
                  static_cast<unsigned long long>(c.i2c_refused), static_cast<unsigned long long>(c.can_to_nodes),
                  static_cast<unsigned long long>(c.can_from_nodes), static_cast<unsigned long long>(c.can_refused),
                  static_cast<unsigned long long>(c.gps_fixes), static_cast<unsigned long long>(c.plant_errors));
    }
    return rc;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "glider-plant: refused: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glider-plant: cannot start: %s\n", e.what());
    return 1;
  }
}
