// gliderd: the onboard runtime. On the vehicle: `gliderd --config /etc/gliderd/gliderd.yaml`.
// On the bench: `gliderd --config firmware/config/hil.yaml --hil [--lockstep]`.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "firmware/app/runtime.h"
#include "firmware/config/runtime_config.h"

int main(int argc, char** argv) {
  using namespace glider::firmware;
  CLI::App app{"gliderd: the UPPGlider onboard runtime (loop, estimator, controller, supervisor)"};
  std::string config_file = "/etc/gliderd/gliderd.yaml";
  std::string out_dir, lcm_url, mission_file, key_file;
  bool hil = false, lockstep = false, realtime = false, check = false, external_plant = false;
  RuntimeOptions opt;
  app.add_option("-c,--config", config_file, "runtime config (YAML)")->check(CLI::ExistingFile);
  app.add_flag("--hil", hil, "hardware-in-the-loop: the simulated plant behind the drivers");
  app.add_flag("--lockstep", lockstep, "HIL on simulated time, as fast as the CPU allows");
  app.add_flag("--external-plant", external_plant,
               "HIL against glider-plant, its own process, over LCM (hil.plant: external; real time)");
  app.add_flag("--realtime", realtime, "HIL at real time (the default for --hil without --lockstep)");
  app.add_option("--out", out_dir, "folder for the flight log (overrides log.folder)");
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides telemetry.lcm_url)");
  app.add_option("--key", key_file, "command key file (overrides security.key_file)")->check(CLI::ExistingFile);
  app.add_option("--mission", mission_file, "mission file (overrides the config's)")->check(CLI::ExistingFile);
  app.add_option("--duration", opt.duration_s, "stop after this many seconds (0: at the mission's end)")
      ->check(CLI::Range(0.0, 30.0 * 86400.0));
  app.add_option("--max-duration", opt.max_duration_s,
                 "stop after this many seconds even if the mission has not ended (0: no cap)")
      ->check(CLI::Range(0.0, 30.0 * 86400.0));
  app.add_option("--linger", opt.linger_after_end_s, "HIL: seconds to keep running after the mission ends")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--faults", opt.faults_file, "HIL: a fault scenario (YAML) to inject")->check(CLI::ExistingFile);
  app.add_flag("--progress", opt.progress, "one-line progress on stderr");
  app.add_flag("--quiet", opt.quiet, "no summary");
  app.add_flag("--check-config", check, "check the config, vehicle and mission files, then exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (lockstep && realtime) {
    std::fprintf(stderr, "gliderd: --lockstep and --realtime exclude each other\n");
    return 2;
  }
  try {
    RuntimeConfig config = load_runtime_config(config_file);
    if (hil || lockstep || external_plant) config.mode = RunMode::kHil;
    if (external_plant) config.hil.external_plant = true;
    if (!out_dir.empty()) {
      config.log.folder = out_dir;
      config.log.name = "run";
      config.security.counter_file = out_dir + "/command.counter";
    }
    if (!key_file.empty()) config.security.key_file = key_file;
    if (!lcm_url.empty()) config.telemetry.lcm_url = lcm_url;
    if (!mission_file.empty()) config.mission_file = mission_file;
    opt.lockstep = lockstep;
    if (lockstep && config.mode != RunMode::kHil) {
      std::fprintf(stderr, "gliderd: --lockstep needs HIL mode\n");
      return 2;
    }
    Runtime runtime(config, opt);
    if (check) {
      std::printf("gliderd: %s, %s and %s are valid\n", config.file.c_str(), config.vehicle_file.c_str(),
                  config.mission_file.c_str());
      return 0;
    }
    return runtime.run();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "gliderd: refused: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gliderd: cannot start: %s\n", e.what());
    return 1;
  }
}
