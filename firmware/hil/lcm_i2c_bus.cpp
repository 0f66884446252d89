#include "firmware/hil/lcm_i2c_bus.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "firmware/hil/lcm_bridge.h"
#include "glider_msgs/hil_i2c_request_t.hpp"

namespace glider::firmware {
namespace {

std::int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

LcmI2cBus::LcmI2cBus(const std::string& lcm_url, std::int64_t reply_timeout_us)
    : lcm_(lcm_url), reply_timeout_us_(reply_timeout_us), client_(hil_bridge::random_client_id()) {
  if (!lcm_.good()) throw std::runtime_error("external plant: LCM cannot open " + lcm_url);
  lcm_.subscribe(hil_bridge::kI2cReply, &LcmI2cBus::on_reply, this);
}

void LcmI2cBus::on_reply(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_i2c_reply_t* m) {
  if (m->client != client_ || m->seq != seq_) return;  // another client's, or a late one of ours
  reply_ = *m;
  have_reply_ = true;
}

drivers::I2cStatus LcmI2cBus::transfer(std::uint8_t address, const std::uint8_t* send, std::size_t n_send,
                                       std::uint8_t* recv, std::size_t n_recv) {
  if (n_send > max_transfer_bytes() || n_recv > max_transfer_bytes() || address > 0x7F)
    return drivers::I2cStatus::kInvalidArgument;
  glider_msgs::hil_i2c_request_t q;
  q.utime = now_us();
  q.client = client_;
  q.seq = ++seq_;
  q.address = address;
  q.n_recv = static_cast<std::int16_t>(n_recv);
  q.n_send = static_cast<std::int16_t>(n_send);
  q.send.assign(send, send + n_send);
  have_reply_ = false;
  if (lcm_.publish(hil_bridge::kI2cRequest, &q) != 0) return drivers::I2cStatus::kBusError;
  const std::int64_t deadline = q.utime + reply_timeout_us_;
  while (!have_reply_) {
    const std::int64_t left = deadline - now_us();
    if (left <= 0) break;
    if (lcm_.handleTimeout(static_cast<int>(std::max<std::int64_t>(1, (left + 999) / 1000))) < 0)
      return drivers::I2cStatus::kBusError;
  }
  if (!have_reply_) {
    ++timeouts_;
    return drivers::I2cStatus::kTimeout;
  }
  if (reply_.status < 0 || reply_.status > static_cast<std::int8_t>(drivers::I2cStatus::kInvalidArgument))
    return drivers::I2cStatus::kBusError;  // a status this side does not know
  const auto status = static_cast<drivers::I2cStatus>(reply_.status);
  if (status != drivers::I2cStatus::kOk) return status;
  if (reply_.n_recv != static_cast<std::int16_t>(n_recv) || reply_.recv.size() != n_recv)
    return drivers::I2cStatus::kShortRead;
  std::copy(reply_.recv.begin(), reply_.recv.end(), recv);
  return drivers::I2cStatus::kOk;
}

}  // namespace glider::firmware
