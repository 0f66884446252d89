// glider-ident flight: identify the flight model (drag, lift, volume, ...) from a flight log and
// validate it on the part of the log not used in the fit. The computation is in
// model/identification/flight_*.h; this file reads the logs (Slocum CSVs, a generic CSV, the
// project's LCM logs), prints the tables and writes the vehicle-file fragment; with --params it
// applies such a fragment to a new log instead (predict and score only). docs/flight_model.md.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <lcm/lcm-cpp.hpp>
#include <yaml-cpp/yaml.h>

#include "commands.h"
#include "tools/cli_range.h"
#include "glider_msgs/actuators_t.hpp"
#include "glider_msgs/estimate_t.hpp"
#include "glider_msgs/pressure_t.hpp"
#include "glider_msgs/vehicle_state_t.hpp"
#include "model/identification/flight_fit.h"
#include "model/identification/flight_score.h"
#include "model/identification/flight_seawater.h"

namespace glider::ident {

namespace mi = glider::model::identification;

namespace {

struct FlightOptions {
  std::string nav, ctd, csv, lcm_log, out, predictions;
  // Generic CSV column names (defaults: the comet ctd_flight file).
  std::string col_time = "time_s", col_pressure = "pressure_pa", col_depth, col_pitch = "pitch_corrected_rad",
              col_ballast = "ballast_interp_cc", col_density = "density_insitu_kgm3",
              col_speed = "speed_through_water_dvl_mps", col_temperature = "temperature_degc",
              col_conductivity = "conductivity_spm";
  // The optional columns named on the command line: a name that is not in the file is an error
  // (a misspelt option must not fall back silently to the log without that column).
  bool col_speed_given = false, col_density_given = false, col_temperature_given = false,
       col_conductivity_given = false;
  std::string pitch_channel = "GLIDER_TRUTH";
  double rho0 = 1025.0;
  double fit_fraction = 0.5;
  std::string split_at = "yo";
  double surface_depth = std::nan("");  // --surface-depth: NaN keeps the defaults (cycles 1 m, model 0.5 m)  // --split-at: yo (surfacing or top inflection) or surfacing
  double fit_until = std::nan("");
  std::string model = "dynamic";
  std::string fit = "C_D0,V_g,epsilon";
  double mass = 70.0, V_g = std::nan(""), C_D0 = 0.15, a_h = 3.8, epsilon = 5e-10, area = 0.1;
  double aspect_ratio = 7.0, sweep_deg = 43.0, k1 = 0.2, k2 = 0.92;
  double pitch_scale = 1.0, pitch_offset = 0.0, V_air = 0.0, alpha_T = 0.0, T_ref = 10.0;
  double huber = 1.5, speed_weight = 0.0, fit_min_depth = 5.0, eval_min_depth = 3.0;
  double input_delay = 0.0, delay_search = 4.0;
  bool raw_w = false;
  std::string params;  // --params: apply this fitted model, predict only
  double eval_max_depth = std::numeric_limits<double>::infinity();
  double dvl_min_speed = 0.0, dvl_max_speed = std::numeric_limits<double>::infinity();
  double dvl_median_window = 0.0, dvl_max_median_dev = std::numeric_limits<double>::infinity();
  bool input_delay_given = false;  // --input-delay on the command line: no search
};

std::ifstream open_or_throw(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(what + ": cannot open '" + path + "'");
  return f;
}

mi::CsvTable read_table(const std::string& path, const std::string& what) {
  auto f = open_or_throw(path, what);
  return mi::parse_csv(f, what + " " + path, {"derived_phase"});
}

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v);
  for (double& x : out) x *= k;
  return out;
}

// Density: a column if present; else from the CTD's conductivity and temperature (PSS-78 and
// EOS-80) when the table has both; else the constant rho0 (said so on stderr).
std::vector<double> density_from_table(const mi::CsvTable& t, const std::string& col, const std::string& col_t,
                                       const std::string& col_c, const std::vector<double>& pressure_pa,
                                       double rho0, const std::string& what) {
  if (!col.empty() && t.has(col)) return t.at(col, what);
  if (!col_t.empty() && !col_c.empty() && t.has(col_t) && t.has(col_c) && !pressure_pa.empty()) {
    const auto& T = t.at(col_t, what);
    const auto& C = t.at(col_c, what);
    std::vector<double> rho(T.size(), mi::kNaN);
    for (std::size_t i = 0; i < T.size(); ++i) {
      const double S = mi::practical_salinity(C[i], T[i], pressure_pa[i]);
      if (std::isfinite(S) && S > 0.5) rho[i] = mi::density_eos80(S, T[i], pressure_pa[i]);
    }
    std::cerr << fmt::format("glider-ident flight: {}: density from '{}' and '{}' (PSS-78, EOS-80)\n", what,
                             col_c, col_t);
    return rho;
  }
  std::cerr << fmt::format("glider-ident flight: {} has no density column '{}' nor conductivity and temperature: "
                           "using rho0 = {} kg/m^3\n", what, col, rho0);
  return std::vector<double>(t.rows(), rho0);
}

