// SeqlockMailbox under stress: a reader must never get a torn value and never a value older than
// one it already got (time going backwards in the tick). The race the issue saw under TSan (a
// reader stalled after choosing a slot while the writer completes one write and the slot store of
// the next, then a reread before the publish) is rare on an idle machine; the test's Pause policy
// makes the threads stall at random at exactly those two points, so the old two-slot design fails
// within a few thousand writes instead of once in tens of runs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "firmware/sensor_io.h"

namespace glider::firmware {
namespace {

// Random stalls: a short spin most of the time, sometimes a yield (a descheduled thread).
struct RandomPause {
  static void stall() noexcept {
    thread_local std::uint64_t x = 0x9e3779b97f4a7c15ull ^
                                   static_cast<std::uint64_t>(std::hash<std::thread::id>{}(std::this_thread::get_id()));
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const unsigned r = static_cast<unsigned>(x & 63u);
    if (r == 0) {
      std::this_thread::yield();
    } else if (r < 16) {
      for (volatile unsigned i = 0; i < (r << 4); i = i + 1) {
      }
    }
  }
  static void reader_after_index_load() noexcept { stall(); }
  static void writer_before_publish() noexcept { stall(); }
};

struct Payload {
  std::uint64_t n;
  std::uint64_t words[6];  // every word derived from n: a torn copy breaks the relation
};

Payload make(std::uint64_t n) {
  Payload p{};
  p.n = n;
  for (std::uint64_t i = 0; i < 6; ++i) p.words[i] = n * 1000003u + i;
  return p;
}

struct StressResult {
  std::uint64_t reads = 0, torn = 0, backwards = 0;
};

template <typename Box>
StressResult stress(std::uint64_t writes, int readers) {
  Box box;
  box.write(make(0));
  std::atomic<bool> done{false};
  std::vector<StressResult> results(static_cast<std::size_t>(readers));
  std::vector<std::thread> threads;
  std::atomic<int> started{0};
  for (int k = 0; k < readers; ++k) {
    threads.emplace_back([&, k] {
      StressResult& r = results[static_cast<std::size_t>(k)];
      std::uint64_t last = 0;
      started.fetch_add(1);
      while (!done.load(std::memory_order_acquire)) {
        const Payload p = box.read();
        for (std::uint64_t i = 0; i < 6; ++i) r.torn += (p.words[i] != p.n * 1000003u + i) ? 1 : 0;
        r.backwards += p.n < last ? 1 : 0;
        last = p.n > last ? p.n : last;
        ++r.reads;
      }
    });
  }
  while (started.load() < readers) std::this_thread::yield();  // the readers run before the writes
  for (std::uint64_t n = 1; n <= writes; ++n) box.write(make(n));
  done.store(true, std::memory_order_release);
  for (auto& t : threads) t.join();
  StressResult total;
  for (const auto& r : results) {
    total.reads += r.reads;
    total.torn += r.torn;
    total.backwards += r.backwards;
  }
  EXPECT_EQ(box.read().n, writes);
  return total;
}

TEST(SeqlockMailbox, NeverBackwardsUnderRandomStalls) {
  const StressResult r = stress<SeqlockMailbox<Payload, RandomPause>>(200000, 2);
  std::printf("%llu reads, %llu torn, %llu backwards\n", static_cast<unsigned long long>(r.reads),
              static_cast<unsigned long long>(r.torn), static_cast<unsigned long long>(r.backwards));
  EXPECT_GT(r.reads, 100u);
  EXPECT_EQ(r.torn, 0u);
  EXPECT_EQ(r.backwards, 0u);
}

TEST(SeqlockMailbox, NeverBackwardsProductionPolicy) {
  const StressResult r = stress<SeqlockMailbox<Payload>>(300000, 2);
  EXPECT_GT(r.reads, 100u);
  EXPECT_EQ(r.torn, 0u);
  EXPECT_EQ(r.backwards, 0u);
}

}  // namespace
}  // namespace glider::firmware
