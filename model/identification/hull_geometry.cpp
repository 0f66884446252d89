#include "model/identification/hull_geometry.h"

#include "model/yaml_strict.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace glider::model::identification {

namespace {

double cap_radius(const EllipseCap& cap, double d) {
  // d: distance from the cap's base towards its tip (eq. 14 with h_e at the base).
  const double s = d / cap.length;
  return cap.radius * std::sqrt(std::max(0.0, 1.0 - s * s));
}

// Myring's profile (hull_geometry.h) at x from the truncated nose tip.
double myring_radius(const MyringProfile& m, double x) {
  const double r0 = 0.5 * m.d;
  const double x_nose = m.a - m.a_offset;
  if (x < x_nose) {
    const double s = (x + m.a_offset - m.a) / m.a;
    return r0 * std::pow(std::max(0.0, 1.0 - s * s), 1.0 / m.n);
  }
  const double l_f = m.a + m.b - m.a_offset;
  if (x < l_f) return r0;
  const double t = x - l_f, tn = std::tan(m.theta), c = m.c;
  return std::max(0.0, r0 - (3.0 * m.d / (2.0 * c * c) - tn / c) * t * t + (m.d / (c * c * c) - tn / (c * c)) * t * t * t);
}

// A YAML map whose keys must all be known: unknown keys are refused by name.
void only_keys(const YAML::Node& node, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!node.IsMap()) throw std::invalid_argument(where + ": must be a map");
  const std::set<std::string> ok(allowed.begin(), allowed.end());
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    const std::string path = where.empty() ? k : where + "." + k;
    if (!ok.count(k)) throw std::invalid_argument(path + ": unknown key");
    if (!seen.insert(k).second) throw std::invalid_argument(path + ": given twice");
  }
}

// A text value (a scalar): a mapping or a list where a name belongs is refused by its key.
std::string text(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = node[key];
  if (!v) throw std::invalid_argument(where + ": missing key '" + key + "'");
  if (!v.IsScalar())
    throw std::invalid_argument((where.empty() ? key : where + "." + key) + ": must be a text, not a " +
                                (v.IsMap() ? "mapping" : v.IsSequence() ? "list" : "null") + " (line " +
                                std::to_string(strict::line_of(v)) + ")");
  return v.Scalar();
}

double number(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = node[key];
  if (!v) throw std::invalid_argument(where + ": missing key '" + key + "'");
  double x = 0.0;
  // Untagged and unquoted ('3' and !!str 3 are text), finite (model/yaml_strict.h).
  if (!strict::plain_number(v, x))
    throw std::invalid_argument(where + "." + key + ": not a finite number (line " + std::to_string(strict::line_of(v)) + ")");
  return x;
}

double positive(const YAML::Node& node, const std::string& key, const std::string& where) {
  const double x = number(node, key, where);
  if (!(x > 0.0)) throw std::invalid_argument(where + "." + key + " must be > 0 (got " + node[key].as<std::string>() + ")");
  return x;
}

double non_negative(const YAML::Node& node, const std::string& key, const std::string& where) {
  const double x = number(node, key, where);
  if (x < 0.0) throw std::invalid_argument(where + "." + key + " must be >= 0 (got " + node[key].as<std::string>() + ")");
  return x;
}

FinOrientation parse_orientation(const std::string& s, const std::string& where) {
  if (s == "horizontal") return FinOrientation::kHorizontal;
  if (s == "vertical") return FinOrientation::kVertical;
  if (s == "cruciform") return FinOrientation::kCruciform;
  throw std::invalid_argument(where + ".orientation: '" + s +
                              "' is not one of horizontal, vertical, cruciform");
}

