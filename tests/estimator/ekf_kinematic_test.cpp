// The kinematic process and the two measurements a real log brings (docs/estimator.md, "Real data:
// comet"): attitude (ZYX Euler angles) and the through-water velocity in body axes. Their H and
// the kinematic step's F against central differences on random states; a synthetic glide through
// a known current, fused as the real-log replay does, learns the current and surfaces on the fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "estimator/ekf.h"
#include "estimator/measurement_models.h"
#include "estimator/process_model.h"
#include "model/state.h"
#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {
namespace {

EstimatorConfig kinematic_config() {
  EstimatorConfig c;
  c.process_model = ProcessModelKind::kKinematic;
  c.fusion_horizon = 0.0;
  c.pressure_timeout = 10.0;
  c.max_step = 0.1;
  return c;
}

NavState random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  NavState x;
  x.p = Eigen::Vector3d(100 * U(rng), 100 * U(rng), 25.0 + 20.0 * U(rng));
  x.q = model::quaternion_from_euler(30 * kDeg * U(rng), 40 * kDeg * U(rng), M_PI * U(rng));
  x.v = Eigen::Vector3d(0.3 + 0.1 * U(rng), 0.05 * U(rng), 0.05 * U(rng));
  x.c = 0.2 * Eigen::Vector2d(U(rng), U(rng));
  return x;
}

ErrorVector unit(int i, double h) {
  ErrorVector e = ErrorVector::Zero();
  e(i) = h;
  return e;
}

TEST(KinematicMeasurements, EulerAndWaterVelocityJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const NavState x = random_state(rng);
    MeasJacobian<3> He, Hw, Ne, Nw;
    euler_model(x, &He);
    water_velocity_model(x, &Hw);
    const double h = 1e-6;
    for (int i = 0; i < kN; ++i) {
      const NavState a = inject(x, unit(i, h)), b = inject(x, unit(i, -h));
      Eigen::Vector3d d = euler_model(a, nullptr) - euler_model(b, nullptr);
      for (int k = 0; k < 3; ++k) d(k) = wrap_pi(d(k));
      Ne.col(i) = d / (2 * h);
      Nw.col(i) = (water_velocity_model(a, nullptr) - water_velocity_model(b, nullptr)) / (2 * h);
    }
    EXPECT_LT((He - Ne).cwiseAbs().maxCoeff(), 1e-6) << "euler, trial " << trial << "\n" << (He - Ne);
    EXPECT_LT((Hw - Nw).cwiseAbs().maxCoeff(), 1e-8) << "water velocity, trial " << trial;
  }
}

TEST(KinematicMeasurements, EulerModelReturnsTheAnglesOfTheAttitude) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d e(30 * kDeg * U(rng), 40 * kDeg * U(rng), M_PI * U(rng));
    NavState x;
    x.q = model::quaternion_from_euler(e.x(), e.y(), e.z());
    const Eigen::Vector3d got = euler_model(x, nullptr);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(wrap_pi(got(i) - e(i)), 0.0, 1e-12);
  }
}

TEST(KinematicProcess, TransitionMatrixMatchesFiniteDifferencesOfTheStep) {
  const EstimatorConfig cfg = kinematic_config();
  const GliderProcess process(cfg);
  ASSERT_TRUE(process.kinematic());
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double dt = 0.1;
  for (int trial = 0; trial < 50; ++trial) {
    const NavState x = random_state(rng);
    ProcessInput u;
    u.gyro_ok = trial % 2 == 0;  // with a gyro and (as on a real log) without
    u.gyro = 0.05 * Eigen::Vector3d(U(rng), U(rng), U(rng));
    DynamicsJacobian J;
    const Eigen::Vector3d vd = process.v_dot(x, u);
    EXPECT_EQ(vd, Eigen::Vector3d::Zero());
    process.jacobian(x, u, vd, J);
    NavState x0 = x;
    Covariance F;
    process.propagate(x0, u, dt, J, vd, &F);
    auto f = [&](const NavState& s) {
      NavState y = s;
      process.propagate(y, u, dt, J, process.v_dot(s, u), nullptr);
      return y;
    };
    Covariance num;
    for (int i = 0; i < kN; ++i) {
      const double h = i < 3 ? 1e-3 : 1e-6;
      num.col(i) = (difference(f(inject(x, unit(i, h))), x0) - difference(f(inject(x, unit(i, -h))), x0)) / (2 * h);
    }
    EXPECT_LT((F - num).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << "\n" << (F - num);
  }
}

TEST(KinematicProcess, ConstructorsRefuseTheOtherProcessModel) {
  EstimatorConfig glider;
  EXPECT_THROW(Ekf{glider}, std::invalid_argument);
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path("uppglider"));
  EXPECT_THROW(Ekf(p, kinematic_config()), std::invalid_argument);
}

