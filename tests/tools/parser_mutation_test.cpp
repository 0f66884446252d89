// Randomized mutation test of the input parsers (issue 11): seeded mutations of the shipped
// vehicle file, the paper scenario, the CFD runs table and a flight log. Each mutation must be
// refused with a message naming the file, or parsed to exactly the values written:
//   value   a number replaced by a token from a hostile pool (NaN, inf, 1e309, hex, "1_0", "5kg",
//           quoted, empty, a list, ...) or a random double: if taken, the value read must be
//           strtod(token) (unquoted), exactly -- the vehicle file checks the one field it lands in,
//           the scenario that it parses as the same text with the number written canonically;
//   dup     a line given twice: refused, or (a comment) the same values as the original; in a
//           CSV a repeated data row is a repeated run (one more run) or a repeated time (dropped
//           and counted);
//   unknown a line with an unknown key at that indentation: refused;
//   bytes   a byte flipped, inserted or deleted, or the text cut short: no crash, no hang, the
//           same verdict twice (exactness is covered by the value mutations).
// Then a sample of the refused files goes through the binaries: exit status 2 and the file named.
// Counts are printed; the seed is fixed so a failure reproduces.
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/identification/flight_log.h"
#include "model/identification/runs_table.h"
#include "model/vehicle_params.h"
#include "scenario.h"

namespace {

namespace mi = glider::model::identification;

const std::string kRoot = GLIDER_SOURCE_DIR;
const std::string kBin = GLIDER_BINARY_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}
std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The number a token denotes (quotes stripped), if it is one: all of it read by strtod, finite.
bool number_of(std::string token, double& v) {
  if (token.size() >= 2 && (token.front() == '\'' || token.front() == '"') && token.back() == token.front())
    token = token.substr(1, token.size() - 2);
  while (!token.empty() && token.front() == ' ') token.erase(0, 1);
  while (!token.empty() && token.back() == ' ') token.pop_back();
  if (token.empty()) return false;
  char* end = nullptr;
  v = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(v);
}

std::string canonical(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const std::vector<std::string> kPool = {
    "0", "-0", "1", "-1", "1e308", "1e309", "-1e309", "1e-320", ".nan", ".NaN", "nan", ".inf", "-.inf", "inf",
    "abc", "", "~", "null", "0x1A", "0x", "1_0", "5kg", "1e", "+3", "3.", ".5", "'3'", "\"2.5\"", "[1]", "{}",
    "true", "1e5", "-1e5", "12345678901234567890", "0.0000001", "--1", "1..2", "#", "&a", "*a", "!!str 3"};

// In a CSV a row starting with '#' is a comment by the format: the pool has no '#' there.
bool g_csv = false;

std::string random_token(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, 2);
  if (pick(rng) == 0) {
    std::uniform_real_distribution<double> e(-6.0, 6.0), s(0.0, 1.0);
    const double v = std::pow(10.0, e(rng)) * (s(rng) < 0.3 ? -1.0 : 1.0);
    return canonical(v);
  }
  std::uniform_int_distribution<std::size_t> k(0, kPool.size() - 1);
  std::string t = kPool[k(rng)];
  while (g_csv && t == "#") t = kPool[k(rng)];
  return t;
}

// Byte-level damage: flip, insert or delete a byte, or cut the text short.
std::string damage_bytes(std::string t, std::mt19937_64& rng) {
  if (t.empty()) return t;
  std::uniform_int_distribution<std::size_t> at(0, t.size() - 1);
  std::uniform_int_distribution<int> kind(0, 3), byte(0, 255);
  const std::size_t i = at(rng);
  switch (kind(rng)) {
    case 0: t[i] = static_cast<char>(byte(rng)); break;
    case 1: t.insert(t.begin() + static_cast<std::ptrdiff_t>(i), static_cast<char>(byte(rng))); break;
    case 2: t.erase(i, 1); break;
    default: t.resize(i); break;
  }
  return t;
}

struct Tally {
  int accepted = 0, refused = 0, failures = 0;
  double max_parse_ms = 0.0;
  std::vector<std::string> refused_files;  // for the CLI sample
};

// One verdict: refused (message) or accepted (fingerprint of the values read).
struct Verdict {
  bool ok = false;
  std::string text;  // fingerprint or message
};

using Parse = std::function<Verdict(const std::string& path)>;