void parse_profile(const YAML::Node& hull, HullGeometry& h) {
  const std::string shape = hull["shape"] ? text(hull, "shape", "hull") : "capped_cylinder";
  if (shape == "capped_cylinder") {
    h.shape = HullShape::kCappedCylinder;
    only_keys(hull, "hull", {"shape", "nose", "sections", "tail"});
    const YAML::Node nose = hull["nose"];
    const YAML::Node tail = hull["tail"];
    if (!nose) throw std::invalid_argument("hull: missing key 'nose'");
    if (!tail) throw std::invalid_argument("hull: missing key 'tail'");
    only_keys(nose, "hull.nose", {"length", "radius"});
    only_keys(tail, "hull.tail", {"length", "radius"});
    h.nose = {positive(nose, "length", "hull.nose"), positive(nose, "radius", "hull.nose")};
    h.tail = {positive(tail, "length", "hull.tail"), positive(tail, "radius", "hull.tail")};
    const YAML::Node secs = hull["sections"];
    if (!secs || !secs.IsSequence()) throw std::invalid_argument("hull: missing list 'sections'");
    for (std::size_t i = 0; i < secs.size(); ++i) {
      const std::string where = "hull.sections[" + std::to_string(i) + "]";
      only_keys(secs[i], where, {"length", "diameter"});
      h.sections.push_back({positive(secs[i], "length", where), positive(secs[i], "diameter", where)});
    }
  } else if (shape == "myring") {
    h.shape = HullShape::kMyring;
    only_keys(hull, "hull",
              {"shape", "nose_length", "nose_offset", "mid_length", "tail_length", "tail_offset", "n", "tail_angle",
               "diameter"});
    MyringProfile& m = h.myring;
    m.a = positive(hull, "nose_length", "hull");
    m.a_offset = hull["nose_offset"] ? non_negative(hull, "nose_offset", "hull") : 0.0;
    m.b = non_negative(hull, "mid_length", "hull");
    m.c = positive(hull, "tail_length", "hull");
    m.c_offset = hull["tail_offset"] ? non_negative(hull, "tail_offset", "hull") : 0.0;
    m.n = positive(hull, "n", "hull");
    m.theta = non_negative(hull, "tail_angle", "hull");
    m.d = positive(hull, "diameter", "hull");
  } else if (shape == "spheroid") {
    h.shape = HullShape::kSpheroid;
    only_keys(hull, "hull", {"shape", "length", "diameter"});
    h.spheroid_length = positive(hull, "length", "hull");
    h.spheroid_diameter = positive(hull, "diameter", "hull");
  } else if (shape == "table") {
    h.shape = HullShape::kTable;
    only_keys(hull, "hull", {"shape", "profile"});
    const YAML::Node rows = hull["profile"];
    if (!rows || !rows.IsSequence()) throw std::invalid_argument("hull: missing list 'profile' of [x, r] rows");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string where = "hull.profile[" + std::to_string(i) + "]";
      if (!rows[i].IsSequence() || rows[i].size() != 2) throw std::invalid_argument(where + ": must be [x, r]");
      ProfilePoint p;
      try {
        p.x = rows[i][0].as<double>();
        p.r = rows[i][1].as<double>();
      } catch (const YAML::Exception&) {
        throw std::invalid_argument(where + ": not numbers");
      }
      h.table.push_back(p);
    }
  } else {
    throw std::invalid_argument("hull.shape: '" + shape + "' is not one of capped_cylinder, myring, spheroid, table");
  }
}

std::optional<double> optional_number(const YAML::Node& node, const char* key, const std::string& where) {
  if (!node[key]) return std::nullopt;
  return number(node, key, where);
}

ReferenceTable parse_reference(const YAML::Node& node) {
  only_keys(node, "reference",
            {"name", "about", "fin_convention", "X_udot", "Y_vdot", "Z_wdot", "K_pdot", "M_qdot", "N_rdot"});
  ReferenceTable t;
  if (!node["name"]) throw std::invalid_argument("reference: missing key 'name'");
  t.name = text(node, "name", "reference");
  const std::string about = node["about"] ? text(node, "about", "reference") : "";
  if (about == "nose") t.about_nose = true;
  else if (about != "centre_of_buoyancy")
    throw std::invalid_argument("reference.about: must be nose or centre_of_buoyancy");
  const std::string conv = node["fin_convention"] ? text(node, "fin_convention", "reference") : "physical";
  if (conv == "paper") t.paper_fin_convention = true;
  else if (conv != "physical") throw std::invalid_argument("reference.fin_convention: must be physical or paper");
  t.X_udot = optional_number(node, "X_udot", "reference");
  t.Y_vdot = optional_number(node, "Y_vdot", "reference");
  t.Z_wdot = optional_number(node, "Z_wdot", "reference");
  t.K_pdot = optional_number(node, "K_pdot", "reference");
  t.M_qdot = optional_number(node, "M_qdot", "reference");
  t.N_rdot = optional_number(node, "N_rdot", "reference");
  return t;
}

}  // namespace