mi::FlightSeries from_generic_csv(const mi::CsvTable& t, const FlightOptions& o, const std::string& what) {
  const auto require_named = [&](bool given, const char* option, const std::string& col) {
    if (given && !col.empty() && !t.has(col))
      throw std::invalid_argument(std::string(option) + ": " + what + " has no column '" + col + "'");
  };
  require_named(o.col_speed_given, "--col-speed", o.col_speed);
  require_named(o.col_density_given, "--col-density", o.col_density);
  require_named(o.col_temperature_given, "--col-temperature", o.col_temperature);
  require_named(o.col_conductivity_given, "--col-conductivity", o.col_conductivity);
  mi::FlightSeries s;
  s.source = o.csv;
  s.line = t.lines;
  const bool rho_column = !o.col_density.empty() && t.has(o.col_density);
  s.column = {{"time", o.col_time}, {"pressure", o.col_depth.empty() ? o.col_pressure : o.col_depth + " x rho0 g"},
              {"pitch", o.col_pitch}, {"ballast", o.col_ballast}, {"density", rho_column ? o.col_density : ""},
              {"speed", o.col_speed}};
  s.time_s = t.at(o.col_time, what);
  if (!o.col_depth.empty()) {
    // Depth to gauge pressure with rho0 (EOS pressure term only; the density column is in-situ).
    const auto& z = t.at(o.col_depth, what);
    s.pressure_pa.resize(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) s.pressure_pa[i] = z[i] * o.rho0 * mi::kGravity;
  } else {
    s.pressure_pa = t.at(o.col_pressure, what);
  }
  s.density_kgm3 = density_from_table(t, o.col_density, o.col_temperature, o.col_conductivity, s.pressure_pa,
                                      o.rho0, what);
  s.pitch_rad = t.at(o.col_pitch, what);
  s.ballast_m3 = scaled(t.at(o.col_ballast, what), 1e-6);
  s.speed_mps = (!o.col_speed.empty() && t.has(o.col_speed)) ? t.at(o.col_speed, what)
                                                             : std::vector<double>(t.rows(), mi::kNaN);
  s.temperature_degc = (!o.col_temperature.empty() && t.has(o.col_temperature))
                           ? t.at(o.col_temperature, what)
                           : std::vector<double>(t.rows(), mi::kNaN);
  return s;
}

// Slocum logs: the CTD (1 Hz, sci clock) is the time base; pitch and ballast come from the CTD
// file when it carries them (the comet ctd_flight file, pitch already tilt-corrected) and are
// otherwise interpolated from the nav file (raw m_pitch: give --pitch-scale/--pitch-offset).
// Without a CTD file the nav cycle (4 s) is the time base.
mi::FlightSeries from_slocum(const FlightOptions& o) {
  mi::FlightSeries s;
  std::unique_ptr<mi::CsvTable> nav;
  if (!o.nav.empty()) nav = std::make_unique<mi::CsvTable>(read_table(o.nav, "nav file"));
  if (o.ctd.empty()) {
    if (!nav) throw std::runtime_error("glider-ident flight: give --nav and/or --ctd, --csv or --lcm-log");
    s.time_s = nav->at("time_s", "nav file");
    s.pressure_pa = nav->at("pressure_pa", "nav file");
    s.pitch_rad = nav->at("pitch_rad", "nav file");
    s.ballast_m3 = scaled(nav->at("ballast_cc", "nav file"), 1e-6);
    s.density_kgm3 = density_from_table(*nav, "", "", "", s.pressure_pa, o.rho0, "nav file");
    s.speed_mps.assign(s.size(), mi::kNaN);
    return s;
  }
  const mi::CsvTable ctd = read_table(o.ctd, "ctd file");
  s.source = o.ctd;
  s.line = ctd.lines;
  s.column = {{"time", "time_s"}, {"pressure", "pressure_pa"},
              {"density", ctd.has("density_insitu_kgm3") ? "density_insitu_kgm3" : ""},
              {"pitch", ctd.has("pitch_corrected_rad") ? "pitch_corrected_rad" : ""},
              {"ballast", ctd.has("ballast_interp_cc") ? "ballast_interp_cc" : ""},
              {"speed", ctd.has("speed_through_water_dvl_mps") ? "speed_through_water_dvl_mps" : ""}};
  s.time_s = ctd.at("time_s", "ctd file");
  s.pressure_pa = ctd.at("pressure_pa", "ctd file");
  s.density_kgm3 = density_from_table(ctd, "density_insitu_kgm3", "temperature_degc", "conductivity_spm",
                                      s.pressure_pa, o.rho0, "ctd file");
  auto from_nav = [&](const std::string& nav_col) {
    if (!nav) {
      throw std::runtime_error("ctd file " + o.ctd + " has no " + nav_col +
                               " equivalent: give the nav file too (--nav)");
    }
    return mi::interpolate_finite(nav->at("time_s", "nav file"), nav->at(nav_col, "nav file"), s.time_s);
  };
  s.pitch_rad = ctd.has("pitch_corrected_rad") ? ctd.at("pitch_corrected_rad", "ctd file") : from_nav("pitch_rad");
  s.ballast_m3 = scaled(ctd.has("ballast_interp_cc") ? ctd.at("ballast_interp_cc", "ctd file")
                                                      : from_nav("ballast_cc"), 1e-6);
  s.speed_mps = ctd.has("speed_through_water_dvl_mps") ? ctd.at("speed_through_water_dvl_mps", "ctd file")
                                                        : std::vector<double>(s.size(), mi::kNaN);
  s.temperature_degc = ctd.has("temperature_degc") ? ctd.at("temperature_degc", "ctd file")
                                                   : std::vector<double>(s.size(), mi::kNaN);
  return s;
}

