#include "drivers/power/power_monitor.h"

#include <stdexcept>

namespace glider::drivers {

PowerMonitor::PowerMonitor(Clock& clock, const PowerMonitorConfig& config)
    : clock_(clock), config_(config), liveness_(clock.now_us()) {
  if (config_.status_period_us <= 0 || config_.heartbeat_period_us <= 0 ||
      config_.status_stale_periods < 1 || config_.heartbeat_stale_periods < 1)
    throw std::invalid_argument("power monitor config: periods must be > 0 and stale counts >= 1");
}

bool PowerMonitor::handle(const CanFrame& f) {
  if (f.error || f.extended) return false;
  if (f.id == proto::can_id(proto::Function::kStatus, proto::NodeId::kPower)) {
    proto::PowerStatus s;
    if (!accept_decode(proto::decode_power_status(f, s), health_.crc_errors, health_.malformed))
      return true;
    liveness_.on_status(f.timestamp_us, s.counter);
    reading_.utime = f.timestamp_us;
    reading_.battery_voltage = s.voltage * proto::kBatteryVoltageLsb;
    reading_.battery_current = s.current * proto::kBatteryCurrentLsb;
    reading_.remaining_Ah = s.remaining * proto::kBatteryChargeLsb_Ah;
    reading_.leak_probes = s.leak_probes;
    health_.heard = true;
    return true;
  }
  if (f.id == proto::can_id(proto::Function::kHeartbeat, proto::NodeId::kPower)) {
    proto::Heartbeat h;
    if (!accept_decode(proto::decode_heartbeat(proto::NodeId::kPower, f, h), health_.crc_errors,
                       health_.malformed))
      return true;
    if (h.version != proto::kProtocolVersion) {
      ++health_.malformed;
      ++health_.version_mismatch;
      health_.node_version = h.version;
      return true;
    }
    liveness_.on_heartbeat(f.timestamp_us);
    health_.state = h.state;
    health_.faults = h.faults;
    health_.heard = true;
    return true;
  }
  return false;
}

PowerHealth PowerMonitor::health() const {
  PowerHealth h = health_;
  const std::int64_t now = clock_.now_us();
  h.status_gaps = liveness_.status_gaps();
  h.status_stale = liveness_.status_stale(now, config_.status_period_us, config_.status_stale_periods);
  h.heartbeat_stale =
      liveness_.heartbeat_stale(now, config_.heartbeat_period_us, config_.heartbeat_stale_periods);
  return h;
}

}  // namespace glider::drivers
