// The paper's Section 5 open-loop run (tools/scenarios/paper_open_loop.yaml) on the UPPGlider of
// model/vehicles/uppglider.yaml shows what the paper reports for its Figures 6-8: roll practically
// unchanged, yaw obeying the programmed rudder, pitch alternating with the 30 s switching of the
// moving mass and ballast, about 250 m travelled in x after 500 s; and the vehicle stays in water.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "model/state.h"
#include "model/vehicle_params.h"
#include "runner.h"
#include "scenario.h"

namespace glider::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Sample {
  double t, x, z, phi, theta, psi, m_b;
};

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string root = GLIDER_SOURCE_DIR;
    params_ = new model::VehicleParams(model::load_vehicle_file(root + "/model/vehicles/uppglider.yaml"));
    const Scenario sc = load_scenario_file(root + "/tools/scenarios/paper_open_loop.yaml");
    model::Plant plant = make_plant(*params_, sc);
    samples_ = new std::vector<Sample>();
    double psi_prev = 0.0, turns = 0.0;
    summary_ = run_scenario(plant, sc, [&](double t, const model::Plant& p) {
      const model::State& s = p.state();
      const Eigen::Vector3d e = model::euler_from_quaternion(s.attitude);
      // Unwrapped heading: the yaw is followed through +-180 deg.
      const double jump = std::remainder(e(2) - psi_prev, 2.0 * 3.14159265358979323846);
      turns += jump;
      psi_prev = e(2);
      samples_->push_back({t, s.position.x(), s.position.z(), e(0), e(1), turns, s.m_b});
    });
  }
  static void TearDownTestSuite() {
    delete samples_;
    delete params_;
  }
  static double yaw_at(double t) {
    const auto it = std::lower_bound(samples_->begin(), samples_->end(), t,
                                     [](const Sample& s, double tt) { return s.t < tt; });
    return it->psi;
  }
  static model::VehicleParams* params_;
  static std::vector<Sample>* samples_;
  static RunSummary summary_;
};

model::VehicleParams* PaperScenario::params_ = nullptr;
std::vector<Sample>* PaperScenario::samples_ = nullptr;
RunSummary PaperScenario::summary_;

TEST_F(PaperScenario, RunsToTheEnd) {
  EXPECT_EQ(summary_.status, model::StepStatus::kOk);
  EXPECT_NEAR(summary_.duration, 500.0, 1e-9);
}

// "the roll angle practically remains unchanged": under 10 deg.
TEST_F(PaperScenario, RollStaysSmall) { EXPECT_LT(summary_.max_abs_roll, 10.0 * kDeg); }

// "the yaw angle obeys the programmed rotation": it turns to starboard under +20 deg of rudder
// (50-210 s), back to port under -20 deg (210-410 s), by at least 10 deg each way, and holds
// (within a few degrees) once the rudder is centred.
TEST_F(PaperScenario, YawFollowsTheRudder) {
  const double starboard = yaw_at(210.0) - yaw_at(50.0);
  const double port = yaw_at(410.0) - yaw_at(210.0);
  EXPECT_GT(starboard, 10.0 * kDeg);
  EXPECT_LT(port, -10.0 * kDeg);
  EXPECT_NEAR(yaw_at(50.0), 0.0, 1e-9);  // nothing turns it before the rudder moves
  EXPECT_LT(std::abs(yaw_at(500.0) - yaw_at(420.0)), 5.0 * kDeg);
}

// "the pitch ... semiperiodic ... due to the change of the moving mass and m_b every 30 s": nose
// down while heavy (mass forward), nose up while light, most of the time after the first switch.
TEST_F(PaperScenario, PitchAlternatesWithTheSwitching) {
  int agree = 0, n = 0;
  for (const Sample& s : *samples_) {
    if (s.t < 30.0) continue;
    ++n;
    agree += (s.m_b > 0.0) == (s.theta < 0.0);
  }
  ASSERT_GT(n, 0);
  EXPECT_GT(static_cast<double>(agree) / n, 0.7);
}

// "travels a slightly longer distance on the shaft 250 m X ... 500 s": we ask for 250 m +-20 %.
TEST_F(PaperScenario, TravelsAboutTwoHundredFiftyMetresInX) {
  EXPECT_GT(summary_.final_position.x(), 200.0);
  EXPECT_LT(summary_.final_position.x(), 300.0);
}

// The hull never breaks the surface: the CB stays deeper than a hull radius.
TEST_F(PaperScenario, StaysInTheWater) { EXPECT_GT(summary_.min_depth, 0.5 * params_->hull_diameter); }

}  // namespace
}  // namespace glider::sim
