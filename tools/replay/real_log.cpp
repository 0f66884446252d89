#include "tools/replay/real_log.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "model/identification/flight_log.h"

namespace glider::tools::realnav {
namespace {

namespace mi = glider::model::identification;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = M_PI / 180.0;

std::string basename(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}
std::string dirname(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? std::string(".") : p.substr(0, s);
}

mi::CsvTable read(const std::string& path, const std::vector<std::string>& text) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  return mi::parse_csv(f, path, text);
}

double wrap(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// A column that must be there, with values in [lo, hi] where finite (else the file is in another
// unit or sign): "file:line: column 'x': value v outside [lo, hi] (unit?)".
const std::vector<double>& column(const mi::CsvTable& t, const std::string& path, const std::string& name, double lo,
                                  double hi, const char* unit) {
  const std::vector<double>& v = t.at(name, path);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i]) && (v[i] < lo || v[i] > hi))
      throw std::runtime_error(path + ":" + std::to_string(t.lines[i]) + ": column '" + name + "': value " +
                               std::to_string(v[i]) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                               "] " + unit);
  }
  return v;
}

void check_time(const mi::CsvTable& t, const std::string& path, const std::vector<double>& time) {
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (!std::isfinite(time[i]))
      throw std::runtime_error(path + ":" + std::to_string(t.lines[i]) + ": column 'time_s': empty");
    if (i > 0 && time[i] < time[i - 1])
      throw std::runtime_error(path + ":" + std::to_string(t.lines[i]) + ": column 'time_s': goes back in time");
  }
}

// Sample-and-hold of a sparse actuator column (Slocum values are logged only when they change).
std::vector<double> held(const std::vector<double>& v) {
  std::vector<double> out(v.size(), kNaN);
  double last = kNaN;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) last = v[i];
    out[i] = last;
  }
  return out;
}

void add_actuator(RealLog& log, const mi::CsvTable& t, const std::string& name) {
  if (!t.has(name)) return;
  log.actuator_names.push_back(name);
  log.actuators.push_back(held(t.columns.at(name)));
}

void set_attitude(RealLog& log, const std::vector<double>& roll, const std::vector<double>& pitch,
                  const std::vector<double>& heading_mag, const LoadOptions& opt) {
  const std::size_t n = log.rows();
  log.roll_rad.resize(n);
  log.pitch_rad.resize(n);
  log.heading_rad.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    log.roll_rad[i] = roll[i];
    log.pitch_rad[i] = opt.pitch_scale * pitch[i] + opt.pitch_offset;
    log.heading_rad[i] = std::isfinite(heading_mag[i]) ? wrap(heading_mag[i] + log.declination_rad) : kNaN;
  }
}

// The vehicle-parameter file beside the logs (README: vehicle_parameters_from_files.json), if it
// has an entry for this log: a Slocum's m_gps_mag_var (mag = true + mag_var, > 0 west, so the
// declination is -mag_var) or a Seaglider's magnetic_variation_deg (taken as the declination,
// east > 0: -25 deg at 43 S 8 E).
double declination_from_parameters(const std::string& path, LogFormat f) {
  const std::string json = dirname(path) + "/vehicle_parameters_from_files.json";
  std::ifstream probe(json);
  if (!probe) return kNaN;
  YAML::Node root;
  try {
    root = YAML::LoadFile(json);
  } catch (const YAML::Exception&) {
    return kNaN;
  }
  const std::string base = basename(path);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (base.rfind(key, 0) != 0 && !(f == LogFormat::kSeaglider && base.rfind("seaglider_sg542_2016", 0) == 0 &&
                                     key == "seaglider_sg542_2016"))
      continue;
    const YAML::Node e = kv.second;
    if (f == LogFormat::kSlocum && e["m_gps_mag_var"] && e["m_gps_mag_var"]["values"])
      return -e["m_gps_mag_var"]["values"][0].as<double>();
    if (f == LogFormat::kSeaglider && e["magnetic_variation_deg"]) {
      const YAML::Node v = e["magnetic_variation_deg"];
      const YAML::Node x = v.IsMap() && v["values"] ? v["values"][0] : (v.IsMap() && v["value"] ? v["value"] : v);
      if (x.IsScalar()) return x.as<double>() * kDeg;
    }
  }
  return kNaN;
}

// The columns every format has: time and depth, and the gauge pressure where the format logs it.
RealLog read_common(const mi::CsvTable& t, const std::string& path, LogFormat format, bool has_pressure) {
  RealLog log;
  log.format = format;
  log.time_s = t.at("time_s", path);
  check_time(t, path, log.time_s);
  log.depth_m = column(t, path, "depth_m", -5.0, 1.2e4, "m");
  if (has_pressure) log.pressure_pa = column(t, path, "pressure_pa", -1e5, 1.2e8, "Pa (gauge)");
  else log.pressure_pa.assign(log.rows(), kNaN);
  return log;
}

