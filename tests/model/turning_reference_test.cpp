// A 500 s turning run (rudder +-20 deg over a dive/climb sawtooth) of the plant against the
// equations written out again here, independently of model/: the 6x6 system of model/plant.h
// assembled mass by mass and solved by LU, eq. 21-22 with explicit trigonometry and R_BW, the
// taper, the Munk switch, the actuators' servo laws as vehicle_params.h states them, quaternion
// kinematics q_dot = q (0, omega) / 2, RK4. Only the parameter struct is shared. Both frames of the
// rate damping (hydro.rate_damping_frame) are checked, and that the two frames give paths further
// apart than the tolerance (so the comparison can tell them apart).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "model/plant.h"
#include "model/vehicle_params.h"

namespace glider::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.81;

// ---- the reference -------------------------------------------------------------------------
namespace ref {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return m;
}

// Paper section 4.2: v = R_BW (V, 0, 0) = V (ca cb, sb, sa cb), written as the product of two
// elementary rotations, R_BW = R_y(-alpha) R_z(beta).
Mat3 r_bw(double alpha, double beta) {
  const Mat3 Ry = Eigen::AngleAxisd(-alpha, Vec3::UnitY()).toRotationMatrix();
  const Mat3 Rz = Eigen::AngleAxisd(beta, Vec3::UnitZ()).toRotationMatrix();
  return Ry * Rz;
}

double taper(double x, double lim) {
  const double a = std::abs(x);
  if (a <= lim) return 1.0;
  if (a >= kPi / 2) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * (a - lim) / (kPi / 2 - lim)));
}

// Eq. 21-22 + rudder in the body frame; rho_ratio = rho / rho_nominal (deep water: fully submerged).
void hydro(const VehicleParams& P, const Vec3& v, const Vec3& w, double dr, double rho_ratio, Vec3& F, Vec3& T) {
  const auto& k = P.hydro;
  const double V = v.norm();
  F.setZero();
  T.setZero();
  if (V < 1e-9) return;
  const double alpha = std::atan2(v(2), v(0)), beta = std::asin(v(1) / V);
  const double wa = taper(alpha, k.angle_linear_limit), wb = taper(beta, k.angle_linear_limit);
  const double a = alpha * wa, b = beta * wb, w0 = wa * wb, q = rho_ratio * V * V;
  const double D = std::max(k.K_D0 + k.K_D * a * a, k.drag_coefficient_floor) * q;
  const double SF = (k.K_beta * b + w0 * k.K_SF_delta * dr) * q;
  const double L = (w0 * k.K_L0 + k.K_alpha * a) * q;
  const Vec3 M_static(k.K_MR * b * q, (w0 * k.K_M0 + k.K_M * a) * q, (k.K_MY * b + w0 * k.K_N_delta * dr) * q);
  const Vec3 M_rate(k.K_p * w(0) * q, k.K_q * w(1) * q, k.K_r * w(2) * q);
  const Mat3 R = r_bw(alpha, beta);
  F = R * Vec3(-D, SF, -L);
  // flow: the whole moment from the flow frame (the damping by the tapered angles); body: the
  // damping about the body axes.
  const Mat3 R_rate = k.rate_damping_frame == RateDampingFrame::kFlow ? r_bw(a, b) : Mat3::Identity();
  T = R * M_static + R_rate * M_rate;
  if (k.static_moments_include_munk) {
    const Vec3 Mf_v(-P.added_mass.X_udot * v(0), -P.added_mass.Y_vdot * v(1), -P.added_mass.Z_wdot * v(2));
    T -= Mf_v.cross(v);
  }
}

struct X {
  Vec3 b = Vec3::Zero();                            // NED position
  Eigen::Vector4d q = Eigen::Vector4d(1, 0, 0, 0);  // w x y z
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();
  double rp = 0, rp_dot = 0, mb = 0, dr = 0;
  X operator+(const X& o) const {
    X r;
    r.b = b + o.b, r.q = q + o.q, r.v = v + o.v, r.w = w + o.w;
    r.rp = rp + o.rp, r.rp_dot = rp_dot + o.rp_dot, r.mb = mb + o.mb, r.dr = dr + o.dr;
    return r;
  }
  X operator*(double h) const {
    X r;
    r.b = b * h, r.q = q * h, r.v = v * h, r.w = w * h;
    r.rp = rp * h, r.rp_dot = rp_dot * h, r.mb = mb * h, r.dr = dr * h;
    return r;
  }
};

