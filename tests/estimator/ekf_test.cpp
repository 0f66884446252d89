// The filter's numerical and real-time properties: covariance symmetric and positive definite
// (Joseph form, also under a near-perfect measurement), no heap allocation in step(), bit-identical
// replay, samples fused at their own time (late within the horizon = on time; later = dropped),
// initialisation from the first samples, and configuration errors.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "estimator/ekf.h"
#include "estimator/estimator_config.h"
#include "tests/estimator/flight_harness.h"

namespace {
std::atomic<bool> g_count{false};
std::atomic<long> g_allocs{0};
}  // namespace

// The replacement pair is matched (new is malloc, delete is free); GCC's heuristic cannot see it
// (-Wmismatched-new-delete at -O1, e.g. the sanitizer build).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_count.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace glider::estimator::testing {
namespace {

model::VehicleParams upp() { return model::load_vehicle_file(vehicle_path("uppglider")); }

// Records every input of a flight so that runs can be replayed and altered.
std::vector<EstimatorInput> record(double seconds, std::uint64_t seed, FlightConfig fc = {}) {
  const model::VehicleParams p = upp();
  SawtoothFlight f(p, fc);
  ScriptedSensors s(seed);
  std::vector<EstimatorInput> out;
  EstimatorInput in;
  while (f.time() < seconds && s.tick(f, in)) out.push_back(in);
  return out;
}

TEST(Ekf, CovarianceStaysSymmetricAndPositiveDefinite) {
  const auto inputs = record(200.0, 3);
  Ekf ekf(upp(), EstimatorConfig{});
  double min_eig = 1e300;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    ekf.step(inputs[k]);
    if (!ekf.estimate().initialised || k % 50 != 0) continue;
    const Covariance& P = ekf.covariance();
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0) << "P not symmetric at tick " << k;
    Eigen::SelfAdjointEigenSolver<Covariance> es(P);
    min_eig = std::min(min_eig, es.eigenvalues().minCoeff());
  }
  EXPECT_GT(min_eig, 0.0);
}

TEST(Ekf, JosephFormKeepsCovariancePositiveUnderANearPerfectMeasurement) {
  // A depth noise of 1 um against a prior of metres: the textbook (I - K H) P loses positive
  // definiteness to rounding here; the Joseph form must not.
  EstimatorConfig cfg;
  cfg.depth_noise = 1e-6;
  cfg.depth_gate = 100.0;
  cfg.initial_depth_sigma = 10.0;
  cfg.min_sigma = 1e-9;
  const auto inputs = record(60.0, 4);
  Ekf ekf(upp(), cfg);
  for (const auto& in : inputs) {
    ekf.step(in);
    if (!ekf.estimate().initialised) continue;
    Eigen::SelfAdjointEigenSolver<Covariance> es(ekf.covariance());
    ASSERT_GT(es.eigenvalues().minCoeff(), -1e-15 * ekf.covariance().trace());
  }
  EXPECT_EQ(ekf.health().skipped_updates, 0u);
}

TEST(Ekf, StepDoesNotAllocate) {
  const auto inputs = record(150.0, 5);
  Ekf ekf(upp(), EstimatorConfig{});
  g_allocs = 0;
  for (const auto& in : inputs) {
    g_count = true;
    ekf.step(in);
    g_count = false;
  }
  EXPECT_TRUE(ekf.estimate().initialised);
  EXPECT_EQ(g_allocs.load(), 0);
}

bool same_bits(const Estimate& a, const Estimate& b) {
  return a.utime == b.utime && a.initialised == b.initialised &&
         std::memcmp(a.position_ned.data(), b.position_ned.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.attitude.coeffs().data(), b.attitude.coeffs().data(), sizeof(double) * 4) == 0 &&
         std::memcmp(a.velocity_body.data(), b.velocity_body.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.current_ne.data(), b.current_ne.data(), sizeof(double) * 2) == 0 &&
         std::memcmp(&a.buoyancy_offset, &b.buoyancy_offset, sizeof(double)) == 0 &&
         std::memcmp(a.covariance_diagonal.data(), b.covariance_diagonal.data(), sizeof(a.covariance_diagonal)) == 0;
}

TEST(Ekf, SameInputsGiveBitIdenticalOutputs) {
  const auto inputs = record(200.0, 6);
  Ekf a(upp(), EstimatorConfig{}), b(upp(), EstimatorConfig{});
  // b runs the flight once, is reset, then runs it again beside a.
  for (const auto& in : inputs) b.step(in);
  b.reset();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    a.step(inputs[k]);
    b.step(inputs[k]);
    ASSERT_TRUE(same_bits(a.estimate(), b.estimate())) << "tick " << k;
    ASSERT_EQ(a.health().healthy, b.health().healthy);
    ASSERT_EQ(std::memcmp(a.health().nis.data(), b.health().nis.data(), sizeof(a.health().nis)), 0);
  }
}

