#include "firmware/io/gps_input.h"

#include <cmath>

namespace glider::firmware {

bool GpsInput::to_measurement(const drivers::GpsFix& fix, estimator::GpsMeasurement& out) {
  if (!fix.valid || !std::isfinite(fix.lat_deg) || !std::isfinite(fix.lon_deg) || std::abs(fix.lat_deg) > 90.0 ||
      std::abs(fix.lon_deg) > 180.0)
    return false;
  if (!have_origin_) {
    origin_ = {fix.lat_deg, fix.lon_deg};
    have_origin_ = true;
  }
  out.utime = fix.utime;
  out.north_east = model::geodetic_to_local(origin_, fix.lat_deg, fix.lon_deg);
  out.velocity_ne = {fix.velocity_north, fix.velocity_east};
  out.velocity_valid = fix.velocity_valid && std::isfinite(fix.velocity_north) && std::isfinite(fix.velocity_east);
  // A receiver that gives no accuracy: a consumer-grade fix, 5 m (1 sigma).
  out.horizontal_accuracy = fix.horizontal_accuracy > 0.0 && std::isfinite(fix.horizontal_accuracy)
                                ? fix.horizontal_accuracy
                                : 5.0;
  out.valid = true;
  return true;
}

}  // namespace glider::firmware
