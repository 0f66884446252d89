// Scoring rules of the flight model (model/identification/flight_score.h): the depth window, the DVL
// quality rule (range and running-median spike rejection), dives and climbs apart.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/identification/flight_score.h"

namespace mi = glider::model::identification;

namespace {

// 100 s at 1 Hz: a dive to 40 m (pitch < 0) then a climb; DVL 0.30 m/s with spikes at 20 s (0.9)
// and 30 s (0.36), nothing logged at 50-59 s, and a zero (no lock) at 70 s.
void make(mi::FlightSeries& s, mi::FlightDerived& d) {
  for (int i = 0; i < 100; ++i) {
    s.time_s.push_back(i);
    const double z = i < 50 ? 0.8 * i : 0.8 * (99 - i);
    s.pressure_pa.push_back(z * 1025 * 9.81);
    s.pitch_rad.push_back(i < 50 ? -0.4 : 0.4);
    s.ballast_m3.push_back(0.0);
    s.density_kgm3.push_back(1025.0);
    double u = 0.30;
    if (i == 20) u = 0.9;
    if (i == 30) u = 0.36;
    if (i >= 50 && i < 60) u = mi::kNaN;
    if (i == 70) u = 0.0;
    s.speed_mps.push_back(u);
    d.depth_m.push_back(z);
    d.w_meas.push_back(i < 50 ? -0.8 : 0.8);
    d.cycle.push_back(z < 1.0 ? -1 : 0);
  }
}

TEST(FlightScore, DepthWindowAndDvlRule) {
  mi::FlightSeries s;
  mi::FlightDerived d;
  make(s, d);
  mi::ScoreRules r;
  r.min_depth_m = 10.0;
  r.max_depth_m = 30.0;
  const auto w = mi::depth_window_mask(d, {}, r);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(w[i] != 0, d.depth_m[i] >= 10.0 && d.depth_m[i] <= 30.0) << i;
  r.dvl_min_speed_mps = 0.05;
  r.dvl_max_speed_mps = 0.8;
  auto u = mi::dvl_quality_mask(s, w, r);
  EXPECT_EQ(u[20], 0);  // 0.9 m/s: above the range
  EXPECT_EQ(u[30], 1);  // 0.36 is in range
  EXPECT_EQ(u[70], 0);  // the zero of no lock
  r.dvl_median_window_s = 5.0;
  r.dvl_max_median_dev_mps = 0.05;
  r.dvl_max_speed_mps = 2.0;
  u = mi::dvl_quality_mask(s, w, r);
  EXPECT_EQ(u[20], 0);  // a spike against its +-5 s median
  EXPECT_EQ(u[30], 0);
  EXPECT_EQ(u[31], 1);
  for (int i = 0; i < 100; ++i) {
    if (u[i]) {
      EXPECT_TRUE(w[i]);
      EXPECT_TRUE(std::isfinite(s.speed_mps[i]));
    }
  }
}

TEST(FlightScore, DivesAndClimbsAreScoredApart) {
  mi::FlightSeries s;
  mi::FlightDerived d;
  make(s, d);
  // A model 1 cm/s too fast down and exact up: the dive rows carry the whole error.
  std::vector<double> w(100), U(100, 0.31);
  for (int i = 0; i < 100; ++i) w[i] = i < 50 ? -0.81 : 0.8;
  mi::ScoreRules r;
  r.dvl_max_speed_mps = 0.8;
  const mi::Scores sc = mi::score(s, d, w, U, {}, r);
  EXPECT_NEAR(sc.w_dives.rms, 0.01, 1e-12);
  EXPECT_NEAR(sc.w_dives.bias, -0.01, 1e-12);
  EXPECT_NEAR(sc.w_climbs.rms, 0.0, 1e-12);
  EXPECT_EQ(sc.w.n, sc.w_dives.n + sc.w_climbs.n);
  EXPECT_EQ(sc.U.n, sc.U_dives.n + sc.U_climbs.n);
  EXPECT_GT(sc.U_climbs.n, 0u);
}

}  // namespace
