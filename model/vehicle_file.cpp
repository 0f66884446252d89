// Vehicle-file loader: YAML, every quantity written as {value: X, unit: U}. Format and keys:
// model/vehicles/README.md.
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <Eigen/Cholesky>
#include <yaml-cpp/yaml.h>

#include "model/vehicle_params.h"
#include "model/yaml_strict.h"

namespace glider::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Accepted spellings of a unit and their factor to SI.
struct UnitChoice {
  const char* name;
  double to_si;
};
using Units = std::vector<UnitChoice>;

const Units kKg{{"kg", 1.0}};
const Units kM{{"m", 1.0}, {"mm", 1e-3}};
const Units kMps{{"m/s", 1.0}, {"mm/s", 1e-3}};
const Units kKgps{{"kg/s", 1.0}, {"g/s", 1e-3}};
const Units kRad{{"rad", 1.0}, {"deg", kPi / 180.0}};
const Units kRadps{{"rad/s", 1.0}, {"deg/s", kPi / 180.0}};
const Units kPerS{{"1/s", 1.0}};
const Units kS{{"s", 1.0}};
const Units kKgM2{{"kg m^2", 1.0}};
const Units kKgM2PerRad{{"kg m^2/rad", 1.0}};
const Units kDensity{{"kg/m^3", 1.0}};
const Units kM3{{"m^3", 1.0}, {"L", 1e-3}, {"cc", 1e-6}};

// A YAML mapping whose keys are consumed one by one; leftover keys are "unknown".
class Section {
 public:
  Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_ || !node_.IsMap()) throw VehicleFileError(path_.empty() ? "<file>" : path_, "must be a mapping");
  }

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  YAML::Node take(const std::string& key) {
    const YAML::Node n = node_[key];
    if (!n) throw VehicleFileError(key_path(key), at(strict::line_of(node_), "missing"));
    used_.insert(key);
    return n;
  }

  // "line N: problem" for the line of key (of the section if the key is absent).
  std::string at_key(const std::string& key, const std::string& problem) const {
    const YAML::Node n = node_[key];
    return at(strict::line_of(n ? n : node_), problem);
  }
  static std::string at(int line, const std::string& problem) {
    return line > 0 ? "line " + std::to_string(line) + ": " + problem : problem;
  }
  void check(bool ok, const std::string& key, const std::string& problem) const {
    if (!ok) fail(key, problem);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw VehicleFileError(key_path(key), at_key(key, problem));
  }

  Section sub(const std::string& key) { return Section(take(key), key_path(key)); }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  std::string text(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsScalar()) fail(key, "must be a string");
    return n.Scalar();
  }

  // A plain YAML boolean (true / false): a switch, not a quantity, so it has no unit.
  bool boolean(const std::string& key) {
    const YAML::Node n = take(key);
    bool b = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b))
      fail(key, "must be true or false");
    return b;
  }

  // {value: X, unit: U} with U one of `units`; returns X in SI.
  double quantity(const std::string& key, const Units& units) {
    double factor = 1.0;
    const YAML::Node v = value_node(key, units, factor);
    return number(v, key_path(key) + ".value") * factor;
  }

  // {value: [x, y, z], unit: U}.
  Eigen::Vector3d vector3(const std::string& key, const Units& units) {
    double factor = 1.0;
    const YAML::Node v = value_node(key, units, factor);
    if (!v.IsSequence() || v.size() != 3)
      throw VehicleFileError(key_path(key) + ".value", at(strict::line_of(v), "must be a list of 3 numbers"));
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) out(i) = number(v[i], key_path(key) + ".value") * factor;
    return out;
  }

  // {value: [Jxx, Jyy, Jzz], unit: U} (principal axes) or a 3x3 nested list.
  Eigen::Matrix3d matrix3(const std::string& key, const Units& units) {
    double factor = 1.0;
    const YAML::Node v = value_node(key, units, factor);
    const std::string kp = key_path(key) + ".value";
    if (!v.IsSequence() || v.size() != 3) throw VehicleFileError(kp, at(strict::line_of(v), "must be [xx, yy, zz] or a 3x3 list"));
    Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
    if (v[0].IsSequence()) {
      for (int i = 0; i < 3; ++i) {
        if (!v[i].IsSequence() || v[i].size() != 3) throw VehicleFileError(kp, at(strict::line_of(v[i]), "must be a 3x3 list"));
        for (int j = 0; j < 3; ++j) out(i, j) = number(v[i][j], kp) * factor;
      }
    } else {
      for (int i = 0; i < 3; ++i) out(i, i) = number(v[i], kp) * factor;
    }
    return out;
  }

  void finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();  // strict::load refused non-scalar keys
      if (!used_.count(k)) throw VehicleFileError(key_path(k), at(strict::line_of(it->first), "unknown key"));
    }
  }

 private:
  YAML::Node value_node(const std::string& key, const Units& units, double& factor) {
    const YAML::Node n = take(key);
    const std::string kp = key_path(key);
    if (!n.IsMap() || !n["value"] || !n["unit"]) fail(key, "must be written as {value: ..., unit: ...}");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (k != "value" && k != "unit") throw VehicleFileError(kp + "." + k, at(strict::line_of(it->first), "unknown key"));
    }
    if (!n["unit"].IsScalar()) throw VehicleFileError(kp + ".unit", at(strict::line_of(n["unit"]), "must be a unit name"));
    const std::string unit = n["unit"].Scalar();
    std::string accepted;
    for (const auto& u : units) {
      if (unit == u.name) {
        factor = u.to_si;
        return n["value"];
      }
      accepted += (accepted.empty() ? "" : ", ") + std::string(u.name);
    }
    throw VehicleFileError(kp, at(strict::line_of(n["unit"]), "wrong unit '" + unit + "' (expected " + accepted + ")"));
  }

  static double number(const YAML::Node& n, const std::string& kp) {
    double x = 0.0;
    if (!strict::plain_number(n, x))
      throw VehicleFileError(kp, at(strict::line_of(n), "must be a finite number" +
                                                        (n.IsScalar() ? ", got '" + n.Scalar() + "'" : std::string())));
    return x;
  }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

