// Eq. 21-22 and the flow frame: laws and the paper's definitions, not recorded outputs.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "model/hydrodynamics.h"
#include "plant_test_util.h"

namespace glider::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(FlowFrame, RotationReproducesThePapersVelocityComponents) {
  // Section 4.2: (V1, V2, V3) = R_WB (V, 0, 0) = (V ca cb, V sb, V cb sa).
  for (double a : {-0.4, 0.0, 0.2, 1.2}) {
    for (double b : {-0.3, 0.0, 0.25}) {
      const Eigen::Matrix3d R = flow_to_body(a, b);
      EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      const Eigen::Vector3d v = R * Eigen::Vector3d(0.5, 0.0, 0.0);
      EXPECT_NEAR(v.x(), 0.5 * std::cos(a) * std::cos(b), 1e-14);
      EXPECT_NEAR(v.y(), 0.5 * std::sin(b), 1e-14);
      EXPECT_NEAR(v.z(), 0.5 * std::cos(b) * std::sin(a), 1e-14);
      const FlowAngles f = flow_angles(v);
      EXPECT_NEAR(f.alpha, a, 1e-12);  // alpha = atan(V3 / V1)
      EXPECT_NEAR(f.beta, b, 1e-12);   // beta = asin(V2 / V)
      EXPECT_NEAR(f.V, 0.5, 1e-14);
    }
  }
}

TEST(Eq21, SmallAngleForcesMatchThePaperRotatedToTheBody) {
  const VehicleParams p = testing::load("uppglider");
  const HydroCoefficients& k = p.hydro;
  const double a = 0.1, b = -0.05, V = 0.5, d = 0.2;
  const Eigen::Vector3d omega(0.1, -0.05, 0.02);
  const Eigen::Vector3d v = flow_to_body(a, b) * Eigen::Vector3d(V, 0, 0);
  const Wrench w = hydro_body_wrench(v, omega, d, k);
  const double V2 = V * V;
  const Eigen::Vector3d F_flow(-(k.K_D0 + k.K_D * a * a) * V2, (k.K_beta * b + k.K_SF_delta * d) * V2,
                               -(k.K_L0 + k.K_alpha * a) * V2);
  const Eigen::Vector3d M_static(k.K_MR * b * V2, (k.K_M0 + k.K_M * a) * V2, (k.K_MY * b + k.K_N_delta * d) * V2);
  const Eigen::Vector3d M_rate(k.K_p * omega.x() * V2, k.K_q * omega.y() * V2, k.K_r * omega.z() * V2);
  const Eigen::Matrix3d R = flow_to_body(a, b);
  EXPECT_NEAR((w.force - R * F_flow).norm(), 0.0, 1e-12);
  // The vehicle file's frame is the literature's (hydro.rate_damping_frame: flow): the whole eq. 22
  // vector rotated from the flow frame.
  ASSERT_EQ(k.rate_damping_frame, RateDampingFrame::kFlow);
  EXPECT_NEAR((w.moment - R * (M_static + M_rate)).norm(), 0.0, 1e-12);
  // The body-axis form: the rate damping about the body axes, the rest rotated.
  HydroCoefficients kb = k;
  kb.rate_damping_frame = RateDampingFrame::kBody;
  const Wrench wb = hydro_body_wrench(v, omega, d, kb);
  EXPECT_NEAR((wb.force - R * F_flow).norm(), 0.0, 1e-12);
  EXPECT_NEAR((wb.moment - (R * M_static + M_rate)).norm(), 0.0, 1e-12);
  // Lift points up (-z body) for alpha > 0; drag opposes the velocity.
  EXPECT_LT(w.force.z(), 0.0);
}

// Both vehicle files carry the frame their coefficients come from (model/vehicles/README.md).
TEST(RateDampingFrame, VehicleFilesUseTheLiteraturesForm) {
  EXPECT_EQ(testing::load("rogue").hydro.rate_damping_frame, RateDampingFrame::kFlow);
  EXPECT_EQ(testing::load("uppglider").hydro.rate_damping_frame, RateDampingFrame::kFlow);
}

// In the flow form the rate damping of the wrench, M(omega) - M(0), never feeds the rotation
// (omega . dM <= 0) for any flow direction, flow from behind included (there R_BW x_w = -x_b would
// turn roll damping into anti-damping if the damping were rotated by the full angles), for both
// vehicles. And far from the linear limit it is the body-axis damping.
TEST(RateDampingFrame, FlowFormNeverAntiDampsInAnyFlowDirection) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const char* name : {"uppglider", "rogue"}) {
    const VehicleParams p = testing::load(name);
    for (int i = 0; i < 4000; ++i) {
      const Eigen::Vector3d v(u(rng), u(rng), u(rng)), omega(u(rng), u(rng), u(rng));
      const Eigen::Vector3d dM =
          hydro_body_wrench(v, omega, 0.0, p.hydro).moment - hydro_body_wrench(v, Eigen::Vector3d::Zero(), 0.0, p.hydro).moment;
      EXPECT_LE(dM.dot(omega), 1e-12) << name << " v " << v.transpose() << " omega " << omega.transpose();
    }
    // Straight from behind: exactly the body-axis damping (K_p p, K_q q, K_r r) V^2.
    const Eigen::Vector3d omega(0.3, -0.2, 0.1), v(-0.5, 0.0, 0.0);
    const Eigen::Vector3d dM =
        hydro_body_wrench(v, omega, 0.0, p.hydro).moment - hydro_body_wrench(v, Eigen::Vector3d::Zero(), 0.0, p.hydro).moment;
    const Eigen::Vector3d body(p.hydro.K_p * 0.3 * 0.25, p.hydro.K_q * -0.2 * 0.25, p.hydro.K_r * 0.1 * 0.25);
    EXPECT_NEAR((dM - body).norm(), 0.0, 1e-12) << name;
  }
}