// The project's own LCM log: depth from GLIDER_PRESSURE (the time base), pitch from the chosen
// channel (GLIDER_TRUTH vehicle_state_t or GLIDER_ESTIMATE estimate_t, euler[1]), ballast mass from
// GLIDER_ACTUATORS (kg, > 0 heavy: dV_b = -m_b / rho0), speed through water from GLIDER_TRUTH.
mi::FlightSeries from_lcm(const FlightOptions& o) {
  lcm::LogFile log(o.lcm_log, "r");
  if (!log.good()) throw std::runtime_error("lcm log: cannot open '" + o.lcm_log + "'");
  std::vector<double> tp, depth, tpi, pitch, tb, mb, tu, speed;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel == "GLIDER_PRESSURE") {
      glider_msgs::pressure_t m{};
      if (m.decode(ev->data, 0, ev->datalen) < 0) throw std::runtime_error("lcm log: bad GLIDER_PRESSURE message");
      tp.push_back(static_cast<double>(m.utime) * 1e-6);
      depth.push_back(m.depth);
    } else if (ev->channel == "GLIDER_ACTUATORS") {
      glider_msgs::actuators_t m{};
      if (m.decode(ev->data, 0, ev->datalen) < 0) throw std::runtime_error("lcm log: bad GLIDER_ACTUATORS message");
      tb.push_back(static_cast<double>(m.utime) * 1e-6);
      mb.push_back(m.ballast);
    } else if (ev->channel == "GLIDER_TRUTH") {
      glider_msgs::vehicle_state_t m{};
      if (m.decode(ev->data, 0, ev->datalen) < 0) throw std::runtime_error("lcm log: bad GLIDER_TRUTH message");
      tu.push_back(static_cast<double>(m.utime) * 1e-6);
      speed.push_back(m.speed);
      if (o.pitch_channel == "GLIDER_TRUTH") {
        tpi.push_back(tu.back());
        pitch.push_back(m.euler[1]);
      }
    } else if (ev->channel == "GLIDER_ESTIMATE" && o.pitch_channel == "GLIDER_ESTIMATE") {
      glider_msgs::estimate_t m{};
      if (m.decode(ev->data, 0, ev->datalen) < 0) throw std::runtime_error("lcm log: bad GLIDER_ESTIMATE message");
      tpi.push_back(static_cast<double>(m.utime) * 1e-6);
      pitch.push_back(m.euler[1]);
    }
  }
  auto need = [&](const std::vector<double>& v, const std::string& ch) {
    if (v.empty()) throw std::runtime_error("lcm log " + o.lcm_log + ": no " + ch + " messages");
  };
  need(tp, "GLIDER_PRESSURE");
  need(tpi, o.pitch_channel);
  need(tb, "GLIDER_ACTUATORS");
  mi::FlightSeries s;
  s.time_s = tp;
  s.density_kgm3.assign(tp.size(), o.rho0);
  s.pressure_pa.resize(tp.size());
  for (std::size_t i = 0; i < tp.size(); ++i) s.pressure_pa[i] = depth[i] * o.rho0 * mi::kGravity;
  s.pitch_rad = mi::interpolate_finite(tpi, pitch, tp);
  s.ballast_m3 = scaled(mi::interpolate_finite(tb, mb, tp), -1.0 / o.rho0);
  s.speed_mps = tu.empty() ? std::vector<double>(tp.size(), mi::kNaN) : mi::interpolate_finite(tu, speed, tp);
  return s;
}

// The fragment `--out` writes, read back: the flight model to apply (--params). Every key of the
// fragment is known; the derived ones (a_w, C_D1) must follow from the geometry, the report ones
// (density_reference, hydro_equivalent, validation) are ignored. Unknown keys are refused.
struct AppliedParams {
  mi::FlightParams p;
  std::string model = "dynamic";
  double input_delay_s = 0.0;
};

