// Vehicle files: the shipped files load with the published numbers, and bad files are refused
// with an error naming the key.
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "model/vehicle_params.h"

namespace glider::model {
namespace {

std::string vehicle_path(const std::string& name) {
  return std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/" + name + ".yaml";
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the first line matching `pattern` (regex, whole line) with `replacement`.
std::string edit(const std::string& text, const std::string& pattern, const std::string& replacement) {
  const std::regex re(pattern);
  std::smatch m;
  EXPECT_TRUE(std::regex_search(text, m, re)) << "pattern not in file: " << pattern;
  return std::regex_replace(text, re, replacement, std::regex_constants::format_first_only);
}

// Replaces the value of `key` (a line "  key: {...}") inside top-level `section` by `replacement`.
std::string edit_in(const std::string& text, const std::string& section, const std::string& key,
                    const std::string& replacement) {
  const std::size_t sec = text.find("\n" + section + ":\n");
  EXPECT_NE(sec, std::string::npos) << section;
  const std::size_t at = text.find("\n  " + key + ": ", sec);
  EXPECT_NE(at, std::string::npos) << section << "." << key;
  const std::size_t end = text.find('\n', at + 1);
  return text.substr(0, at) + "\n  " + key + ": " + replacement + text.substr(end);
}

// Parses `text`, expects a VehicleFileError naming `key` with `problem` in the message.
void expect_refused(const std::string& text, const std::string& key, const std::string& problem) {
  try {
    parse_vehicle_yaml(text);
    FAIL() << "accepted a bad file (expected an error on " << key << ")";
  } catch (const VehicleFileError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
}

TEST(VehicleFile, UppgliderHasThePapersNumbers) {
  const VehicleParams p = load_vehicle_file(vehicle_path("uppglider"));
  EXPECT_EQ(p.name, "uppglider");
  // Table 1: 15 kg, 0.9 m x 0.154 m.
  EXPECT_DOUBLE_EQ(p.vehicle_mass(0.0), 15.0);
  EXPECT_DOUBLE_EQ(p.hull_length, 0.90);
  EXPECT_DOUBLE_EQ(p.hull_diameter, 0.154);
  // Section 5: r_p1 +-0.3 m, m_b +-0.5 kg.
  EXPECT_DOUBLE_EQ(p.moving_mass.r_p1_max, 0.3);
  EXPECT_DOUBLE_EQ(p.moving_mass.r_p1_min, -0.3);
  EXPECT_DOUBLE_EQ(p.pump.m_b_max, 0.5);
  EXPECT_DOUBLE_EQ(p.pump.m_b_min, -0.5);
  // Table 3 (about the CB), its Y and Z exchanged: the paper's Y axis is the vertical one.
  EXPECT_DOUBLE_EQ(p.added_mass.X_udot, -0.7738890384);
  EXPECT_DOUBLE_EQ(p.added_mass.Y_vdot, -22.49920646);
  EXPECT_DOUBLE_EQ(p.added_mass.Z_wdot, -60.49746284);
  EXPECT_DOUBLE_EQ(p.added_mass.K_pdot, -0.8306898369);
  EXPECT_DOUBLE_EQ(p.added_mass.M_qdot, -15.85575167);
  EXPECT_DOUBLE_EQ(p.added_mass.N_rdot, -7.843744090);
  // Table 4, as published (K_D negative).
  const HydroCoefficients& k = p.hydro;
  EXPECT_DOUBLE_EQ(k.K_D0, 5.04);
  EXPECT_DOUBLE_EQ(k.K_D, -4.2863);
  EXPECT_DOUBLE_EQ(k.K_beta, -42.3403);
  EXPECT_DOUBLE_EQ(k.K_L0, 0.7);
  EXPECT_DOUBLE_EQ(k.K_alpha, 95.3556);
  EXPECT_DOUBLE_EQ(k.K_MR, -16.7381);
  EXPECT_DOUBLE_EQ(k.K_p, -174.3244);
  EXPECT_DOUBLE_EQ(k.K_M0, 0.392);
  EXPECT_DOUBLE_EQ(k.K_M, -40.2293);
  EXPECT_DOUBLE_EQ(k.K_q, -117.804);
  EXPECT_DOUBLE_EQ(k.K_MY, 20.794);
  EXPECT_DOUBLE_EQ(k.K_r, -41.2834);
  // Units converted: rudder limit 30 deg.
  EXPECT_NEAR(p.rudder.limit, 30.0 * 3.14159265358979 / 180.0, 1e-12);
  // Roll inertia with added mass under 1 kg m^2 (what makes the roll mode stiff).
  EXPECT_LT(p.J_h(0, 0) - p.added_mass.K_pdot, 1.0);
}

TEST(VehicleFile, RogueHasLeonardAndGraversNumbers) {
  const VehicleParams p = load_vehicle_file(vehicle_path("rogue"));
  EXPECT_DOUBLE_EQ(p.m_h, 8.22);
  EXPECT_DOUBLE_EQ(p.m_bar, 2.0);
  EXPECT_DOUBLE_EQ(p.displaced_mass, 11.22);
  EXPECT_DOUBLE_EQ(-p.added_mass.X_udot, 2.0);
  EXPECT_DOUBLE_EQ(-p.added_mass.Z_wdot, 14.0);
  EXPECT_DOUBLE_EQ(p.moving_mass.r_p3, 0.04);
  EXPECT_DOUBLE_EQ(p.hydro.K_D0, 18.0);
  EXPECT_DOUBLE_EQ(p.hydro.K_D, 109.0);
  EXPECT_DOUBLE_EQ(p.hydro.K_L0, 0.0);
  EXPECT_DOUBLE_EQ(p.hydro.K_alpha, 306.0);
  EXPECT_DOUBLE_EQ(p.hydro.K_M0, 0.0);
  EXPECT_DOUBLE_EQ(p.hydro.K_M, -36.5);
  // Neutral at m_b = 1 kg: m0 = m_v - m.
  EXPECT_NEAR(p.vehicle_mass(1.0) - p.displaced_mass, 0.0, 1e-12);
}

class BadFile : public ::testing::Test {
 protected:
  std::string good_ = read(vehicle_path("uppglider"));
};

TEST_F(BadFile, MissingKeyIsNamed) {
  expect_refused(edit(good_, "\\n  K_q: \\{[^\\n]*\\}", ""), "hydro.K_q", "missing");
  expect_refused(edit(good_, "\\ndisplaced_mass: \\{[^\\n]*\\}", ""), "displaced_mass", "missing");
}

TEST_F(BadFile, UnknownKeyIsNamed) {
  expect_refused(edit(good_, "  K_q: ", "  K_qq: {value: 1.0, unit: kg}\n  K_q: "), "hydro.K_qq", "unknown key");
  expect_refused(good_ + "colour: yellow\n", "colour", "unknown key");
  expect_refused(edit_in(good_, "hydro", "K_p", "{value: -174.3244, unit: kg s/rad, note: x}"), "hydro.K_p.note",
                 "unknown key");
}

TEST_F(BadFile, WrongUnitIsNamed) {
  expect_refused(edit_in(good_, "hull", "mass", "{value: 12.5, unit: lb}"), "hull.mass", "wrong unit 'lb'");
  expect_refused(edit_in(good_, "hydro", "K_p", "{value: -174.3244, unit: kg/rad}"), "hydro.K_p", "wrong unit");
  // A bare number has no unit.
  expect_refused(edit_in(good_, "hull", "length", "0.90"), "hull.length", "{value: ..., unit: ...}");
}

TEST_F(BadFile, NegativeMassIsNamed) {
  expect_refused(edit_in(good_, "moving_mass", "mass", "{value: -1.5, unit: kg}"), "moving_mass.mass",
                 "negative mass");
  expect_refused(edit_in(good_, "hull", "mass", "{value: -12.5, unit: kg}"), "hull.mass", "negative mass");
  expect_refused(edit_in(good_, "trim_mass", "mass", "{value: -0.1, unit: kg}"), "trim_mass.mass", "negative mass");
}

TEST_F(BadFile, OutOfRangeIsNamed) {
  // Moving mass outside the 0.9 m hull.
  expect_refused(edit_in(good_, "moving_mass", "r_p1_max", "{value: 0.60, unit: m}"), "moving_mass.r_p1_max",
                 "out of range");
  // Positive (destabilising) roll damping.
  expect_refused(edit_in(good_, "hydro", "K_p", "{value: 174.3244, unit: kg s/rad}"), "hydro.K_p", "out of range");
  // Positive added mass.
  expect_refused(edit_in(good_, "added_mass", "X_udot", "{value: 0.77, unit: kg}"), "added_mass.X_udot",
                 "out of range");
  // Not a number.
  expect_refused(edit_in(good_, "hydro", "K_r", "{value: abc, unit: kg s/rad}"), "hydro.K_r.value", "number");
}

TEST_F(BadFile, NoseReferenceIsMovedToTheCb) {
  // Parallel-axis move: M_qdot_cb = M_qdot_nose - x^2 Z_wdot.
  std::string t = edit(good_, "reference: centre_of_buoyancy", "reference: nose");
  t = edit_in(t, "added_mass", "nose_to_cb", "{value: 0.20, unit: m}");
  const VehicleParams p = parse_vehicle_yaml(t);
  EXPECT_EQ(p.added_mass.reference, AddedMassReference::kCentreOfBuoyancy);
  EXPECT_EQ(p.added_mass.reference_in_file, AddedMassReference::kNose);
  EXPECT_NEAR(p.added_mass.M_qdot, -15.85575167 + 0.04 * 60.49746284, 1e-12);
  EXPECT_NEAR(p.added_mass.N_rdot, -7.843744090 + 0.04 * 22.49920646, 1e-12);
  // At 0.6 m the move makes M_qdot positive (-15.86 + 0.36 * 60.5 > 0): refused.
  std::string far = edit(good_, "reference: centre_of_buoyancy", "reference: nose");
  far = edit_in(far, "added_mass", "nose_to_cb", "{value: 0.60, unit: m}");
  expect_refused(far, "added_mass.M_qdot", "out of range");
}

TEST(VehicleFileLoad, UnreadableFileIsRefused) {
  EXPECT_THROW(load_vehicle_file("/nonexistent/vehicle.yaml"), VehicleFileError);
  EXPECT_THROW(parse_vehicle_yaml("name: [unclosed"), VehicleFileError);
}

}  // namespace
}  // namespace glider::model
