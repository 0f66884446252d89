#pragma once
// A GpsSource fed by glider-plant's simulated receiver over LCM (HIL_GPS, gps_t): HIL with an
// external plant reads GPS the way the vehicle does, as latitude and longitude through GpsInput.
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "drivers/clock.h"
#include "drivers/gps/gps_source.h"
#include "glider_msgs/gps_t.hpp"

namespace glider::firmware {

class LcmGpsSource final : public drivers::GpsSource {
 public:
  // Throws std::runtime_error when LCM cannot open the URL.
  LcmGpsSource(drivers::Clock& clock, const std::string& lcm_url);
  bool poll(drivers::GpsFix& fix) override;
  bool connected() const override { return true; }

 private:
  void on_fix(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::gps_t* m);

  drivers::Clock& clock_;
  lcm::LCM lcm_;
  bool have_ = false;
  drivers::GpsFix fix_;
};

}  // namespace glider::firmware
