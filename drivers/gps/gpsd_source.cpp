#include "drivers/gps/gpsd_source.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#ifdef GLIDER_HAVE_LIBGPS
#include <gps.h>
#endif

namespace glider::drivers {

#ifdef GLIDER_HAVE_LIBGPS
struct GpsdSource::Impl {
  gps_data_t data{};
};

bool GpsdSource::available() { return true; }

GpsdSource::GpsdSource(Clock& clock, GpsdConfig config)
    : clock_(clock), config_(std::move(config)), impl_(std::make_unique<Impl>()) {
  if (gps_open(config_.host.c_str(), config_.port.c_str(), &impl_->data) != 0)
    throw std::runtime_error("gpsd: cannot connect to " + config_.host + ":" + config_.port + " (" +
                             gps_errstr(errno) +
                             "); is gpsd installed (Debian: gpsd) and running with the receiver, e.g. "
                             "'gpsd -N /dev/ttyUSB0'?");
  gps_stream(&impl_->data, WATCH_ENABLE | WATCH_JSON, nullptr);
  connected_ = true;
}

GpsdSource::~GpsdSource() {
  if (connected_) {
    gps_stream(&impl_->data, WATCH_DISABLE, nullptr);
    gps_close(&impl_->data);
  }
}

bool GpsdSource::poll(GpsFix& fix) {
  if (!connected_) return false;
  bool got = false;
  // Drain what is waiting (timeout 0: never blocks).
  for (int i = 0; i < 16 && gps_waiting(&impl_->data, 0); ++i) {
    if (gps_read(&impl_->data, nullptr, 0) < 0) {
      connected_ = false;
      return got;
    }
    const gps_data_t& d = impl_->data;
    if (!(d.set & (LATLON_SET | MODE_SET))) continue;
    const gps_fix_t& f = d.fix;
    GpsFix out;
    out.utime = clock_.now_us();
    out.valid = f.mode >= MODE_2D && std::isfinite(f.latitude) && std::isfinite(f.longitude);
    out.lat_deg = f.latitude;
    out.lon_deg = f.longitude;
    if (std::isfinite(f.speed) && std::isfinite(f.track)) {
      const double track = f.track * M_PI / 180.0;
      out.velocity_north = f.speed * std::cos(track);
      out.velocity_east = f.speed * std::sin(track);
      out.velocity_valid = true;
    }
    // gpsd's eph is a 2D error estimate of unspecified confidence; epx, epy are 1-sigma-like.
    if (std::isfinite(f.epx) && std::isfinite(f.epy)) out.horizontal_accuracy = std::hypot(f.epx, f.epy) / std::sqrt(2.0);
    else if (std::isfinite(f.eph)) out.horizontal_accuracy = f.eph;
    fix = out;
    got = true;
  }
  return got;
}
#else
struct GpsdSource::Impl {};
bool GpsdSource::available() { return false; }
GpsdSource::GpsdSource(Clock& clock, GpsdConfig config) : clock_(clock), config_(std::move(config)) {
  throw std::runtime_error("gpsd: this build has no libgps (install Debian libgps-dev and reconfigure)");
}
GpsdSource::~GpsdSource() = default;
bool GpsdSource::poll(GpsFix&) { return false; }
#endif

}  // namespace glider::drivers
