// The simulated GPS receiver: fixes at its rate only while the antenna is out, after its latency,
// with the configured noise (sample statistics), deterministic per seed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/clock.h"
#include "drivers/gps/sim_gps_source.h"

namespace glider::drivers {
namespace {

struct GpsRun {
  std::vector<GpsFix> fixes;
};

GpsRun fly(std::uint64_t seed, double seconds, bool out_second_half_only) {
  ManualClock clock(0);
  SimGpsConfig c;
  c.seed = seed;
  SimGpsSource gps(clock, c);
  GpsRun r;
  for (std::int64_t t = 0; t < static_cast<std::int64_t>(seconds * 1e6); t += 20000) {
    clock.set_us(t);
    const bool out = !out_second_half_only || t > static_cast<std::int64_t>(seconds * 0.5e6);
    gps.set_truth(59.0, 18.0, 0.1, -0.2, out);
    GpsFix f;
    if (gps.poll(f)) r.fixes.push_back(f);
  }
  return r;
}

TEST(SimGps, RateLatencyAndNoFixUnderWater) {
  const GpsRun r = fly(1, 200.0, true);
  ASSERT_FALSE(r.fixes.empty());
  EXPECT_GT(r.fixes.front().utime, 100000000);  // none while the antenna was under water
  EXPECT_NEAR(static_cast<double>(r.fixes.size()), 100.0, 2.0);  // 1 Hz over 100 s
  for (std::size_t i = 1; i < r.fixes.size(); ++i) EXPECT_EQ(r.fixes[i].utime - r.fixes[i - 1].utime, 1000000);
}

TEST(SimGps, NoiseHasTheConfiguredSigma) {
  const GpsRun r = fly(2, 2000.0, false);
  ASSERT_GT(r.fixes.size(), 1500u);
  double sn = 0, se = 0, svn = 0;
  const double m_per_deg = 6378137.0 * M_PI / 180.0;
  for (const GpsFix& f : r.fixes) {
    const double dn = (f.lat_deg - 59.0) * m_per_deg, de = (f.lon_deg - 18.0) * m_per_deg * std::cos(59.0 * M_PI / 180);
    sn += dn * dn;
    se += de * de;
    svn += (f.velocity_north - 0.1) * (f.velocity_north - 0.1);
    EXPECT_TRUE(f.valid);
  }
  const double n = static_cast<double>(r.fixes.size());
  // sigma of a sample sigma ~ sigma / sqrt(2 n): 5 % is > 2.5 of those.
  EXPECT_NEAR(std::sqrt(sn / n), 3.0, 0.15);
  EXPECT_NEAR(std::sqrt(se / n), 3.0, 0.15);
  EXPECT_NEAR(std::sqrt(svn / n), 0.05, 0.0025);
}

TEST(SimGps, SameSeedSameFixes) {
  const GpsRun a = fly(3, 100.0, false), b = fly(3, 100.0, false);
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  for (std::size_t i = 0; i < a.fixes.size(); ++i) {
    EXPECT_EQ(a.fixes[i].lat_deg, b.fixes[i].lat_deg);
    EXPECT_EQ(a.fixes[i].lon_deg, b.fixes[i].lon_deg);
  }
}

}  // namespace
}  // namespace glider::drivers
