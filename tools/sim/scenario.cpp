#include "scenario.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "model/yaml_strict.h"

namespace glider::sim {
namespace {

namespace strict = model::strict;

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
    if (!n) throw ScenarioError(key_path(key), at(strict::line_of(node_), "missing"));
    used_.insert(key);
    return n;
  }

  int line() const { return strict::line_of(node_); }
  static std::string at(int line, const std::string& problem) {
    return line > 0 ? "line " + std::to_string(line) + ": " + problem : problem;
  }
  // Problem with key: the message gets the key's line (the section's if the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    const YAML::Node n = node_[key];
    throw ScenarioError(key_path(key), at(strict::line_of(n ? n : node_), problem));
  }
  void check(bool ok, const std::string& key, const std::string& problem) const {
    if (!ok) fail(key, problem);
  }

  // A number in its physical range [lo, hi] (unit: what the message says).
  double number_in(const std::string& key, double lo, double hi, const char* unit) {
    const double x = number(key);
    check(x >= lo && x <= hi, key, strict::out_of_range(x, lo, hi, unit));
    return x;
  }
  double number_in_or(const std::string& key, double lo, double hi, const char* unit, double fallback) {
    return has(key) ? number_in(key, lo, hi, unit) : fallback;
  }
  Eigen::Vector3d vector3_in(const std::string& key, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                             const char* unit) {
    const Eigen::Vector3d v = vector3(key);
    for (int i = 0; i < 3; ++i)
      check(v(i) >= lo(i) && v(i) <= hi(i), key,
            "element " + std::to_string(i) + ": " + strict::out_of_range(v(i), lo(i), hi(i), unit));
    return v;
  }

  Section sub(const std::string& key) { return Section(take(key), key_path(key)); }

  double number(const std::string& key) { return as_number(take(key), key_path(key)); }
  double number_or(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

  std::string text(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsScalar()) fail(key, "must be a string");
    return n.Scalar();
  }

  Eigen::Vector3d vector3(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsSequence() || n.size() != 3) fail(key, "must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v(i) = as_number(n[i], key_path(key));
    return v;
  }

  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();  // strict::load refused non-scalar keys
      if (!used_.count(k)) throw ScenarioError(key_path(k), at(strict::line_of(kv.first), "unknown key"));
    }
  }

  static double as_number(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) throw ScenarioError(path, at(strict::line_of(n), "must be a number"));
    double v = 0.0;
    if (!strict::plain_number(n, v))
      throw ScenarioError(path, at(strict::line_of(n), "must be a finite number, got '" + n.Scalar() + "'"));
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

// Physical ranges of the scenario's values (SI). Finite and generous: outside them a value is a
// typo or a unit error.
constexpr double kMaxDuration = 1e7;   // s (116 days)
constexpr double kMaxStep = 100.0;     // s
constexpr double kMaxSteps = 1e8;      // a run of more steps is meaningless (and overflowed the count)
constexpr double kMaxCommandTime = kMaxDuration;
constexpr double kMaxHorizontal = 1e7; // m
constexpr double kMinZ = -10.0, kMaxZ = 11000.0;  // m, NED down
constexpr double kMaxSpeed = 10.0;     // m/s
constexpr double kMaxRate = 10.0;      // rad/s
constexpr double kMinDensity = 900.0, kMaxDensity = 1250.0;  // kg/m^3
// Command levels: the actuators saturate them, but a level beyond these is a unit error.
constexpr double kMaxCommandRp1 = 10.0;  // m
constexpr double kMaxCommandMb = 1e3;    // kg
constexpr double kMaxCommandRudder = kPi;  // rad

struct Range {
  double lo, hi;
  const char* unit;
};

