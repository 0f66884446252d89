// The estimator harness's flight (no filter): started afloat at rest, ROGUE's fixed steady-glide
// trims sink it level and stalled, since its glides' pitch is carried by the flow (+-0.6 mm of
// moving mass for +-16.9 deg); the autopilot's pitch loop (FlightConfig::pitch_loop) pitches it
// over and it glides (from 60 s on, when the loop's feedback starts, as the autopilot's does).
// Measured against the steady glide's own path: 100 m down at 25 deg is 100 / tan(25 deg) = 214 m
// of horizontal run through the water.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {
namespace {

struct Dive {
  double run = 0.0;          // m horizontal, start of the dive to the bottom
  double min_pitch = 0.0;    // rad, the most nose-down pitch of the dive
  double end_pitch = 0.0;    // rad, at the bottom
  double end_path = 0.0;     // rad, the glide path angle there (through the water)
  double steady_pitch = 0.0; // rad, the steady glide's (model/steady_glide.h)
  double steady_path = 0.0;  // rad
};

Dive first_dive(const std::string& vehicle, bool pitch_loop) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path(vehicle));
  FlightConfig fc;
  fc.start_afloat = true;
  fc.pitch_loop = pitch_loop;
  fc.current.setZero();  // the run through the water is the run over ground
  fc.yos = 1;
  fc.bottom = 100.0;
  SawtoothFlight f(p, fc);
  Dive d;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  bool diving = false;
  while (f.step() && f.time() < 3600.0) {
    if (!diving && f.phase() == Phase::kDive) {
      diving = true;
      start = f.position().head<2>();
    }
    if (diving && f.phase() == Phase::kDive)
      d.min_pitch = std::min(d.min_pitch, model::euler_from_quaternion(f.plant().state().attitude).y());
    if (diving && f.phase() != Phase::kDive) break;
  }
  EXPECT_TRUE(diving);
  d.run = (f.position().head<2>() - start).norm();
  const model::State& x = f.plant().state();
  const Eigen::Vector3d v_ned = x.attitude * x.v;
  d.end_pitch = model::euler_from_quaternion(x.attitude).y();
  d.end_path = -std::atan2(v_ned.z(), v_ned.head<2>().norm());
  d.steady_pitch = f.dive().theta;
  d.steady_path = f.dive().xi;
  std::printf("%s, %s: first dive to %.0f m runs %.1f m (steady glide: %.1f m), pitch down to %.1f deg, at the "
              "bottom pitch %.2f deg and path %.2f deg (steady glide %.2f, %.2f)\n",
              vehicle.c_str(), pitch_loop ? "pitch loop" : "fixed trims", fc.bottom, d.run,
              fc.bottom / std::tan(fc.xi), d.min_pitch / kDeg, d.end_pitch / kDeg, d.end_path / kDeg,
              d.steady_pitch / kDeg, d.steady_path / kDeg);
  return d;
}

const double kSteadyRun = 100.0 / std::tan(FlightConfig{}.xi);

TEST(FlightHarness, RoguesFixedTrimsSinkItStalledFromRestAfloat) {
  const Dive d = first_dive("rogue", false);
  EXPECT_LT(d.run, 0.3 * kSteadyRun) << "run " << d.run << " m";
  EXPECT_GT(d.min_pitch, -3.0 * kDeg);  // it stays level
}

TEST(FlightHarness, ThePitchLoopPitchesRogueOverAndItGlides) {
  const Dive d = first_dive("rogue", true);
  EXPECT_GT(d.run, 0.7 * kSteadyRun) << "run " << d.run << " m";
  // By the bottom the loop has brought it onto the steady glide, the equilibrium of eq. 1-11
  // that the steady-glide solver finds for this buoyancy and glide angle (to PitchControl's 0.5 deg
  // deadband, and as much again).
  EXPECT_NEAR(d.end_pitch, d.steady_pitch, 1.0 * kDeg);
  EXPECT_NEAR(d.end_path, d.steady_path, 1.0 * kDeg);
}

TEST(FlightHarness, TheUppgliderGlidesFromRestEitherWay) {
  for (bool loop : {false, true}) {
    const Dive d = first_dive("uppglider", loop);
    EXPECT_GT(d.run, 0.7 * kSteadyRun) << (loop ? "pitch loop" : "fixed trims") << ": run " << d.run << " m";
    EXPECT_NEAR(d.end_pitch, d.steady_pitch, 1.0 * kDeg);
    EXPECT_NEAR(d.end_path, d.steady_path, 1.0 * kDeg);
  }
}

}  // namespace
}  // namespace glider::estimator::testing
