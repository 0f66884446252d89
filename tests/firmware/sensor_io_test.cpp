// Acceptance for the sensor I/O thread: the MS5837 and ICM-20948 drivers run against their
// emulators on the simulated bus at CP2112-like latency (3-6 ms per transaction) while a 50 Hz
// tick reads the newest samples. The tick must never wait on I/O: its latest() call has to stay
// far below one bus transaction (a mailbox that held a lock across I/O would fail this), and it
// must not allocate. Samples must arrive at the expected rates with increasing timestamps.
// Then the same scheduler in lockstep with a ManualClock: deterministic, stale and frozen flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "drivers/clock.h"
#include "drivers/steady_clock.h"
#include "drivers/sensors/icm20948.h"
#include "drivers/sensors/ms5837.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/icm20948_emulator.h"
#include "drivers/sim/ms5837_emulator.h"
#include "firmware/sensor_io.h"

// Counting allocator: counts allocations made on a thread while it has counting switched on.
namespace {
thread_local bool g_count_allocations = false;
std::atomic<long> g_allocations{0};
}  // namespace

// The replacement pair is matched (new is malloc, delete is free); GCC's heuristic cannot see it
// (-Wmismatched-new-delete at -O1, e.g. the sanitizer build).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_count_allocations) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace glider::firmware {
namespace {

using drivers::I2cBridge;
using drivers::I2cLatencyProfile;

struct Rig {
  Rig(drivers::Clock& clock, std::uint64_t seed, bool noise = true)
      : bus(clock, I2cLatencyProfile::for_bridge(I2cBridge::kCp2112), seed),
        icm_chip(make_icm(seed, noise)),
        ms_chip(make_ms(seed, noise)),
        imu(bus, clock),
        baro(bus, clock),
        io(clock, &imu, &baro) {
    bus.attach(drivers::icm20948::kAddressLow, icm_chip);
    bus.attach(drivers::kMs5837Address, ms_chip);
    ms_chip.set_truth(101325.0 + 1025.0 * 9.80665 * 50.0, 8.0);  // 50 m
  }
  static drivers::Icm20948EmulatorConfig make_icm(std::uint64_t seed, bool noise) {
    drivers::Icm20948EmulatorConfig c;
    c.seed = seed;
    c.noise = noise;
    return c;
  }
  static drivers::Ms5837EmulatorConfig make_ms(std::uint64_t seed, bool noise) {
    drivers::Ms5837EmulatorConfig c;
    c.seed = seed;
    c.noise = noise;
    return c;
  }
  drivers::I2cSimBus bus;
  drivers::Icm20948Emulator icm_chip;
  drivers::Ms5837Emulator ms_chip;
  drivers::Icm20948 imu;
  drivers::Ms5837 baro;
  SensorIo io;
};

TEST(SensorIo, TickNeverWaitsOnIoRealTimeCp2112) {
  drivers::SteadyClock clock;
  Rig rig(clock, 3);
  rig.io.start();
  const auto t_start = std::chrono::steady_clock::now();

  const auto tick = std::chrono::microseconds(20000);  // 50 Hz
  auto deadline = std::chrono::steady_clock::now() + tick;
  const int ticks = 75;  // 1.5 s
  long max_latest_ns = 0;
  int slow_latest = 0;  // latest() calls that took longer than 1 ms
  std::int64_t last_imu_utime = 0, last_p_utime = 0;
  std::uint64_t first_imu = 0, first_p = 0;
  std::int64_t t_first_imu = 0, t_first_p = 0;
  int imu_updates = 0, p_updates = 0;
  long allocations = 0;
  SensorSnapshot snap;
  for (int k = 0; k < ticks; ++k) {
    std::this_thread::sleep_until(deadline);
    deadline += tick;
    g_count_allocations = true;
    const long before = g_allocations.load();
    const auto t0 = std::chrono::steady_clock::now();
    snap = rig.io.latest();
    const auto t1 = std::chrono::steady_clock::now();
    allocations += g_allocations.load() - before;
    g_count_allocations = false;
    const long latest_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    max_latest_ns = std::max(max_latest_ns, latest_ns);
    slow_latest += latest_ns > 1000000 ? 1 : 0;
    if (snap.imu_valid && snap.imu.utime != last_imu_utime) {
      EXPECT_GT(snap.imu.utime, last_imu_utime);
      if (imu_updates++ == 0) {
        first_imu = snap.counters.imu_samples;
        t_first_imu = snap.imu.utime;
      }
      last_imu_utime = snap.imu.utime;
    }
    if (snap.pressure_valid && snap.pressure.utime != last_p_utime) {
      EXPECT_GT(snap.pressure.utime, last_p_utime);
      if (p_updates++ == 0) {
        first_p = snap.counters.pressure_samples;
        t_first_p = snap.pressure.utime;
      }
      last_p_utime = snap.pressure.utime;
    }
  }
  const auto t_end = std::chrono::steady_clock::now();
  rig.io.stop();

  const auto bus = rig.bus.counters();
  const double mean_transaction_us = static_cast<double>(bus.busy_us) / static_cast<double>(bus.transfers);
  const double imu_hz = (snap.counters.imu_samples - first_imu) / ((last_imu_utime - t_first_imu) * 1e-6);
  const double p_hz = (snap.counters.pressure_samples - first_p) / ((last_p_utime - t_first_p) * 1e-6);
  // On a starved machine the I/O thread oversleeps every transfer; the rates then say more
  // about the machine than about the scheduler (the lockstep test checks them exactly).
  const double oversleep_us =
      static_cast<double>(bus.elapsed_us - bus.busy_us) / static_cast<double>(bus.transfers);
  // What the I/O thread actually got done: transfers per second of wall time. On a loaded CI
  // machine (ctest -j2 beside everything else) this drops, and the rate floors follow it.
  const double wall_s =
      std::chrono::duration_cast<std::chrono::microseconds>(t_end - t_start).count() * 1e-6;
  const double transfers_per_s = static_cast<double>(bus.transfers) / wall_s;
  // Starved: transfers overslept, or the thread was kept from starting them (an idle machine
  // does ~200 transfers/s here: the IMU burst every 10 ms plus the pressure cycle).
  const bool starved = oversleep_us > 300.0 || transfers_per_s < 170.0;
  std::printf("latest() max %.1f us, %d of %d over 1 ms; bus %llu transfers (%.0f/s), mean %.0f us each "
              "(+%.0f us oversleep); IMU %.1f Hz, pressure %.1f Hz%s\n",
              max_latest_ns * 1e-3, slow_latest, ticks, static_cast<unsigned long long>(bus.transfers),
              transfers_per_s, mean_transaction_us, oversleep_us, imu_hz, p_hz,
              starved ? " (machine starved: rate floors from the achieved transfers)" : "");
  RecordProperty("latest_max_us", std::to_string(max_latest_ns / 1000.0));
  RecordProperty("imu_hz", std::to_string(imu_hz));
  RecordProperty("pressure_hz", std::to_string(p_hz));

  EXPECT_GE(mean_transaction_us, 3000.0) << "the bus really costs CP2112 milliseconds";
  // The I/O thread is inside a 3-6 ms transfer most of the time: a latest() that waited for it
  // (a lock held across I/O) would be slow on most ticks. A preemption inside the ~1 us call is
  // rare even on a loaded machine, so a few slow calls are allowed, not a quarter of them; the
  // maximum is printed, not asserted (one descheduling can exceed any bound).
  EXPECT_LE(slow_latest, ticks / 4) << "the tick waited on I/O (max " << max_latest_ns / 1000 << " us)";
  EXPECT_EQ(allocations, 0) << "latest() allocated";
  // One bridge: ~100 Hz IMU and 10-25 Hz pressure. Taking turns, the IMU gets at least a third
  // of the transfers the thread achieved (a burst each; pressure and config checks the rest),
  // capped by its 100 Hz period; the pressure sensor needs 4 transfers per sample.
  const double imu_floor = starved ? 0.7 * std::min(100.0, transfers_per_s / 3.0) : 90.0;
  const double p_floor = starved ? 0.5 * std::min(10.0, transfers_per_s / 12.0) : 10.0;
  EXPECT_GT(imu_hz, imu_floor);
  EXPECT_LT(imu_hz, 105.0);
  EXPECT_GT(p_hz, p_floor);
  EXPECT_LT(p_hz, 40.0);
  EXPECT_GT(p_updates, 2);
  if (!starved) {
    EXPECT_FALSE(snap.imu_stale);
    EXPECT_FALSE(snap.pressure_stale);
  }
  EXPECT_FALSE(snap.imu_frozen);
  EXPECT_FALSE(snap.pressure_frozen);
  EXPECT_NEAR(snap.depth_m, 50.0, 0.05);
  EXPECT_NEAR(snap.imu.specific_force_m_s2[2], 9.80665, 0.05);
  EXPECT_EQ(snap.imu_health.bus_errors, 0u);
  EXPECT_EQ(snap.pressure_health.early_reads, 0u);
}

TEST(SeqlockMailbox, ReadersNeverSeeATornValue) {
  struct Payload {
    std::uint64_t n;
    std::uint64_t words[40];  // every word derived from n: a torn copy breaks the relation
  };
  SeqlockMailbox<Payload> box;
  Payload p{};
  for (std::uint64_t i = 0; i < 40; ++i) p.words[i] = i;  // n = 0 satisfies the relation too
  box.write(p);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Payload w{};
    for (std::uint64_t n = 1; n <= 300000; ++n) {
      w.n = n;
      for (std::uint64_t i = 0; i < 40; ++i) w.words[i] = n * 1000003u + i;
      box.write(w);
    }
    done.store(true);
  });
  std::uint64_t reads = 0, torn = 0, last = 0, backwards = 0;
  while (!done.load()) {
    const Payload r = box.read();
    for (std::uint64_t i = 0; i < 40; ++i) torn += (r.words[i] != r.n * 1000003u + i) ? 1 : 0;
    backwards += r.n < last ? 1 : 0;
    last = r.n;
    ++reads;
  }
  writer.join();
  EXPECT_GT(reads, 100u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(box.read().n, 300000u);
}

