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
  f.id = static_cast<std::uint32_t>(m->id);
  f.extended = m->extended;
  f.rtr = m->rtr;
  f.dlc = static_cast<std::uint8_t>(m->dlc);
  std::copy(m->data, m->data + 8, f.data.begin());
  f.timestamp_us = clock_.now_us();
  if (!drivers::is_valid(f) || f.error) return;  // not a frame a bus could carry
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
  m.utime = clock_.now_us();
  m.sender = sender_;
  m.id = static_cast<std::int32_t>(frame.id);
  m.extended = frame.extended;
  m.rtr = frame.rtr;
  m.dlc = static_cast<std::int8_t>(frame.dlc);
  std::copy(frame.data.begin(), frame.data.end(), m.data);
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
