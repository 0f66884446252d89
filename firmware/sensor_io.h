#pragma once
// Sensor I/O off the control tick (DESIGN.md "One tick of the loop", step 2). One transaction
// through a USB-I2C bridge costs 3-6 ms, so the drivers run on their own thread, owned here
// (firmware/ owns every thread): the IMU is read at a fixed period, the MS5837 state machine is
// stepped in the gaps (its conversion waits overlap the IMU reads). Each result is published
// through a two-slot seqlock mailbox; the tick's latest() copies the newest one out without ever
// taking a lock or allocating, so it never waits on I/O. The snapshot says how old each sample is
// (stale), whether the raw data have stopped changing (frozen), and carries the drivers' health
// counters. The same scheduler runs in lockstep with a ManualClock through run_until().
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

#include "drivers/clock.h"
#include "drivers/sensors/depth.h"
#include "drivers/sensors/icm20948.h"
#include "drivers/sensors/ms5837.h"

namespace glider::firmware {

// Test seam: the stress test widens the race windows through these (no-ops in production).
struct NoMailboxPause {
  static void reader_after_index_load() noexcept {}
  static void writer_before_publish() noexcept {}
};

// Single-writer, many-reader mailbox: two seqlocked slots, each stamped with the number of the
// write it holds. The writer fills the slot the readers are not told about, then publishes it; so
// a writer preempted half-way through a write never makes a reader wait (the readers keep reading
// the other, complete slot). A reader takes the slot of the newest published write n and accepts
// the copy only if it is untorn (seq unchanged and even) AND it is write n: a reader stalled after
// loading n could otherwise copy write n+2 from the same slot before n+1 is even published and
// then, on its next read, get n+1 -- time going backwards. With the stamp every read returns the
// write published at its own load of the index, and those loads are ordered, so one reader's
// reads never go back in time. A reader retries only if the writer completed a write and started
// the next during its copy (the writer made progress); the writer never waits. The data are
// atomic words, so there is no data race in the C++ memory model. No locks, no
// allocation; read() is noexcept.
template <typename T, typename Pause = NoMailboxPause>
class SeqlockMailbox {
  static_assert(std::is_trivially_copyable_v<T>, "mailbox payload must be trivially copyable");
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  void write(const T& value) noexcept {
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, &value, sizeof(T));
    const std::uint64_t n = published_.load(std::memory_order_relaxed);
    Slot& slot = slots_[n & 1u];
    const std::uint64_t s = slot.seq.load(std::memory_order_relaxed);
    // Release stores of the data (free on x86, and no fences, which TSan cannot model): a reader
    // that sees any word of this write also sees the odd seq stored before it.
    slot.seq.store(s + 1, std::memory_order_relaxed);
    slot.stamp.store(n + 1, std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) slot.words[i].store(buf[i], std::memory_order_release);
    slot.seq.store(s + 2, std::memory_order_release);
    Pause::writer_before_publish();
    published_.store(n + 1, std::memory_order_release);
  }

  // Pre: write() was called at least once.
  T read() const noexcept {
    std::uint64_t buf[kWords];
    for (;;) {
      const std::uint64_t n = published_.load(std::memory_order_acquire);
      Pause::reader_after_index_load();
      const Slot& slot = slots_[(n - 1) & 1u];
      const std::uint64_t s1 = slot.seq.load(std::memory_order_acquire);
      if (s1 & 1u) continue;  // the writer lapped us and is refilling this slot: take the other
      // Acquire loads: the seq re-check below cannot move before them.
      const std::uint64_t stamp = slot.stamp.load(std::memory_order_acquire);
      for (std::size_t i = 0; i < kWords; ++i) buf[i] = slot.words[i].load(std::memory_order_acquire);
      if (slot.seq.load(std::memory_order_relaxed) == s1 && stamp == n) break;
    }
    T value;
    std::memcpy(&value, buf, sizeof(T));
    return value;
  }

  std::uint64_t writes() const noexcept { return published_.load(std::memory_order_acquire); }

