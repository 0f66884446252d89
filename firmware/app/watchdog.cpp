#include "firmware/app/watchdog.h"

#include <systemd/sd-daemon.h>

#include <chrono>

#include "firmware/app/realtime.h"

namespace glider::firmware {

LoopWatchdog::LoopWatchdog(drivers::CanBus& port, std::int64_t timeout_us)
    : emergency_(port), timeout_us_(timeout_us) {}

LoopWatchdog::~LoopWatchdog() { stop(); }

void LoopWatchdog::start() {
  last_kick_us_.store(monotonic_us(), std::memory_order_release);
  stop_.store(false);
  thread_ = std::thread(&LoopWatchdog::thread_main, this);
}

void LoopWatchdog::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void LoopWatchdog::thread_main() {
  const auto check = std::chrono::microseconds(std::max<std::int64_t>(timeout_us_ / 4, 1000));
  std::int64_t last_notify = 0;
  int repeats = 0;
  while (!stop_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(check);
    const std::int64_t now = monotonic_us();
    const bool stalled = now - last_kick_us_.load(std::memory_order_acquire) > timeout_us_;
    if (stalled) {
      if (!tripped_.exchange(true)) trips_.fetch_add(1);
      // A few broadcasts while stalled: the frame is idempotent, a lost one must not matter.
      if (repeats < 5) {
        emergency_.send(false);
        ++repeats;
      }
    } else {
      repeats = 0;
      if (now - last_notify > 500000) {
        notify_watchdog();
        last_notify = now;
      }
    }
  }
}

void notify_ready() { sd_notify(0, "READY=1"); }
void notify_watchdog() { sd_notify(0, "WATCHDOG=1"); }
void notify_stopping() { sd_notify(0, "STOPPING=1"); }

}  // namespace glider::firmware