// The declination: the option's, else the one of the log's parameter file, else `fallback`.
double declination(const std::string& path, LogFormat format, const LoadOptions& opt, double fallback) {
  if (std::isfinite(opt.declination_rad)) return opt.declination_rad;
  const double d = declination_from_parameters(path, format);
  return std::isfinite(d) ? d : fallback;
}

// Roll, pitch and magnetic heading, once log.declination_rad is known.
void read_attitude(RealLog& log, const mi::CsvTable& t, const std::string& path, const LoadOptions& opt) {
  const auto& roll = column(t, path, "roll_rad", -M_PI, M_PI, "rad");
  const auto& pitch = column(t, path, "pitch_rad", -M_PI / 2, M_PI / 2, "rad");
  const auto& heading = column(t, path, "heading_rad", -2.0 * M_PI, 2.0 * M_PI, "rad");
  set_attitude(log, roll, pitch, heading, opt);
}

RealLog load_slocum(const mi::CsvTable& t, const std::string& path, const LoadOptions& opt) {
  RealLog log = read_common(t, path, LogFormat::kSlocum, true);
  log.declination_rad = declination(path, log.format, opt, 0.0);
  read_attitude(log, t, path, opt);
  for (const char* a : {"ballast_cc", "battpos_m", "fin_rad"}) add_actuator(log, t, a);
  const auto& lat = column(t, path, "gps_lat_deg", -90.0, 90.0, "deg");
  const auto& lon = column(t, path, "gps_lon_deg", -180.0, 180.0, "deg");
  const auto& status = t.at("gps_status", path);
  const auto& dr_state = t.at("dr_state", path);
  const auto& lat_dr = column(t, path, "lat_dr_deg", -90.0, 90.0, "deg");
  const auto& lon_dr = column(t, path, "lon_dr_deg", -180.0, 180.0, "deg");
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (std::isfinite(lat[i]) && std::isfinite(lon[i])) {
      GpsFix f{log.time_s[i], lat[i], lon[i], false, ""};
      const double s = dr_state[i];
      if (status[i] != 0.0) f.why_not = "gps_status " + std::to_string(static_cast<int>(status[i]));
      else if (!(s == 2.0 || s == 3.0 || s == 4.0)) f.why_not = "dr_state " + std::to_string(static_cast<int>(s));
      else if (!(log.depth_m[i] <= opt.max_fix_depth_m)) f.why_not = "logged at " + std::to_string(log.depth_m[i]) + " m";
      else f.good = true;
      log.fixes.push_back(f);
    }
    // The on-board DR under water (dr_state 1); at the surface m_lat/m_lon is the fix itself.
    if (std::isfinite(lat_dr[i]) && std::isfinite(lon_dr[i]) && dr_state[i] == 1.0)
      log.dead_reckoning.push_back({log.time_s[i], lat_dr[i], lon_dr[i]});
  }
  return log;
}

RealLog load_seaglider(const mi::CsvTable& t, const std::string& path, const LoadOptions& opt) {
  RealLog log = read_common(t, path, LogFormat::kSeaglider, true);
  log.declination_rad = declination(path, log.format, opt, -25.0 * kDeg);  // the file's magnetic_variation
  read_attitude(log, t, path, opt);
  for (const char* a : {"vbd_cc", "pitch_mass_pos_m", "roll_mass_deg"}) add_actuator(log, t, a);
  // The GPS fixes: a file of their own (3 per dive: before the dive, at the dive start, after it).
  std::string gps = opt.gps_file;
  if (gps.empty()) {
    const std::string base = basename(path);
    const auto k = base.find("dives");
    if (k == std::string::npos) throw std::runtime_error(path + ": Seaglider log: give its GPS file (--gps)");
    gps = dirname(path) + "/" + base.substr(0, k) + "gps.csv";
  }
  const mi::CsvTable g = read(gps, {"fix"});
  const auto& gt = g.at("time_s", gps);
  check_time(g, gps, gt);
  const auto& glat = column(g, gps, "gps_lat_deg", -90.0, 90.0, "deg");
  const auto& glon = column(g, gps, "gps_lon_deg", -180.0, 180.0, "deg");
  for (std::size_t i = 0; i < g.rows(); ++i) {
    if (!std::isfinite(glat[i]) || !std::isfinite(glon[i]))
      throw std::runtime_error(gps + ":" + std::to_string(g.lines[i]) + ": column 'gps_lat_deg': empty");
    // GPS1 of a dive repeats the previous dive's GPSE (same time): kept once.
    if (!log.fixes.empty() && log.fixes.back().time_s == gt[i]) continue;
    log.fixes.push_back({gt[i], glat[i], glon[i], true, ""});
  }
  // lat_deg/lon_deg of the dives file are the basestation's post-processed track (current-corrected
  // between fixes), not on-board dead reckoning: no DR.
  return log;
}