double HullGeometry::length() const {
  switch (shape) {
    case HullShape::kMyring: return myring.a + myring.b + myring.c - myring.a_offset - myring.c_offset;
    case HullShape::kSpheroid: return spheroid_length;
    case HullShape::kTable: return table.empty() ? 0.0 : table.back().x;
    case HullShape::kCappedCylinder: break;
  }
  double l = nose.length + tail.length;
  for (const auto& s : sections) l += s.length;
  return l;
}

double HullGeometry::main_diameter() const {
  switch (shape) {
    case HullShape::kMyring: return myring.d;
    case HullShape::kSpheroid: return spheroid_diameter;
    case HullShape::kTable: {
      double r = 0.0;
      for (const auto& p : table) r = std::max(r, p.r);
      return 2.0 * r;
    }
    case HullShape::kCappedCylinder: break;
  }
  return sections.empty() ? 0.0 : sections.front().diameter;
}

double HullGeometry::radius(double x) const {
  if (x < 0.0 || x > length()) return 0.0;
  switch (shape) {
    case HullShape::kMyring: return myring_radius(myring, x);
    case HullShape::kSpheroid: {
      const double a = 0.5 * spheroid_length, s = (x - a) / a;
      return 0.5 * spheroid_diameter * std::sqrt(std::max(0.0, 1.0 - s * s));
    }
    case HullShape::kTable: {
      const auto it = std::upper_bound(table.begin(), table.end(), x,
                                       [](double v, const ProfilePoint& p) { return v < p.x; });
      if (it == table.begin()) return table.front().r;
      if (it == table.end()) return table.back().r;
      const ProfilePoint& p0 = *(it - 1);
      const ProfilePoint& p1 = *it;
      return p0.r + (p1.r - p0.r) * (x - p0.x) / (p1.x - p0.x);
    }
    case HullShape::kCappedCylinder: break;
  }
  if (x < nose.length) return cap_radius(nose, nose.length - x);
  double x0 = nose.length;
  for (const auto& s : sections) {
    if (x < x0 + s.length) return 0.5 * s.diameter;
    x0 += s.length;
  }
  return cap_radius(tail, x - x0);
}

std::vector<double> HullGeometry::breakpoints() const {
  std::vector<double> b{0.0, length()};
  switch (shape) {
    case HullShape::kMyring:
      b.push_back(myring.a - myring.a_offset);
      b.push_back(myring.a + myring.b - myring.a_offset);
      break;
    case HullShape::kSpheroid: break;
    case HullShape::kTable:
      for (const auto& p : table) b.push_back(p.x);
      break;
    case HullShape::kCappedCylinder: {
      b.push_back(nose.length);
      double x0 = nose.length;
      for (const auto& s : sections) {
        x0 += s.length;
        b.push_back(x0);
      }
      break;
    }
  }
  for (const auto& f : fins) {
    b.push_back(f.x_leading_edge);
    b.push_back(f.x_leading_edge + f.chord);
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end(), [](double p, double q) { return std::abs(p - q) < 1e-12; }),
          b.end());
  return b;
}

