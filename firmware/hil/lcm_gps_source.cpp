#include "firmware/hil/lcm_gps_source.h"

#include <cmath>
#include <stdexcept>

#include "firmware/hil/lcm_bridge.h"

namespace glider::firmware {

LcmGpsSource::LcmGpsSource(drivers::Clock& clock, const std::string& lcm_url) : clock_(clock), lcm_(lcm_url) {
  if (!lcm_.good()) throw std::runtime_error("external plant: LCM cannot open " + lcm_url);
  lcm_.subscribe(hil_bridge::kGps, &LcmGpsSource::on_fix, this);
}

void LcmGpsSource::on_fix(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::gps_t* m) {
  // What a receiver could not report is no fix (gpsd gives NaN for unknown fields).
  const bool finite = std::isfinite(m->latitude_deg) && std::isfinite(m->longitude_deg) &&
                      std::abs(m->latitude_deg) <= 90.0 && std::abs(m->longitude_deg) <= 180.0;
  fix_ = {};
  fix_.utime = clock_.now_us();
  fix_.lat_deg = m->latitude_deg;
  fix_.lon_deg = m->longitude_deg;
  fix_.velocity_north = m->velocity_ne[0];
  fix_.velocity_east = m->velocity_ne[1];
  fix_.velocity_valid = std::isfinite(m->velocity_ne[0]) && std::isfinite(m->velocity_ne[1]);
  fix_.horizontal_accuracy = std::isfinite(m->accuracy) && m->accuracy > 0.0 ? m->accuracy : 0.0;
  fix_.valid = m->valid && finite;
  have_ = true;
}

bool LcmGpsSource::poll(drivers::GpsFix& fix) {
  for (int i = 0; i < 16 && lcm_.handleTimeout(0) > 0; ++i) {
  }
  if (!have_) return false;
  fix = fix_;
  have_ = false;
  return true;
}

}  // namespace glider::firmware
