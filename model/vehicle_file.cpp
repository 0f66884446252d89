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

// A YAML mapping whose keys are consumed one by one; leftover keys are "unknown".
class Section {
 public:
  Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_ || !node_.IsMap()) throw VehicleFileError(path_.empty() ? "<file>" : path_, "must be a mapping");
  }

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  YAML::Node take(const std::string& key) {
    const YAML::Node n = node_[key];
    if (!n) throw VehicleFileError(key_path(key), "missing");
    used_.insert(key);
    return n;
  }

  Section sub(const std::string& key) { return Section(take(key), key_path(key)); }

  std::string text(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsScalar()) throw VehicleFileError(key_path(key), "must be a string");
    return n.as<std::string>();
  }

  // A plain YAML boolean (true / false): a switch, not a quantity, so it has no unit.
  bool boolean(const std::string& key) {
    const YAML::Node n = take(key);
    bool b = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b))
      throw VehicleFileError(key_path(key), "must be true or false");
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
    if (!v.IsSequence() || v.size() != 3) throw VehicleFileError(key_path(key) + ".value", "must be a list of 3 numbers");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) out(i) = number(v[i], key_path(key) + ".value") * factor;
    return out;
  }

  // {value: [Jxx, Jyy, Jzz], unit: U} (principal axes) or a 3x3 nested list.
  Eigen::Matrix3d matrix3(const std::string& key, const Units& units) {
    double factor = 1.0;
    const YAML::Node v = value_node(key, units, factor);
    const std::string kp = key_path(key) + ".value";
    if (!v.IsSequence() || v.size() != 3) throw VehicleFileError(kp, "must be [xx, yy, zz] or a 3x3 list");
    Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
    if (v[0].IsSequence()) {
      for (int i = 0; i < 3; ++i) {
        if (!v[i].IsSequence() || v[i].size() != 3) throw VehicleFileError(kp, "must be a 3x3 list");
        for (int j = 0; j < 3; ++j) out(i, j) = number(v[i][j], kp) * factor;
      }
    } else {
      for (int i = 0; i < 3; ++i) out(i, i) = number(v[i], kp) * factor;
    }
    return out;
  }

  void finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (!used_.count(k)) throw VehicleFileError(key_path(k), "unknown key");
    }
  }

 private:
  YAML::Node value_node(const std::string& key, const Units& units, double& factor) {
    const YAML::Node n = take(key);
    const std::string kp = key_path(key);
    if (!n.IsMap() || !n["value"] || !n["unit"])
      throw VehicleFileError(kp, "must be written as {value: ..., unit: ...}");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (k != "value" && k != "unit") throw VehicleFileError(kp + "." + k, "unknown key");
    }
    const std::string unit = n["unit"].as<std::string>();
    std::string accepted;
    for (const auto& u : units) {
      if (unit == u.name) {
        factor = u.to_si;
        return n["value"];
      }
      accepted += (accepted.empty() ? "" : ", ") + std::string(u.name);
    }
    throw VehicleFileError(kp, "wrong unit '" + unit + "' (expected " + accepted + ")");
  }

  static double number(const YAML::Node& n, const std::string& kp) {
    double x = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, x) || !std::isfinite(x))
      throw VehicleFileError(kp, "must be a finite number");
    return x;
  }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

void require(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw VehicleFileError(key, problem);
}

double mass(Section& s, const std::string& key, bool strictly_positive) {
  const double m = s.quantity(key, kKg);
  require(m >= 0.0, s.key_path(key), "negative mass");
  if (strictly_positive) require(m > 0.0, s.key_path(key), "out of range: must be > 0");
  return m;
}

double positive(Section& s, const std::string& key, const Units& u) {
  const double x = s.quantity(key, u);
  require(x > 0.0, s.key_path(key), "out of range: must be > 0");
  return x;
}

double non_negative(Section& s, const std::string& key, const Units& u) {
  const double x = s.quantity(key, u);
  require(x >= 0.0, s.key_path(key), "out of range: must be >= 0");
  return x;
}