AppliedParams read_params_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error("params file: cannot open '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("params file '" + path + "': YAML error: " + e.what());
  }
  const std::string where = "params file '" + path + "'";
  const YAML::Node fm = root.IsMap() ? root["flight_model"] : YAML::Node();
  if (!fm || !fm.IsMap()) throw std::runtime_error(where + ": missing map 'flight_model' (a glider-ident flight --out file)");
  AppliedParams a;
  mi::FlightParams& p = a.p;
  struct Key {
    const char* name;
    double* target;  // nullptr: accepted, not used
  };
  double a_w = mi::kNaN, C_D1 = mi::kNaN;
  const Key keys[] = {{"mass", &p.mass},       {"V_g", &p.V_g},
                      {"C_D0", &p.C_D0},       {"a_h", &p.a_h},
                      {"a_w", &a_w},           {"C_D1", &C_D1},
                      {"epsilon", &p.epsilon}, {"pitch_scale", &p.pitch_scale},
                      {"pitch_offset", &p.pitch_offset}, {"V_air", &p.V_air},
                      {"S", &p.S},             {"aspect_ratio", &p.aspect_ratio},
                      {"sweep", &p.sweep},     {"oswald", &p.oswald},
                      {"C_D1_hull", &p.C_D1_hull}, {"k1", &p.k1},
                      {"k2", &p.k2},           {"input_delay_s", &a.input_delay_s},
                      {"alpha_T", &p.alpha_T}, {"T_ref", &p.T_ref},
                      {"density_reference", nullptr}};
  for (auto it = fm.begin(); it != fm.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (k == "model" || k == "hydro_equivalent" || k == "validation") continue;
    if (std::none_of(std::begin(keys), std::end(keys), [&](const Key& x) { return k == x.name; }))
      throw std::runtime_error(where + ": flight_model." + k + ": unknown key");
  }
  for (const Key& k : keys) {
    const YAML::Node v = fm[k.name];
    if (!v) {
      // Optional: older fragments have no delay and no thermal term.
      if (k.target == &a.input_delay_s || k.target == &p.alpha_T || k.target == &p.T_ref || k.target == nullptr)
        continue;
      throw std::runtime_error(where + ": flight_model." + k.name + ": missing");
    }
    double x = 0.0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(where + ": flight_model." + k.name + ": not a number");
    }
    if (!std::isfinite(x)) throw std::runtime_error(where + ": flight_model." + k.name + ": not finite");
    if (k.target) *k.target = x;
  }
  a.model = fm["model"] ? fm["model"].as<std::string>() : "dynamic";
  if (a.model != "dynamic" && a.model != "steady")
    throw std::runtime_error(where + ": flight_model.model: must be dynamic or steady, got '" + a.model + "'");
  if (!(p.mass > 0.0 && p.V_g > 0.0 && p.S > 0.0 && p.aspect_ratio > 0.0))
    throw std::runtime_error(where + ": flight_model: mass, V_g, S and aspect_ratio must be > 0");
  // The file prints a_w and C_D1 to 4 decimals: they must be the ones its geometry gives.
  if (std::abs(a_w - p.a_w()) > 6e-5 || std::abs(C_D1 - p.C_D1()) > 6e-5)
    throw std::runtime_error(fmt::format("{}: flight_model.a_w = {} and C_D1 = {} do not follow from aspect_ratio, "
                                         "sweep and oswald ({:.4f}, {:.4f}): edit those, not the derived values",
                                         where, a_w, C_D1, p.a_w(), p.C_D1()));
  return a;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string cms(const mi::Stat& st) {
  if (st.n == 0) return fmt::format("{:>8} {:>8} {:>6}", "-", "-", 0);
  return fmt::format("{:8.2f} {:8.2f} {:6d}", st.rms * 100.0, st.bias * 100.0, st.n);
}

void write_fragment(const std::string& path, const mi::FitReport& r, const FlightOptions& o,
                    double rho_mean, const std::string& source) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  const auto& p = r.params;
  auto se = [&](const char* n) {
    auto it = r.standard_error.find(n);
    return it == r.standard_error.end() ? std::string("fixed") : fmt::format("+- {:.3g}", it->second);
  };
  const double q = 0.5 * rho_mean * p.S;  // eq. 21 coefficients: K = 1/2 rho S C
  f << "# Flight model identified by glider-ident flight from " << source << "\n"
    << "# (docs/flight_model.md). Values after '#' are standard errors (inflated for serially\n"
    << "# correlated residuals) or 'fixed' when the parameter was not fitted.\n"
    << "flight_model:\n"
    << "  model: " << o.model << "\n"
    << fmt::format("  mass: {:.4f}            # kg, fixed\n", p.mass)
    << fmt::format("  V_g: {:.9f}       # m^3 {}\n", p.V_g, se("V_g"))
    << fmt::format("  C_D0: {:.7f}         # - {}\n", p.C_D0, se("C_D0"))
    << fmt::format("  a_h: {:.6f}           # 1/rad hull lift slope {}\n", p.a_h, se("a_h"))
    << fmt::format("  a_w: {:.4f}             # 1/rad wing lift slope (from AR, sweep)\n", p.a_w())
    << fmt::format("  C_D1: {:.4f}            # 1/rad^2 induced drag\n", p.C_D1())
    << fmt::format("  epsilon: {:.6g}         # 1/Pa hull compressibility {}\n", p.epsilon, se("epsilon"))
    << fmt::format("  pitch_scale: {:.6f}   # - {}\n", p.pitch_scale, se("pitch_scale"))
    << fmt::format("  pitch_offset: {:.7f}  # rad {}\n", p.pitch_offset, se("pitch_offset"))
    << fmt::format("  V_air: {:.6g}           # m^3 trapped air at the surface {}\n", p.V_air, se("V_air"))
    << fmt::format("  alpha_T: {:.6g}         # 1/K hull thermal expansion {}\n", p.alpha_T, se("alpha_T"))
    << fmt::format("  T_ref: {:.3f}           # deg C, V_g is the volume at this temperature\n", p.T_ref)
    << fmt::format("  S: {:.4f}               # m^2\n", p.S)
    << fmt::format("  aspect_ratio: {:.3f}\n", p.aspect_ratio)
    << fmt::format("  sweep: {:.7f}        # rad\n", p.sweep)
    << fmt::format("  oswald: {:.3f}\n", p.oswald)
    << fmt::format("  C_D1_hull: {:.3f}       # 1/rad^2\n", p.C_D1_hull)
    << fmt::format("  k1: {:.3f}              # added-mass fraction along the hull\n", p.k1)
    << fmt::format("  k2: {:.3f}              # added-mass fraction across the hull\n", p.k2)
    << fmt::format("  density_reference: {:.2f}   # kg/m^3 mean in-situ density of the log\n", rho_mean)
    << fmt::format("  input_delay_s: {:.3f}      # s pitch/ballast record behind the pressure record\n", r.input_delay_s)
    << "  # The same as the hydrodynamic coefficients of eq. 21 (D = (K_D0 + K_D alpha^2) V^2,\n"
    << "  # L = K_alpha alpha V^2) at density_reference:\n"
    << "  hydro_equivalent:\n"
    << fmt::format("    K_D0: {:.5f}          # kg/m\n", q * p.C_D0)
    << fmt::format("    K_D: {:.5f}           # kg/m/rad^2\n", q * p.C_D1())
    << fmt::format("    K_alpha: {:.5f}       # kg/m/rad\n", q * p.lift_slope())
    << "  validation:\n"
    << fmt::format("    split_time_s: {:.3f}\n", r.split_time_s)
    << fmt::format("    w_rms_mps: {:.5f}\n", r.w_validation.rms)
    << fmt::format("    w_bias_mps: {:.5f}\n", r.w_validation.bias)
    << fmt::format("    U_rms_mps: {:.5f}\n", r.U_validation.rms)
    << fmt::format("    U_bias_mps: {:.5f}\n", r.U_validation.bias);
  f.close();  // checked to the end: a full disk shows at the flush
  if (!f) throw std::runtime_error("error writing '" + path + "' (disk full?)");
}

