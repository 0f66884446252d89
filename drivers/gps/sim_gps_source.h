#pragma once
// A simulated receiver for HIL: fed the truth (lat, lon, velocity, whether the antenna is out of
// the water), it gives fixes at a fixed rate with white position and velocity noise, after a
// latency, and none while the antenna is under water. Seeded, deterministic with a ManualClock.
#include <cstdint>
#include <random>

#include "drivers/clock.h"
#include "drivers/gps/gps_source.h"

namespace glider::drivers {

struct SimGpsConfig {
  double rate_hz = 1.0;
  double position_sigma = 3.0;    // m, each axis
  double velocity_sigma = 0.05;   // m/s, each axis
  std::int64_t latency_us = 100000;
  std::int64_t acquire_us = 0;    // time after the antenna comes out before the first fix
  std::uint64_t seed = 1;
};

class SimGpsSource final : public GpsSource {
 public:
  SimGpsSource(Clock& clock, SimGpsConfig config = {});
  void set_truth(double lat_deg, double lon_deg, double v_north, double v_east, bool antenna_out);
  bool poll(GpsFix& fix) override;
  bool connected() const override { return true; }

 private:
  Clock& clock_;
  SimGpsConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  double lat_ = 0.0, lon_ = 0.0, vn_ = 0.0, ve_ = 0.0;
  bool out_ = false;
  std::int64_t out_since_ = 0;
  std::int64_t next_fix_ = 0;
  // One fix in flight (taken, not yet delivered).
  bool pending_ = false;
  GpsFix pending_fix_;
  std::int64_t deliver_at_ = 0;
};

}  // namespace glider::drivers
