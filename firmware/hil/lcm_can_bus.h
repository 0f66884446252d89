#pragma once
// A CanBus that carries frames to and from glider-plant's actuator node emulators over LCM (HIL
// with an external plant). It sees what the nodes send and what the other gliderd ports send (the
// watchdog's emergency broadcast), as a port on the vehicle's bus does; never its own frames.
// Filters as SocketCAN's. No bus errors exist on this transport: the error state stays active.
// Used by one thread at a time, like a SocketCAN socket.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "drivers/can/can_bus.h"
#include "drivers/clock.h"
#include "glider_msgs/hil_can_frame_t.hpp"

namespace glider::firmware {

class LcmCanBus final : public drivers::CanBus {
 public:
  // Throws std::runtime_error when LCM cannot open the URL.
  LcmCanBus(drivers::Clock& clock, const std::string& lcm_url);

  drivers::CanStatus send(const drivers::CanFrame& frame) override;
  drivers::CanStatus receive(drivers::CanFrame& out) override;
  drivers::CanStatus receive(drivers::CanFrame& out, std::int64_t timeout_us) override;
  drivers::CanStatus set_filters(const drivers::CanFilter* filters, std::size_t count) override;
  drivers::CanStatus set_error_mask(std::uint32_t) override { return drivers::CanStatus::kOk; }
  drivers::CanBusState state() const override { return state_; }

 private:
  void on_frame(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_can_frame_t* m);
  bool pop(drivers::CanFrame& out);

  drivers::Clock& clock_;
  lcm::LCM lcm_;
  std::int32_t sender_;
  std::array<drivers::CanFilter, drivers::kCanMaxFilters> filters_{};
  std::size_t n_filters_ = 0;
  // Receive queue (a SocketCAN socket's): full drops the newest frame and counts an overrun.
  std::array<drivers::CanFrame, 256> queue_{};
  std::size_t head_ = 0, size_ = 0;
  drivers::CanBusState state_;
};

}  // namespace glider::firmware
