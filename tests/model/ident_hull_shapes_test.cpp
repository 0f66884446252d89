// Hull shapes for strip theory: Myring's profile (as Prestero writes the REMUS 100) against
// Prestero's published added mass, the prolate spheroid against Lamb's formulas, tabulated
// profiles against closed-form volumes, and hull files with unknown keys refused.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "model/identification/added_mass.h"
#include "model/identification/hull_geometry.h"

namespace gi = glider::model::identification;
namespace gm = glider::model;

namespace {

constexpr double kPi = 3.14159265358979323846;

double rel(double est, double ref) { return std::abs(est / ref - 1.0); }

gi::HullGeometry parse(const std::string& yaml) { return gi::parse_hull_geometry(YAML::Load(yaml)); }

std::string refused(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

// Acceptance: the shipped REMUS 100 Myring hull gives Prestero's (2001) strip-theory added mass
// (hull and cruciform fins, about the CB) within 5 % for X_udot, Y_vdot, Z_wdot, M_qdot, N_rdot.
TEST(HullShapes, Remus100MyringHullGivesPresterosAddedMass) {
  const gi::HullGeometry h =
      gi::load_hull_geometry(std::string(GLIDER_SOURCE_DIR) + "/tools/ident/data/remus100_hull.yaml");
  ASSERT_EQ(h.shape, gi::HullShape::kMyring);
  EXPECT_NEAR(h.length(), 1.3327, 1e-12);  // a + b + c - a_offset - c_offset
  // Prestero's values, written here so that the file's reference table cannot drift from them.
  ASSERT_TRUE(h.reference.has_value());
  EXPECT_EQ(*h.reference->X_udot, -0.930);
  EXPECT_EQ(*h.reference->Y_vdot, -35.5);
  EXPECT_EQ(*h.reference->Z_wdot, -35.5);
  EXPECT_EQ(*h.reference->M_qdot, -4.88);
  EXPECT_EQ(*h.reference->N_rdot, -4.88);
  const gm::AddedMass am = gi::strip_theory_added_mass(h, gm::AddedMassReference::kCentreOfBuoyancy);
  EXPECT_LT(rel(am.X_udot, -0.930), 0.05) << am.X_udot;
  EXPECT_LT(rel(am.Y_vdot, -35.5), 0.05) << am.Y_vdot;
  EXPECT_LT(rel(am.Z_wdot, -35.5), 0.05) << am.Z_wdot;
  EXPECT_LT(rel(am.M_qdot, -4.88), 0.05) << am.M_qdot;
  EXPECT_LT(rel(am.N_rdot, -4.88), 0.05) << am.N_rdot;
}

// Myring's profile (Myring 1976 as Prestero writes it): untruncated it starts and ends on the axis,
// the nose (n = 2: a half ellipse) meets the cylinder at d/2 with zero slope, and the cubic tail
// leaves it with zero slope and ends at the half-angle theta.
TEST(HullShapes, MyringProfileHasItsDefiningProperties) {
  const gi::HullGeometry h = parse(
      "hull: {shape: myring, nose_length: 0.2, mid_length: 0.6, tail_length: 0.5, n: 2, tail_angle: 0.4, "
      "diameter: 0.2}\n");
  const double l = 1.3, lf = 0.8, eps = 1e-7;
  EXPECT_NEAR(h.length(), l, 1e-15);
  EXPECT_NEAR(h.radius(0.0), 0.0, 1e-15);
  EXPECT_NEAR(h.radius(0.2), 0.1, 1e-15);
  EXPECT_NEAR(h.radius(0.1), 0.1 * std::sqrt(1.0 - 0.25), 1e-15);  // ellipse
  EXPECT_NEAR(h.radius(lf + eps) - h.radius(lf), 0.0, 1e-12);       // smooth join
  EXPECT_NEAR(h.radius(l), 0.0, 1e-14);
  EXPECT_NEAR((h.radius(l) - h.radius(l - eps)) / eps, -std::tan(0.4), 1e-6);
  // Nose volume: half an ellipsoid of revolution, 2/3 pi r^2 a; mid-body pi r^2 b.
  gi::HullGeometry nose_only = h;
  const double v = gi::hull_volume(h);
  const double v_nose_mid = 2.0 / 3.0 * kPi * 0.01 * 0.2 + kPi * 0.01 * 0.6;
  // Tail: integral of pi R(t)^2 for the cubic R = r0 + A t^2 + B t^3 in closed form.
  const double r0 = 0.1, c = 0.5, tn = std::tan(0.4);
  const double A = -(3 * 0.2 / (2 * c * c) - tn / c), B = 0.2 / (c * c * c) - tn / (c * c);
  const double tail = kPi * (r0 * r0 * c + 2 * r0 * A * std::pow(c, 3) / 3 + 2 * r0 * B * std::pow(c, 4) / 4 +
                             A * A * std::pow(c, 5) / 5 + 2 * A * B * std::pow(c, 6) / 6 + B * B * std::pow(c, 7) / 7);
  EXPECT_LT(rel(v, v_nose_mid + tail), 1e-12);
}

// The spheroid: the Lamb column is Lamb's k-factors times the displaced fluid (Newman, Marine
// Hydrodynamics, sect. 4.13), written out again here; strip theory's sway added mass is the
// displaced mass (its k2 is 1).
TEST(HullShapes, SpheroidLambColumnMatchesTheSpheroidFormulas) {
  for (double ratio : {2.0, 5.0, 7.0, 10.0}) {
    const double l = 1.4, d = l / ratio, rho = 1025.0;
    const gi::HullGeometry h = parse("rho: 1025\nhull: {shape: spheroid, length: 1.4, diameter: " +
                                     std::to_string(d) + "}\n");
    const double V = kPi / 6.0 * l * d * d, m = rho * V, a = l / 2, b = d / 2;
    EXPECT_LT(rel(gi::hull_volume(h), V), 1e-12);
    const double e = std::sqrt(1.0 - (b / a) * (b / a)), e2 = e * e;
    const double L = std::log((1 + e) / (1 - e));
    const double alpha0 = 2 * (1 - e2) / (e2 * e) * (L / 2 - e);
    const double beta0 = 1 / e2 - (1 - e2) / (2 * e2 * e) * L;
    const double k1 = alpha0 / (2 - alpha0), k2 = beta0 / (2 - beta0);
    const double kp = e2 * e2 * (beta0 - alpha0) / ((2 - e2) * (2 * e2 - (2 - e2) * (beta0 - alpha0)));
    const gm::AddedMass lamb = gi::lamb_spheroid_added_mass(h, gm::AddedMassReference::kCentreOfBuoyancy);
    EXPECT_LT(rel(-lamb.X_udot, k1 * m), 1e-6) << ratio;
    EXPECT_LT(rel(-lamb.Y_vdot, k2 * m), 1e-6) << ratio;
    EXPECT_LT(rel(-lamb.Z_wdot, k2 * m), 1e-6) << ratio;
    EXPECT_LT(rel(-lamb.M_qdot, kp * m * (a * a + b * b) / 5.0), 1e-6) << ratio;
    EXPECT_LT(rel(-lamb.N_rdot, kp * m * (a * a + b * b) / 5.0), 1e-6) << ratio;
    const gm::AddedMass strip = gi::strip_theory_added_mass(h, gm::AddedMassReference::kCentreOfBuoyancy);
    EXPECT_LT(rel(-strip.Y_vdot, m), 1e-9) << ratio;
    // About its centre: strip M_qdot = rho pi int (x - a)^2 R^2 dx = m (a^2) / 5.
    EXPECT_LT(rel(-strip.M_qdot, m * a * a / 5.0), 1e-9) << ratio;
  }
}

// A tabulated profile: a cylinder with conical nose and tail; volume and sway added mass in closed
// form, and fins work on it as on any other shape.
TEST(HullShapes, TabulatedProfileIsLinearBetweenItsPoints) {
  const gi::HullGeometry h = parse(
      "rho: 1000\nhull: {shape: table, profile: [[0, 0], [0.2, 0.1], [1.0, 0.1], [1.3, 0.0]]}\n"
      "fins: [{name: wings, orientation: horizontal, a_fin: 0.4, x_leading_edge: 0.4, chord: 0.1}]\n");
  EXPECT_NEAR(h.length(), 1.3, 1e-15);
  EXPECT_NEAR(h.main_diameter(), 0.2, 1e-15);
  EXPECT_NEAR(h.radius(0.1), 0.05, 1e-15);
  EXPECT_NEAR(h.radius(1.15), 0.05, 1e-15);
  const double V = kPi * 0.01 * (0.2 / 3 + 0.8 + 0.3 / 3);
  EXPECT_LT(rel(gi::hull_volume(h), V), 1e-12);
  const gm::AddedMass am = gi::strip_theory_added_mass(h, gm::AddedMassReference::kNose);
  EXPECT_LT(rel(-am.Y_vdot, 1000.0 * V), 1e-12);  // horizontal wings: sway strips are the hull's
  // Heave: the wing strip (eq. 18) replaces the hull strip over its chord.
  const double maf = kPi * 1000.0 * (0.16 - 0.01 + 1e-4 / 0.16);
  EXPECT_LT(rel(-am.Z_wdot, 1000.0 * V - kPi * 1000.0 * 0.01 * 0.1 + maf * 0.1), 1e-12);
}

TEST(HullShapes, UnknownAndBadKeysAreRefusedByName) {
  const std::string myring =
      "hull: {shape: myring, nose_length: 0.2, mid_length: 0.6, tail_length: 0.5, n: 2, tail_angle: 0.4, "
      "diameter: 0.2";
  EXPECT_EQ(refused(myring + "}\n"), "accepted");
  EXPECT_NE(refused(myring + ", radius: 0.1}\n").find("hull.radius: unknown key"), std::string::npos);
  EXPECT_NE(refused(myring + "}\nrhoo: 1000\n").find("rhoo: unknown key"), std::string::npos);
  EXPECT_NE(refused(myring + "}\nfins: [{name: f, orientation: cruciform, a_fin: 0.3, x_leading_edge: 1.0, "
                             "chord: 0.1, span: 2}]\n")
                .find("fins.f.span: unknown key"),
            std::string::npos);
  EXPECT_NE(refused(myring + "}\nreference: {name: x, about: nose, Xudot: 1}\n").find("reference.Xudot: unknown key"),
            std::string::npos);
  EXPECT_NE(refused(myring + ", n: 3}\n").find("hull.n: given twice"), std::string::npos);
  EXPECT_NE(refused("hull: {shape: blob}\n").find("hull.shape: 'blob'"), std::string::npos);
  // The UPPGlider's capped shape ignores no keys either: `shape: myring` keys on it are refused.
  EXPECT_NE(refused("hull: {nose: {length: 0.1, radius: 0.08}, tail: {length: 0.2, radius: 0.08}, "
                    "sections: [{length: 0.8, diameter: 0.16}], n: 2}\n")
                .find("hull.n: unknown key"),
            std::string::npos);
  EXPECT_NE(refused("hull: {shape: spheroid, length: 0.2, diameter: 0.4}\n").find("diameter <= length"),
            std::string::npos);
  EXPECT_NE(refused("hull: {shape: table, profile: [[0, 0], [0.5, 0.1], [0.4, 0.1]]}\n").find("hull.profile[2]"),
            std::string::npos);
  EXPECT_NE(refused(myring + "}\nreference: {name: x, about: tail}\n").find("reference.about"), std::string::npos);
  // A mapping or a list where a name belongs is refused by its key (yaml-cpp said "bad conversion").
  EXPECT_NE(refused("hull: {shape: {a: 1}}\n").find("hull.shape: must be a text, not a mapping (line 1)"),
            std::string::npos);
  EXPECT_NE(refused(myring + "}\nfins: [{name: f, orientation: [1, 2], a_fin: 0.3, x_leading_edge: 1.0, chord: 0.1}]\n")
                .find("fins.f.orientation: must be a text, not a list"),
            std::string::npos);
  EXPECT_NE(refused(myring + "}\nreference: {name: {x: 1}}\n").find("reference.name: must be a text"),
            std::string::npos);
}

}  // namespace