TEST(Ekf, LateSampleInsideTheHorizonIsFusedAtItsOwnTime) {
  // The same pressure samples, once on time and once handed over 100 ms (5 ticks) late: the
  // filter fuses both at their sample time, so the two runs agree bit for bit after the horizon.
  const auto inputs = record(120.0, 7);
  std::vector<EstimatorInput> late = inputs;
  // (The first 5 s on time in both, so that both initialise from the same samples.)
  for (auto& in : late)
    if (in.utime > 5000000) in.pressure_new = false;
  for (std::size_t k = 0; k + 5 < inputs.size(); ++k) {
    if (!inputs[k].pressure_new || inputs[k].utime <= 5000000) continue;
    late[k + 5].pressure_new = true;
    late[k + 5].pressure = inputs[k].pressure;
  }
  Ekf a(upp(), EstimatorConfig{}), b(upp(), EstimatorConfig{});
  int compared = 0;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    a.step(inputs[k]);
    b.step(late[k]);
    if (inputs[k].utime > 20000000 && b.estimate().initialised) {
      ASSERT_TRUE(same_bits(a.estimate(), b.estimate())) << "tick " << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  // (The one fix taken at the initialisation instant is late in both runs alike.)
  EXPECT_EQ(b.health().late_samples, a.health().late_samples);
  EXPECT_LE(b.health().late_samples, 1u);
}

TEST(Ekf, SampleOlderThanTheHorizonIsDroppedNotFusedAsNew) {
  const auto inputs = record(60.0, 8);
  Ekf ekf(upp(), EstimatorConfig{});
  for (std::size_t k = 0; k < inputs.size() / 2; ++k) ekf.step(inputs[k]);
  EstimatorInput in = inputs[inputs.size() / 2];
  in.pressure_new = true;
  in.pressure.utime = in.utime - 500000;  // 0.5 s old: behind the 0.2 s horizon
  in.pressure.pressure += 50000.0;        // 5 m: would move the depth if it were fused
  const std::uint32_t late_before = ekf.health().late_samples;
  ekf.step(in);
  for (std::size_t k = inputs.size() / 2 + 1; k < inputs.size() / 2 + 50; ++k) ekf.step(inputs[k]);
  EXPECT_EQ(ekf.health().late_samples, late_before + 1);
  EXPECT_EQ(ekf.health().rejected_bits & (1u << static_cast<int>(EstimatorSensor::kPressure)), 0u);
}

TEST(Ekf, InitialisesFromTheFirstSamples) {
  FlightConfig fc;
  fc.psi0 = 130.0 * kDeg;
  const model::VehicleParams p = upp();
  SawtoothFlight f(p, fc);
  ScriptedSensors s(9);
  Ekf ekf(p, EstimatorConfig{});
  EstimatorInput in;
  ASSERT_TRUE(s.tick(f, in));
  in.gps_new = false;
  ekf.step(in);
  ASSERT_TRUE(ekf.estimate().initialised);
  EXPECT_LT(attitude_error(ekf.estimate().attitude, f.plant().state().attitude), 3.0 * kDeg);
  EXPECT_NEAR(ekf.estimate().position_ned.z(), f.plant().state().position.z(), 0.01);
  EXPECT_EQ(ekf.estimate().position_ned.head<2>(), Eigen::Vector2d::Zero());  // no fix yet
  EXPECT_NEAR(std::sqrt(ekf.estimate().covariance_diagonal[0]), EstimatorConfig{}.initial_position_sigma, 1.0);
  EXPECT_EQ(ekf.estimate().n_states, Ekf::kStates);
}

TEST(Ekf, NotInitialisedWithoutPressure) {
  const auto inputs = record(5.0, 10);
  Ekf ekf(upp(), EstimatorConfig{});
  for (auto in : inputs) {
    in.pressure_new = false;
    ekf.step(in);
  }
  EXPECT_FALSE(ekf.estimate().initialised);
  EXPECT_FALSE(ekf.health().healthy);
}

TEST(EstimatorConfig, DefaultsValidateAndBadValuesNameTheField) {
  EXPECT_NO_THROW(EstimatorConfig{}.validate());
  EstimatorConfig c;
  c.depth_noise = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth_noise"), std::string::npos) << e.what();
  }
  c = EstimatorConfig{};
  c.soft_iron = Eigen::Matrix3d::Zero();
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_THROW(Ekf(upp(), c), std::invalid_argument);
}

