// The filter's Jacobians against finite differences on random states (STYLE.md: GTSAM's
// numerical-derivative checks): the model's v_dot Jacobian, the error-state transition F of one
// prediction step, and every measurement's H.
#include <gtest/gtest.h>

#include <random>

#include "estimator/measurement_models.h"
#include "estimator/process_model.h"
#include "model/state.h"
#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {
namespace {

struct Case {
  NavState x;
  ProcessInput u;
};

Case random_case(std::mt19937_64& rng, const model::VehicleParams& p) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Case c;
  c.x.p = Eigen::Vector3d(100 * U(rng), 100 * U(rng), 25.0 + 20.0 * U(rng));
  c.x.q = model::quaternion_from_euler(10 * kDeg * U(rng), 30 * kDeg * U(rng), M_PI * U(rng));
  c.x.v = Eigen::Vector3d(0.45 + 0.15 * U(rng), 0.05 * U(rng), 0.1 * U(rng));
  c.x.bg = 0.01 * Eigen::Vector3d(U(rng), U(rng), U(rng));
  c.x.ba = 0.05 * Eigen::Vector3d(U(rng), U(rng), U(rng));
  c.x.c = 0.2 * Eigen::Vector2d(U(rng), U(rng));
  c.x.mb = 0.05 * U(rng);
  c.u.gyro = 0.05 * Eigen::Vector3d(U(rng), U(rng), U(rng));
  c.u.r_p1 = p.moving_mass.r_p1_max * U(rng);
  c.u.r_p1_dot = 0.01 * U(rng);
  c.u.m_b = 0.3 * U(rng);
  c.u.delta_r = 0.2 * U(rng);
  return c;
}

ErrorVector unit(int i, double h) {
  ErrorVector e = ErrorVector::Zero();
  e(i) = h;
  return e;
}

// Central-difference step per state group.
double step_for(int i) {
  if (i >= kIdxTh && i < kIdxTh + 3) return 1e-5;
  if (i >= kIdxP && i < kIdxP + 3) return 1e-3;
  return 1e-5;
}

class JacobianTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    p_ = model::load_vehicle_file(vehicle_path(GetParam()));
    process_ = std::make_unique<GliderProcess>(p_, cfg_);
  }
  model::VehicleParams p_;
  EstimatorConfig cfg_;
  std::unique_ptr<GliderProcess> process_;
};

TEST_P(JacobianTest, ModelAccelerationJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Case c = random_case(rng, p_);
    DynamicsJacobian J;
    process_->jacobian(c.x, c.u, process_->v_dot(c.x, c.u), J);
    // Numerical v_dot Jacobian in the error-state coordinates (theta, v, bias -> omega, mb, z).
    Eigen::Matrix<double, 3, kN> num;
    for (int i = 0; i < kN; ++i) {
      const double h = step_for(i);
      num.col(i) = (process_->v_dot(inject(c.x, unit(i, h)), c.u) - process_->v_dot(inject(c.x, unit(i, -h)), c.u)) /
                   (2 * h);
    }
    Eigen::Matrix<double, 3, kN> ana = Eigen::Matrix<double, 3, kN>::Zero();
    ana.block<3, 3>(0, kIdxTh) = J.d_theta;
    ana.block<3, 3>(0, kIdxV) = J.d_v;
    ana.block<3, 3>(0, kIdxBg) = -J.d_omega;
    ana.block<3, 1>(0, kIdxMb) = J.d_mb;
    ana.block<3, 1>(0, kIdxP + 2) = J.d_z;
    const double scale = 1.0 + num.cwiseAbs().maxCoeff();
    EXPECT_LT((ana - num).cwiseAbs().maxCoeff(), 1e-4 * scale) << "trial " << trial << "\nana\n" << ana << "\nnum\n" << num;
  }
}

// One prediction step of dt from c: the analytic F (returned through F) and the central
// differences of the real nonlinear step (the model's v_dot at each perturbed state).
Covariance numeric_transition(const GliderProcess& process, const Case& c, double dt, Covariance& F,
                              DynamicsJacobian& J) {
  const Eigen::Vector3d vd = process.v_dot(c.x, c.u);
  process.jacobian(c.x, c.u, vd, J);
  NavState x0 = c.x;
  process.propagate(x0, c.u, dt, J, vd, &F);
  auto f = [&](const NavState& x) {
    NavState y = x;
    DynamicsJacobian Jx;
    process.propagate(y, c.u, dt, Jx, process.v_dot(x, c.u), nullptr);
    return y;
  };
  Covariance num;
  for (int i = 0; i < kN; ++i) {
    const double h = step_for(i);
    num.col(i) = (difference(f(inject(c.x, unit(i, h))), x0) - difference(f(inject(c.x, unit(i, -h))), x0)) / (2 * h);
  }
  return num;
}