Verdict timed(const Parse& parse, const std::string& path, Tally& tally) {
  const auto t0 = std::chrono::steady_clock::now();
  Verdict v = parse(path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  tally.max_parse_ms = std::max(tally.max_parse_ms, ms);
  return v;
}

// --- fingerprints ---------------------------------------------------------------------------

void put(std::vector<std::pair<std::string, double>>& f, const char* k, double v) { f.emplace_back(k, v); }

std::vector<std::pair<std::string, double>> vehicle_fields(const glider::model::VehicleParams& p) {
  std::vector<std::pair<std::string, double>> f;
  put(f, "m_h", p.m_h);
  for (int i = 0; i < 9; ++i) put(f, "J_h", p.J_h(i / 3, i % 3));
  put(f, "m_bar", p.m_bar);
  const auto& a = p.moving_mass;
  for (double v : {a.r_p1_min, a.r_p1_max, a.r_p2, a.r_p3, a.rate_max, a.position_gain, a.velocity_time_constant, a.deadband})
    put(f, "moving_mass", v);
  put(f, "m_w", p.m_w);
  for (int i = 0; i < 3; ++i) put(f, "r_w", p.r_w(i));
  for (int i = 0; i < 3; ++i) put(f, "r_b", p.r_b(i));
  const auto& b = p.pump;
  for (double v : {b.m_b_min, b.m_b_max, b.rate_surface, b.rate_at_max_depth, b.max_depth, b.gain, b.deadband}) put(f, "pump", v);
  put(f, "displaced_mass", p.displaced_mass);
  put(f, "nominal_density", p.nominal_density);
  put(f, "hull_length", p.hull_length);
  put(f, "hull_diameter", p.hull_diameter);
  const auto& m = p.added_mass;
  for (double v : {m.X_udot, m.Y_vdot, m.Z_wdot, m.K_pdot, m.M_qdot, m.N_rdot, m.nose_to_cb}) put(f, "added_mass", v);
  const auto& k = p.hydro;
  for (double v : {k.K_D0, k.K_D, k.K_beta, k.K_L0, k.K_alpha, k.K_MR, k.K_p, k.K_M0, k.K_M, k.K_q, k.K_MY, k.K_r,
                   k.K_SF_delta, k.K_N_delta, k.drag_coefficient_floor, k.angle_linear_limit,
                   k.static_moments_include_munk ? 1.0 : 0.0})
    put(f, "hydro", v);
  for (double v : {p.rudder.limit, p.rudder.rate_max, p.rudder.gain, p.rudder.deadband}) put(f, "rudder", v);
  return f;
}

std::string print(const std::vector<std::pair<std::string, double>>& f) {
  std::string s;
  for (const auto& [k, v] : f) s += k + "=" + canonical(v) + ";";
  return s;
}

std::string scenario_fingerprint(const glider::sim::Scenario& sc) {
  std::vector<std::pair<std::string, double>> f;
  put(f, "duration", sc.duration);
  put(f, "step", sc.step);
  put(f, "output_interval", sc.output_interval);
  put(f, "integrator", static_cast<double>(sc.integrator));
  put(f, "rel_tol", sc.adaptive.rel_tol);
  put(f, "abs_tol", sc.adaptive.abs_tol);
  for (int i = 0; i < 3; ++i) put(f, "position", sc.initial.position(i));
  put(f, "qw", sc.initial.attitude.w());
  put(f, "qx", sc.initial.attitude.x());
  put(f, "qy", sc.initial.attitude.y());
  put(f, "qz", sc.initial.attitude.z());
  for (int i = 0; i < 3; ++i) put(f, "v", sc.initial.v(i));
  for (int i = 0; i < 3; ++i) put(f, "omega", sc.initial.omega(i));
  put(f, "r_p1_0", sc.initial_r_p1.value_or(-999.0));
  put(f, "m_b_0", sc.initial_m_b.value_or(-999.0));
  put(f, "delta_r_0", sc.initial_delta_r.value_or(-999.0));
  for (double z : {0.0, 5.0, 50.0, 500.0}) {
    put(f, "rho", sc.environment.density(z));
    put(f, "temp", sc.environment.temperature(z));
    const Eigen::Vector3d c = sc.environment.current(z);
    for (int i = 0; i < 3; ++i) put(f, "current", c(i));
  }
  put(f, "g", sc.environment.gravity());
  put(f, "free_surface", sc.environment.free_surface() ? 1.0 : 0.0);
  for (double t = 0.0; t <= 600.0; t += 0.5) {
    const auto c = sc.commands(t);
    put(f, "rp1", c.r_p1);
    put(f, "mb", c.m_b);
    put(f, "dr", c.delta_r);
  }
  return sc.name + "|" + print(f);
}

// --- the parsers as the tools call them -----------------------------------------------------

Verdict parse_vehicle(const std::string& path) {
  try {
    return {true, print(vehicle_fields(glider::model::load_vehicle_file(path)))};
  } catch (const glider::model::VehicleFileError& e) {
    return {false, e.what()};
  }
}
Verdict parse_scenario(const std::string& path) {
  try {
    return {true, scenario_fingerprint(glider::sim::load_scenario_file(path))};
  } catch (const glider::sim::ScenarioError& e) {
    return {false, e.what()};
  }
}
Verdict parse_runs(const std::string& path) {
  std::ifstream in(path);
  try {
    const mi::RunsTable t = mi::parse_runs_csv(in, path);
    std::vector<std::pair<std::string, double>> f;
    put(f, "frame", static_cast<double>(t.frame));
    for (const auto& r : t.runs) {
      for (double v : {r.alpha, r.beta, r.V, r.p, r.q, r.r, r.delta_r}) put(f, "kin", v);
      for (int i = 0; i < 3; ++i) put(f, "F", r.force(i));
      for (int i = 0; i < 3; ++i) put(f, "M", r.moment(i));
    }
    return {true, print(f)};
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
}
Verdict parse_flight(const std::string& path) {
  std::ifstream in(path);
  try {
    const mi::CsvTable t = mi::parse_csv(in, path);
    mi::FlightSeries s;
    s.time_s = t.at("time_s", path);
    s.pressure_pa = t.at("pressure_pa", path);
    s.pitch_rad = t.at("pitch_rad", path);
    s.ballast_m3 = t.at("ballast_m3", path);
    s.density_kgm3 = t.at("density", path);
    s.line = t.lines;
    s.source = path;
    const mi::FlightSeries c = mi::clean_series(s);
    std::vector<std::pair<std::string, double>> f;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (double v : {c.time_s[i], c.pressure_pa[i], c.pitch_rad[i], c.ballast_m3[i], c.density_kgm3[i]}) put(f, "x", v);
    put(f, "dropped", static_cast<double>(c.dropped_incomplete + c.dropped_repeated_time));
    return {true, print(f)};
  } catch (const std::runtime_error& e) {
    return {false, e.what()};
  }
}

// --- the mutation loop ----------------------------------------------------------------------

// A number field inside a line: where it is, so a value mutation can replace it.
struct NumberAt {
  std::size_t line, pos, len;
};
std::vector<NumberAt> numbers_in(const std::vector<std::string>& lines, const std::regex& re) {
  std::vector<NumberAt> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (!l.empty() && l[l.find_first_not_of(' ') == std::string::npos ? 0 : l.find_first_not_of(' ')] == '#') continue;
    for (auto it = std::sregex_iterator(l.begin(), l.end(), re); it != std::sregex_iterator(); ++it) {
      const auto& m = *it;
      out.push_back({i, static_cast<std::size_t>(m.position(1)), static_cast<std::size_t>(m.length(1))});
    }
  }
  return out;
}

struct Target {
  std::string name, original;  // file kind, its text
  std::regex number;           // group 1: a number the value mutation replaces
  std::string unknown_line;    // a line with an unknown key (indentation copied)
  Parse parse;
  // Extra exactness check for an accepted value mutation (empty: none). Gets the original and
  // mutated verdicts and the number written.
  std::function<std::string(const std::string&, const std::string&, double)> exact;
  // CSV: whether an accepted duplicated data row gave what it must (base, mutated verdicts);
  // empty: it must give the base.
  std::function<bool(const std::string&, const std::string&)> after_dup_row;
  // Tokens that mean "missing" (a flight log's empty field or nan): the row is dropped and
  // counted; checked by this (base, mutated verdicts). Empty: no such token.
  std::function<bool(const std::string&, const std::string&)> after_missing;
};

bool is_missing_token(const std::string& t) { return t.empty() || t == "nan" || t == "NaN"; }

Tally mutate(const Target& tg, int n, std::uint64_t seed) {
  Tally tally;
  std::mt19937_64 rng(seed);
  const std::string dir = kBin + "/mutation_" + tg.name;
  std::system(("mkdir -p '" + dir + "'").c_str());
  const std::string base_path = dir + "/original";
  write(base_path, tg.original);
  const Verdict base = tg.parse(base_path);
  EXPECT_TRUE(base.ok) << tg.name << ": the original is refused: " << base.text;
  const std::vector<std::string> lines = lines_of(tg.original);
  const std::vector<NumberAt> numbers = numbers_in(lines, tg.number);
  EXPECT_GT(numbers.size(), 3u) << tg.name;
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<std::size_t> pick_line(0, lines.size() - 1), pick_number(0, numbers.size() - 1);
  const auto fail = [&](const std::string& what) {
    ++tally.failures;
    if (tally.failures <= 10) ADD_FAILURE() << tg.name << ": " << what;
  };
  for (int k = 0; k < n; ++k) {
    const std::string path = dir + "/m" + std::to_string(k % 50);  // a few files, rewritten
    const int kd = kind(rng);
    std::string text, token, canon_text;
    enum { kValue, kDup, kUnknown, kBytes } what;
    if (kd < 5) {
      what = kValue;
      const NumberAt at = numbers[pick_number(rng)];
      token = random_token(rng);
      std::vector<std::string> l = lines;
      std::string canon = l[at.line];
      l[at.line].replace(at.pos, at.len, token);
      double v = 0.0;
      if (number_of(token, v)) {
        canon.replace(at.pos, at.len, canonical(v));
        std::vector<std::string> c = lines;
        c[at.line] = canon;
        canon_text = join(c);
      }
      text = join(l);
    } else if (kd < 7) {
      what = kDup;
      std::vector<std::string> l = lines;
      const std::size_t i = pick_line(rng);
      l.insert(l.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
      text = join(l);
    } else if (kd < 8) {
      what = kUnknown;
      std::vector<std::string> l = lines;
      const std::size_t i = pick_line(rng);
      const std::size_t indent = lines[i].find_first_not_of(' ') == std::string::npos ? 0 : lines[i].find_first_not_of(' ');
      l.insert(l.begin() + static_cast<std::ptrdiff_t>(i), std::string(indent, ' ') + tg.unknown_line);
      text = join(l);
    } else {
      what = kBytes;
      text = damage_bytes(tg.original, rng);
    }
    write(path, text);
    const Verdict v = timed(tg.parse, path, tally);
    if (!v.ok) {
      ++tally.refused;
      if (v.text.find(path) == std::string::npos) fail("refusal does not name the file: " + v.text);
      if (tally.refused_files.size() < 15 && k % 7 == 0) {
        const std::string keep = dir + "/refused" + std::to_string(tally.refused_files.size());
        write(keep, text);
        tally.refused_files.push_back(keep);
      }
      continue;
    }
    ++tally.accepted;
    switch (what) {
      case kValue: {
        double num = 0.0;
        if (tg.after_missing && is_missing_token(token)) {
          if (!tg.after_missing(base.text, v.text)) fail("a missing value '" + token + "' was not dropped and counted");
          break;
        }
        if (!number_of(token, num)) {
          fail("took '" + token + "', which is not a number");
          break;
        }
        write(path, canon_text);
        const Verdict c = tg.parse(path);
        if (!c.ok || c.text != v.text) fail("'" + token + "' read differently from " + canonical(num));
        if (tg.exact) {
          const std::string why = tg.exact(base.text, v.text, num);
          if (!why.empty()) fail("'" + token + "': " + why);
        }
        break;
      }
      case kDup:
        if (v.text != base.text && !(tg.after_dup_row && tg.after_dup_row(base.text, v.text)))
          fail("a duplicated line was taken and changed the values");
        break;
      case kUnknown:
        fail("an unknown key was taken");
        break;
      case kBytes: {
        const Verdict again = tg.parse(path);
        if (again.ok != v.ok || again.text != v.text) fail("two parses of the same bytes differ");
        break;
      }
    }
  }
  std::printf("%s: %d mutations, %d refused, %d taken, %d failures, slowest parse %.1f ms\n", tg.name.c_str(), n,
              tally.refused, tally.accepted, tally.failures, tally.max_parse_ms);
  EXPECT_LT(tally.max_parse_ms, 2000.0) << tg.name << ": a parse that slow is a hang";
  return tally;
}

// The vehicle file's values are scalars in SI (this file's units are): the one field that
// changed must hold exactly the number written.
std::string vehicle_exact(const std::string& base, const std::string& mutated, double written) {
  const auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
      if (c == ';') {
        out.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    return out;
  };
  const auto a = split(base), b = split(mutated);
  if (a.size() != b.size()) return "field count changed";
  int changed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == b[i]) continue;
    ++changed;
    const double got = std::strtod(b[i].substr(b[i].find('=') + 1).c_str(), nullptr);
    // Units in the file other than SI: deg (rudder, angle limit) and mm would scale the number.
    const bool deg = std::abs(got - written * 3.14159265358979323846 / 180.0) <= 1e-15 * std::abs(got);
    if (got != written && !deg) return "read " + canonical(got) + ", written " + canonical(written);
  }
  if (changed > 1) return std::to_string(changed) + " fields changed";
  return "";
}