RealLog load_seaexplorer(const mi::CsvTable& t, const std::string& path, const LoadOptions& opt) {
  RealLog log = read_common(t, path, LogFormat::kSeaExplorer, false);
  const auto& decl = column(t, path, "declination_deg", -90.0, 90.0, "deg");
  double d = kNaN;
  for (double x : decl)
    if (std::isfinite(x)) {
      d = x * kDeg;
      break;
    }
  log.declination_rad = std::isfinite(opt.declination_rad) ? opt.declination_rad : (std::isfinite(d) ? d : 0.0);
  read_attitude(log, t, path, opt);
  for (const char* a : {"ballast_cc", "linmass_pos_mm", "rollmass_pos_deg"}) add_actuator(log, t, a);
  const auto& state = t.at("nav_state", path);
  const auto& lat = column(t, path, "lat_deg", -90.0, 90.0, "deg");
  const auto& lon = column(t, path, "lon_deg", -180.0, 180.0, "deg");
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (!std::isfinite(lat[i]) || !std::isfinite(lon[i])) continue;
    if (state[i] == 116.0) {
      // At the surface (116) the navigation position is the GPS; a repeated value is not a new fix.
      if (!log.fixes.empty() && log.fixes.back().lat_deg == lat[i] && log.fixes.back().lon_deg == lon[i]) continue;
      GpsFix f{log.time_s[i], lat[i], lon[i], true, ""};
      if (!(log.depth_m[i] <= opt.max_fix_depth_m + 1.0)) {  // its depth reads ~1 m afloat
        f.good = false;
        f.why_not = "logged at " + std::to_string(log.depth_m[i]) + " m";
      }
      log.fixes.push_back(f);
    } else if (state[i] == 100.0 || state[i] == 110.0 || state[i] == 117.0 || state[i] == 118.0) {
      log.dead_reckoning.push_back({log.time_s[i], lat[i], lon[i]});  // estimated between fixes
    }
  }
  // A position that under water only repeats the last fix is not a dead reckoning.
  std::size_t held = 0;
  for (std::size_t k = 1; k < log.dead_reckoning.size(); ++k)
    held += log.dead_reckoning[k].lat_deg == log.dead_reckoning[k - 1].lat_deg &&
            log.dead_reckoning[k].lon_deg == log.dead_reckoning[k - 1].lon_deg;
  if (log.dead_reckoning.size() > 1 && held > 0.95 * static_cast<double>(log.dead_reckoning.size() - 1)) {
    log.notes = "lat/lon under water is held at the last fix in " + std::to_string(held) + " of " +
                std::to_string(log.dead_reckoning.size() - 1) + " samples: no on-board DR in this file";
    log.dead_reckoning.clear();
  }
  return log;
}

}  // namespace

const char* format_name(LogFormat f) {
  switch (f) {
    case LogFormat::kSlocum: return "Slocum";
    case LogFormat::kSeaglider: return "Seaglider";
    case LogFormat::kSeaExplorer: return "SeaExplorer";
  }
  return "?";
}

RealLog load_real_log(const std::string& path, const LoadOptions& opt) {
  if (!(std::isfinite(opt.pitch_scale) && opt.pitch_scale > 0.5 && opt.pitch_scale < 2.0))
    throw std::runtime_error("pitch scale must be in (0.5, 2)");
  if (!std::isfinite(opt.pitch_offset) || std::abs(opt.pitch_offset) > 0.5)
    throw std::runtime_error("pitch offset must be within +-0.5 rad");
  // Text columns of the three formats (skipped by the parser).
  const mi::CsvTable t = read(path, {"derived_phase", "fix"});
  RealLog log;
  if (t.has("lat_dr_deg")) log = load_slocum(t, path, opt);
  else if (t.has("vbd_cc") && t.has("dive")) log = load_seaglider(t, path, opt);
  else if (t.has("nav_state")) log = load_seaexplorer(t, path, opt);
  else
    throw std::runtime_error(path + ":1: not a Slocum nav (lat_dr_deg), Seaglider (vbd_cc, dive) or SeaExplorer "
                             "(nav_state) log");
  log.source = path;
  if (log.rows() < 10) throw std::runtime_error(path + ": fewer than 10 rows");
  return log;
}

}  // namespace glider::tools::realnav
