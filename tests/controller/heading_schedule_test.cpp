// The heading law's gain schedule (docs/simulation.md, the climb turn reversal): in a steady dive
// the UPPGlider turns with the rudder, in a steady climb against it. The heading controller with
// the scheduled sign turns the vehicle onto a new heading in both; with the dive's sign in a climb
// it turns the vehicle away (the schedule is what makes the climb work).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "closed_loop.h"
#include "controller/control_laws.h"
#include "model/plant.h"
#include "model/steady_glide.h"

namespace glider::controller {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct TurnResult {
  double final_error = 0.0;  // rad, at the end
  double max_error = 0.0;    // rad, over the run
  double late_rms = 0.0;     // rad, over the last third
};

// Holds the glide's controls, steps the heading target by `step` and runs HeadingControl with the
// turn rate per rudder angle `b` for `duration` s (plant RK4 0.02 s, controller 10 Hz).
TurnResult turn(const model::VehicleParams& p, const GlideSetpoint& g, double b, double step, double duration) {
  model::Environment env;
  env.set_density(p.nominal_density);
  env.set_free_surface(false);  // long straight glides: the depth does not matter
  model::IntegratorSettings settings;
  settings.dt_max = 0.02;
  settings.max_speed = 0.8;
  model::Plant plant(p, env, settings);
  const model::SteadyGlide sg = model::solve_steady_glide_for_buoyancy(p, g.xi, std::abs(g.m0));
  plant.set_state(model::steady_glide_state(p, sg, {0.0, 0.0, 500.0}, 0.0));
  HeadingControl hc(p);
  model::ActuatorCommands cmd{g.r_p1, g.m_b, 0.0};
  TurnResult r;
  double late2 = 0.0;
  int late_n = 0;
  for (int k = 0; plant.time() < duration; ++k) {
    const model::State& s = plant.state();
    const Eigen::Vector3d e = model::euler_from_quaternion(s.attitude);
    const double psi_dot = (s.omega.y() * std::sin(e.x()) + s.omega.z() * std::cos(e.x())) / std::cos(e.y());
    cmd.delta_r = hc.step(step, e.z(), psi_dot, b, 0.1);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(plant.step(0.02, cmd), model::StepStatus::kOk);
    const double err = std::abs(sim::wrap(model::euler_from_quaternion(plant.state().attitude).z() - step));
    r.max_error = std::max(r.max_error, err);
    r.final_error = err;
    if (plant.time() > duration * 2.0 / 3.0) {
      late2 += err * err;
      ++late_n;
    }
  }
  r.late_rms = std::sqrt(late2 / std::max(late_n, 1));
  std::printf("xi %.0f deg, b %.4f 1/s, step %.0f deg: final error %.2f deg, max %.1f deg, last third rms %.2f deg\n",
              g.xi / kDeg, b, step / kDeg, r.final_error / kDeg, r.max_error / kDeg, r.late_rms / kDeg);
  return r;
}

class HeadingSchedule : public ::testing::Test {
 protected:
  void SetUp() override {
    p_ = sim::vehicle("uppglider");
    mission_ = load_mission_file(sim::mission_path("survey_100m"), p_);
  }
  model::VehicleParams p_;
  Mission mission_;
};

TEST_F(HeadingSchedule, TheScheduledSignFlipsBetweenDiveAndClimb) {
  const Leg& l = mission_.legs[0];
  EXPECT_GT(l.dive.turn_rate_per_rudder, 0.0);
  EXPECT_LT(l.climb.turn_rate_per_rudder, 0.0);
  // The size is scheduled too: the climb's bank turn is weaker than the dive's rudder turn.
  EXPECT_LT(std::abs(l.climb.turn_rate_per_rudder), std::abs(l.dive.turn_rate_per_rudder));
}

TEST_F(HeadingSchedule, DiveTurnsOntoAStarboardAndAPortHeading) {
  const GlideSetpoint& g = mission_.legs[0].dive;
  for (double step : {20.0 * kDeg, -20.0 * kDeg}) {
    const TurnResult r = turn(p_, g, g.turn_rate_per_rudder, step, 600.0);
    EXPECT_LT(r.final_error, 2.0 * kDeg) << step;
    EXPECT_LT(r.late_rms, 2.0 * kDeg) << step;
    EXPECT_LT(r.max_error, 21.0 * kDeg) << step;  // it never turned away first
  }
}

TEST_F(HeadingSchedule, ClimbTurnsOntoAStarboardAndAPortHeading) {
  const GlideSetpoint& g = mission_.legs[0].climb;
  for (double step : {20.0 * kDeg, -20.0 * kDeg}) {
    const TurnResult r = turn(p_, g, g.turn_rate_per_rudder, step, 1200.0);
    EXPECT_LT(r.final_error, 3.0 * kDeg) << step;
    EXPECT_LT(r.late_rms, 3.0 * kDeg) << step;
  }
}

TEST_F(HeadingSchedule, TheDiveSignInAClimbTurnsTheWrongWay) {
  const GlideSetpoint& g = mission_.legs[0].climb;
  const TurnResult r = turn(p_, g, std::abs(g.turn_rate_per_rudder), 20.0 * kDeg, 1200.0);
  EXPECT_GT(r.max_error, 40.0 * kDeg);  // turned away from the target
}

}  // namespace
}  // namespace glider::controller