int run_tool(const std::string& cmd, std::string& out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  out.clear();
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

void check_cli(const Tally& tally, const std::string& cmd_before, const std::string& cmd_after) {
  int checked = 0;
  for (const auto& f : tally.refused_files) {
    std::string out;
    const int code = run_tool("timeout 20 " + cmd_before + " '" + f + "' " + cmd_after, out);
    EXPECT_EQ(code, 2) << f << ": " << out;
    EXPECT_NE(out.find(f), std::string::npos) << "the message does not name the file: " << out;
    ++checked;
  }
  std::printf("  %d refused files through the binary: exit 2, file named\n", checked);
}

TEST(ParserMutation, VehicleFile) {
  Target tg{"vehicle", read(kRoot + "/model/vehicles/uppglider.yaml"),
            std::regex("value: (-?[0-9][0-9.eE+-]*)[,}]"), "zz_unknown_key: {value: 1.0, unit: kg}", parse_vehicle,
            vehicle_exact, nullptr, nullptr};
  const Tally t = mutate(tg, 2000, 11);
  EXPECT_EQ(t.failures, 0);
  EXPECT_GT(t.refused, 500);
  EXPECT_GT(t.accepted, 200);
  check_cli(t, kBin + "/tools/sim/glider-sim steady --glide-angle-deg -30 --speed 0.3 --vehicle", "");
}

TEST(ParserMutation, ScenarioFile) {
  Target tg{"scenario", read(kRoot + "/tools/scenarios/paper_open_loop.yaml"),
            std::regex("[:,\\[] *(-?[0-9][0-9.eE+-]*)[,}\\] ]?"), "zz_unknown_key: 1.0", parse_scenario, nullptr,
            nullptr, nullptr};
  const Tally t = mutate(tg, 2000, 12);
  EXPECT_EQ(t.failures, 0);
  EXPECT_GT(t.refused, 500);
  EXPECT_GT(t.accepted, 200);
  check_cli(t, kBin + "/tools/sim/glider-sim run --vehicle " + kRoot + "/model/vehicles/uppglider.yaml --out " + kBin +
                   "/mutation_scenario/out.csv --scenario",
            "");
}

TEST(ParserMutation, RunsTable) {
  Target tg{"runs", read(kRoot + "/tools/ident/data/uppglider_cfd_synthetic.csv"),
            std::regex("(?:^|,)(-?[0-9][0-9.eE+-]*)"), "zz_unknown,1,2", parse_runs, nullptr, nullptr, nullptr};
  // A repeated data row is a repeated run: one more run (13 more fields), the others unchanged.
  g_csv = true;
  tg.after_dup_row = [](const std::string& base, const std::string& mutated) {
    const auto fields = [](const std::string& x) { return std::count(x.begin(), x.end(), ';'); };
    return fields(mutated) == fields(base) + 13 && mutated.compare(0, 8, base, 0, 8) == 0;
  };
  const Tally t = mutate(tg, 1500, 13);
  EXPECT_EQ(t.failures, 0);
  check_cli(t, kBin + "/tools/ident/glider-ident coefficients --runs", "");
}

TEST(ParserMutation, FlightLog) {
  std::ostringstream s;
  s << "time_s,pressure_pa,pitch_rad,ballast_m3,density\n";
  for (int i = 0; i < 120; ++i) {
    const double depth = 60.0 * std::sin(3.14159265 * i / 119.0);
    s << 1000 + 2 * i << "," << canonical(depth * 1025.0 * 9.81) << "," << (i < 60 ? -0.4 : 0.4) << ","
      << (i < 60 ? "-0.0002" : "0.0002") << ",1025.5\n";
  }
  // A repeated row is a repeated time: dropped and counted, the samples unchanged.
  const auto dropped_one_more = [](const std::string& base, const std::string& mutated) {
    const std::size_t at = base.rfind("dropped=");
    const double d = std::strtod(base.c_str() + at + 8, nullptr);
    return mutated == base.substr(0, at) + "dropped=" + canonical(d + 1.0) + ";";
  };
  Target tg{"flight", s.str(), std::regex("(?:^|,)(-?[0-9][0-9.eE+-]*)"), "1,2", parse_flight, nullptr,
            dropped_one_more, nullptr};
  // A missing value drops its row (5 fields fewer) and counts it.
  tg.after_missing = [](const std::string& base, const std::string& mutated) {
    const auto fields = [](const std::string& x) { return std::count(x.begin(), x.end(), ';'); };
    const std::size_t at = mutated.rfind("dropped=");
    return fields(mutated) == fields(base) - 5 && std::strtod(mutated.c_str() + at + 8, nullptr) == 1.0;
  };
  g_csv = true;
  const Tally t = mutate(tg, 1500, 14);
  EXPECT_EQ(t.failures, 0);
}

}  // namespace
