// A receiver's fix becomes a measurement in the mission's local plane; without a mission origin
// the first valid fix is the origin. Checked against the WGS-84 meridian arc (one minute of
// latitude at 45 deg is 1852.2 m) and an invalid fix giving no measurement.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/io/gps_input.h"

namespace glider::firmware {
namespace {

drivers::GpsFix fix(double lat, double lon) {
  drivers::GpsFix f;
  f.utime = 5;
  f.lat_deg = lat;
  f.lon_deg = lon;
  f.valid = true;
  return f;
}

TEST(GpsInput, FixIsNorthEastOfTheMissionOrigin) {
  GpsInput g(model::GeoOrigin{45.0, 10.0});
  estimator::GpsMeasurement m;
  ASSERT_TRUE(g.to_measurement(fix(45.0 + 1.0 / 60.0, 10.0), m));
  // WGS-84 meridional radius at 45 deg: 6367382 m; one arc minute = 1852.2 m.
  EXPECT_NEAR(m.north_east.x(), 1852.2, 0.5);
  EXPECT_NEAR(m.north_east.y(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.horizontal_accuracy, 5.0);  // none given: the consumer-grade default
  EXPECT_EQ(m.utime, 5);
}

TEST(GpsInput, WithoutAnOriginTheFirstFixIsTheOrigin) {
  GpsInput g;
  estimator::GpsMeasurement m;
  ASSERT_TRUE(g.to_measurement(fix(-33.9, 151.2), m));
  EXPECT_NEAR(m.north_east.norm(), 0.0, 1e-9);
  ASSERT_TRUE(g.has_origin());
  ASSERT_TRUE(g.to_measurement(fix(-33.9, 151.2 + 0.001), m));
  EXPECT_GT(m.north_east.y(), 90.0);  // 0.001 deg of longitude at 34 S: 92.4 m east
  EXPECT_LT(m.north_east.y(), 95.0);
}

TEST(GpsInput, InvalidOrImpossibleFixesGiveNoMeasurement) {
  GpsInput g;
  estimator::GpsMeasurement m;
  drivers::GpsFix f = fix(10.0, 10.0);
  f.valid = false;
  EXPECT_FALSE(g.to_measurement(f, m));
  EXPECT_FALSE(g.to_measurement(fix(std::numeric_limits<double>::quiet_NaN(), 0.0), m));
  EXPECT_FALSE(g.to_measurement(fix(95.0, 0.0), m));
  EXPECT_FALSE(g.has_origin());  // a bad fix never becomes the origin
}

}  // namespace
}  // namespace glider::firmware