// A quantity within its physical range [lo, hi] (in SI; (lo, hi] if lo_open). The message names
// the key, its line, the value and the range.
double in_range(Section& s, const std::string& key, const Units& u, double lo, double hi, bool lo_open = false) {
  const double x = s.quantity(key, u);
  if (!((lo_open ? x > lo : x >= lo) && x <= hi)) s.fail(key, strict::out_of_range(x, lo, hi, u.front().name, lo_open));
  return x;
}

// Physical ranges. Generous (a glider from a 1 m lab model to a 10 t vehicle) but finite: a value
// outside them is a typo or a unit error, not a vehicle.
constexpr double kMaxMass = 1e4;         // kg
constexpr double kMaxLength = 100.0;     // m
constexpr double kMaxInertia = 1e5;      // kg m^2
constexpr double kMaxGain = 1e4;         // 1/s
constexpr double kMaxCoefficient = 1e6;  // hydrodynamic coefficients, SI

double mass(Section& s, const std::string& key, bool strictly_positive) {
  const double m = s.quantity(key, kKg);
  if (!((strictly_positive ? m > 0.0 : m >= 0.0) && m <= kMaxMass))
    s.fail(key, strict::out_of_range(m, 0.0, kMaxMass, "kg", strictly_positive) + (m < 0.0 ? " (negative mass)" : ""));
  return m;
}

double positive(Section& s, const std::string& key, const Units& u, double hi) { return in_range(s, key, u, 0.0, hi, true); }

double non_negative(Section& s, const std::string& key, const Units& u, double hi) { return in_range(s, key, u, 0.0, hi); }

double non_positive(Section& s, const std::string& key, const Units& u, const char* why) {
  const double x = s.quantity(key, u);
  if (!(x <= 0.0 && x >= -kMaxCoefficient))
    s.fail(key, strict::out_of_range(x, -kMaxCoefficient, 0.0, u.front().name) + " (" + why + ")");
  return x;
}

double coefficient(Section& s, const std::string& key, const Units& u) {
  return in_range(s, key, u, -kMaxCoefficient, kMaxCoefficient);
}

}  // namespace