TEST_P(JacobianTest, TransitionMatrixMatchesFiniteDifferencesOfTheStep) {
  std::mt19937_64 rng(12);
  const double dt = 0.02;
  for (int trial = 0; trial < 50; ++trial) {
    const Case c = random_case(rng, p_);
    Covariance F;
    DynamicsJacobian J;
    const Covariance num = numeric_transition(*process_, c, dt, F, J);
    EXPECT_LT((F - num).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << "\nF - num\n" << (F - num);
  }
}

// The stall's inertial mode (ProcessInput::inertial: v_dot from the measured specific force, an
// INS's mechanization) through the same check: its analytic J. The velocity's dependence on the
// accelerometer bias (-I dt) is left out of F by design (process_model.cpp); the test holds that
// block to exactly that and the rest to the finite differences.
TEST_P(JacobianTest, InertialTransitionMatrixMatchesFiniteDifferencesOfTheStep) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double dt = 0.02;
  for (int trial = 0; trial < 50; ++trial) {
    Case c = random_case(rng, p_);
    c.u.inertial = true;
    c.u.specific_force = Eigen::Vector3d(0.3 * U(rng), 0.3 * U(rng), -9.8 + 0.3 * U(rng));
    Covariance F;
    DynamicsJacobian J;
    Covariance num = numeric_transition(*process_, c, dt, F, J);
    EXPECT_EQ(J.d_ba.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT((num.block<3, 3>(kIdxV, kIdxBa) + Eigen::Matrix3d::Identity() * dt).cwiseAbs().maxCoeff(), 1e-9);
    num.block<3, 3>(kIdxV, kIdxBa).setZero();
    EXPECT_LT((F - num).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << "\nF - num\n" << (F - num);
    // A body at rest in the water measures -g R^T e3: the mechanization gives v_dot = 0 there.
    NavState rest = c.x;
    rest.v.setZero();
    rest.ba.setZero();
    ProcessInput ur = c.u;
    ur.gyro = rest.bg;
    ur.specific_force = -cfg_.gravity * Eigen::Vector3d(rest.q.toRotationMatrix().row(2).transpose());
    EXPECT_LT(process_->v_dot(rest, ur).norm(), 1e-12);
  }
}

TEST_P(JacobianTest, MeasurementJacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(13);
  const double g = process_->gravity();
  for (int trial = 0; trial < 50; ++trial) {
    const Case c = random_case(rng, p_);
    // Specific force, with the model's v_dot and omega re-evaluated at every perturbed state.
    auto accel = [&](const NavState& x) {
      DynamicsJacobian Jx;
      return accel_model(x, GliderProcess::omega(x, c.u), process_->v_dot(x, c.u), Jx, g, nullptr);
    };
    DynamicsJacobian J;
    process_->jacobian(c.x, c.u, process_->v_dot(c.x, c.u), J);
    MeasJacobian<3> Ha;
    accel_model(c.x, GliderProcess::omega(c.x, c.u), process_->v_dot(c.x, c.u), J, g, &Ha);
    MeasJacobian<1> Hh;
    heading_model(c.x, &Hh);
    MeasJacobian<2> Hv;
    gps_velocity_model(c.x, &Hv);
    MeasJacobian<3> Na;
    MeasJacobian<1> Nh;
    MeasJacobian<2> Nv;
    for (int i = 0; i < kN; ++i) {
      const double h = step_for(i);
      const NavState a = inject(c.x, unit(i, h)), b = inject(c.x, unit(i, -h));
      Na.col(i) = (accel(a) - accel(b)) / (2 * h);
      Nh(0, i) = wrap_pi(heading_model(a, nullptr) - heading_model(b, nullptr)) / (2 * h);
      Nv.col(i) = (gps_velocity_model(a, nullptr) - gps_velocity_model(b, nullptr)) / (2 * h);
    }
    EXPECT_LT((Ha - Na).cwiseAbs().maxCoeff(), 1e-4 * (1.0 + Na.cwiseAbs().maxCoeff())) << "accel, trial " << trial;
    EXPECT_LT((Hh - Nh).cwiseAbs().maxCoeff(), 1e-6) << "heading, trial " << trial;
    EXPECT_LT((Hv - Nv).cwiseAbs().maxCoeff(), 1e-7) << "gps velocity, trial " << trial;
  }
}

TEST(HeadingFromField, RecoversTheHeadingAtAnyTilt) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::Vector3d b_ned(2.0e-5, 0.0, 4.5e-5);
  for (int k = 0; k < 100; ++k) {
    const double psi = M_PI * U(rng);
    const Eigen::Quaterniond q = model::quaternion_from_euler(30 * kDeg * U(rng), 40 * kDeg * U(rng), psi);
    const Eigen::Vector3d b_body = q.conjugate() * b_ned;
    EXPECT_NEAR(wrap_pi(heading_from_field(b_body, q, 0.0) - psi), 0.0, 1e-9);
    // Declination: the field points declination east of true north.
    const double dec = 0.2;
    const Eigen::Vector3d b_dec = Eigen::AngleAxisd(dec, Eigen::Vector3d::UnitZ()) * b_ned;
    EXPECT_NEAR(wrap_pi(heading_from_field(q.conjugate() * b_dec, q, dec) - psi), 0.0, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Vehicles, JacobianTest, ::testing::Values("uppglider", "rogue"));

}  // namespace
}  // namespace glider::estimator::testing