// One row per sample. fit: in the fit part (0 with --params); validation: scored for w (the
// validation part in the depth window; with --params every sample in the window); dvl_scored:
// scored for U (of those, the DVL samples that pass the quality rule).
void write_predictions(const std::string& path, const mi::FlightSeries& s, const mi::FlightDerived& d,
                       const mi::FlightPrediction& pr, const std::vector<double>& w_model,
                       const std::vector<unsigned char>& fit_mask, const mi::Scores& sc) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  f << "time_s,depth_m,pitch_rad,w_meas_mps,w_model_mps,U_model_mps,U_meas_mps,alpha_rad,fit,validation,dvl_scored\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    f << fmt::format("{:.3f},{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{}\n", s.time_s[i], d.depth_m[i],
                     s.pitch_rad[i], d.w_meas[i], w_model[i], pr.U[i], s.speed_mps[i], pr.alpha[i],
                     fit_mask.empty() ? 0 : int(fit_mask[i]), int(sc.w_mask[i]), int(sc.dvl_mask[i]));
  }
  f.close();  // checked to the end: a full disk shows at the flush
  if (!f) throw std::runtime_error("error writing '" + path + "' (disk full?)");
}

mi::ScoreRules score_rules(const FlightOptions& o) {
  mi::ScoreRules r;
  r.min_depth_m = o.eval_min_depth;
  r.max_depth_m = o.eval_max_depth;
  r.dvl_min_speed_mps = o.dvl_min_speed;
  r.dvl_max_speed_mps = o.dvl_max_speed;
  r.dvl_median_window_s = o.dvl_median_window;
  r.dvl_max_median_dev_mps = o.dvl_max_median_dev;
  return r;
}

std::string rules_text(const mi::ScoreRules& r) {
  std::string t = fmt::format("depth {:g} .. {:g} m; DVL speed {:g} .. {:g} m/s", r.min_depth_m, r.max_depth_m,
                              r.dvl_min_speed_mps, r.dvl_max_speed_mps);
  if (r.dvl_median_window_s > 0.0 && std::isfinite(r.dvl_max_median_dev_mps))
    t += fmt::format(", within {:g} m/s of the +-{:g} s median", r.dvl_max_median_dev_mps, r.dvl_median_window_s);
  return t;
}

void print_scores(const mi::Scores& sc, const std::string& part) {
  std::cout << fmt::format("{:<34} {}\n", "w, " + part, cms(sc.w))
            << fmt::format("{:<34} {}\n", "w, " + part + ", dives", cms(sc.w_dives))
            << fmt::format("{:<34} {}\n", "w, " + part + ", climbs", cms(sc.w_climbs))
            << fmt::format("{:<34} {}\n", "U vs DVL, " + part, cms(sc.U))
            << fmt::format("{:<34} {}\n", "U vs DVL, " + part + ", dives", cms(sc.U_dives))
            << fmt::format("{:<34} {}\n", "U vs DVL, " + part + ", climbs", cms(sc.U_climbs));
}

// --params: the fitted model applied to this log, predict only.
double model_surface_depth(const FlightOptions& o) {
  return std::isfinite(o.surface_depth) ? o.surface_depth : 0.5;
}

void run_applied(const FlightOptions& o, const mi::FlightSeries& s, const mi::FlightDerived& d,
                 const std::string& source, double rho_mean) {
  const AppliedParams a = read_params_file(o.params);
  const mi::ScoreRules rules = score_rules(o);
  const mi::Application app =
      mi::apply_flight_model(s, d, a.p, a.model == "steady" ? mi::FlightModelKind::kSteady : mi::FlightModelKind::kDynamic,
                             a.input_delay_s, !o.raw_w, rules, model_surface_depth(o));
  std::cout << fmt::format("glider-ident flight: {} ({} samples, {} dive-climb cycles, mean density {:.2f} kg/m^3)\n",
                           source, s.size(), d.n_cycles, rho_mean)
            << fmt::format("applied {} (model {}, input delay {:.1f} s): predict only, nothing fitted\n", o.params,
                           a.model, a.input_delay_s)
            << fmt::format("scored: {}\n\n", rules_text(rules));
  std::cout << fmt::format("{:<34} {:>8} {:>8} {:>6}\n", "metric (model - measured)", "RMS cm/s", "bias", "n");
  print_scores(app.scores, "scored");
  if (!o.predictions.empty()) {
    write_predictions(o.predictions, s, d, app.prediction, app.w_model, {}, app.scores);
    std::cout << "wrote predictions " << o.predictions << "\n";
  }
}

