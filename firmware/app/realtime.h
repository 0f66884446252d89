#pragma once
// Real-time set-up of a thread and the absolute-deadline sleep of the loop (DESIGN.md, "One tick
// of the loop", step 1). Asking for SCHED_FIFO or mlockall without the right (CAP_SYS_NICE,
// RLIMIT_RTPRIO / RLIMIT_MEMLOCK) is not an error: the runtime runs, and says so once.
#include <cstdint>
#include <string>

namespace glider::firmware {

struct RealtimeResult {
  bool fifo = false;
  bool locked = false;
  std::string warning;  // empty when all that was asked was granted
};

// SCHED_FIFO at `priority` (0: do not ask) for the calling thread.
bool set_thread_fifo(int priority, std::string& warning);
// mlockall(MCL_CURRENT | MCL_FUTURE).
bool lock_memory(std::string& warning);

// CLOCK_MONOTONIC in microseconds (the same base as drivers::SteadyClock).
std::int64_t monotonic_us();
// Sleeps until the absolute CLOCK_MONOTONIC time deadline_us (clock_nanosleep, TIMER_ABSTIME),
// resuming after signals.
void sleep_until_us(std::int64_t deadline_us);

}  // namespace glider::firmware