namespace {

void validate_profile(const HullGeometry& hull) {
  switch (hull.shape) {
    case HullShape::kCappedCylinder:
      if (!(hull.nose.length > 0.0 && hull.nose.radius > 0.0))
        throw std::invalid_argument("hull.nose: length and radius must be > 0");
      if (!(hull.tail.length > 0.0 && hull.tail.radius > 0.0))
        throw std::invalid_argument("hull.tail: length and radius must be > 0");
      if (hull.sections.empty()) throw std::invalid_argument("hull.sections: need at least one cylinder section");
      for (std::size_t i = 0; i < hull.sections.size(); ++i) {
        if (!(hull.sections[i].length > 0.0 && hull.sections[i].diameter > 0.0))
          throw std::invalid_argument("hull.sections[" + std::to_string(i) + "]: length and diameter must be > 0");
      }
      return;
    case HullShape::kMyring: {
      const MyringProfile& m = hull.myring;
      if (!(m.a > 0.0 && m.c > 0.0 && m.d > 0.0 && m.n > 0.0 && m.b >= 0.0))
        throw std::invalid_argument("hull: Myring nose_length, tail_length, diameter and n must be > 0, mid_length >= 0");
      if (!(m.a_offset >= 0.0 && m.a_offset < m.a)) throw std::invalid_argument("hull.nose_offset: must be in [0, nose_length)");
      if (!(m.c_offset >= 0.0 && m.c_offset < m.c)) throw std::invalid_argument("hull.tail_offset: must be in [0, tail_length)");
      if (!(m.theta >= 0.0 && m.theta < 1.5707963267948966))
        throw std::invalid_argument("hull.tail_angle: must be in [0, pi/2) rad");
      // The cubic tail must not cross the axis before its end.
      for (int i = 1; i <= 200; ++i) {
        const double x = m.a + m.b - m.a_offset + (m.c - m.c_offset) * i / 200.0;
        if (!(myring_radius(m, x) > 0.0) && i < 200)
          throw std::invalid_argument("hull: the Myring tail reaches the axis before its end (tail_angle too large)");
      }
      return;
    }
    case HullShape::kSpheroid:
      if (!(hull.spheroid_length > 0.0 && hull.spheroid_diameter > 0.0))
        throw std::invalid_argument("hull: spheroid length and diameter must be > 0");
      if (hull.spheroid_diameter > hull.spheroid_length)
        throw std::invalid_argument("hull.diameter: a prolate spheroid needs diameter <= length");
      return;
    case HullShape::kTable: {
      const auto& t = hull.table;
      if (t.size() < 2) throw std::invalid_argument("hull.profile: needs at least 2 rows");
      if (t.front().x != 0.0) throw std::invalid_argument("hull.profile[0]: x must be 0 (the nose tip)");
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::string where = "hull.profile[" + std::to_string(i) + "]";
        if (!(t[i].r >= 0.0) || !std::isfinite(t[i].r) || !std::isfinite(t[i].x))
          throw std::invalid_argument(where + ": r must be >= 0");
        if (i > 0 && !(t[i].x > t[i - 1].x)) throw std::invalid_argument(where + ": x must increase strictly");
      }
      if (!(hull.main_diameter() > 0.0)) throw std::invalid_argument("hull.profile: every radius is 0");
      return;
    }
  }
}

}  // namespace

void validate(const HullGeometry& hull) {
  validate_profile(hull);
  if (!(hull.rho > 0.0)) throw std::invalid_argument("rho must be > 0");
  const double l = hull.length();
  // Physical ranges of a vehicle hull (a glider is ~1-3 m; the largest AUVs ~20 m).
  if (!(l <= 100.0)) throw std::invalid_argument("hull: length " + std::to_string(l) + " m is outside (0, 100] m");
  if (!(hull.main_diameter() <= 10.0))
    throw std::invalid_argument("hull: diameter " + std::to_string(hull.main_diameter()) + " m is outside (0, 10] m");
  if (!(l <= 1000.0 * hull.main_diameter()))
    throw std::invalid_argument("hull: length/diameter " + std::to_string(l / hull.main_diameter()) +
                                " is above 1000: not a vehicle hull (a diameter in mm where m belong?)");
  if (!(hull.rho >= 900.0 && hull.rho <= 1100.0))
    throw std::invalid_argument("rho: " + std::to_string(hull.rho) + " kg/m^3 is outside [900, 1100] kg/m^3 (water)");
  // Without alpha_f, X_udot takes Lamb's k1 of the l/d spheroid, which needs l > d.
  if (!(hull.alpha_f > 0.0) && !(l > hull.main_diameter()))
    throw std::invalid_argument("hull: length " + std::to_string(l) + " m must exceed the diameter " +
                                std::to_string(hull.main_diameter()) +
                                " m for Lamb's k1 (X_udot, eq. 15); give alpha_f for a body as wide as long");
  for (const auto& f : hull.fins) {
    const std::string where = "fins." + f.name;
    if (!(f.chord > 0.0 && f.a_fin > 0.0)) throw std::invalid_argument(where + ": a_fin and chord must be > 0");
    const double x1 = f.x_leading_edge + f.chord;
    if (f.x_leading_edge < 0.0 || x1 > l + 1e-12) {
      throw std::invalid_argument(where + ": spans x = [" + std::to_string(f.x_leading_edge) + ", " +
                                  std::to_string(x1) + "] m, outside the hull [0, " + std::to_string(l) + "] m");
    }
    // Eq. 18 needs the fin tip outside the hull everywhere along the chord.
    const double r_max = std::max({hull.radius(f.x_leading_edge), hull.radius(x1),
                                   hull.radius(0.5 * (f.x_leading_edge + x1))});
    if (f.a_fin <= r_max) {
      throw std::invalid_argument(where + ": a_fin = " + std::to_string(f.a_fin) +
                                  " m is not above the hull radius " + std::to_string(r_max) + " m");
    }
  }
  for (std::size_t i = 0; i < hull.fins.size(); ++i) {
    for (std::size_t j = i + 1; j < hull.fins.size(); ++j) {
      const auto& p = hull.fins[i];
      const auto& q = hull.fins[j];
      if (p.x_leading_edge < q.x_leading_edge + q.chord && q.x_leading_edge < p.x_leading_edge + p.chord) {
        throw std::invalid_argument("fins." + p.name + " and fins." + q.name +
                                    " overlap along x: merge them into one set (orientation: cruciform)");
      }
    }
  }
  if (hull.has_x_cb && (hull.x_cb <= 0.0 || hull.x_cb >= l)) {
    throw std::invalid_argument("x_cb must lie inside the hull (0, " + std::to_string(l) + ") m");
  }
}

