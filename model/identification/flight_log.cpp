#include "model/identification/flight_log.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace glider::model::identification {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream ss(line);
  while (std::getline(ss, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

}  // namespace

std::size_t CsvTable::rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }

const std::vector<double>& CsvTable::at(const std::string& name, const std::string& what) const {
  auto it = columns.find(name);
  if (it == columns.end()) {
    std::string have;
    for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
    throw std::runtime_error(what + ": column '" + name + "' missing (have: " + have + ")");
  }
  return it->second;
}

CsvTable parse_csv(std::istream& in, const std::string& source,
                   const std::vector<std::string>& text_columns) {
  CsvTable table;
  std::string line;
  if (!std::getline(in, line) || trim(line).empty()) {
    throw std::runtime_error(source + ": empty file (no header line)");
  }
  std::vector<std::string> header = split_csv_line(trim(line));
  std::vector<bool> numeric(header.size(), true);
  for (std::size_t j = 0; j < header.size(); ++j) {
    header[j] = trim(header[j]);
    if (std::find(header.begin(), header.begin() + static_cast<std::ptrdiff_t>(j), header[j]) !=
        header.begin() + static_cast<std::ptrdiff_t>(j)) {
      throw std::runtime_error(source + ":1: column '" + header[j] + "' given twice");
    }
    if (std::find(text_columns.begin(), text_columns.end(), header[j]) != text_columns.end()) {
      numeric[j] = false;
    } else {
      table.names.push_back(header[j]);
      table.columns[header[j]];
    }
  }
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty()) continue;
    const auto fields = split_csv_line(line);
    if (fields.size() != header.size()) {
      throw std::runtime_error(source + ":" + std::to_string(line_no) + ": " +
                               std::to_string(fields.size()) + " fields, header has " +
                               std::to_string(header.size()));
    }
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (!numeric[j]) continue;
      const std::string f = trim(fields[j]);
      double v = kNaN;
      if (!f.empty() && f != "nan" && f != "NaN") {
        char* end = nullptr;
        v = std::strtod(f.c_str(), &end);
        if (end == f.c_str() || *end != '\0') {
          throw std::runtime_error(source + ":" + std::to_string(line_no) + ": column '" +
                                   header[j] + "' is not a number: '" + f + "'");
        }
        // Empty and "nan" mean missing (dropped and counted later); infinity or an overflow
        // ("1e309") is no measurement and no gap either.
        if (!std::isfinite(v)) {
          throw std::runtime_error(source + ":" + std::to_string(line_no) + ": column '" +
                                   header[j] + "' is not finite: '" + f + "'");
        }
      }
      table.columns[header[j]].push_back(v);
    }
    table.lines.push_back(static_cast<int>(line_no));
  }
  if (table.rows() == 0) throw std::runtime_error(source + ": no data rows after the header");
  return table;
}

std::vector<double> interpolate_finite(const std::vector<double>& t, const std::vector<double>& v,
                                       const std::vector<double>& tq) {
  std::vector<double> tf, vf;
  for (std::size_t i = 0; i < t.size() && i < v.size(); ++i) {
    if (std::isfinite(t[i]) && std::isfinite(v[i]) && (tf.empty() || t[i] > tf.back())) {
      tf.push_back(t[i]);
      vf.push_back(v[i]);
    }
  }
  std::vector<double> out(tq.size(), kNaN);
  if (tf.empty()) return out;
  for (std::size_t i = 0; i < tq.size(); ++i) {
    const double x = tq[i];
    if (x <= tf.front()) {
      out[i] = vf.front();
    } else if (x >= tf.back()) {
      out[i] = vf.back();
    } else {
      const auto k = static_cast<std::size_t>(std::upper_bound(tf.begin(), tf.end(), x) - tf.begin());
      const double f = (x - tf[k - 1]) / (tf[k] - tf[k - 1]);
      out[i] = vf[k - 1] + f * (vf[k] - vf[k - 1]);
    }
  }
  return out;
}