VehicleParams parse_vehicle_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = strict::load(text);  // duplicate keys refused here
  } catch (const strict::KeyError& e) {
    throw VehicleFileError(e.key(), e.what());
  }
  VehicleParams p;
  try {
    Section top(root, "");
    p.name = top.text("name");

    Section hull = top.sub("hull");
    p.m_h = mass(hull, "mass", true);
    p.J_h = hull.matrix3("inertia", kKgM2);
    if (!(p.J_h.cwiseAbs().maxCoeff() <= kMaxInertia))
      hull.fail("inertia", strict::out_of_range(p.J_h.cwiseAbs().maxCoeff(), 0.0, kMaxInertia, "kg m^2") +
                               " (largest element)");
    hull.check(p.J_h.isApprox(p.J_h.transpose()), "inertia", "out of range: must be symmetric");
    hull.check(p.J_h.diagonal().minCoeff() > 0.0 && p.J_h.llt().info() == Eigen::Success, "inertia",
            "out of range: must be positive definite");
    p.hull_length = positive(hull, "length", kM, kMaxLength);
    p.hull_diameter = positive(hull, "diameter", kM, kMaxLength / 2.0);
    p.depth_rating = positive(hull, "depth_rating", kM, 11000.0);
    hull.finish();

    p.displaced_mass = in_range(top, "displaced_mass", kKg, 0.0, 2.0 * kMaxMass, true);
    p.nominal_density = in_range(top, "nominal_density", kDensity, 900.0, 1250.0);
    const double half = 0.5 * p.hull_length;
    const double radius = 0.5 * p.hull_diameter;

    Section mm = top.sub("moving_mass");
    p.m_bar = mass(mm, "mass", false);
    auto& a = p.moving_mass;
    a.r_p1_min = in_range(mm, "r_p1_min", kM, -half, half);
    a.r_p1_max = in_range(mm, "r_p1_max", kM, -half, half);
    mm.check(a.r_p1_min <= a.r_p1_max, "r_p1_max", "out of range: must be >= r_p1_min");
    mm.check(std::abs(a.r_p1_min) <= half, "r_p1_min", "out of range: outside the hull (|x| > length/2)");
    mm.check(std::abs(a.r_p1_max) <= half, "r_p1_max", "out of range: outside the hull (|x| > length/2)");
    a.r_p2 = in_range(mm, "r_p2", kM, -radius, radius);
    a.r_p3 = in_range(mm, "r_p3", kM, -radius, radius);
    mm.check(std::hypot(a.r_p2, a.r_p3) <= radius, "r_p3", "out of range: outside the hull radius");
    a.rate_max = positive(mm, "rate_max", kMps, 10.0);
    a.position_gain = positive(mm, "position_gain", kPerS, kMaxGain);
    a.velocity_time_constant = positive(mm, "velocity_time_constant", kS, 1000.0);
    a.deadband = non_negative(mm, "deadband", kM, 2.0 * half);
    mm.finish();

    Section tm = top.sub("trim_mass");
    p.m_w = mass(tm, "mass", false);
    p.r_w = tm.vector3("position", kM);
    tm.check(std::abs(p.r_w.x()) <= half && std::hypot(p.r_w.y(), p.r_w.z()) <= radius, "position",
            "out of range: outside the hull");
    tm.finish();

    Section bl = top.sub("ballast");
    p.r_b = bl.vector3("position", kM);
    bl.check(std::abs(p.r_b.x()) <= half && std::hypot(p.r_b.y(), p.r_b.z()) <= radius, "position",
            "out of range: outside the hull");
    auto& pu = p.pump;
    pu.m_b_min = in_range(bl, "m_b_min", kKg, -kMaxMass, kMaxMass);
    pu.m_b_max = in_range(bl, "m_b_max", kKg, -kMaxMass, kMaxMass);
    bl.check(pu.m_b_min <= pu.m_b_max, "m_b_max", "out of range: must be >= m_b_min");
    bl.check(p.m_h + p.m_bar + p.m_w + pu.m_b_min > 0.0, "m_b_min",
            "negative mass: the vehicle mass m_v would be <= 0");
    pu.rate_surface = positive(bl, "rate_surface", kKgps, 100.0);
    pu.rate_at_max_depth = non_negative(bl, "rate_at_max_depth", kKgps, 100.0);
    bl.check(pu.rate_at_max_depth <= pu.rate_surface, "rate_at_max_depth",
            "out of range: the pump rate falls with depth (must be <= rate_surface)");
    pu.max_depth = positive(bl, "max_depth", kM, 11000.0);
    pu.gain = positive(bl, "gain", kPerS, kMaxGain);
    pu.deadband = non_negative(bl, "deadband", kKg, kMaxMass);
    bl.finish();

    Section ru = top.sub("rudder");
    p.rudder.limit = positive(ru, "limit", kRad, kPi / 2.0);
    ru.check(p.rudder.limit <= kPi / 2.0, "limit", "out of range: must be <= 90 deg");
    p.rudder.rate_max = positive(ru, "rate_max", kRadps, 100.0);
    p.rudder.gain = positive(ru, "gain", kPerS, kMaxGain);
    p.rudder.deadband = non_negative(ru, "deadband", kRad, kPi / 2.0);
    ru.finish();

    Section am = top.sub("added_mass");
    auto& ad = p.added_mass;
    const std::string ref = am.text("reference");
    if (ref == "centre_of_buoyancy") ad.reference_in_file = AddedMassReference::kCentreOfBuoyancy;
    else if (ref == "nose") ad.reference_in_file = AddedMassReference::kNose;
    else am.fail("reference", "must be centre_of_buoyancy or nose, got '" + ref + "'");
    ad.nose_to_cb = non_negative(am, "nose_to_cb", kM, p.hull_length);
    const char* sign = "added mass is negative, as in Table 3";
    ad.X_udot = non_positive(am, "X_udot", kKg, sign);
    ad.Y_vdot = non_positive(am, "Y_vdot", kKg, sign);
    ad.Z_wdot = non_positive(am, "Z_wdot", kKg, sign);
    ad.K_pdot = non_positive(am, "K_pdot", kKgM2PerRad, sign);
    ad.M_qdot = non_positive(am, "M_qdot", kKgM2PerRad, sign);
    ad.N_rdot = non_positive(am, "N_rdot", kKgM2PerRad, sign);
    if (ad.reference_in_file == AddedMassReference::kNose) {
      const double x2 = ad.nose_to_cb * ad.nose_to_cb;
      ad.M_qdot -= x2 * ad.Z_wdot;
      ad.N_rdot -= x2 * ad.Y_vdot;
      am.check(ad.M_qdot <= 0.0, "M_qdot",
              "out of range: moved from the nose to the CB it becomes positive (M_qdot - x_cb^2 Z_wdot > 0)");
      am.check(ad.N_rdot <= 0.0, "N_rdot",
              "out of range: moved from the nose to the CB it becomes positive (N_rdot - x_cb^2 Y_vdot > 0)");
    }
    ad.reference = AddedMassReference::kCentreOfBuoyancy;
    am.finish();

    Section hy = top.sub("hydro");
    auto& k = p.hydro;
    const Units kgm{{"kg/m", 1.0}}, kgmr{{"kg/m/rad", 1.0}}, kgmr2{{"kg/m/rad^2", 1.0}}, kgr{{"kg/rad", 1.0}},
        kgsr{{"kg s/rad", 1.0}}, kg{{"kg", 1.0}};
    k.K_D0 = non_negative(hy, "K_D0", kgm, kMaxCoefficient);
    k.K_D = coefficient(hy, "K_D", kgmr2);
    k.K_beta = non_positive(hy, "K_beta", kgmr, "side force opposes sideslip");
    k.K_L0 = coefficient(hy, "K_L0", kgm);
    k.K_alpha = coefficient(hy, "K_alpha", kgmr);
    k.K_MR = coefficient(hy, "K_MR", kgr);
    k.K_p = non_positive(hy, "K_p", kgsr, "roll damping");
    k.K_M0 = coefficient(hy, "K_M0", kg);
    k.K_M = coefficient(hy, "K_M", kgr);
    k.K_q = non_positive(hy, "K_q", kgsr, "pitch damping");
    k.K_MY = coefficient(hy, "K_MY", kgr);
    k.K_r = non_positive(hy, "K_r", kgsr, "yaw damping");
    k.K_SF_delta = coefficient(hy, "K_SF_delta", kgmr);
    k.K_N_delta = coefficient(hy, "K_N_delta", kgr);
    k.drag_coefficient_floor = coefficient(hy, "drag_coefficient_floor", kgm);
    k.angle_linear_limit = positive(hy, "angle_linear_limit", kRad, kPi / 2.0 + 1e-12);
    hy.check(k.angle_linear_limit <= kPi / 2.0 + 1e-12, "angle_linear_limit",
            "out of range: must be <= 90 deg");
    k.static_moments_include_munk = hy.boolean("static_moments_include_munk");
    const std::string frame = hy.text("rate_damping_frame");
    if (frame == "flow") k.rate_damping_frame = RateDampingFrame::kFlow;
    else if (frame == "body") k.rate_damping_frame = RateDampingFrame::kBody;
    else hy.fail("rate_damping_frame", "out of range: must be flow or body, got '" + frame + "'");
    hy.finish();

    if (top.has("drop_weight")) {
      // Optional: absent = none. Part of the hull while attached (its mass inside hull.mass, its
      // volume inside displaced_mass), denser than the water so that dropping it lightens.
      Section dw = top.sub("drop_weight");
      auto& d = p.drop_weight;
      d.mass = mass(dw, "mass", true);
      dw.check(d.mass < p.m_h, "mass", "out of range: must be < hull.mass (the weight is part of the hull)");
      d.position = dw.vector3("position", kM);
      dw.check(std::abs(d.position.x()) <= half && std::hypot(d.position.y(), d.position.z()) <= radius, "position",
               "out of range: outside the hull");
      d.volume = non_negative(dw, "volume", kM3, kMaxMass);
      dw.check(d.volume * p.nominal_density < d.mass, "volume",
               "out of range: the weight must be denser than the water (volume * nominal_density < mass)");
      dw.finish();
    }

    top.finish();
  } catch (const YAML::Exception& e) {
    throw VehicleFileError("<file>", std::string("malformed YAML: ") + e.what());
  }
  return p;
}

VehicleParams load_vehicle_file(const std::string& path) {
  std::string text;
  try {
    text = strict::read_regular_file(path);
  } catch (const strict::FileError& e) {
    throw VehicleFileError("<file>", e.what());
  }
  try {
    return parse_vehicle_yaml(text);
  } catch (const VehicleFileError& e) {
    throw VehicleFileError(e.key(), e.problem() + " (in " + path + ")");
  }
}

}  // namespace glider::model