// One command channel: {constant: X} | {segments: [{t, value}, ...]} | {square: {...}}.
// `scale` converts the file's unit to SI (deg -> rad for delta_r_deg).
CommandSchedule parse_schedule(Section s, double scale, Range level, double step) {
  // Levels are checked in the file's unit (deg for delta_r_deg).
  level.lo /= scale;
  level.hi /= scale;
  const int kinds = int(s.has("constant")) + int(s.has("segments")) + int(s.has("square"));
  require(kinds == 1, s.key_path("constant|segments|square"),
          Section::at(s.line(), "give exactly one of constant, segments, square"));
  CommandSchedule out;
  if (s.has("constant")) {
    out = CommandSchedule::constant(s.number_in("constant", level.lo, level.hi, level.unit) * scale);
  } else if (s.has("segments")) {
    const YAML::Node list = s.take("segments");
    const std::string path = s.key_path("segments");
    require(list.IsSequence() && list.size() > 0, path,
            Section::at(strict::line_of(list), "must be a non-empty list of {t, value}"));
    std::vector<Segment> segs;
    for (std::size_t i = 0; i < list.size(); ++i) {
      Section item(list[i], path + "[" + std::to_string(i) + "]");
      Segment seg{item.number_in("t", 0.0, kMaxCommandTime, "s"),
                  item.number_in("value", level.lo, level.hi, level.unit) * scale};
      item.finish();
      item.check(segs.empty() || seg.t > segs.back().t, "t",
              "segment times must increase strictly");
      segs.push_back(seg);
    }
    out = CommandSchedule::segments(std::move(segs));
  } else {
    Section sq = s.sub("square");
    SquareWave w;
    // A period shorter than two steps cannot be flown (and a tiny one overflowed the half-period
    // count in the schedule).
    w.period = sq.number_in("period", 2.0 * step, kMaxCommandTime, "s");
    w.high = sq.number_in("high", level.lo, level.hi, level.unit) * scale;
    w.low = sq.number_in("low", level.lo, level.hi, level.unit) * scale;
    w.start = sq.number_in_or("start", 0.0, kMaxCommandTime, "s", 0.0);
    w.end = sq.number_in_or("end", 0.0, kMaxCommandTime, "s", 0.0);
    sq.check(!sq.has("end") || w.end > w.start, "end", "must be after start");
    if (sq.has("first")) {
      const std::string first = sq.text("first");
      sq.check(first == "high" || first == "low", "first", "must be 'high' or 'low', got '" + first + "'");
      w.starts_high = first == "high";
    }
    w.before = sq.number_in_or("before", level.lo, level.hi, level.unit, 0.0) * scale;
    w.after = sq.number_in_or("after", level.lo, level.hi, level.unit, 0.0) * scale;
    sq.finish();
    out = CommandSchedule::square(w);
  }
  s.finish();
  return out;
}

// A profile: list of [depth, value...] rows of n numbers each, depths increasing.
std::vector<std::vector<double>> parse_rows(const YAML::Node& list, const std::string& path,
                                            const std::vector<Range>& columns) {
  const std::size_t n = columns.size();
  require(list.IsSequence() && list.size() > 0, path, Section::at(strict::line_of(list), "must be a non-empty list"));
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ip = path + "[" + std::to_string(i) + "]";
    const int line = strict::line_of(list[i]);
    require(list[i].IsSequence() && list[i].size() == n, ip,
            Section::at(line, "must be a list of " + std::to_string(n) + " numbers"));
    std::vector<double> row;
    for (std::size_t j = 0; j < n; ++j) {
      const double x = Section::as_number(list[i][j], ip);
      require(x >= columns[j].lo && x <= columns[j].hi, ip,
              Section::at(line, "element " + std::to_string(j) + ": " +
                                    strict::out_of_range(x, columns[j].lo, columns[j].hi, columns[j].unit)));
      row.push_back(x);
    }
    require(rows.empty() || row[0] > rows.back()[0], ip, Section::at(line, "depths must increase strictly"));
    rows.push_back(row);
  }
  return rows;
}

