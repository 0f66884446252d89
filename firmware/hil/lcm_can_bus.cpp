#include "firmware/hil/lcm_can_bus.h"

#include <algorithm>
#include <stdexcept>

#include "firmware/hil/lcm_bridge.h"

namespace glider::firmware {

LcmCanBus::LcmCanBus(drivers::Clock& clock, const std::string& lcm_url)
    : clock_(clock), lcm_(lcm_url), sender_(hil_bridge::random_client_id()) {
  if (!lcm_.good()) throw std::runtime_error("external plant: LCM cannot open " + lcm_url);
  lcm_.subscribe(hil_bridge::kCanFromPlant, &LcmCanBus::on_frame, this);
  lcm_.subscribe(hil_bridge::kCanToPlant, &LcmCanBus::on_frame, this);
}

void LcmCanBus::on_frame(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_can_frame_t* m) {
  if (m->sender == sender_) return;
  drivers::CanFrame f;
  if (!hil_bridge::from_msg(*m, f)) return;  // not a frame a bus could carry
  f.timestamp_us = clock_.now_us();
  if (n_filters_ > 0 &&
      std::none_of(filters_.begin(), filters_.begin() + static_cast<std::ptrdiff_t>(n_filters_),
                   [&](const drivers::CanFilter& k) { return k.matches(f); }))
    return;
  if (size_ == queue_.size()) {
    ++state_.rx_overruns;
    return;
  }
  queue_[(head_ + size_) % queue_.size()] = f;
  ++size_;
  ++state_.rx_frames;
}

bool LcmCanBus::pop(drivers::CanFrame& out) {
  if (size_ == 0) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % queue_.size();
  --size_;
  return true;
}

drivers::CanStatus LcmCanBus::send(const drivers::CanFrame& frame) {
  if (!drivers::is_valid(frame) || frame.error) return drivers::CanStatus::kInvalidFrame;
  glider_msgs::hil_can_frame_t m{};
  hil_bridge::to_msg(frame, sender_, clock_.now_us(), m);
  if (lcm_.publish(hil_bridge::kCanToPlant, &m) != 0) return drivers::CanStatus::kIoError;
  ++state_.tx_frames;
  return drivers::CanStatus::kOk;
}

drivers::CanStatus LcmCanBus::receive(drivers::CanFrame& out) {
  // Bounded: a flood on the channel cannot hold the tick here.
  for (std::size_t i = 0; i < queue_.size() && lcm_.handleTimeout(0) > 0; ++i) {
  }
  return pop(out) ? drivers::CanStatus::kOk : drivers::CanStatus::kNoFrame;
}

drivers::CanStatus LcmCanBus::receive(drivers::CanFrame& out, std::int64_t timeout_us) {
  const std::int64_t deadline = clock_.now_us() + timeout_us;
  while (!pop(out)) {
    const std::int64_t left = deadline - clock_.now_us();
    if (left <= 0) return drivers::CanStatus::kTimeout;
    lcm_.handleTimeout(static_cast<int>(std::max<std::int64_t>(1, (left + 999) / 1000)));
  }
  return drivers::CanStatus::kOk;
}

drivers::CanStatus LcmCanBus::set_filters(const drivers::CanFilter* filters, std::size_t count) {
  if (count > drivers::kCanMaxFilters) return drivers::CanStatus::kTooManyFilters;
  std::copy(filters, filters + count, filters_.begin());
  n_filters_ = count;
  return drivers::CanStatus::kOk;
}

}  // namespace glider::firmware