double non_positive(Section& s, const std::string& key, const Units& u, const char* why) {
  const double x = s.quantity(key, u);
  require(x <= 0.0, s.key_path(key), std::string("out of range: must be <= 0 (") + why + ")");
  return x;
}

}  // namespace

VehicleParams parse_vehicle_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw VehicleFileError("<file>", std::string("malformed YAML: ") + e.what());
  }
  VehicleParams p;
  try {
    Section top(root, "");
    p.name = top.text("name");

    Section hull = top.sub("hull");
    p.m_h = mass(hull, "mass", true);
    p.J_h = hull.matrix3("inertia", kKgM2);
    require(p.J_h.isApprox(p.J_h.transpose()), hull.key_path("inertia"), "out of range: must be symmetric");
    require(p.J_h.diagonal().minCoeff() > 0.0 && p.J_h.llt().info() == Eigen::Success, hull.key_path("inertia"),
            "out of range: must be positive definite");
    p.hull_length = positive(hull, "length", kM);
    p.hull_diameter = positive(hull, "diameter", kM);
    hull.finish();

    p.displaced_mass = mass(top, "displaced_mass", true);
    p.nominal_density = positive(top, "nominal_density", kDensity);
    const double half = 0.5 * p.hull_length;
    const double radius = 0.5 * p.hull_diameter;

    Section mm = top.sub("moving_mass");
    p.m_bar = mass(mm, "mass", false);
    auto& a = p.moving_mass;
    a.r_p1_min = mm.quantity("r_p1_min", kM);
    a.r_p1_max = mm.quantity("r_p1_max", kM);
    require(a.r_p1_min <= a.r_p1_max, mm.key_path("r_p1_max"), "out of range: must be >= r_p1_min");
    require(std::abs(a.r_p1_min) <= half, mm.key_path("r_p1_min"), "out of range: outside the hull (|x| > length/2)");
    require(std::abs(a.r_p1_max) <= half, mm.key_path("r_p1_max"), "out of range: outside the hull (|x| > length/2)");
    a.r_p2 = mm.quantity("r_p2", kM);
    a.r_p3 = mm.quantity("r_p3", kM);
    require(std::hypot(a.r_p2, a.r_p3) <= radius, mm.key_path("r_p3"), "out of range: outside the hull radius");
    a.rate_max = positive(mm, "rate_max", kMps);
    a.position_gain = positive(mm, "position_gain", kPerS);
    a.velocity_time_constant = positive(mm, "velocity_time_constant", kS);
    a.deadband = non_negative(mm, "deadband", kM);
    mm.finish();

    Section tm = top.sub("trim_mass");
    p.m_w = mass(tm, "mass", false);
    p.r_w = tm.vector3("position", kM);
    require(std::abs(p.r_w.x()) <= half && std::hypot(p.r_w.y(), p.r_w.z()) <= radius, tm.key_path("position"),
            "out of range: outside the hull");
    tm.finish();

    Section bl = top.sub("ballast");
    p.r_b = bl.vector3("position", kM);
    require(std::abs(p.r_b.x()) <= half && std::hypot(p.r_b.y(), p.r_b.z()) <= radius, bl.key_path("position"),
            "out of range: outside the hull");
    auto& pu = p.pump;
    pu.m_b_min = bl.quantity("m_b_min", kKg);
    pu.m_b_max = bl.quantity("m_b_max", kKg);
    require(pu.m_b_min <= pu.m_b_max, bl.key_path("m_b_max"), "out of range: must be >= m_b_min");
    require(p.m_h + p.m_bar + p.m_w + pu.m_b_min > 0.0, bl.key_path("m_b_min"),
            "negative mass: the vehicle mass m_v would be <= 0");
    pu.rate_surface = positive(bl, "rate_surface", kKgps);
    pu.rate_at_max_depth = non_negative(bl, "rate_at_max_depth", kKgps);
    require(pu.rate_at_max_depth <= pu.rate_surface, bl.key_path("rate_at_max_depth"),
            "out of range: the pump rate falls with depth (must be <= rate_surface)");
    pu.max_depth = positive(bl, "max_depth", kM);
    pu.gain = positive(bl, "gain", kPerS);
    pu.deadband = non_negative(bl, "deadband", kKg);
    bl.finish();

    Section ru = top.sub("rudder");
    p.rudder.limit = positive(ru, "limit", kRad);
    require(p.rudder.limit <= kPi / 2.0, ru.key_path("limit"), "out of range: must be <= 90 deg");
    p.rudder.rate_max = positive(ru, "rate_max", kRadps);
    p.rudder.gain = positive(ru, "gain", kPerS);
    p.rudder.deadband = non_negative(ru, "deadband", kRad);
    ru.finish();

    Section am = top.sub("added_mass");
    auto& ad = p.added_mass;
    const std::string ref = am.text("reference");
    if (ref == "centre_of_buoyancy") ad.reference_in_file = AddedMassReference::kCentreOfBuoyancy;
    else if (ref == "nose") ad.reference_in_file = AddedMassReference::kNose;
    else throw VehicleFileError(am.key_path("reference"), "out of range: must be centre_of_buoyancy or nose");
    ad.nose_to_cb = non_negative(am, "nose_to_cb", kM);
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
      require(ad.M_qdot <= 0.0, am.key_path("M_qdot"),
              "out of range: moved from the nose to the CB it becomes positive (M_qdot - x_cb^2 Z_wdot > 0)");
      require(ad.N_rdot <= 0.0, am.key_path("N_rdot"),
              "out of range: moved from the nose to the CB it becomes positive (N_rdot - x_cb^2 Y_vdot > 0)");
    }
    ad.reference = AddedMassReference::kCentreOfBuoyancy;
    am.finish();

    Section hy = top.sub("hydro");
    auto& k = p.hydro;
    const Units kgm{{"kg/m", 1.0}}, kgmr{{"kg/m/rad", 1.0}}, kgmr2{{"kg/m/rad^2", 1.0}}, kgr{{"kg/rad", 1.0}},
        kgsr{{"kg s/rad", 1.0}}, kg{{"kg", 1.0}};
    k.K_D0 = non_negative(hy, "K_D0", kgm);
    k.K_D = hy.quantity("K_D", kgmr2);
    k.K_beta = non_positive(hy, "K_beta", kgmr, "side force opposes sideslip");
    k.K_L0 = hy.quantity("K_L0", kgm);
    k.K_alpha = hy.quantity("K_alpha", kgmr);
    k.K_MR = hy.quantity("K_MR", kgr);
    k.K_p = non_positive(hy, "K_p", kgsr, "roll damping");
    k.K_M0 = hy.quantity("K_M0", kg);
    k.K_M = hy.quantity("K_M", kgr);
    k.K_q = non_positive(hy, "K_q", kgsr, "pitch damping");
    k.K_MY = hy.quantity("K_MY", kgr);
    k.K_r = non_positive(hy, "K_r", kgsr, "yaw damping");
    k.K_SF_delta = hy.quantity("K_SF_delta", kgmr);
    k.K_N_delta = hy.quantity("K_N_delta", kgr);
    k.drag_coefficient_floor = hy.quantity("drag_coefficient_floor", kgm);
    k.angle_linear_limit = positive(hy, "angle_linear_limit", kRad);
    require(k.angle_linear_limit <= kPi / 2.0 + 1e-12, hy.key_path("angle_linear_limit"),
            "out of range: must be <= 90 deg");
    k.static_moments_include_munk = hy.boolean("static_moments_include_munk");
    const std::string frame = hy.text("rate_damping_frame");
    if (frame == "flow") k.rate_damping_frame = RateDampingFrame::kFlow;
    else if (frame == "body") k.rate_damping_frame = RateDampingFrame::kBody;
    else throw VehicleFileError(hy.key_path("rate_damping_frame"), "out of range: must be flow or body");
    hy.finish();

    top.finish();
  } catch (const YAML::Exception& e) {
    throw VehicleFileError("<file>", std::string("malformed YAML: ") + e.what());
  }
  return p;
}

VehicleParams load_vehicle_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw VehicleFileError("<file>", "cannot read '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return parse_vehicle_yaml(ss.str());
  } catch (const VehicleFileError& e) {
    throw VehicleFileError(e.key(), e.problem() + " (in " + path + ")");
  }
}

}  // namespace glider::model