 private:
  struct Slot {
    std::atomic<std::uint64_t> seq{0};
    std::atomic<std::uint64_t> stamp{0};  // the number (1, 2, ...) of the write this slot holds
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };
  Slot slots_[2];
  std::atomic<std::uint64_t> published_{0};
};

struct SensorIoConfig {
  std::int64_t imu_period_us = 10000;             // 100 Hz: what one bridge carries with the baro
  std::int64_t imu_stale_after_us = 50000;        // 5 IMU periods
  std::int64_t pressure_stale_after_us = 250000;
  std::uint32_t frozen_after_repeats = 5;         // identical raw samples in a row
  drivers::DepthConfig depth;
  std::int64_t idle_sleep_max_us = 1000;          // bounds how long stop() waits
  int realtime_priority = 0;  // SCHED_FIFO for the I/O thread (0: do not ask; refused: runs normal)
};

struct SensorIoCounters {
  std::uint64_t steps = 0;          // scheduler steps that did a driver poll
  std::uint64_t imu_late = 0;       // IMU polls started more than one period late
  std::uint64_t imu_samples = 0;
  std::uint64_t pressure_samples = 0;
};

// What the I/O thread publishes (trivially copyable).
struct SensorIoPublished {
  bool imu_valid = false;
  drivers::ImuSample imu;
  std::uint32_t imu_repeats = 0;  // consecutive samples with identical raw data
  bool pressure_valid = false;
  drivers::PressureSample pressure;
  double depth_m = 0.0;
  std::uint32_t pressure_repeats = 0;
  drivers::Icm20948Health imu_health;
  drivers::Ms5837Health pressure_health;
  SensorIoCounters counters;
};

// What the tick gets.
struct SensorSnapshot : SensorIoPublished {
  std::int64_t now_us = 0;
  std::int64_t imu_age_us = 0;       // now - imu.utime
  std::int64_t pressure_age_us = 0;  // now - pressure.utime
  bool imu_stale = true;             // no sample, or older than imu_stale_after_us
  bool pressure_stale = true;
  bool imu_frozen = false;           // raw data repeated frozen_after_repeats times
  bool pressure_frozen = false;
};

class SensorIo {
 public:
  // imu and/or pressure may be null (sensor not fitted). They, and the bus under them, are used
  // only by the I/O thread (or by run_until) once started.
  SensorIo(drivers::Clock& clock, drivers::Icm20948* imu, drivers::Ms5837* pressure,
           SensorIoConfig config = {});
  ~SensorIo();
  SensorIo(const SensorIo&) = delete;
  SensorIo& operator=(const SensorIo&) = delete;

  // Real time: the I/O thread. start() twice or run_until() while running is a programming error
  // (throws std::logic_error at set-up).
  void start();
  void stop();
  bool running() const { return running_.load(std::memory_order_acquire); }
  // Whether the I/O thread got SCHED_FIFO (valid once started).
  bool realtime() const { return realtime_.load(std::memory_order_acquire); }

  // Lockstep: runs the same scheduler on the caller's thread until clock.now_us() >= t_end_us
  // (a transaction in progress may carry time a little past it).
  void run_until(std::int64_t t_end_us);

  // The newest samples. Never blocks on I/O, never allocates, never throws.
  SensorSnapshot latest() const noexcept { return latest(clock_.now_us()); }
  SensorSnapshot latest(std::int64_t now_us) const noexcept;

 private:
  // One scheduling decision: polls a due driver, or sleeps until the next due time (at most
  // max_sleep_us). Returns true if a driver was polled.
  bool step(std::int64_t max_sleep_us);
  void publish();
  void thread_main();

  drivers::Clock& clock_;
  drivers::Icm20948* imu_;
  drivers::Ms5837* pressure_;
  SensorIoConfig config_;
  SeqlockMailbox<SensorIoPublished> mailbox_;
  SensorIoPublished state_;  // I/O thread's working copy
  std::int64_t imu_next_us_ = 0;
  bool started_schedule_ = false;
  bool last_was_imu_ = false;
  std::atomic<bool> running_{false};
  std::atomic<bool> realtime_{false};
  std::atomic<bool> stop_requested_{false};
  std::thread thread_;
};

}  // namespace glider::firmware
