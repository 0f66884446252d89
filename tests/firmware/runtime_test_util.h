#pragma once
// A HIL runtime config for tests: the UPPGlider and the demo mission, the flight log in a fresh
// temporary folder, LCM on a udpm port of this process's own (loopback, ttl=0), a command key.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "firmware/config/runtime_config.h"

namespace glider::firmware::testing {

inline std::string temp_dir(const char* tag) {
  std::string t = std::string("/tmp/glider-") + tag + "-XXXXXX";
  if (!::mkdtemp(t.data())) std::abort();
  return t;
}

inline std::string test_lcm_url(int offset = 0) {
  const int port = 20000 + static_cast<int>((getpid() * 7 + offset) % 20000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

// 64 hex digits, mode 600.
inline std::string write_key(const std::string& dir, const char* hex =
                                 "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff") {
  const std::string p = dir + "/command.key";
  std::ofstream(p) << hex << "\n";
  ::chmod(p.c_str(), 0600);
  return p;
}

inline std::string hil_config_text(const std::string& dir, const std::string& lcm_url,
                                   const std::string& mission = "tests/firmware/data/test_mission.yaml",
                                   const std::string& extra = "") {
  const std::string src = GLIDER_SOURCE_DIR;
  return "vehicle: " + src + "/model/vehicles/uppglider.yaml\n"
         "mission: " + src + "/" + mission + "\n"
         "mode: hil\n"
         "loop: {rate_hz: 50, realtime_priority: 0, io_realtime_priority: 0, lock_memory: false}\n"
         "telemetry: {lcm_url: \"" + lcm_url + "\"}\n"
         "log: {folder: " + dir + ", name: run, flush_interval_s: 0.2}\n"
         "security: {key_file: " + dir + "/command.key, counter_file: " + dir + "/command.counter}\n"
         "hil: {seed: 3, current_ne: [0.05, 0.0]}\n" + extra;
}

inline RuntimeConfig hil_config(const std::string& dir, const std::string& lcm_url,
                                const std::string& mission = "tests/firmware/data/test_mission.yaml",
                                const std::string& extra = "") {
  write_key(dir);
  return parse_runtime_config(hil_config_text(dir, lcm_url, mission, extra), dir + "/gliderd.yaml");
}

}  // namespace glider::firmware::testing
