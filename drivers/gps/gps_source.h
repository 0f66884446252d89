#pragma once
// A GPS receiver as the runtime sees it: newest fixes, polled from the I/O side, never blocking.
// Backends: gpsd (gpsd_source.h, how Linux vehicles read GPS) and a simulated receiver for HIL
// (sim_gps_source.h). The estimator takes fixes in local north-east metres: firmware/ converts
// with model/geodesy.h (drivers/ does not include model/).
#include <cstdint>

namespace glider::drivers {

struct GpsFix {
  std::int64_t utime = 0;            // us, the Clock's base: time of the fix (gpsd: when received)
  double lat_deg = 0.0;              // WGS-84
  double lon_deg = 0.0;
  double velocity_north = 0.0;       // m/s over ground
  double velocity_east = 0.0;        // m/s
  bool velocity_valid = false;
  double horizontal_accuracy = 0.0;  // m, 1 sigma (the receiver's estimate; 0 when unknown)
  bool valid = false;                // a 2D or 3D fix
};

class GpsSource {
 public:
  virtual ~GpsSource() = default;
  // Takes what the receiver has sent since the last call. Returns true and fills `fix` when a new
  // fix (valid or a report of no fix) arrived. Never blocks, never throws.
  virtual bool poll(GpsFix& fix) = 0;
  // Whether the source is delivering (gpsd connection up; simulated: always).
  virtual bool connected() const = 0;
};

}  // namespace glider::drivers