void run(const FlightOptions& o) {
  const int sources = int(!o.csv.empty()) + int(!o.lcm_log.empty()) + int(!o.nav.empty() || !o.ctd.empty());
  if (sources != 1) {
    throw std::runtime_error("glider-ident flight: give exactly one input: --nav/--ctd, --csv or --lcm-log");
  }
  if (o.model != "dynamic" && o.model != "steady") {
    throw std::runtime_error("--model must be 'dynamic' or 'steady', got '" + o.model + "'");
  }
  std::string source;
  mi::FlightSeries raw;
  if (!o.csv.empty()) {
    raw = from_generic_csv(read_table(o.csv, "csv file"), o, "csv file " + o.csv);
    source = o.csv;
  } else if (!o.lcm_log.empty()) {
    raw = from_lcm(o);
    source = o.lcm_log;
  } else {
    raw = from_slocum(o);
    source = o.ctd.empty() ? o.nav : o.ctd;
  }
  const mi::FlightSeries s = mi::clean_series(std::move(raw));
  const mi::FlightDerived d = mi::derive(s, 4.0, std::isfinite(o.surface_depth) ? o.surface_depth : 1.0);
  double rho_mean = 0.0;
  for (double r : s.density_kgm3) rho_mean += r;
  rho_mean /= static_cast<double>(s.size());
  if (!o.params.empty()) {
    run_applied(o, s, d, source, rho_mean);
    return;
  }

  const double split = std::isfinite(o.fit_until) ? o.fit_until : mi::split_time_at_fraction(s, d, o.fit_fraction, o.split_at == "surfacing");
  mi::FlightParams p0;
  p0.mass = o.mass;
  p0.V_g = std::isfinite(o.V_g) ? o.V_g : o.mass / rho_mean;
  p0.C_D0 = o.C_D0;
  p0.a_h = o.a_h;
  p0.epsilon = o.epsilon;
  p0.S = o.area;
  p0.aspect_ratio = o.aspect_ratio;
  p0.sweep = o.sweep_deg * 3.14159265358979323846 / 180.0;
  p0.k1 = o.k1;
  p0.k2 = o.k2;
  p0.pitch_scale = o.pitch_scale;
  p0.pitch_offset = o.pitch_offset;
  p0.V_air = o.V_air;
  p0.alpha_T = o.alpha_T;
  p0.T_ref = o.T_ref;
  mi::FlightFitOptions fo;
  fo.parameters = split_list(o.fit);
  fo.model = o.model == "steady" ? mi::FlightModelKind::kSteady : mi::FlightModelKind::kDynamic;
  fo.huber_k = o.huber;
  fo.speed_weight = o.speed_weight;
  fo.fit_min_depth_m = o.fit_min_depth;
  fo.eval_min_depth_m = o.eval_min_depth;
  fo.measurement_operator = !o.raw_w;
  fo.surface_depth_m = model_surface_depth(o);
  fo.input_delays_s = {o.input_delay};
  if (o.delay_search > 0.0 && !o.input_delay_given) {
    fo.input_delays_s.clear();
    // Steps of 0.5 s, from 0 outwards so that the warm start follows the search.
    fo.input_delays_s.push_back(0.0);
    for (double dl = 0.5; dl <= o.delay_search + 1e-9; dl += 0.5) {
      fo.input_delays_s.push_back(dl);
      fo.input_delays_s.push_back(-dl);
    }
  }
  const mi::FitReport r = mi::fit_flight_model(s, d, p0, split, fo);

  std::cout << fmt::format("glider-ident flight: {} ({} samples, {} dive-climb cycles, mean density {:.2f} kg/m^3)\n",
                           source, s.size(), d.n_cycles, rho_mean)
            << fmt::format("model: {}; fit on t < {:.1f} ({} cycles, {} samples), validation after ({} cycles)\n",
                           o.model, split, r.fit_cycles, r.w_fit.n, r.validation_cycles)
            << fmt::format("LM {} after {} iterations; standard errors inflated x{:.2f} for serial correlation\n",
                           r.converged ? "converged" : "stopped", r.iterations, r.inflation)
            << fmt::format("input delay (pitch/ballast behind pressure): {:.1f} s{}\n\n", r.input_delay_s,
                           fo.input_delays_s.size() > 1 ? " (searched)" : "");
  std::cout << fmt::format("{:<14} {:>14} {:>12}   {}\n", "parameter", "value", "std error", "unit");
  auto row = [&](const char* name, double v, const char* unit) {
    auto it = r.standard_error.find(name);
    std::cout << fmt::format("{:<14} {:>14.6g} {:>12}   {}\n", name, v,
                             it == r.standard_error.end() ? std::string("fixed") : fmt::format("{:.3g}", it->second), unit);
  };
  row("C_D0", r.params.C_D0, "-");
  row("V_g", r.params.V_g, "m^3");
  row("a_h", r.params.a_h, "1/rad");
  row("epsilon", r.params.epsilon, "1/Pa");
  row("pitch_scale", r.params.pitch_scale, "-");
  row("pitch_offset", r.params.pitch_offset, "rad");
  row("V_air", r.params.V_air, "m^3");
  row("alpha_T", r.params.alpha_T, "1/K");
  row("mass", r.params.mass, "kg");
  std::cout << fmt::format("{:<14} {:>14.6g} {:>12}   {}\n", "a_w (derived)", r.params.a_w(), "", "1/rad")
            << fmt::format("{:<14} {:>14.6g} {:>12}   {}\n", "C_D1 (derived)", r.params.C_D1(), "", "1/rad^2")
            << fmt::format("{:<14} {:>14.4f} {:>12}   {}\n\n", "rho V_g - m", rho_mean * r.params.V_g - r.params.mass, "", "kg");
  std::cout << fmt::format("{:<34} {:>8} {:>8} {:>6}\n", "metric (model - measured)", "RMS cm/s", "bias", "n")
            << fmt::format("{:<34} {}\n", "w, fit part", cms(r.w_fit))
            << fmt::format("{:<34} {}\n", "w, validation part", cms(r.w_validation))
            << fmt::format("{:<34} {}\n", "w, validation, no-skill constant", cms(r.w_validation_no_skill))
            << fmt::format("{:<34} {}\n", "U vs logged speed, fit part", cms(r.U_fit))
            << fmt::format("{:<34} {}\n", "U vs logged speed, validation", cms(r.U_validation));
  const mi::ScoreRules rules = score_rules(o);
  const mi::Scores sc = mi::score(s, d, r.w_model, r.prediction.U, r.validation_mask, rules);
  std::cout << fmt::format("validation part scored: {}\n", rules_text(rules));
  print_scores(sc, "validation");
  if (!o.out.empty()) {
    write_fragment(o.out, r, o, rho_mean, source);
    std::cout << "\nwrote vehicle-file fragment " << o.out << "\n";
  }
  if (!o.predictions.empty()) {
    write_predictions(o.predictions, s, d, r.prediction, r.w_model, r.fit_mask, sc);
    std::cout << "wrote predictions " << o.predictions << "\n";
  }
}

}  // namespace

