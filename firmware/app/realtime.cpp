#include "firmware/app/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace glider::firmware {

bool set_thread_fifo(int priority, std::string& warning) {
  if (priority <= 0) return false;
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0) {
    warning = std::string("SCHED_FIFO ") + std::to_string(priority) + " refused (" + std::strerror(rc) +
              "): running at normal priority; grant CAP_SYS_NICE or LimitRTPRIO (systemd unit)";
    return false;
  }
  return true;
}

bool lock_memory(std::string& warning) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warning = std::string("mlockall refused (") + std::strerror(errno) +
              "): pages may be swapped out; grant LimitMEMLOCK=infinity (systemd unit)";
    return false;
  }
  return true;
}

std::int64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

void sleep_until_us(std::int64_t deadline_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_us / 1000000);
  ts.tv_nsec = static_cast<long>((deadline_us % 1000000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace glider::firmware