double servo(double e, double gain, double deadband, double rate) {
  if (std::abs(e) <= deadband) return 0.0;
  return std::clamp((e > 0 ? 1.0 : -1.0) * gain * (std::abs(e) - deadband / 2), -rate, rate);
}

struct Cmd {
  double rp, mb, dr;
};

X f(const VehicleParams& P, double rho, const X& x, const Cmd& c) {
  const Eigen::Quaterniond qn = Eigen::Quaterniond(x.q(0), x.q(1), x.q(2), x.q(3)).normalized();
  const Mat3 R = qn.toRotationMatrix();
  X d;
  d.b = R * x.v;
  const Eigen::Quaterniond qd = qn * Eigen::Quaterniond(0, x.w(0), x.w(1), x.w(2));
  d.q = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  // Actuators.
  const auto& mm = P.moving_mass;
  const double v_des = servo(std::clamp(c.rp, mm.r_p1_min, mm.r_p1_max) - x.rp, mm.position_gain, mm.deadband,
                             mm.rate_max);
  d.rp = x.rp_dot;
  d.rp_dot = (v_des - x.rp_dot) / mm.velocity_time_constant;
  const auto& pu = P.pump;
  const double depth = std::max(0.0, x.b(2));
  const double rate = pu.max_depth > 0
                          ? pu.rate_surface + std::min(1.0, depth / pu.max_depth) * (pu.rate_at_max_depth - pu.rate_surface)
                          : pu.rate_surface;
  d.mb = servo(std::clamp(c.mb, pu.m_b_min, pu.m_b_max) - x.mb, pu.gain, pu.deadband, rate);
  d.dr = servo(std::clamp(c.dr, -P.rudder.limit, P.rudder.limit) - x.dr, P.rudder.gain, P.rudder.deadband,
               P.rudder.rate_max);
  // Rigid body + fluid (M, J) and three point masses, the 6x6 system of model/plant.h.
  const auto& am = P.added_mass;
  const Mat3 M = Vec3(P.m_h - am.X_udot, P.m_h - am.Y_vdot, P.m_h - am.Z_wdot).asDiagonal();
  const Mat3 J = P.J_h - Mat3(Vec3(am.K_pdot, am.M_qdot, am.N_rdot).asDiagonal());
  const Vec3 g_b = kG * R.transpose().col(2);
  struct Pm {
    double m;
    Vec3 r, r_dot, r_ddot;
  };
  const Pm masses[3] = {
      {P.m_bar, Vec3(x.rp, mm.r_p2, mm.r_p3), Vec3(x.rp_dot, 0, 0), Vec3(d.rp_dot, 0, 0)},
      {P.m_w, P.r_w, Vec3::Zero(), Vec3::Zero()},
      {x.mb, P.r_b, Vec3::Zero(), Vec3::Zero()},
  };
  const double rho_ratio = rho / P.nominal_density;
  Vec3 Fh, Th;
  hydro(P, x.v, x.w, x.dr, rho_ratio, Fh, Th);
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<3, 3>() = M;
  A.bottomRightCorner<3, 3>() = J;
  Vec3 F = (M * x.v).cross(x.w) + Fh + (P.m_h - P.displaced_mass * rho_ratio) * g_b;
  Vec3 T = (J * x.w).cross(x.w) + (M * x.v).cross(x.v) + Th;
  for (const Pm& p : masses) {
    const Vec3 ci = x.w.cross(x.v) + x.w.cross(x.w.cross(p.r)) + 2 * x.w.cross(p.r_dot) + p.r_ddot;
    A.topLeftCorner<3, 3>() += p.m * Mat3::Identity();
    A.topRightCorner<3, 3>() -= p.m * skew(p.r);
    A.bottomLeftCorner<3, 3>() += p.m * skew(p.r);
    A.bottomRightCorner<3, 3>() -= p.m * skew(p.r) * skew(p.r);
    F -= p.m * (ci - g_b);
    T -= p.m * p.r.cross(ci - g_b);
  }
  Eigen::Matrix<double, 6, 1> rhs;
  rhs << F, T;
  const Eigen::Matrix<double, 6, 1> acc = A.partialPivLu().solve(rhs);
  d.v = acc.head<3>();
  d.w = acc.tail<3>();
  return d;
}

