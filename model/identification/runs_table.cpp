#include "model/identification/runs_table.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <stdexcept>

#include "model/hydrodynamics.h"

namespace glider::model::identification {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

const std::vector<std::string> kBodyColumns{"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
const std::vector<std::string> kFlowColumns{"D", "SF", "L", "T1", "T2", "T3"};
// Kinematic columns: name -> factor to SI (the _deg forms are converted to rad).
const std::map<std::string, std::pair<std::string, double>> kKinematic{
    {"alpha", {"alpha", 1.0}},     {"alpha_deg", {"alpha", kDegToRad}},
    {"beta", {"beta", 1.0}},       {"beta_deg", {"beta", kDegToRad}},
    {"V", {"V", 1.0}},             {"p", {"p", 1.0}},
    {"q", {"q", 1.0}},             {"r", {"r", 1.0}},
    {"delta_r", {"delta_r", 1.0}}, {"delta_r_deg", {"delta_r", kDegToRad}}};

// Physical range of each column (SI after the _deg conversion): a tow tank or a CFD campaign of
// a glider, generously. An angle in radians beyond 90 deg is a column of degrees named wrongly.
struct ColumnRange {
  double lo, hi;
  const char* unit;
};
ColumnRange range_of(const std::string& quantity) {
  constexpr double kHalfPi = 1.57079632679489661923;
  if (quantity == "alpha" || quantity == "beta" || quantity == "delta_r") return {-kHalfPi, kHalfPi, "rad"};
  if (quantity == "V") return {0.0, 20.0, "m/s"};
  if (quantity == "p" || quantity == "q" || quantity == "r") return {-10.0, 10.0, "rad/s"};
  if (quantity.size() >= 2 && (quantity[0] == 'M' || quantity[0] == 'T')) return {-1e6, 1e6, "N m"};
  return {-1e6, 1e6, "N"};
}

std::string range_text(double v, const ColumnRange& r, bool lo_open) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "value %.9g %s is out of range %c%.9g, %.9g] %s", v, r.unit, lo_open ? '(' : '[',
                r.lo, r.hi, r.unit);
  return buf;
}

}  // namespace