// A synthetic saw-tooth glide (as a Slocum's 4 s nav log gives it: attitude, depth, the flight
// model's through-water velocity, GPS only at the surface) through a uniform current. Pitch and
// speed change at a Slocum's rates (its pump and battery take ~20 s to reverse the glide).
TEST(KinematicEkf, LearnsTheCurrentAtTheSurfacingsAndNavigatesTheNextDive) {
  EstimatorConfig cfg = kinematic_config();
  cfg.kinematic_velocity_process_noise = 0.01;  // as tools/replay/slocum_replay.yaml
  cfg.surface_velocity_process_noise = 0.01;
  cfg.gyro_fault_rate_noise = 0.05;
  Ekf ekf(cfg);
  const Eigen::Vector2d current(0.05, -0.10);
  const double psi = 60 * kDeg, U_glide = 0.3, theta_glide = 25 * kDeg, alpha_glide = 3 * kDeg, dt = 4.0;
  const double pitch_rate = 2.5 * kDeg, accel = 0.015;  // per s
  std::mt19937_64 rng(24);
  std::normal_distribution<double> N(0.0, 1.0);
  double t = 0.0, depth = 0.0, pitch = 0.0, U = 0.0, dist = 0.0, surfaced_at = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  std::vector<double> errors, distances;
  bool was_under = false;
  // 4 cycles: 120 s at the surface (a fix every 12 s), a yo to 30 m and back.
  for (int cycle = 0; cycle < 4; ++cycle) {
    for (int phase = 0; phase < 3; ++phase) {  // 0 surface, 1 dive, 2 climb
      for (double tt = 0.0;; tt += dt) {
        if (phase == 0 && tt >= 120.0) break;
        if (phase == 1 && depth >= 30.0) break;
        if (phase == 2 && depth <= 0.0 && tt > 0.0) break;
        t += dt;
        const double pitch_target = phase == 0 ? 0.0 : (phase == 1 ? -theta_glide : theta_glide);
        const double U_target = phase == 0 ? 0.0 : U_glide;
        pitch += std::clamp(pitch_target - pitch, -pitch_rate * dt, pitch_rate * dt);
        U += std::clamp(U_target - U, -accel * dt, accel * dt);
        // Angle of attack: the path steeper than the pitch both ways (gamma = pitch + alpha).
        const double alpha = -alpha_glide * pitch / theta_glide;
        const double gamma = pitch + alpha;
        const Eigen::Vector3d v_body(U * std::cos(alpha), 0.0, -U * std::sin(alpha));
        depth = std::max(0.0, depth - U * std::sin(gamma) * dt);
        const double vh = U * std::cos(gamma);
        p += (vh * Eigen::Vector2d(std::cos(psi), std::sin(psi)) + current) * dt;
        dist += vh * dt;
        EstimatorInput in;
        in.utime = static_cast<std::int64_t>(t * 1e6);
        in.attitude_new = true;
        in.attitude.utime = in.utime;
        in.attitude.euler = Eigen::Vector3d(0.01 * N(rng), pitch + 0.01 * N(rng), psi + 0.02 * N(rng));
        in.attitude.sigma = Eigen::Vector3d(0.01, 0.01, 0.02);
        in.pressure_new = true;
        in.pressure.utime = in.utime;
        in.pressure.pressure = cfg.surface_pressure + depth * cfg.water_density * cfg.gravity;
        if (phase != 0) surfaced_at = t;
        // As the replay gives it: under water, and for the first 30 s after surfacing (the glide
        // stops; after that the hull's drift through the water is left free).
        if (phase != 0 || t - surfaced_at <= 30.0) {
          in.water_velocity_new = true;
          in.water_velocity.utime = in.utime;
          in.water_velocity.v_body = v_body + 0.01 * Eigen::Vector3d(N(rng), N(rng), N(rng));
          in.water_velocity.sigma = Eigen::Vector3d::Constant(phase != 0 ? 0.01 : 0.1);
        }
        if (phase == 0 && static_cast<int>(tt) % 12 == 0) {
          if (was_under) {  // the first fix after a dive: the estimate before it
            EstimatorInput before;
            before.utime = in.utime - 1;
            ekf.step(before);
            errors.push_back((ekf.estimate().position_ned.head<2>() - p).norm());
            distances.push_back(dist);
            was_under = false;
          }
          in.gps_new = true;
          in.gps.utime = in.utime;
          in.gps.north_east = p + 2.0 * Eigen::Vector2d(N(rng), N(rng));
          in.gps.horizontal_accuracy = 2.0;
          dist = 0.0;
        }
        ekf.step(in);
        ASSERT_TRUE(ekf.estimate().position_ned.allFinite());
        if (phase != 0) was_under = true;
      }
    }
  }
  ASSERT_EQ(errors.size(), 3u);
  // The current is learnt from the surface drift and the dives: the second surfacing ends closer
  // than the first, after two the current is known to 0.01 m/s (the simulation asks 0.02), and
  // the next dive ends within 5 % of its distance: one dive's 2 m fixes at both ends give the
  // current to ~0.005 m/s, 2.3 m over its 460 s, so 3 sigma is ~7 m (seeds 1, 2, 3, 5, 7, 24: 0.9-5.1 m; the 2 %
  // of the IMU simulation is not reached on a 4 s log with 2 m fixes). Without a current
  // estimate a dive would end |current| x 460 s = 51 m off.
  for (std::size_t k = 0; k < errors.size(); ++k)
    std::printf("surfacing %zu: %.2f m in %.1f m\n", k + 1, errors[k], distances[k]);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT((ekf.estimate().current_ne - current).norm(), 0.01) << ekf.estimate().current_ne.transpose();
  EXPECT_LT(errors[2], 0.05 * distances[2]) << errors[2] << " m in " << distances[2];
  EXPECT_EQ(ekf.health().skipped_updates, 0u);
  EXPECT_EQ(ekf.health().fault_bits & (1u << static_cast<int>(EstimatorSensor::kWaterVelocity)), 0u);
}

}  // namespace
}  // namespace glider::estimator::testing