// One RK4 step with the command held, then the actuators' travel limits and the moving-mass brake
// (vehicle_params.h: inside the deadband the drive stops).
void step(const VehicleParams& P, double rho, X& x, const Cmd& c, double h) {
  const X k1 = f(P, rho, x, c);
  const X k2 = f(P, rho, x + k1 * (h / 2), c);
  const X k3 = f(P, rho, x + k2 * (h / 2), c);
  const X k4 = f(P, rho, x + k3 * h, c);
  x = x + (k1 + k2 * 2 + k3 * 2 + k4) * (h / 6);
  x.q.normalize();
  const auto& mm = P.moving_mass;
  if (x.rp < mm.r_p1_min) x.rp = mm.r_p1_min, x.rp_dot = std::max(0.0, x.rp_dot);
  if (x.rp > mm.r_p1_max) x.rp = mm.r_p1_max, x.rp_dot = std::min(0.0, x.rp_dot);
  x.mb = std::clamp(x.mb, P.pump.m_b_min, P.pump.m_b_max);
  x.dr = std::clamp(x.dr, -P.rudder.limit, P.rudder.limit);
  if (std::abs(std::clamp(c.rp, mm.r_p1_min, mm.r_p1_max) - x.rp) <= mm.deadband && std::abs(x.rp_dot) < 1e-9)
    x.rp_dot = 0.0;
}

}  // namespace ref

// ---- the run -------------------------------------------------------------------------------