FlightSeries clean_series(FlightSeries s, std::size_t min_rows, const FlightLogRanges& r) {
  const std::size_t n = s.time_s.size();
  if (s.speed_mps.empty()) s.speed_mps.assign(n, kNaN);
  if (s.temperature_degc.empty()) s.temperature_degc.assign(n, kNaN);
  if (s.pressure_pa.size() != n || s.pitch_rad.size() != n || s.ballast_m3.size() != n ||
      s.density_kgm3.size() != n || s.speed_mps.size() != n || s.temperature_degc.size() != n ||
      (!s.line.empty() && s.line.size() != n)) {
    throw std::runtime_error("flight log: columns of unequal length");
  }
  const std::string prefix = s.source.empty() ? "flight log: " : "flight log " + s.source + ": ";
  const auto where = [&](std::size_t i) {
    return s.line.empty() ? "sample " + std::to_string(i) : "line " + std::to_string(s.line[i]);
  };
  const auto fmt = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return std::string(buf);
  };
  // "pitch (rad)" -> "'pitch_rad' (pitch, rad)" when the file's column is known.
  const auto named = [&](const std::string& role, const std::string& unit) {
    const auto it = s.column.find(role);
    return it == s.column.end() || it->second.empty() ? role + " (" + unit + ")"
                                                      : "'" + it->second + "' (" + role + ", " + unit + ")";
  };
  // A finite value outside [lo, hi] refuses the log: the column is in another unit.
  const auto check = [&](std::size_t i, double v, double lo, double hi, const char* role, const char* unit,
                         const char* hint) {
    if (std::isfinite(v) && !(v >= lo && v <= hi)) {
      throw std::runtime_error(prefix + where(i) + ": column " + named(role, unit) + ": value " + fmt(v) +
                               " is out of range [" + fmt(lo) + ", " + fmt(hi) + "] (" + hint + "); refused");
    }
  };
  FlightSeries out;
  out.source = s.source;
  double max_p = 0.0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    check(i, s.pitch_rad[i], -r.pitch_abs_max_rad, r.pitch_abs_max_rad, "pitch", "rad", "degrees given as radians?");
    check(i, s.pressure_pa[i], r.pressure_min_pa, r.pressure_max_pa, "pressure", "Pa", "gauge pressure in Pa");
    check(i, s.ballast_m3[i], -r.ballast_abs_max_m3, r.ballast_abs_max_m3, "ballast", "m^3", "cc not converted to m^3?");
    check(i, s.density_kgm3[i], r.density_min, r.density_max, "density", "kg/m^3", "in-situ sea water");
    check(i, s.speed_mps[i], 0.0, r.speed_max_mps, "speed", "m/s", "speed through the water");
    if (!std::isfinite(s.time_s[i]) || !std::isfinite(s.pressure_pa[i]) ||
        !std::isfinite(s.pitch_rad[i]) || !std::isfinite(s.ballast_m3[i]) ||
        !std::isfinite(s.density_kgm3[i])) {
      ++out.dropped_incomplete;
      continue;
    }
    if (!out.time_s.empty()) {
      const double prev = out.time_s.back();
      if (s.time_s[i] < prev) {
        throw std::runtime_error(prefix + where(i) + ": time " + fmt(s.time_s[i]) + " s goes back from " +
                                 fmt(prev) + " s at " + where(last) + "; refused (sort the log or fix its clock)");
      }
      if (s.time_s[i] == prev) {
        ++out.dropped_repeated_time;
        continue;
      }
      if (s.time_s[i] - prev > r.max_time_gap_s) {
        throw std::runtime_error(prefix + where(i) + ": time " + fmt(s.time_s[i]) + " s is " +
                                 fmt(s.time_s[i] - prev) + " s after the previous sample (" + where(last) +
                                 "), more than " + fmt(r.max_time_gap_s) + " s; refused (a bad timestamp?)");
      }
    }
    last = i;
    out.time_s.push_back(s.time_s[i]);
    out.pressure_pa.push_back(s.pressure_pa[i]);
    out.pitch_rad.push_back(s.pitch_rad[i]);
    out.ballast_m3.push_back(s.ballast_m3[i]);
    out.density_kgm3.push_back(s.density_kgm3[i]);
    out.speed_mps.push_back(s.speed_mps[i]);
    if (!s.line.empty()) out.line.push_back(s.line[i]);
    out.temperature_degc.push_back(s.temperature_degc[i]);
    max_p = std::max(max_p, s.pressure_pa[i]);
  }
  if (out.size() < min_rows) {
    // Say which required column is (nearly) empty: that is the usual cause.
    std::string empty;
    const std::pair<const char*, const std::vector<double>*> required[] = {
        {"time", &s.time_s}, {"pressure", &s.pressure_pa}, {"pitch", &s.pitch_rad},
        {"ballast", &s.ballast_m3}, {"density", &s.density_kgm3}};
    for (const auto& [role, v] : required) {
      const auto finite = static_cast<std::size_t>(
          std::count_if(v->begin(), v->end(), [](double x) { return std::isfinite(x); }));
      if (finite < min_rows) {
        const auto it = s.column.find(role);
        empty += "; column " + (it == s.column.end() || it->second.empty() ? std::string(role)
                                                                          : "'" + it->second + "' (" + role + ")") +
                 " has only " + std::to_string(finite) + " values";
      }
    }
    throw std::runtime_error(prefix + "only " + std::to_string(out.size()) +
                             " complete rows (time, pressure, pitch, ballast, density), need " +
                             std::to_string(min_rows) + empty);
  }
  if (max_p < 3.0e4) {
    throw std::runtime_error(prefix + "no dives (pressure never exceeds 3 dbar, max " +
                             std::to_string(max_p / 1e4) + " dbar)");
  }
  return out;
}