void add_flight_command(CLI::App& app) {
  auto o = std::make_shared<FlightOptions>();
  auto* cmd = app.add_subcommand(
      "flight", "identify the steady/dynamic flight model (drag, lift, volume) from a flight log and validate it");
  cmd->add_option("--nav", o->nav, "Slocum nav CSV (time_s, pressure_pa, pitch_rad, ballast_cc)");
  cmd->add_option("--ctd", o->ctd, "Slocum CTD CSV (time_s, pressure_pa [, pitch_corrected_rad, ballast_interp_cc, "
                                   "density_insitu_kgm3, speed_through_water_dvl_mps])");
  cmd->add_option("--csv", o->csv, "generic CSV log with the columns named by --col-*");
  cmd->add_option("--lcm-log", o->lcm_log, "the project's LCM flight log (GLIDER_PRESSURE, GLIDER_TRUTH/ESTIMATE, "
                                           "GLIDER_ACTUATORS)");
  cmd->add_option("--pitch-channel", o->pitch_channel, "LCM channel for pitch: GLIDER_TRUTH or GLIDER_ESTIMATE")
      ->check(CLI::IsMember({"GLIDER_TRUTH", "GLIDER_ESTIMATE"}));
  cmd->add_option("--col-time", o->col_time, "generic CSV: time column, s")->capture_default_str();
  cmd->add_option("--col-pressure", o->col_pressure, "generic CSV: gauge pressure column, Pa")->capture_default_str();
  cmd->add_option("--col-depth", o->col_depth, "generic CSV: depth column, m (instead of pressure)");
  cmd->add_option("--col-pitch", o->col_pitch, "generic CSV: pitch column, rad, > 0 nose up")->capture_default_str();
  cmd->add_option("--col-ballast", o->col_ballast, "generic CSV: buoyancy-engine column, cc, > 0 buoyant")
      ->capture_default_str();
  cmd->add_option("--col-density", o->col_density, "generic CSV: in-situ density column, kg/m^3 ('' for --rho0)")
      ->capture_default_str();
  cmd->add_option("--col-temperature", o->col_temperature, "generic CSV: temperature, degC (density if none given)")
      ->capture_default_str();
  cmd->add_option("--col-conductivity", o->col_conductivity, "generic CSV: conductivity, S/m (density if none given)")
      ->capture_default_str();
  cmd->add_option("--col-speed", o->col_speed, "generic CSV: measured speed through water, m/s (validation)")
      ->capture_default_str();
  cmd->add_option("--rho0", o->rho0, "density when the log has none, kg/m^3")
      ->check(glider::tools::finite_in(900.0, 1100.0, "kg/m^3"))->capture_default_str();
  auto* ff = cmd->add_option("--fit-fraction", o->fit_fraction,
                             "fit on this first fraction of the log (split moved to the next surfacing)")
                 ->capture_default_str();
  cmd->add_option("--split-at", o->split_at,
                  "where --fit-fraction's split moves to: 'yo' (the next surfacing or top inflection) or "
                  "'surfacing' (the next surfacing only)")
      ->check(CLI::IsMember({"yo", "surfacing"}))
      ->capture_default_str();
  cmd->add_option("--surface-depth", o->surface_depth,
                  "m: shallower is at the surface, for the cycles and masks and for the dynamic model (at rest); "
                  "default 1 m and 0.5 m (a Slocum); a SeaExplorer reads 1-1.5 m afloat")
      ->check(CLI::Range(0.0, 20.0));
  cmd->add_option("--fit-until", o->fit_until, "fit on samples before this time (s, log time base)")->excludes(ff);
  cmd->add_option("--model", o->model, "dynamic (inertia + added mass) or steady (Merckelbach steady state)")
      ->capture_default_str();
  cmd->add_option("--fit", o->fit,
                  "comma-separated parameters to fit: C_D0,V_g,a_h,epsilon,pitch_scale,pitch_offset,V_air,alpha_T")
      ->capture_default_str();
  cmd->add_option("--mass", o->mass, "vehicle mass, kg (fixed)")
      ->check(glider::tools::finite_in(0.0, 1e5, "kg", true))->capture_default_str();
  cmd->add_option("--V-g", o->V_g, "initial vehicle volume, m^3 (default mass / mean density)");
  cmd->add_option("--C-D0", o->C_D0, "initial/fixed parasitic drag coefficient")->capture_default_str();
  cmd->add_option("--a-h", o->a_h, "initial/fixed hull lift slope, 1/rad")->capture_default_str();
  cmd->add_option("--epsilon", o->epsilon, "initial/fixed hull compressibility, 1/Pa")->capture_default_str();
  cmd->add_option("--area", o->area, "wing reference area S, m^2")
      ->check(glider::tools::finite_in(0.0, 10.0, "m^2", true))->capture_default_str();
  cmd->add_option("--aspect-ratio", o->aspect_ratio, "wing aspect ratio")
      ->check(glider::tools::finite_in(0.0, 100.0, "", true))->capture_default_str();
  cmd->add_option("--sweep-deg", o->sweep_deg, "wing sweep, deg")->capture_default_str();
  cmd->add_option("--k1", o->k1, "added-mass fraction along the hull")
      ->check(glider::tools::finite_in(0.0, 1.0))->capture_default_str();
  cmd->add_option("--k2", o->k2, "added-mass fraction across the hull")
      ->check(glider::tools::finite_in(0.0, 1.0))->capture_default_str();
  cmd->add_option("--pitch-scale", o->pitch_scale, "pitch = scale * logged pitch + offset (initial/fixed)")
      ->capture_default_str();
  cmd->add_option("--pitch-offset", o->pitch_offset, "rad (initial/fixed)")->capture_default_str();
  cmd->add_option("--V-air", o->V_air, "trapped air volume at the surface, m^3 (initial/fixed)")->capture_default_str();
  cmd->add_option("--alpha-T", o->alpha_T, "hull thermal expansion, 1/K (initial/fixed; needs a temperature column)")
      ->capture_default_str();
  cmd->add_option("--T-ref", o->T_ref, "deg C at which the hull volume is V_g")->capture_default_str();
  cmd->add_option("--huber", o->huber, "Huber loss threshold in robust sigmas (0: least squares)")
      ->check(glider::tools::finite_in(0.0, 100.0))->capture_default_str();
  cmd->add_option("--speed-weight", o->speed_weight, "weight of logged speed (DVL) in the fit, 0: w only")
      ->capture_default_str();
  cmd->add_option("--fit-min-depth", o->fit_min_depth, "fit only deeper than this, m")->capture_default_str();
  cmd->add_option("--eval-min-depth", o->eval_min_depth, "validate deeper than this, m")->capture_default_str();
  cmd->add_option("--input-delay", o->input_delay, "s, pitch/ballast record behind the pressure record")
      ->capture_default_str();
  cmd->add_option("--delay-search", o->delay_search,
                  "search the input delay in [-X, X] s (0.5 s steps; off when --input-delay is given)")
      ->check(glider::tools::finite_in(0.0, 600.0, "s"))->capture_default_str();
  cmd->add_flag("--raw-w", o->raw_w, "compare the instantaneous model w with w_meas (no measurement operator)");
  cmd->add_option("--eval-max-depth", o->eval_max_depth, "score only shallower than this, m (default: no limit)");
  cmd->add_option("--dvl-min-speed", o->dvl_min_speed, "DVL quality rule: score logged speeds >= this, m/s")
      ->capture_default_str();
  cmd->add_option("--dvl-max-speed", o->dvl_max_speed, "DVL quality rule: score logged speeds <= this, m/s");
  cmd->add_option("--dvl-median-window", o->dvl_median_window,
                  "DVL quality rule: half-window (s) of the running median for spike rejection");
  cmd->add_option("--dvl-max-median-dev", o->dvl_max_median_dev,
                  "DVL quality rule: drop logged speeds further than this from the running median, m/s");
  cmd->add_option("--out", o->out, "write the vehicle-file fragment (YAML) here");
  cmd->add_option("--predictions", o->predictions, "write per-sample measured and modelled w, U (CSV) here");
  auto* params = cmd->add_option("--params", o->params,
                                 "apply this fitted model (an --out file) to the log: predict and score only");
  for (const char* fit_only : {"--fit", "--fit-fraction", "--split-at", "--fit-until", "--model", "--mass", "--V-g", "--C-D0",
                               "--a-h", "--epsilon", "--area", "--aspect-ratio", "--sweep-deg", "--k1", "--k2",
                               "--pitch-scale", "--pitch-offset", "--V-air", "--alpha-T", "--T-ref", "--huber",
                               "--speed-weight",
                               "--fit-min-depth", "--input-delay", "--delay-search", "--out"})
    params->excludes(cmd->get_option(fit_only));
  cmd->callback([o, cmd] {
    o->input_delay_given = cmd->count("--input-delay") > 0;
    o->col_speed_given = cmd->count("--col-speed") > 0;
    o->col_density_given = cmd->count("--col-density") > 0;
    o->col_temperature_given = cmd->count("--col-temperature") > 0;
    o->col_conductivity_given = cmd->count("--col-conductivity") > 0;
    run(*o);
  });
}

}  // namespace glider::ident
