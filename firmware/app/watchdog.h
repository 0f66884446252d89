#pragma once
// The loop watchdog, on a thread of its own with a CAN port of its own: when the loop has not
// finished a tick for longer than the timeout it takes the abort path by itself (the CAN
// emergency-surface broadcast: every node to its emergency position, latched) and tells the loop,
// which enters the supervisor's abort at its next tick. Under systemd it sends READY once and the
// WATCHDOG keep-alive only while the loop is alive, so that systemd restarts a hung runtime.
#include <atomic>
#include <cstdint>
#include <thread>

#include "drivers/actuators/emergency_surface.h"
#include "drivers/can/can_bus.h"

namespace glider::firmware {

class LoopWatchdog {
 public:
  LoopWatchdog(drivers::CanBus& port, std::int64_t timeout_us);
  ~LoopWatchdog();

  void start();
  void stop();
  // Loop side, once per tick (lock-free).
  void kick(std::int64_t mono_us) { last_kick_us_.store(mono_us, std::memory_order_release); }
  // Latched once tripped.
  bool tripped() const { return tripped_.load(std::memory_order_acquire); }
  std::int64_t trips() const { return trips_.load(std::memory_order_acquire); }

 private:
  void thread_main();

  drivers::EmergencySurfaceSender emergency_;
  std::int64_t timeout_us_;
  std::atomic<std::int64_t> last_kick_us_{0};
  std::atomic<bool> tripped_{false};
  std::atomic<std::int64_t> trips_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// sd_notify wrappers (no-ops outside systemd).
void notify_ready();
void notify_watchdog();
void notify_stopping();

}  // namespace glider::firmware