FlightDerived derive(const FlightSeries& s, double half_window_s, double surface_depth_m) {
  const std::size_t n = s.size();
  FlightDerived d;
  d.depth_m.resize(n);
  d.w_meas.assign(n, kNaN);
  d.cycle.assign(n, -1);
  d.diff_lo.assign(n, 0);
  d.diff_hi.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) d.depth_m[i] = s.pressure_pa[i] / (s.density_kgm3[i] * kGravity);
  // Centred difference over the widest span inside +-half_window_s (at least the neighbours), so
  // 1 Hz CTD data are smoothed over ~8 s and 4 s nav data use their neighbours.
  std::size_t j0 = 0, j1 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (s.time_s[i] - s.time_s[j0] > half_window_s && j0 + 1 < i) ++j0;
    if (j1 < i) j1 = i;
    while (j1 + 1 < n && s.time_s[j1 + 1] - s.time_s[i] <= half_window_s) ++j1;
    std::size_t a = j0, b = j1;
    if (a == i && i > 0) a = i - 1;
    if (b == i && i + 1 < n) b = i + 1;
    const double dt = s.time_s[b] - s.time_s[a];
    // Sparse logs (Seaglider ~10 s) fall back to the neighbours, up to 60 s apart.
    if (b > a && dt > 0.0 && dt <= std::max(4.0 * half_window_s, 60.0) + 1e-9) {
      d.w_meas[i] = -(s.pressure_pa[b] - s.pressure_pa[a]) / dt / (s.density_kgm3[i] * kGravity);
      d.diff_lo[i] = a;
      d.diff_hi[i] = b;
    }
  }
  int c = -1;
  bool under = false;
  for (std::size_t i = 0; i < n; ++i) {
    const bool now = d.depth_m[i] > surface_depth_m;
    // A new cycle at each departure from the surface and at each top inflection under water
    // (pitch turning nose down), for gliders that fly several yos per surfacing.
    const bool top_inflection = now && under && s.pitch_rad[i - 1] > 0.0 && s.pitch_rad[i] <= 0.0;
    if ((now && !under) || top_inflection) ++c;
    under = now;
    if (now) d.cycle[i] = c;
  }
  d.n_cycles = c + 1;
  return d;
}

std::vector<double> as_measured(const FlightSeries& s, const FlightDerived& d, const std::vector<double>& w) {
  const std::size_t n = s.size();
  // Cumulative integral of w (the modelled height change), then the same differences as w_meas.
  std::vector<double> z(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) z[i] = z[i - 1] + 0.5 * (w[i] + w[i - 1]) * (s.time_s[i] - s.time_s[i - 1]);
  std::vector<double> out(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = d.diff_lo[i], b = d.diff_hi[i];
    if (b > a) out[i] = (z[b] - z[a]) / (s.time_s[b] - s.time_s[a]);
  }
  return out;
}

FlightSeries delayed_inputs(const FlightSeries& s, double delay_s) {
  if (delay_s == 0.0) return s;
  FlightSeries out = s;
  std::vector<double> tq(s.time_s);
  for (double& t : tq) t -= delay_s;
  out.pitch_rad = interpolate_finite(s.time_s, s.pitch_rad, tq);
  out.ballast_m3 = interpolate_finite(s.time_s, s.ballast_m3, tq);
  return out;
}

}  // namespace glider::model::identification
