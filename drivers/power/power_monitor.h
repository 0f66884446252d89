#pragma once
// The host side of the power node (docs/can_protocol.md): battery voltage [V], current [A]
// (> 0 discharging), remaining charge [Ah], leak probes, the node's faults and state, and
// staleness like the actuator links. A heartbeat of a protocol version it does not speak is
// refused as the actuator links refuse it (counted, the node not taken as alive). Never throws
// after construction.
#include <cstdint>

#include "drivers/can/actuator_protocol.h"
#include "drivers/can/can_dispatcher.h"
#include "drivers/can/node_liveness.h"
#include "drivers/clock.h"

namespace glider::drivers {

struct PowerMonitorConfig {
  std::int64_t status_period_us = 100000;
  int status_stale_periods = 3;
  std::int64_t heartbeat_period_us = 200000;
  int heartbeat_stale_periods = 3;
};

struct PowerReading {
  std::int64_t utime = 0;  // [us] receive time of the status; 0 before the first
  double battery_voltage = 0.0;  // [V]
  double battery_current = 0.0;  // [A]
  double remaining_Ah = 0.0;     // [Ah]
  std::uint8_t leak_probes = 0;  // bit i: probe i wet
  bool leak_detected() const { return leak_probes != 0; }
};

struct PowerHealth {
  proto::NodeState state = proto::NodeState::kBoot;
  std::uint8_t faults = 0;
  bool heard = false;
  bool status_stale = true;
  bool heartbeat_stale = true;
  std::uint64_t crc_errors = 0;
  std::uint64_t malformed = 0;          // includes a heartbeat of another protocol version
  std::uint64_t version_mismatch = 0;   // heartbeats of a protocol version we do not speak
  std::uint8_t node_version = 0;        // the version of the last such heartbeat (0: none)
  std::uint64_t status_gaps = 0;
};

class PowerMonitor final : public CanFrameHandler {
 public:
  PowerMonitor(Clock& clock, const PowerMonitorConfig& config = {});
  bool handle(const CanFrame& frame) override;
  const PowerReading& reading() const { return reading_; }
  PowerHealth health() const;

 private:
  Clock& clock_;
  PowerMonitorConfig config_;
  PowerReading reading_;
  PowerHealth health_;
  NodeLiveness liveness_;
};

}  // namespace glider::drivers
