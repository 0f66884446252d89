// The loop watchdog on its own thread and its own CAN port: while the loop kicks it stays quiet;
// when the loop stalls past the timeout it trips (latched) and its emergency broadcast puts every
// actuator node into the emergency state by itself, the loop being of no help.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "drivers/can/actuator_protocol.h"
#include "drivers/sim/can_actuator_nodes.h"
#include "drivers/steady_clock.h"
#include "firmware/app/realtime.h"
#include "firmware/app/watchdog.h"

namespace glider::firmware {
namespace {

using drivers::proto::NodeState;

// Runs the nodes (and kicks the watchdog when asked) for `seconds` of real time.
void run_for(double seconds, drivers::SimActuatorNodes& nodes, LoopWatchdog* kick) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (kick) kick->kick(monotonic_us());
    nodes.update(101325.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TEST(LoopWatchdog, QuietWhileKickedTripsAndSurfacesWhenTheLoopStalls) {
  drivers::SteadyClock clock;
  drivers::SimActuatorNodes nodes(clock);
  drivers::CanBus& port = nodes.bus().attach("watchdog");
  const std::int64_t timeout_us = 200000;
  LoopWatchdog wd(port, timeout_us);
  wd.start();
  run_for(0.8, nodes, &wd);  // a loop that ticks every 5 ms
  EXPECT_FALSE(wd.tripped());
  EXPECT_NE(nodes.moving_mass().state(), NodeState::kEmergency);

  const std::int64_t stalled_at = monotonic_us();
  wd.kick(stalled_at);  // the loop's last tick
  std::int64_t tripped_at = -1;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < end && tripped_at < 0) {
    nodes.update(101325.0);
    if (wd.tripped()) tripped_at = monotonic_us();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_GT(tripped_at, 0) << "the watchdog never tripped";
  // It checks every timeout/4: a trip between the timeout and 1.25 x timeout (plus scheduling).
  EXPECT_GE(tripped_at - stalled_at, timeout_us);
  EXPECT_LT(tripped_at - stalled_at, timeout_us + timeout_us / 4 + 200000);
  run_for(0.3, nodes, nullptr);
  EXPECT_EQ(nodes.moving_mass().state(), NodeState::kEmergency);
  EXPECT_EQ(nodes.ballast_pump().state(), NodeState::kEmergency);
  EXPECT_EQ(nodes.rudder().state(), NodeState::kEmergency);
  // Latched: kicks again do not clear it (the supervisor's abort is cleared by the operator).
  run_for(0.3, nodes, &wd);
  EXPECT_TRUE(wd.tripped());
  EXPECT_EQ(wd.trips(), 1);
  wd.stop();
}

}  // namespace
}  // namespace glider::firmware
