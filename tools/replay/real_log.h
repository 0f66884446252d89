#pragma once
// A real glider log as the navigation replay needs it, from the three vehicle types in
// ../shared/data/real-glider/ (README.md there): Slocum nav CSV, Seaglider (dives CSV + GPS CSV),
// SeaExplorer. One interface; each format maps the columns it has:
//   time, depth / gauge pressure, roll, pitch, true heading (magnetic + declination), actuator
//   positions (named, the vehicle's units), GPS fixes with a "good" flag, the vehicle's own
//   on-board dead reckoning where the file has it.
// Signs: NED / Fossen (roll > 0 starboard down, pitch > 0 nose up, heading clockwise from north).
// Errors: std::runtime_error "file:line: column 'x': ..." (the CLI exits 2 on them).
#include <limits>
#include <string>
#include <vector>

namespace glider::tools::realnav {

enum class LogFormat { kSlocum, kSeaglider, kSeaExplorer };
const char* format_name(LogFormat f);

struct GpsFix {
  double time_s = 0.0;
  double lat_deg = 0.0, lon_deg = 0.0;
  bool good = false;      // a surface fix the filter may use (see LoadOptions)
  std::string why_not;    // why it is not good ("status 1", "logged at 3.1 m", ...)
};

struct DrSample {
  double time_s = 0.0;
  double lat_deg = 0.0, lon_deg = 0.0;
};

struct RealLog {
  LogFormat format = LogFormat::kSlocum;
  std::string source;
  std::vector<double> time_s;
  std::vector<double> depth_m;        // > 0 down, NaN where none
  std::vector<double> pressure_pa;    // gauge, NaN where none
  std::vector<double> roll_rad, pitch_rad, heading_rad;  // heading true, [-pi, pi); NaN where none
  std::vector<std::string> actuator_names;               // e.g. "ballast_cc", "battpos_m"
  std::vector<std::vector<double>> actuators;            // [actuator][row], sample-and-held
  std::vector<GpsFix> fixes;                             // time order
  std::vector<DrSample> dead_reckoning;                  // on-board DR under water; empty if none
  double declination_rad = 0.0;                          // true = magnetic + declination
  std::string notes;                                     // what the loader decided (e.g. no DR)
  std::size_t rows() const { return time_s.size(); }
};

struct LoadOptions {
  // Declination, true = magnetic + declination (rad). NaN: the format's own (Slocum: -m_gps_mag_var
  // of comet, 0.068 rad; Seaglider SG542: the file's magnetic_variation, -25 deg; SeaExplorer: its
  // Declination column, taken as not yet applied).
  double declination_rad = std::numeric_limits<double>::quiet_NaN();
  // Pitch correction: pitch = scale * logged + offset (comet's author: 0.86, -0.004 rad).
  double pitch_scale = 1.0, pitch_offset = 0.0;
  // A fix logged with the vehicle deeper than this is not a surface fix (the antenna is under):
  // comet logs extrapolated fixes with status 0 while diving (README "caveat").
  double max_fix_depth_m = 1.0;
  // Seaglider: the GPS CSV (default: the dives file's name with "dives*" replaced by "gps").
  std::string gps_file;
};

// Reads the file, detects the format from its columns, maps them. Throws std::runtime_error.
RealLog load_real_log(const std::string& path, const LoadOptions& opt = {});

}  // namespace glider::tools::realnav