std::string parse_error(const std::string& yaml) {
  try {
    parse_estimator_config(YAML::Load(yaml), "est.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorConfig, ParsesAMappingWithEveryKeyOptional) {
  const EstimatorConfig c = parse_estimator_config(YAML::Load(
      "depth_noise: 0.02\n"
      "gate_failures_for_fault: 4\n"
      "hard_iron: [1.0e-6, -2.0e-6, 0.5e-6]\n"
      "soft_iron: [1.1, 0, 0, 0, 0.9, 0, 0, 0, 1.0]\n"
      "density_profile: [[0, 1024.0], [50, 1026.0], [100, 1027.5]]\n"), "est.yaml");
  EXPECT_EQ(c.depth_noise, 0.02);
  EXPECT_EQ(c.gate_failures_for_fault, 4);
  EXPECT_EQ(c.hard_iron.y(), -2.0e-6);
  EXPECT_EQ(c.soft_iron(1, 1), 0.9);
  EXPECT_EQ(c.density_profile_size, 3);
  EXPECT_EQ(c.accel_noise, EstimatorConfig{}.accel_noise);
  EXPECT_NO_THROW(parse_estimator_config(YAML::Load("{}"), "est.yaml"));
}

TEST(EstimatorConfig, RefusesUnknownDuplicateAndOutOfRangeKeysWithFileAndLine) {
  EXPECT_EQ(parse_error("depth_noise: 0.02\nfoo: 1\n"), "est.yaml:2: foo: unknown key");
  EXPECT_EQ(parse_error("depth_noise: 0.02\ndepth_noise: 0.03\n"), "est.yaml:2: depth_noise: duplicate key");
  EXPECT_NE(parse_error("\n\ndepth_gate: 0.5\n").find("est.yaml:3: depth_gate: 0.5 out of range"), std::string::npos);
  EXPECT_NE(parse_error("depth_noise: abc\n").find("est.yaml:1: depth_noise: expected a number"), std::string::npos);
  EXPECT_NE(parse_error("hard_iron: [1, 2]\n").find("est.yaml:1: hard_iron:"), std::string::npos);
  EXPECT_NE(parse_error("density_profile: [[10, 1025], [5, 1026]]\n").find("depths must increase"), std::string::npos);
  EXPECT_NE(parse_error("- 1\n- 2\n").find("expected a mapping"), std::string::npos);
  EXPECT_EQ(parse_error("stall_inertial: yes\n"), "est.yaml:1: stall_inertial: expected true or false, got 'yes'");
  EXPECT_NE(parse_error("inertial_max_accel: 0\n").find("est.yaml:1: inertial_max_accel: 0 out of range"), std::string::npos);
  EXPECT_NE(parse_error("inertial_max_time: -1\n").find("est.yaml:1: inertial_max_time: -1 out of range"), std::string::npos);
  EXPECT_EQ(parse_estimator_config(YAML::Load("inertial_max_time: 3\n"), "est.yaml").inertial_max_time, 3.0);
  EXPECT_NE(parse_error("gps_reset_after: 0.5\n").find("est.yaml:1: gps_reset_after: 0.5 out of range"), std::string::npos);
  EXPECT_EQ(parse_estimator_config(YAML::Load("gps_reset_after: 600\n"), "est.yaml").gps_reset_after, 600.0);
  EXPECT_NE(parse_error("reinit_after: 0\n").find("est.yaml:1: reinit_after: 0 out of range"), std::string::npos);
  EXPECT_NE(parse_error("reinit_fix_age: 0\n").find("est.yaml:1: reinit_fix_age: 0 out of range"), std::string::npos);
  EXPECT_EQ(parse_estimator_config(YAML::Load("reinit_fix_age: 30\n"), "est.yaml").reinit_fix_age, 30.0);
  EXPECT_NE(parse_error("still_moving_mass_rate: 2\n").find("est.yaml:1: still_moving_mass_rate: 2 out of range"),
            std::string::npos);
  EXPECT_NE(parse_error("still_ballast_rate: -1\n").find("est.yaml:1: still_ballast_rate: -1 out of range"),
            std::string::npos);
  EXPECT_EQ(parse_estimator_config(YAML::Load("still_ballast_rate: 1e-3\n"), "est.yaml").still_ballast_rate, 1e-3);
  EXPECT_FALSE(parse_estimator_config(YAML::Load("stall_inertial: false\n"), "est.yaml").stall_inertial);
  EXPECT_TRUE(EstimatorConfig{}.stall_inertial);
}

TEST(EstimatorConfig, DepthFromPressureInvertsTheProfile) {
  EstimatorConfig c;
  c.density_profile_size = 3;
  c.density_profile[0] = {0.0, 1024.0};
  c.density_profile[1] = {50.0, 1026.0};
  c.density_profile[2] = {100.0, 1028.0};
  model::Environment env;
  env.set_density_profile({{0.0, 1024.0}, {50.0, 1026.0}, {100.0, 1028.0}});
  env.set_gravity(c.gravity);
  for (double z : {0.0, 1.0, 30.0, 50.0, 77.0, 150.0}) EXPECT_NEAR(c.depth_from_pressure(env.pressure(z)), z, 1e-3);
  EXPECT_NEAR(EstimatorConfig{}.depth_from_pressure(101325.0 + 1025.0 * 9.80665 * 10.0), 10.0, 1e-12);
}

}  // namespace
}  // namespace glider::estimator::testing
