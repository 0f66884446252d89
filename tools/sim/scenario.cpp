#include "scenario.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace glider::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// A mapping whose keys are taken one by one; finish() refuses the keys nobody took.
class Section {
 public:
  Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_ || !node_.IsMap()) throw ScenarioError(path_.empty() ? "<file>" : path_, "must be a mapping");
  }

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node take(const std::string& key) {
    const YAML::Node n = node_[key];
    if (!n) throw ScenarioError(key_path(key), "missing");
    used_.insert(key);
    return n;
  }

  Section sub(const std::string& key) { return Section(take(key), key_path(key)); }

  double number(const std::string& key) { return as_number(take(key), key_path(key)); }
  double number_or(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

  std::string text(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsScalar()) throw ScenarioError(key_path(key), "must be a string");
    return n.as<std::string>();
  }

  Eigen::Vector3d vector3(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsSequence() || n.size() != 3) throw ScenarioError(key_path(key), "must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v(i) = as_number(n[i], key_path(key));
    return v;
  }

  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k)) throw ScenarioError(key_path(k), "unknown key");
    }
  }

  static double as_number(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) throw ScenarioError(path, "must be a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      throw ScenarioError(path, "must be a finite number, got '" + n.Scalar() + "'");
    return v;
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

void require(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw ScenarioError(key, problem);
}

// One command channel: {constant: X} | {segments: [{t, value}, ...]} | {square: {...}}.
// `scale` converts the file's unit to SI (deg -> rad for delta_r_deg).
CommandSchedule parse_schedule(Section s, double scale) {
  const int kinds = int(s.has("constant")) + int(s.has("segments")) + int(s.has("square"));
  require(kinds == 1, s.key_path("constant|segments|square"), "give exactly one of constant, segments, square");
  CommandSchedule out;
  if (s.has("constant")) {
    out = CommandSchedule::constant(s.number("constant") * scale);
  } else if (s.has("segments")) {
    const YAML::Node list = s.take("segments");
    const std::string path = s.key_path("segments");
    require(list.IsSequence() && list.size() > 0, path, "must be a non-empty list of {t, value}");
    std::vector<Segment> segs;
    for (std::size_t i = 0; i < list.size(); ++i) {
      Section item(list[i], path + "[" + std::to_string(i) + "]");
      Segment seg{item.number("t"), item.number("value") * scale};
      item.finish();
      require(segs.empty() || seg.t > segs.back().t, item.key_path("t"),
              "segment times must increase strictly");
      segs.push_back(seg);
    }
    out = CommandSchedule::segments(std::move(segs));
  } else {
    Section sq = s.sub("square");
    SquareWave w;
    w.period = sq.number("period");
    require(w.period > 0.0, sq.key_path("period"), "must be > 0 s");
    w.high = sq.number("high") * scale;
    w.low = sq.number("low") * scale;
    w.start = sq.number_or("start", 0.0);
    w.end = sq.number_or("end", 0.0);
    require(!sq.has("end") || w.end > w.start, sq.key_path("end"), "must be after start");
    if (sq.has("first")) {
      const std::string first = sq.text("first");
      require(first == "high" || first == "low", sq.key_path("first"), "must be 'high' or 'low'");
      w.starts_high = first == "high";
    }
    w.before = sq.number_or("before", 0.0) * scale;
    w.after = sq.number_or("after", 0.0) * scale;
    sq.finish();
    out = CommandSchedule::square(w);
  }
  s.finish();
  return out;
}

// A profile: list of [depth, value...] rows of n numbers each, depths increasing.
std::vector<std::vector<double>> parse_rows(const YAML::Node& list, const std::string& path, std::size_t n) {
  require(list.IsSequence() && list.size() > 0, path, "must be a non-empty list");
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ip = path + "[" + std::to_string(i) + "]";
    require(list[i].IsSequence() && list[i].size() == n, ip, "must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> row;
    for (std::size_t j = 0; j < n; ++j) row.push_back(Section::as_number(list[i][j], ip));
    require(rows.empty() || row[0] > rows.back()[0], ip, "depths must increase strictly");
    rows.push_back(row);
  }
  return rows;
}

void parse_environment(Section e, model::Environment& env, bool& density_given) {
  require(!(e.has("density") && e.has("density_profile")), e.key_path("density"),
          "give density or density_profile, not both");
  density_given = e.has("density") || e.has("density_profile");
  if (e.has("density")) {
    const double rho = e.number("density");
    require(rho > 0.0, e.key_path("density"), "must be > 0 kg/m^3");
    env.set_density(rho);
  } else if (e.has("density_profile")) {
    const std::string path = e.key_path("density_profile");
    std::vector<model::DensitySample> samples;
    for (const auto& r : parse_rows(e.take("density_profile"), path, 2)) {
      require(r[1] > 0.0, path, "densities must be > 0 kg/m^3");
      samples.push_back({r[0], r[1]});
    }
    env.set_density_profile(samples);
  }
  require(!(e.has("current_ned") && e.has("current_profile")), e.key_path("current_ned"),
          "give current_ned or current_profile, not both");
  if (e.has("current_ned")) env.set_current(e.vector3("current_ned"));
  else if (e.has("current_profile")) {
    std::vector<model::CurrentSample> samples;
    for (const auto& r : parse_rows(e.take("current_profile"), e.key_path("current_profile"), 4))
      samples.push_back({r[0], Eigen::Vector3d(r[1], r[2], r[3])});
    env.set_current_profile(samples);
  }
  if (e.has("temperature")) env.set_temperature(e.number("temperature"));
  if (e.has("gravity")) {
    const double g = e.number("gravity");
    require(g >= 0.0, e.key_path("gravity"), "must be >= 0 m/s^2");
    env.set_gravity(g);
  }
  if (e.has("free_surface")) {
    const YAML::Node n = e.take("free_surface");
    bool on = true;
    require(n.IsScalar() && YAML::convert<bool>::decode(n, on), e.key_path("free_surface"), "must be true or false");
    env.set_free_surface(on);
  }
  e.finish();
}

void parse_initial(Section s, Scenario& sc) {
  sc.initial.position = s.has("position") ? s.vector3("position") : Eigen::Vector3d::Zero();
  const Eigen::Vector3d e = s.has("euler_deg") ? Eigen::Vector3d(s.vector3("euler_deg") * kDegToRad)
                                               : Eigen::Vector3d::Zero();
  sc.initial.attitude = model::quaternion_from_euler(e(0), e(1), e(2));
  sc.initial.v = s.has("velocity_body") ? s.vector3("velocity_body") : Eigen::Vector3d::Zero();
  sc.initial.omega = s.has("omega_body") ? s.vector3("omega_body") : Eigen::Vector3d::Zero();
  if (s.has("r_p1")) sc.initial_r_p1 = s.number("r_p1");
  if (s.has("m_b")) sc.initial_m_b = s.number("m_b");
  require(!(s.has("delta_r") && s.has("delta_r_deg")), s.key_path("delta_r"), "give delta_r or delta_r_deg, not both");
  if (s.has("delta_r")) sc.initial_delta_r = s.number("delta_r");
  if (s.has("delta_r_deg")) sc.initial_delta_r = s.number("delta_r_deg") * kDegToRad;
  s.finish();
}

void parse_commands(Section c, Scenario& sc) {
  if (c.has("r_p1")) sc.r_p1 = parse_schedule(c.sub("r_p1"), 1.0);
  if (c.has("m_b")) sc.m_b = parse_schedule(c.sub("m_b"), 1.0);
  require(!(c.has("delta_r") && c.has("delta_r_deg")), c.key_path("delta_r"), "give delta_r or delta_r_deg, not both");
  if (c.has("delta_r")) sc.delta_r = parse_schedule(c.sub("delta_r"), 1.0);
  if (c.has("delta_r_deg")) sc.delta_r = parse_schedule(c.sub("delta_r_deg"), kDegToRad);
  c.finish();
}

}  // namespace

