#pragma once
// Applies a FaultPlan to the HIL world while it runs: each fault at its time, at the level where a
// real fault would be met (the simulated I2C and CAN buses, the node emulators, the truth the
// sensor emulators are fed, the command channel), and removes it after its duration. The drivers,
// the supervisor and the rest of the runtime are the real ones and are told nothing.
//
// HilWorld::advance_to calls update(); in lockstep that is the loop thread, at real time too.
// update() allocates nothing. Command-channel faults publish on the runtime's own LCM URL from a
// second LCM instance, as another sender on the network would (so they need a udpm:// URL).
// Each fault applied or removed is said on stderr, one line, with its utime:
//   gliderd: fault 0 leak applied utime=201000000
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "firmware/config/runtime_config.h"
#include "firmware/hil/fault_plan.h"

namespace lcm {
class LCM;
}

namespace glider::firmware {

class HilWorld;

class FaultInjector {
 public:
  // t0_us: the start of the run on the world's clock (fault times count from it).
  // Throws ConfigError for a plan the mode cannot carry out (a command fault without udpm://, no key).
  FaultInjector(FaultPlan plan, HilWorld& world, const RuntimeConfig& config, std::int64_t t0_us);
  ~FaultInjector();
  FaultInjector(const FaultInjector&) = delete;
  FaultInjector& operator=(const FaultInjector&) = delete;

  void update(std::int64_t t_us);

  struct State {
    bool applied = false;
    bool removed = false;
    std::int64_t applied_us = -1;
    std::int64_t removed_us = -1;
  };
  const std::vector<State>& states() const { return states_; }
  const FaultPlan& plan() const { return plan_; }

 private:
  void apply(std::size_t i, bool on, std::int64_t t_us);
  void while_active(std::size_t i, std::int64_t t_us);
  void refresh_offsets();
  void publish_command(std::int32_t code, std::int64_t utime_offset_us, bool good_key);
  void send_due(std::int64_t t_us);
  void start_hog(int threads);
  void stop_hog();

  FaultPlan plan_;
  HilWorld& world_;
  std::uint8_t imu_address_;
  std::uint8_t pressure_address_;
  std::int64_t t0_us_;
  std::vector<State> states_;
  std::vector<std::uint8_t> key_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::vector<std::uint8_t> buf_;      // encoded command (sized at construction)
  std::vector<std::uint8_t> replay_;   // the bytes of the last valid command, for a replay
  // Sends to come: the command faults repeat theirs (a UDP datagram may be lost on a busy host,
  // the runtime's own telemetry included); the replay resends the bytes of the original.
  struct PendingSend {
    std::int64_t due_us = 0;
    std::size_t fault = 0;
    bool resend = false;  // replay_ as is, else a fresh message of the fault's kind
  };
  std::vector<PendingSend> pending_;
  std::uint64_t noise_ = 0x243F6A8885A308D3ULL;  // xorshift state for malformed bytes
  std::atomic<bool> hog_stop_{false};
  std::vector<std::thread> hog_;
};

}  // namespace glider::firmware