RunsTable parse_runs_csv(std::istream& in, const std::string& source) {
  const auto fail = [&](int line, const std::string& what) {
    throw std::invalid_argument(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
  };
  RunsTable table;
  std::optional<ForceFrame> frame;
  std::vector<std::string> header;
  int header_line = 0;
  // Column index per quantity (kinematics by SI name, loads by file name).
  std::map<std::string, std::size_t> kin_index;
  std::map<std::string, double> kin_factor;
  std::map<std::string, std::size_t> load_index;

  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const std::string body = lower(trim(t.substr(1)));
      if (body.rfind("frame:", 0) == 0) {
        const std::string v = trim(body.substr(6));
        if (v == "body") {
          frame = ForceFrame::kBody;
        } else if (v == "flow") {
          frame = ForceFrame::kFlow;
        } else {
          fail(n, "unknown frame '" + v + "' (the '# frame:' line takes body or flow)");
        }
        if (!header.empty()) fail(n, "'# frame:' must come before the header line");
      }
      continue;
    }
    if (header.empty()) {
      header = split(t);
      header_line = n;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string& h = header[i];
        const auto k = kKinematic.find(h);
        const bool is_load = std::find(kBodyColumns.begin(), kBodyColumns.end(), h) != kBodyColumns.end() ||
                             std::find(kFlowColumns.begin(), kFlowColumns.end(), h) != kFlowColumns.end();
        if (k != kKinematic.end()) {
          if (kin_index.count(k->second.first)) fail(n, "column '" + k->second.first + "' given twice (" + h + ")");
          kin_index[k->second.first] = i;
          kin_factor[k->second.first] = k->second.second;
        } else if (is_load) {
          if (load_index.count(h)) fail(n, "column '" + h + "' given twice");
          load_index[h] = i;
        } else {
          // An unknown column is refused: a misspelt optional one (delta_r_dge) would otherwise be
          // taken as zero without a word.
          std::string known;
          for (const auto& kv : kKinematic) known += kv.first + ", ";
          for (const auto& c : kBodyColumns) known += c + ", ";
          for (const auto& c : kFlowColumns) known += c + (c == "T3" ? "" : ", ");
          fail(n, "unknown column '" + h + "' (known: " + known + ")");
        }
      }
      const auto has_all = [&](const std::vector<std::string>& cols) {
        return std::all_of(cols.begin(), cols.end(), [&](const std::string& c) { return load_index.count(c) > 0; });
      };
      if (!frame) {
        const bool body = has_all(kBodyColumns), flow = has_all(kFlowColumns);
        if (body == flow) {
          fail(n, body ? "both body (Fx..Mz) and flow (D..T3) columns: say which with a '# frame: body|flow' line"
                       : "no complete set of load columns: need Fx,Fy,Fz,Mx,My,Mz (body) or D,SF,L,T1,T2,T3 (flow)");
        }
        frame = body ? ForceFrame::kBody : ForceFrame::kFlow;
      }
      const auto& need = *frame == ForceFrame::kBody ? kBodyColumns : kFlowColumns;
      std::string missing;
      for (const auto& c : need) {
        if (!load_index.count(c)) missing += (missing.empty() ? "" : ", ") + c;
      }
      for (const std::string c : {"alpha", "beta", "V"}) {
        if (kin_index.count(c)) continue;
        missing += (missing.empty() ? "" : ", ") + c + (c == "V" ? "" : " (or " + c + "_deg)");
      }
      if (!missing.empty()) {
        fail(n, std::string("missing column(s) ") + missing + " for frame " +
                    (*frame == ForceFrame::kBody ? "body" : "flow"));
      }
      table.frame = *frame;
      continue;
    }
    const auto fields = split(t);
    if (fields.size() != header.size()) {
      fail(n, std::to_string(fields.size()) + " fields, the header (line " + std::to_string(header_line) + ") has " +
                  std::to_string(header.size()));
    }
    const auto value = [&](std::size_t i) {
      const std::string& s = fields[i];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size()) fail(n, "column '" + header[i] + "': '" + s + "' is not a number");
      if (!std::isfinite(v)) fail(n, "column '" + header[i] + "': '" + s + "' is not finite");
      return v;
    };
    Run run;
    run.line = n;
    const auto in_range = [&](std::size_t i, const std::string& quantity, double v) {
      const ColumnRange r = range_of(quantity);
      const bool lo_open = quantity == "V";  // a speed through the water > 0
      if (!((lo_open ? v > r.lo : v >= r.lo) && v <= r.hi)) {
        const bool deg = header[i].size() > 4 && header[i].compare(header[i].size() - 4, 4, "_deg") == 0;
        fail(n, "column '" + header[i] + "': " + range_text(v, r, lo_open) +
                    (r.unit == std::string("rad") && !deg ? " (degrees? name the column " + header[i] + "_deg)" : ""));
      }
      return v;
    };
    const auto kin = [&](const char* name, double& dst) {
      const auto it = kin_index.find(name);
      if (it != kin_index.end()) dst = in_range(it->second, name, value(it->second) * kin_factor[name]);
    };
    kin("alpha", run.alpha);
    kin("beta", run.beta);
    kin("V", run.V);
    kin("p", run.p);
    kin("q", run.q);
    kin("r", run.r);
    kin("delta_r", run.delta_r);
    const auto& cols = table.frame == ForceFrame::kBody ? kBodyColumns : kFlowColumns;
    for (int k = 0; k < 3; ++k) {
      const std::string& fc = cols[static_cast<std::size_t>(k)];
      const std::string& mc = cols[static_cast<std::size_t>(k + 3)];
      run.force(k) = in_range(load_index[fc], fc, value(load_index[fc]));
      run.moment(k) = in_range(load_index[mc], mc, value(load_index[mc]));
    }
    table.runs.push_back(run);
  }
  if (header.empty()) fail(0, "no header line (and no data)");
  if (table.runs.empty()) fail(0, "no data rows after the header");
  return table;
}

FlowFrameMeasurement to_flow_frame(const Run& run, ForceFrame frame, const Eigen::Vector3d& d) {
  Eigen::Vector3d f = run.force, m = run.moment;
  if (frame == ForceFrame::kBody) {
    const Eigen::Matrix3d R_BW = glider::model::flow_to_body(run.alpha, run.beta);
    f = R_BW.transpose() * run.force;  // F_flow = (-D, SF, -L)
    m = R_BW.transpose() * (run.moment - d) + d;
    f.x() = -f.x();
    f.z() = -f.z();
  }
  return {f.x(), f.y(), f.z(), m.x(), m.y(), m.z()};
}

}  // namespace glider::model::identification
