// The GPS thread opens the receiver when it can: absent at start it is retried until it comes,
// a dropped connection is reopened, and the tick's side gets each fix at most once, in order (the
// newest when it polls slower than fixes come).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "firmware/io/gps_thread.h"

namespace glider::firmware {
namespace {

// A receiver that gives one fix per poll (lat counts them) and drops after `life` fixes.
class CountingSource final : public drivers::GpsSource {
 public:
  CountingSource(std::atomic<int>& next, int life) : next_(next), life_(life) {}
  bool poll(drivers::GpsFix& fix) override {
    if (life_ <= 0) return false;
    --life_;
    fix = {};
    fix.lat_deg = next_++;
    fix.valid = true;
    return true;
  }
  bool connected() const override { return life_ > 0; }

 private:
  std::atomic<int>& next_;
  int life_;
};

bool wait_for(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

TEST(GpsThread, AbsentAtStartIsRetriedAndADropIsReopened) {
  std::atomic<int> opens{0}, next{0};
  GpsThread t(
      [&]() -> std::unique_ptr<drivers::GpsSource> {
        // gpsd not up for the first three tries; then a receiver that drops after 5 fixes.
        if (opens++ < 3) throw std::runtime_error("gpsd: cannot connect to localhost:2947");
        return std::make_unique<CountingSource>(next, 5);
      },
      0.01, 0.001);
  t.start();
  // Fixes are taken as the tick takes them: each once, never backwards.
  double last = -1.0;
  int taken = 0;
  ASSERT_TRUE(wait_for(
      [&] {
        drivers::GpsFix f;
        while (t.poll(f)) {
          EXPECT_GT(f.lat_deg, last);
          last = f.lat_deg;
          ++taken;
        }
        return opens.load() >= 6;  // three refusals, then opened, dropped and reopened twice
      },
      20.0));
  t.stop();
  EXPECT_GE(t.open_attempts(), 6u);
  EXPECT_GT(taken, 0);
}

TEST(GpsThread, NothingBeforeTheFirstFix) {
  GpsThread t([]() -> std::unique_ptr<drivers::GpsSource> { throw std::runtime_error("no gpsd"); }, 0.01, 0.001);
  t.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  drivers::GpsFix f;
  EXPECT_FALSE(t.poll(f));
  EXPECT_FALSE(t.connected());
  EXPECT_GT(t.open_attempts(), 1u);
}

}  // namespace
}  // namespace glider::firmware