struct LockstepTrace {
  std::vector<std::int64_t> imu_utime, p_utime;
  std::vector<double> depth;
  SensorSnapshot last;
};

LockstepTrace run_lockstep(std::uint64_t seed, int ticks) {
  drivers::ManualClock clock(1000000);
  Rig rig(clock, seed);
  LockstepTrace trace;
  std::int64_t t = clock.now_us();
  for (int k = 0; k < ticks; ++k) {
    t += 20000;
    rig.io.run_until(t);
    const SensorSnapshot s = rig.io.latest(t);
    if (s.imu_valid) trace.imu_utime.push_back(s.imu.utime);
    if (s.pressure_valid) {
      trace.p_utime.push_back(s.pressure.utime);
      trace.depth.push_back(s.depth_m);
    }
    trace.last = s;
  }
  return trace;
}

TEST(SensorIo, LockstepRatesAndDeterminism) {
  const LockstepTrace a = run_lockstep(8, 250);  // 5 s simulated
  const SensorSnapshot& s = a.last;
  // Rates over the 5 s (start-up of ~0.1 s included).
  EXPECT_GT(s.counters.imu_samples, 5u * 85u);
  EXPECT_LE(s.counters.imu_samples, 5u * 101u);
  EXPECT_GT(s.counters.pressure_samples, 5u * 10u);
  for (std::size_t i = 1; i < a.imu_utime.size(); ++i) EXPECT_GE(a.imu_utime[i], a.imu_utime[i - 1]);
  for (std::size_t i = 1; i < a.p_utime.size(); ++i) EXPECT_GE(a.p_utime[i], a.p_utime[i - 1]);
  EXPECT_FALSE(s.imu_stale);
  EXPECT_FALSE(s.pressure_stale);
  EXPECT_LT(s.imu_age_us, 20000);
  EXPECT_NEAR(s.depth_m, 50.0, 0.05);
  const LockstepTrace b = run_lockstep(8, 250);
  EXPECT_EQ(a.imu_utime, b.imu_utime);
  EXPECT_EQ(a.p_utime, b.p_utime);
  EXPECT_EQ(a.depth, b.depth);
}

