#pragma once
// glider-replay: the logged inputs of every tick through the same deterministic core, and the
// outputs compared with the logged ones byte for byte (DESIGN.md, "The deterministic core of a
// tick"). The core is rebuilt from the run configuration recorded at the head of the log.
#include <cstdint>
#include <string>
#include <vector>

namespace glider::firmware {

struct ReplayResult {
  std::int64_t ticks = 0;       // inputs replayed
  std::int64_t identical = 0;   // outputs equal to the logged ones, byte for byte
  std::int64_t different = 0;
  std::int64_t unmatched = 0;   // inputs whose logged outputs are missing (log cut off)
  std::int64_t first_difference_tick = -1;
  std::string first_difference;  // which field differed first
};

// Reads the log files in order (a run's rotated parts). Throws std::runtime_error on a log that is
// not a gliderd flight log (no run configuration) or whose configuration does not load.
ReplayResult replay_logs(const std::vector<std::string>& files);

// The log files of a run: `path` itself, or, for a folder or <name>.lcmlog, its rotated parts
// <name>.lcmlog, <name>.1.lcmlog, ... in order.
std::vector<std::string> run_log_files(const std::string& path);

}  // namespace glider::firmware
