// glider-ident coefficients follows hydro.rate_damping_frame: body-frame runs with rotation rates at
// an angle are taken back to the flow frame the way the model builds them (whole rotation for
// flow, damping about the body axes for body); each recovers Table 4 exactly from noise-free runs
// made in its own frame, and the other frame's fit does not.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model/identification/cfd_synthesis.h"
#include "model/identification/coefficient_fit.h"

namespace gi = glider::model::identification;
namespace gm = glider::model;

namespace {

gm::HydroCoefficients table4(gm::RateDampingFrame frame) {
  gm::HydroCoefficients k;
  k.K_D0 = 5.04, k.K_D = -4.2863, k.K_beta = -42.3403, k.K_L0 = 0.7, k.K_alpha = 95.3556, k.K_MR = -16.7381;
  k.K_p = -174.3244, k.K_M0 = 0.392, k.K_M = -40.2293, k.K_q = -117.804, k.K_MY = 20.794, k.K_r = -41.2834;
  k.K_SF_delta = -7.622, k.K_N_delta = 4.34454;
  k.drag_coefficient_floor = -1e9;
  k.rate_damping_frame = frame;
  return k;
}

double worst_damping_error(const gi::CoefficientFit& fit, const gm::HydroCoefficients& k) {
  double worst = 0.0;
  for (const auto& eq : fit.equations)
    for (const auto& c : eq.coefficients) {
      const double truth = c.name == "K_p" ? k.K_p : c.name == "K_q" ? k.K_q : c.name == "K_r" ? k.K_r : NAN;
      if (std::isfinite(truth)) worst = std::max(worst, std::abs(c.value / truth - 1.0));
    }
  return worst;
}

TEST(IdentCoefficientsFrame, EachFrameRecoversItsOwnCampaign) {
  for (auto frame : {gm::RateDampingFrame::kFlow, gm::RateDampingFrame::kBody}) {
    const gm::HydroCoefficients k = table4(frame);
    gi::CampaignOptions o;
    o.noise = 0.0;
    o.frame = gi::ForceFrame::kBody;
    const gi::RunsTable runs = gi::synthesize_campaign(k, o);
    gi::FitOptions same;
    same.rate_damping_frame = frame;
    const gi::CoefficientFit fit = gi::fit_hydro_coefficients(runs, same);
    EXPECT_EQ(fit.coefficients.rate_damping_frame, frame);
    EXPECT_LT(worst_damping_error(fit, k), 1e-9);
    gi::FitOptions other;
    other.rate_damping_frame = frame == gm::RateDampingFrame::kFlow ? gm::RateDampingFrame::kBody : gm::RateDampingFrame::kFlow;
    // The rate runs at 10 deg make the two frames differ by (1 - cos 10 deg) and sin 10 deg terms.
    EXPECT_GT(worst_damping_error(gi::fit_hydro_coefficients(runs, other), k), 1e-4);
  }
}

}  // namespace
