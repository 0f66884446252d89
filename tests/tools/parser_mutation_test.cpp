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
#include "mutation_harness.h"
#include "model/identification/flight_log.h"
#include "model/identification/runs_table.h"
#include "model/vehicle_params.h"
#include "scenario.h"

namespace {

namespace mi = glider::model::identification;

// --- fingerprints ---------------------------------------------------------------------------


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
