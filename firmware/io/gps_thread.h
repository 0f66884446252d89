#pragma once
// GPS off the control tick: a thread that owns the receiver (gpsd on the vehicle), opens it when
// it can and again whenever it drops or was absent at start (gpsd started after gliderd, a USB
// receiver replugged), and polls it. Opening a socket may block, so the tick never does it: it
// takes the newest fix from a seqlock mailbox without a lock or an allocation.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "drivers/gps/gps_source.h"
#include "firmware/sensor_io.h"

namespace glider::firmware {

class GpsThread final : public drivers::GpsSource {
 public:
  // open() makes a connected source or throws std::exception with the reason (said once per
  // outage on stderr). Retries every retry_interval_s; polls every poll_interval_s.
  using Opener = std::function<std::unique_ptr<drivers::GpsSource>()>;
  GpsThread(Opener open, double retry_interval_s = 5.0, double poll_interval_s = 0.1);
  ~GpsThread() override;
  GpsThread(const GpsThread&) = delete;
  GpsThread& operator=(const GpsThread&) = delete;

  void start();
  void stop();

  // The tick's side: true and the newest fix when one arrived since the last call (each fix at
  // most once, never an older one after a newer). Lock-free.
  bool poll(drivers::GpsFix& fix) override;
  bool connected() const override { return connected_.load(std::memory_order_relaxed); }
  std::uint64_t open_attempts() const { return attempts_.load(std::memory_order_relaxed); }

 private:
  struct Stamped {
    std::uint64_t n = 0;  // fixes delivered so far (0: none yet)
    drivers::GpsFix fix;
  };
  void run();

  Opener open_;
  double retry_s_, poll_s_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> attempts_{0};
  SeqlockMailbox<Stamped> mailbox_;
  std::uint64_t written_ = 0;  // thread side
  std::uint64_t taken_ = 0;    // tick side
  std::thread thread_;
};

}  // namespace glider::firmware