model::ActuatorCommands Scenario::commands(double t) const {
  model::ActuatorCommands c;
  c.r_p1 = r_p1.value(t);
  c.m_b = m_b.value(t);
  c.delta_r = delta_r.value(t);
  return c;
}

Scenario parse_scenario_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("<file>", std::string("malformed YAML: ") + e.what());
  }
  Section top(root, "");
  Scenario sc;
  if (top.has("name")) sc.name = top.text("name");
  sc.duration = top.number("duration");
  require(sc.duration > 0.0, "duration", "must be > 0 s");
  sc.step = top.number("step");
  require(sc.step > 0.0 && sc.step <= sc.duration, "step", "must be > 0 s and <= duration");
  if (top.has("integrator")) {
    const std::string m = top.text("integrator");
    if (m == "rk4") sc.integrator = model::IntegratorMethod::kRk4;
    else if (m == "dopri45") sc.integrator = model::IntegratorMethod::kDormandPrince45;
    else throw ScenarioError("integrator", "must be 'rk4' or 'dopri45', got '" + m + "'");
  }
  if (top.has("tolerance")) {
    Section tol = top.sub("tolerance");
    sc.adaptive.rel_tol = tol.number_or("relative", sc.adaptive.rel_tol);
    sc.adaptive.abs_tol = tol.number_or("absolute", sc.adaptive.abs_tol);
    require(sc.adaptive.rel_tol > 0.0 && sc.adaptive.abs_tol > 0.0, "tolerance", "must be > 0");
    tol.finish();
  }
  sc.output_interval = top.number_or("output_interval", std::max(sc.step, 0.1));
  {
    const double n = sc.output_interval / sc.step;
    require(sc.output_interval >= sc.step && std::abs(n - std::round(n)) < 1e-6 * n, "output_interval",
            "must be a whole multiple of step");
  }
  if (top.has("initial_state")) parse_initial(top.sub("initial_state"), sc);
  if (top.has("environment")) parse_environment(top.sub("environment"), sc.environment, sc.density_given);
  if (top.has("commands")) parse_commands(top.sub("commands"), sc);
  top.finish();
  return sc;
}

Scenario load_scenario_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError("<file>", "cannot read '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return parse_scenario_yaml(ss.str());
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.key(), e.problem() + " (in " + path + ")");
  }
}

}  // namespace glider::sim