VehicleParams load(const std::string& name, RateDampingFrame frame) {
  VehicleParams p = load_vehicle_file(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/" + name + ".yaml");
  p.hydro.rate_damping_frame = frame;
  if (name == "rogue") {
    // ROGUE's file has no rudder; give it one (0.01 m^2, lift slope 1.48 /rad, 0.5 m aft of the CB,
    // behind its lateral neutral point K_MY / |K_beta| = 0.25 m) so that it turns.
    p.hydro.K_SF_delta = -0.5 * 1000.0 * 0.01 * 1.48;
    p.hydro.K_N_delta = 0.5 * 0.5 * 1000.0 * 0.01 * 1.48;
  }
  return p;
}

// Rudder +20 deg on [50, 210) s, -20 deg on [210, 410) s (the paper's Section 5 programme), and a
// sawtooth: dive (mass forward, heavy) and climb halves of `half` seconds.
ref::Cmd command(double t, double rp_amp, double mb_mid, double mb_amp, double half) {
  const bool dive = static_cast<long>(std::floor(t / half)) % 2 == 0;
  const double dr = (t >= 50 && t < 210) ? 20 * kDeg : (t >= 210 && t < 410) ? -20 * kDeg : 0.0;
  return {dive ? rp_amp : -rp_amp, mb_mid + (dive ? mb_amp : -mb_amp), dr};
}

struct Gap {
  double position = 0;  // max |b_plant - b_ref|, m
  double attitude = 0;  // max rotation angle between the two attitudes, rad
  double max_alpha = 0;  // largest |angle of attack| on the way, rad (beyond the taper's 30 deg?)
  double yaw_span = 0;  // max - min of the plant's (unwrapped) heading over the run, rad
};

struct Case {
  const char* vehicle;
  double rp_amp, mb_mid, mb_amp, half;
};
const Case kUpp{"uppglider", 0.3, 0.0, 0.5, 30.0};  // Section 5's amplitudes
const Case kRogue{"rogue", 0.01, 1.0, 0.36, 60.0};  // ROGUE's neutral fill is m_b = 1 kg

// Plant in `plant_frame`, reference in `ref_frame`.
Gap run(const Case& c, RateDampingFrame plant_frame, RateDampingFrame ref_frame) {
  const VehicleParams P = load(c.vehicle, plant_frame);
  const VehicleParams Pref = load(c.vehicle, ref_frame);
  const double rho = P.nominal_density;
  Environment env;
  env.set_density(rho);
  env.set_gravity(kG);
  IntegratorSettings st;
  st.dt_max = 0.01;
  Plant plant(P, env, st);
  State s0;
  s0.position = Eigen::Vector3d(0, 0, 150.0);  // deep: never near the surface
  s0.r_p = Eigen::Vector3d(0.0, P.moving_mass.r_p2, P.moving_mass.r_p3);
  s0.m_b = c.mb_mid;
  plant.set_state(s0);
  ref::X x;
  x.b = s0.position;
  x.mb = c.mb_mid;
  const double h = 0.01;
  Gap g;
  double psi_unwrapped = 0, psi_prev = 0, psi_min = 0, psi_max = 0;
  for (int i = 0; i < 50000; ++i) {
    const double t = i * h;
    const ref::Cmd cmd = command(t, c.rp_amp, c.mb_mid, c.mb_amp, c.half);
    EXPECT_EQ(plant.step(h, {cmd.rp, cmd.mb, cmd.dr}), StepStatus::kOk);
    ref::step(Pref, rho, x, cmd, h);
    const State& s = plant.state();
    g.position = std::max(g.position, (s.position - x.b).norm());
    const Eigen::Quaterniond qr(x.q(0), x.q(1), x.q(2), x.q(3));
    g.attitude = std::max(g.attitude, s.attitude.angularDistance(qr));
    const Eigen::Vector3d fwd = s.attitude * Eigen::Vector3d::UnitX();
    const double psi = std::atan2(fwd.y(), fwd.x());
    psi_unwrapped += std::remainder(psi - psi_prev, 2 * kPi);
    psi_prev = psi;
    psi_min = std::min(psi_min, psi_unwrapped);
    psi_max = std::max(psi_max, psi_unwrapped);
    g.max_alpha = std::max(g.max_alpha, std::abs(std::atan2(s.v.z(), s.v.x())));
    EXPECT_GT(s.position.z(), 5.0);  // stays deep: the free surface plays no part
  }
  g.yaw_span = psi_max - psi_min;
  return g;
}

class TurningReference : public ::testing::TestWithParam<std::tuple<int, RateDampingFrame>> {};

TEST_P(TurningReference, PlantMatchesTheIndependentEquationsOver500s) {
  const Case& c = std::get<0>(GetParam()) == 0 ? kUpp : kRogue;
  const RateDampingFrame frame = std::get<1>(GetParam());
  const Gap g = run(c, frame, frame);
  RecordProperty("position_gap_m", std::to_string(g.position));
  RecordProperty("attitude_gap_deg", std::to_string(g.attitude / kDeg));
  std::printf("%s, %s frame: position gap %.3g m, attitude gap %.3g deg, heading span %.1f deg, max |alpha| %.1f deg\n",
              c.vehicle, frame == RateDampingFrame::kFlow ? "flow" : "body", g.position, g.attitude / kDeg,
              g.yaw_span / kDeg, g.max_alpha / kDeg);
  EXPECT_GT(g.yaw_span, 20 * kDeg);       // it is a turning run
  EXPECT_LE(g.position, 0.01);            // goal: <= 1 cm
  EXPECT_LE(g.attitude, 0.05 * kDeg);     // goal: <= 0.05 deg
}

INSTANTIATE_TEST_SUITE_P(BothFormsBothVehicles, TurningReference,
                         ::testing::Combine(::testing::Values(0, 1),
                                            ::testing::Values(RateDampingFrame::kFlow, RateDampingFrame::kBody)),
                         [](const ::testing::TestParamInfo<TurningReference::ParamType>& param_info) {
                           return std::string(std::get<0>(param_info.param) == 0 ? "uppglider" : "rogue") +
                                  (std::get<1>(param_info.param) == RateDampingFrame::kFlow ? "_flow" : "_body");
                         });

// The comparison can fail: the other frame in the reference puts the paths metres apart.
TEST(TurningReferenceSensitivity, TheOtherDampingFrameIsFarOutsideTheTolerance) {
  for (const Case& c : {kUpp, kRogue}) {
    const Gap g = run(c, RateDampingFrame::kFlow, RateDampingFrame::kBody);
    EXPECT_GT(g.position, 0.1) << c.vehicle;
    EXPECT_GT(g.yaw_span, 20 * kDeg) << c.vehicle;  // the run really turns
    std::printf("%s, plant flow vs reference body: position %.3f m, attitude %.3f deg, heading span %.1f deg\n",
                c.vehicle, g.position, g.attitude / kDeg, g.yaw_span / kDeg);
  }
}

}  // namespace
}  // namespace glider::model