HullGeometry parse_hull_geometry(const YAML::Node& root) {
  HullGeometry h;
  if (!root.IsMap()) throw std::invalid_argument("hull file: the top level must be a map");
  only_keys(root, "", {"rho", "alpha_f", "x_cb", "hull", "fins", "reference"});
  const YAML::Node hull = root["hull"];
  if (!hull) throw std::invalid_argument("hull file: missing key 'hull'");
  if (!hull.IsMap()) throw std::invalid_argument("hull: must be a map");
  parse_profile(hull, h);
  if (root["rho"]) h.rho = positive(root, "rho", "hull file");
  if (root["alpha_f"]) h.alpha_f = positive(root, "alpha_f", "hull file");
  if (root["x_cb"]) {
    h.has_x_cb = true;
    h.x_cb = positive(root, "x_cb", "hull file");
  }
  if (const YAML::Node fins = root["fins"]) {
    if (!fins.IsSequence()) throw std::invalid_argument("fins: must be a list");
    for (std::size_t i = 0; i < fins.size(); ++i) {
      const YAML::Node f = fins[i];
      FinSet s;
      s.name = f.IsMap() && f["name"] ? text(f, "name", "fins[" + std::to_string(i) + "]") : "fin" + std::to_string(i);
      const std::string where = "fins." + s.name;
      only_keys(f, where, {"name", "orientation", "a_fin", "x_leading_edge", "chord"});
      if (!f["orientation"]) throw std::invalid_argument(where + ": missing key 'orientation'");
      s.orientation = parse_orientation(text(f, "orientation", where), where);
      s.a_fin = positive(f, "a_fin", where);
      s.x_leading_edge = number(f, "x_leading_edge", where);
      s.chord = positive(f, "chord", where);
      h.fins.push_back(s);
    }
  }
  if (const YAML::Node ref = root["reference"]) h.reference = parse_reference(ref);
  validate(h);
  return h;
}

HullGeometry load_hull_geometry(const std::string& path) {
  YAML::Node root;
  try {
    // Only a regular file of sane size, and no key given twice (model/yaml_strict.h).
    root = strict::load(strict::read_regular_file(path));
  } catch (const strict::FileError& e) {
    throw std::invalid_argument("cannot open hull file '" + path + "': " + e.what());
  } catch (const strict::KeyError& e) {
    throw std::invalid_argument("hull file '" + path + "': " + e.key() + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("hull file '" + path + "': YAML error: " + e.what());
  }
  try {
    return parse_hull_geometry(root);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("hull file '" + path + "': " + e.what());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("hull file '" + path + "': " + e.what());
  }
}

}  // namespace glider::model::identification
