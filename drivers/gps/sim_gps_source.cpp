#include "drivers/gps/sim_gps_source.h"

#include <cmath>

namespace glider::drivers {
namespace {
constexpr double kEarthRadius = 6378137.0;  // m, WGS-84 a: metres -> degrees for the noise only
}

SimGpsSource::SimGpsSource(Clock& clock, SimGpsConfig config) : clock_(clock), config_(config), rng_(config.seed) {}

void SimGpsSource::set_truth(double lat_deg, double lon_deg, double v_north, double v_east, bool antenna_out) {
  lat_ = lat_deg;
  lon_ = lon_deg;
  vn_ = v_north;
  ve_ = v_east;
  if (antenna_out && !out_) out_since_ = clock_.now_us();
  out_ = antenna_out;
}

bool SimGpsSource::poll(GpsFix& fix) {
  const std::int64_t now = clock_.now_us();
  const std::int64_t period = static_cast<std::int64_t>(std::llround(1e6 / config_.rate_hz));
  if (!pending_ && out_ && now >= next_fix_ && now - out_since_ >= config_.acquire_us) {
    GpsFix f;
    const double dn = config_.position_sigma * normal_(rng_), de = config_.position_sigma * normal_(rng_);
    f.lat_deg = lat_ + dn / kEarthRadius * 180.0 / M_PI;
    f.lon_deg = lon_ + de / (kEarthRadius * std::cos(lat_ * M_PI / 180.0)) * 180.0 / M_PI;
    f.velocity_north = vn_ + config_.velocity_sigma * normal_(rng_);
    f.velocity_east = ve_ + config_.velocity_sigma * normal_(rng_);
    f.velocity_valid = true;
    f.horizontal_accuracy = config_.position_sigma;
    f.valid = true;
    f.utime = now;
    pending_fix_ = f;
    pending_ = true;
    deliver_at_ = now + config_.latency_us;
    next_fix_ = now + period;
  }
  if (pending_ && now >= deliver_at_) {
    pending_ = false;
    fix = pending_fix_;
    return true;
  }
  return false;
}

}  // namespace glider::drivers
