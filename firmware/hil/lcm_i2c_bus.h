#pragma once
// An I2cBus whose transfers go to glider-plant's chip emulators over LCM (HIL with an external
// plant): each transfer publishes a request and waits for its reply. No reply in time is what a
// hung USB bridge gives: kTimeout. Used by one thread (the sensor I/O thread), like a real bus.
#include <cstddef>
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "drivers/i2c/i2c_bus.h"
#include "glider_msgs/hil_i2c_reply_t.hpp"

namespace glider::firmware {

class LcmI2cBus final : public drivers::I2cBus {
 public:
  // Throws std::runtime_error when LCM cannot open the URL.
  LcmI2cBus(const std::string& lcm_url, std::int64_t reply_timeout_us = 20000);

  drivers::I2cStatus transfer(std::uint8_t address, const std::uint8_t* send, std::size_t n_send,
                              std::uint8_t* recv, std::size_t n_recv) override;
  // One CP2112 report, as the vehicle's bridge.
  std::size_t max_transfer_bytes() const override { return 61; }

  std::uint64_t timeouts() const { return timeouts_; }

 private:
  void on_reply(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_i2c_reply_t* m);

  lcm::LCM lcm_;
  std::int64_t reply_timeout_us_;
  std::int32_t client_;
  std::int32_t seq_ = 0;
  bool have_reply_ = false;
  glider_msgs::hil_i2c_reply_t reply_;
  std::uint64_t timeouts_ = 0;
};

}  // namespace glider::firmware