// The flow form is continuous across the linear limit (the branch inside it is R_BW (T1, T2, T3)).
TEST(RateDampingFrame, FlowFormIsContinuousAtTheLinearLimit) {
  const VehicleParams p = testing::load("uppglider");
  const double lim = p.hydro.angle_linear_limit;
  const Eigen::Vector3d omega(0.2, 0.1, -0.15);
  for (double b : {0.0, 0.1}) {
    const Wrench in = hydro_body_wrench(flow_to_body(lim - 1e-9, b) * Eigen::Vector3d(0.5, 0, 0), omega, 0.1, p.hydro);
    const Wrench out = hydro_body_wrench(flow_to_body(lim + 1e-9, b) * Eigen::Vector3d(0.5, 0, 0), omega, 0.1, p.hydro);
    EXPECT_LT((in.moment - out.moment).norm(), 1e-6);
    EXPECT_LT((in.force - out.force).norm(), 1e-6);
  }
}

// Drag never does positive work, lift and side force none: F . v_rel = -D V <= 0 for any flow
// direction, with the drag floor at 0 (uppglider's K_D < 0 would otherwise make a thrust).
// And rate damping never feeds rotation: M_damping . omega <= 0.
TEST(Eq21, ForcesDissipateInEveryFlowDirection) {
  const VehicleParams p = testing::load("uppglider");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d v(u(rng), u(rng), u(rng));
    const Wrench w = hydro_body_wrench(v, Eigen::Vector3d::Zero(), 0.0, p.hydro);
    EXPECT_LE(w.force.dot(v), 1e-12) << v.transpose();
    const Eigen::Vector3d omega(u(rng), u(rng), u(rng));
    const HydroTerms t = hydro_terms(flow_angles(v), omega, 0.0, p.hydro);
    EXPECT_LE(t.damping.dot(omega), 0.0);
  }
}

TEST(Eq21, RudderPositiveYawsToStarboard) {
  const VehicleParams p = testing::load("uppglider");
  const Eigen::Vector3d v(0.5, 0.0, 0.0);
  const Wrench plus = hydro_body_wrench(v, Eigen::Vector3d::Zero(), 0.2, p.hydro);
  const Wrench zero = hydro_body_wrench(v, Eigen::Vector3d::Zero(), 0.0, p.hydro);
  EXPECT_GT(plus.moment.z() - zero.moment.z(), 0.0);
  EXPECT_NEAR(plus.moment.z() - zero.moment.z(), p.hydro.K_N_delta * 0.2 * 0.25, 1e-12);
}

TEST(Eq21, TaperIsContinuousAndExactBelowTheLimit) {
  const double lim = 30.0 * kPi / 180.0;
  EXPECT_DOUBLE_EQ(angle_weight(0.2, lim), 1.0);
  EXPECT_DOUBLE_EQ(angle_weight(lim, lim), 1.0);
  EXPECT_NEAR(angle_weight(kPi / 2 - 1e-9, lim), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(angle_weight(2.0, lim), 0.0);
  double prev = 1.0;
  for (double a = lim; a <= kPi / 2; a += 1e-4) {
    const double w = angle_weight(a, lim);
    EXPECT_LE(w, prev + 1e-15);
    EXPECT_LT(prev - w, 1e-3);  // no jumps
    prev = w;
  }
}

TEST(Eq21, ZeroVelocityGivesZeroWrench) {
  const VehicleParams p = testing::load("uppglider");
  const Wrench w = hydro_body_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1), 0.3, p.hydro);
  EXPECT_EQ(w.force.norm(), 0.0);
  EXPECT_EQ(w.moment.norm(), 0.0);
}

}  // namespace
}  // namespace glider::model

namespace glider::model {
namespace {

std::string rogue_text() {
  std::ifstream in(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/rogue.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string refused_key(const std::string& text) {
  try {
    parse_vehicle_yaml(text);
  } catch (const VehicleFileError& e) {
    return e.key();
  }
  return "<accepted>";
}

TEST(RateDampingFrame, TheKeyIsRequiredAndChecked) {
  const std::string text = rogue_text();
  const std::string line = "  rate_damping_frame: flow\n";
  const auto at = text.find(line);
  ASSERT_NE(at, std::string::npos);
  std::string missing = text;
  missing.erase(at, line.size());
  EXPECT_EQ(refused_key(missing), "hydro.rate_damping_frame");
  std::string bad = text;
  bad.replace(at, line.size(), "  rate_damping_frame: wind\n");
  EXPECT_EQ(refused_key(bad), "hydro.rate_damping_frame");
  std::string body = text;
  body.replace(at, line.size(), "  rate_damping_frame: body\n");
  EXPECT_EQ(parse_vehicle_yaml(body).hydro.rate_damping_frame, RateDampingFrame::kBody);
}

}  // namespace
}  // namespace glider::model