TEST(SensorIo, StaleWhenTheBusHangsAndRecovers) {
  drivers::ManualClock clock(1000000);
  Rig rig(clock, 4);
  std::int64_t t = clock.now_us();
  auto tick = [&] {
    t += 20000;
    rig.io.run_until(t);
    return rig.io.latest(t);
  };
  for (int k = 0; k < 50; ++k) tick();
  ASSERT_FALSE(tick().imu_stale);
  rig.bus.set_hung(true);
  SensorSnapshot s;
  for (int k = 0; k < 25; ++k) s = tick();  // 0.5 s
  EXPECT_TRUE(s.imu_stale);
  EXPECT_TRUE(s.pressure_stale);
  EXPECT_GT(s.imu_age_us, 400000);
  EXPECT_EQ(s.imu_health.last_bus_error, drivers::I2cStatus::kTimeout);
  EXPECT_GT(s.pressure_health.bus_errors, 0u);
  rig.bus.set_hung(false);
  for (int k = 0; k < 50; ++k) s = tick();
  EXPECT_FALSE(s.imu_stale);
  EXPECT_FALSE(s.pressure_stale);
  EXPECT_GT(s.imu_health.resets, 1u);
}

TEST(SensorIo, FrozenDataIsFlagged) {
  // A real sensor's raw codes always carry noise: identical samples in a row mean stuck data.
  drivers::ManualClock clock(1000000);
  Rig quiet(clock, 5, /*noise=*/false);
  std::int64_t t = clock.now_us();
  SensorSnapshot s;
  for (int k = 0; k < 50; ++k) {
    t += 20000;
    quiet.io.run_until(t);
    s = quiet.io.latest(t);
  }
  EXPECT_TRUE(s.imu_frozen);
  EXPECT_TRUE(s.pressure_frozen);

  drivers::ManualClock clock2(1000000);
  Rig noisy(clock2, 5, /*noise=*/true);
  t = clock2.now_us();
  for (int k = 0; k < 50; ++k) {
    t += 20000;
    noisy.io.run_until(t);
    s = noisy.io.latest(t);
  }
  EXPECT_FALSE(s.imu_frozen);
  EXPECT_FALSE(s.pressure_frozen);
}

}  // namespace
}  // namespace glider::firmware
