#pragma once
// Hull geometry for added-mass strip theory: a body of revolution R(x) and fin sets (wings, tail
// fins, rudder). Lengths in m, x measured from the nose tip towards the tail (the paper's eq. 19
// axis). The profile is one of
//  - capped cylinder (paper section 4.1, Fig. 4, Table 2): elliptical nose, cylinder sections,
//    elliptical tail;
//  - Myring (Myring 1976, as Prestero 2001 writes the REMUS hull): nose
//    R = d/2 [1 - ((x + a_offset - a) / a)^2]^(1/n) for x < a - a_offset, cylinder of diameter d
//    up to l_f = a + b - a_offset, tail R = d/2 - (3 d / (2 c^2) - tan(theta) / c) t^2
//    + (d / c^3 - tan(theta) / c^2) t^3, t = x - l_f, up to l = a + b + c - a_offset - c_offset;
//  - prolate spheroid of length l and diameter d;
//  - a table of (x, R) points from x = 0 to the tail, linear in between.
// The file may also carry the reference table the tool compares with (ReferenceTable).
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace glider::model::identification {

// One half-ellipse end cap (paper eq. 13-14): length along x and base radius where it meets
// the cylinder.
struct EllipseCap {
  double length = 0.0;  // m
  double radius = 0.0;  // m
};

struct CylinderSection {
  double length = 0.0;    // m
  double diameter = 0.0;  // m
};

// Which strips a fin set changes. A horizontal fin (wing, span along y) resists heave w and pitch
// q; a vertical one (rudder, span along z) resists sway v and yaw r; cruciform both.
enum class FinOrientation { kHorizontal, kVertical, kCruciform };

struct FinSet {
  std::string name;
  FinOrientation orientation = FinOrientation::kHorizontal;
  double a_fin = 0.0;           // m, max height of the fin tip from the hull axis (eq. 18, 20)
  double x_leading_edge = 0.0;  // m from the nose
  double chord = 0.0;           // m, length along x of the finned strip
};

enum class HullShape { kCappedCylinder, kMyring, kSpheroid, kTable };

// Myring's profile with Prestero's truncations (a_offset at the nose, c_offset at the tail).
struct MyringProfile {
  double a = 0.0;         // m, nose length of the untruncated profile
  double a_offset = 0.0;  // m, cut off the nose tip
  double b = 0.0;         // m, mid-body (cylinder) length
  double c = 0.0;         // m, tail length of the untruncated profile
  double c_offset = 0.0;  // m, cut off the tail end
  double n = 2.0;         // nose exponent (2: elliptical)
  double theta = 0.0;     // rad, tail half-angle at its end
  double d = 0.0;         // m, maximum diameter
};

struct ProfilePoint {
  double x = 0.0;  // m from the nose
  double r = 0.0;  // m, radius
};

// The added-mass table the tool compares its strip theory with (paper Table 3, Prestero's table
// ...): where its moments are taken and which fin convention reproduces its method. Terms not given
// are not compared.
struct ReferenceTable {
  std::string name;
  bool about_nose = false;       // moments about the nose tip (else about the CB)
  bool paper_fin_convention = false;  // eq. 19 as printed (else the physical convention)
  std::optional<double> X_udot, Y_vdot, Z_wdot, K_pdot, M_qdot, N_rdot;  // as in AddedMass
};

struct HullGeometry {
  HullShape shape = HullShape::kCappedCylinder;
  EllipseCap nose;                        // kCappedCylinder
  std::vector<CylinderSection> sections;  // kCappedCylinder, nose to tail
  EllipseCap tail;                        // kCappedCylinder
  MyringProfile myring;                   // kMyring
  double spheroid_length = 0.0;           // kSpheroid, m
  double spheroid_diameter = 0.0;         // kSpheroid, m
  std::vector<ProfilePoint> table;        // kTable: x from 0 (the nose) increasing to the tail
  std::vector<FinSet> fins;
  std::optional<ReferenceTable> reference;
  double rho = 1030.0;     // kg/m^3, density of the surrounding water
  double alpha_f = 0.0;    // eq. 15 axial factor (Blevins); <= 0 means "use Lamb's k1"
  bool has_x_cb = false;   // true when the file gives the centre of buoyancy
  double x_cb = 0.0;       // m from the nose (else the hull volume's centroid is used)

  double length() const;         // capped: a + sum(b_i) + c; Myring: a + b + c - offsets; m
  // D_b1 of eq. 15, m: capped: the first cylinder section's diameter; Myring, spheroid: d;
  // table: twice the largest radius.
  double main_diameter() const;
  // Hull radius R(x), m; 0 outside [0, length()].
  double radius(double x) const;
  // Breakpoints of the profile and fin edges along x, sorted, from 0 to length().
  std::vector<double> breakpoints() const;
};

// Checks the geometry (positive lengths, fins inside the hull and taller than it, no overlapping
// fin sets); throws std::invalid_argument naming the offending entry.
void validate(const HullGeometry& hull);

// Parses a hull file's root node (format: docs/identification.md, examples
// tools/ident/data/uppglider_hull.yaml, remus100_hull.yaml) and validates it. Throws
// std::invalid_argument naming the missing, unknown or bad key.
HullGeometry parse_hull_geometry(const YAML::Node& root);

// Reads and parses a hull file. Throws std::invalid_argument (with the path) on any error.
HullGeometry load_hull_geometry(const std::string& path);

}  // namespace glider::model::identification