void parse_environment(Section e, model::Environment& env, bool& density_given) {
  e.check(!(e.has("density") && e.has("density_profile")), "density",
          "give density or density_profile, not both");
  density_given = e.has("density") || e.has("density_profile");
  if (e.has("density")) {
    const double rho = e.number_in("density", kMinDensity, kMaxDensity, "kg/m^3");
    env.set_density(rho);
  } else if (e.has("density_profile")) {
    const std::string path = e.key_path("density_profile");
    std::vector<model::DensitySample> samples;
    for (const auto& r : parse_rows(e.take("density_profile"), path,
                                    {{kMinZ, kMaxZ, "m"}, {kMinDensity, kMaxDensity, "kg/m^3"}}))
      samples.push_back({r[0], r[1]});
    env.set_density_profile(samples);
  }
  e.check(!(e.has("current_ned") && e.has("current_profile")), "current_ned",
          "give current_ned or current_profile, not both");
  const Eigen::Vector3d vmax = Eigen::Vector3d::Constant(kMaxSpeed);
  if (e.has("current_ned")) env.set_current(e.vector3_in("current_ned", -vmax, vmax, "m/s"));
  else if (e.has("current_profile")) {
    std::vector<model::CurrentSample> samples;
    const Range c{-kMaxSpeed, kMaxSpeed, "m/s"};
    for (const auto& r : parse_rows(e.take("current_profile"), e.key_path("current_profile"),
                                    {{kMinZ, kMaxZ, "m"}, c, c, c}))
      samples.push_back({r[0], Eigen::Vector3d(r[1], r[2], r[3])});
    env.set_current_profile(samples);
  }
  if (e.has("temperature")) env.set_temperature(e.number_in("temperature", -5.0, 40.0, "degC"));
  if (e.has("gravity")) env.set_gravity(e.number_in("gravity", 0.0, 30.0, "m/s^2"));
  if (e.has("free_surface")) {
    const YAML::Node n = e.take("free_surface");
    bool on = true;
    e.check(n.IsScalar() && YAML::convert<bool>::decode(n, on), "free_surface", "must be true or false");
    env.set_free_surface(on);
  }
  e.finish();
}

void parse_initial(Section s, Scenario& sc) {
  const Eigen::Vector3d pmin(-kMaxHorizontal, -kMaxHorizontal, kMinZ), pmax(kMaxHorizontal, kMaxHorizontal, kMaxZ);
  sc.initial.position = s.has("position") ? s.vector3_in("position", pmin, pmax, "m") : Eigen::Vector3d::Zero();
  const Eigen::Vector3d emax(180.0, 90.0, 360.0);
  const Eigen::Vector3d e = s.has("euler_deg") ? Eigen::Vector3d(s.vector3_in("euler_deg", -emax, emax, "deg") * kDegToRad)
                                               : Eigen::Vector3d::Zero();
  sc.initial.attitude = model::quaternion_from_euler(e(0), e(1), e(2));
  const Eigen::Vector3d vmax = Eigen::Vector3d::Constant(kMaxSpeed), wmax = Eigen::Vector3d::Constant(kMaxRate);
  sc.initial.v = s.has("velocity_body") ? s.vector3_in("velocity_body", -vmax, vmax, "m/s") : Eigen::Vector3d::Zero();
  sc.initial.omega = s.has("omega_body") ? s.vector3_in("omega_body", -wmax, wmax, "rad/s") : Eigen::Vector3d::Zero();
  // Actuator positions: plausibility here, the vehicle's own limits in make_plant.
  if (s.has("r_p1")) sc.initial_r_p1 = s.number_in("r_p1", -kMaxCommandRp1, kMaxCommandRp1, "m");
  if (s.has("m_b")) sc.initial_m_b = s.number_in("m_b", -kMaxCommandMb, kMaxCommandMb, "kg");
  s.check(!(s.has("delta_r") && s.has("delta_r_deg")), "delta_r", "give delta_r or delta_r_deg, not both");
  if (s.has("delta_r")) sc.initial_delta_r = s.number_in("delta_r", -kMaxCommandRudder, kMaxCommandRudder, "rad");
  if (s.has("delta_r_deg")) sc.initial_delta_r = s.number_in("delta_r_deg", -180.0, 180.0, "deg") * kDegToRad;
  s.finish();
}

void parse_commands(Section c, Scenario& sc) {
  const Range rp1{-kMaxCommandRp1, kMaxCommandRp1, "m"}, mb{-kMaxCommandMb, kMaxCommandMb, "kg"},
      rud{-kMaxCommandRudder, kMaxCommandRudder, "rad"};
  if (c.has("r_p1")) sc.r_p1 = parse_schedule(c.sub("r_p1"), 1.0, rp1, sc.step);
  if (c.has("m_b")) sc.m_b = parse_schedule(c.sub("m_b"), 1.0, mb, sc.step);
  c.check(!(c.has("delta_r") && c.has("delta_r_deg")), "delta_r", "give delta_r or delta_r_deg, not both");
  if (c.has("delta_r")) sc.delta_r = parse_schedule(c.sub("delta_r"), 1.0, rud, sc.step);
  if (c.has("delta_r_deg")) sc.delta_r = parse_schedule(c.sub("delta_r_deg"), kDegToRad, {rud.lo, rud.hi, "deg"}, sc.step);
  c.finish();
}

Scenario parse_scenario_root(const YAML::Node& root);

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
    root = strict::load(text);  // duplicate keys refused here
  } catch (const strict::KeyError& e) {
    throw ScenarioError(e.key(), e.what());
  }
  try {
    return parse_scenario_root(root);
  } catch (const YAML::Exception& e) {  // not expected (every value is checked before conversion)
    throw ScenarioError("<file>", std::string("YAML: ") + e.what());
  }
}

namespace {
Scenario parse_scenario_root(const YAML::Node& root) {
  Section top(root, "");
  Scenario sc;
  if (top.has("name")) sc.name = top.text("name");
  sc.duration = top.number("duration");
  top.check(sc.duration > 0.0 && sc.duration <= kMaxDuration, "duration",
            strict::out_of_range(sc.duration, 0.0, kMaxDuration, "s", true));
  sc.step = top.number("step");
  top.check(sc.step > 0.0 && sc.step <= std::min(kMaxStep, sc.duration), "step",
            strict::out_of_range(sc.step, 0.0, std::min(kMaxStep, sc.duration), "s", true) + " (at most duration)");
  top.check(sc.duration / sc.step <= kMaxSteps, "step",
            "duration / step = " + std::to_string(sc.duration / sc.step) + " steps, more than the " +
                std::to_string(static_cast<long>(kMaxSteps)) + " a run may have");
  if (top.has("integrator")) {
    const std::string m = top.text("integrator");
    if (m == "rk4") sc.integrator = model::IntegratorMethod::kRk4;
    else if (m == "dopri45") sc.integrator = model::IntegratorMethod::kDormandPrince45;
    else top.fail("integrator", "must be 'rk4' or 'dopri45', got '" + m + "'");
  }
  if (top.has("tolerance")) {
    Section tol = top.sub("tolerance");
    sc.adaptive.rel_tol = tol.number_in_or("relative", 1e-14, 1.0, "", sc.adaptive.rel_tol);
    sc.adaptive.abs_tol = tol.number_in_or("absolute", 1e-14, 1.0, "", sc.adaptive.abs_tol);
    tol.finish();
  }
  // Between one step and the whole run (a huge interval overflowed the sample count and wrote
  // every step).
  sc.output_interval = top.number_in_or("output_interval", sc.step, std::max(sc.step, sc.duration), "s",
                                        std::max(sc.step, 0.1));
  {
    const double n = sc.output_interval / sc.step;
    top.check(std::abs(n - std::round(n)) < 1e-6 * n, "output_interval", "must be a whole multiple of step");
  }
  if (top.has("initial_state")) parse_initial(top.sub("initial_state"), sc);
  if (top.has("environment")) parse_environment(top.sub("environment"), sc.environment, sc.density_given);
  if (top.has("commands")) parse_commands(top.sub("commands"), sc);
  top.finish();
  return sc;
}
}  // namespace

Scenario load_scenario_file(const std::string& path) {
  std::string text;
  try {
    text = strict::read_regular_file(path);
  } catch (const strict::FileError& e) {
    throw ScenarioError("<file>", e.what());
  }
  try {
    return parse_scenario_yaml(text);
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.key(), e.problem() + " (in " + path + ")");
  }
}

}  // namespace glider::sim
