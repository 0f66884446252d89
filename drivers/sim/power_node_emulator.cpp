#include "drivers/sim/power_node_emulator.h"
#include "drivers/sim/periodic.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace glider::drivers {

namespace {
// Typical NMC 18650 open-circuit voltage against state of charge (manufacturers' curves at 25 C).
constexpr double kSoc[] = {0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
constexpr double kOcv[] = {3.00, 3.30, 3.45, 3.55, 3.62, 3.68, 3.74, 3.80, 3.87, 3.95, 4.05, 4.20};

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("power node config: ") + what);
}
}  // namespace

double li_ion_cell_ocv(double soc) {
  soc = std::clamp(soc, 0.0, 1.0);
  for (std::size_t i = 1; i < sizeof kSoc / sizeof kSoc[0]; ++i) {
    if (soc <= kSoc[i]) {
      const double w = (soc - kSoc[i - 1]) / (kSoc[i] - kSoc[i - 1]);
      return kOcv[i - 1] + w * (kOcv[i] - kOcv[i - 1]);
    }
  }
  return kOcv[sizeof kOcv / sizeof kOcv[0] - 1];
}

void PowerNodeConfig::validate() const {
  require(cells_series >= 1 && cells_series <= 8, "cells_series must be 1..8");
  require(capacity_Ah > 0.0 && capacity_Ah <= 65.0, "capacity_Ah must be in (0, 65] (the wire carries 65.535 Ah)");
  require(initial_soc >= 0.0 && initial_soc <= 1.0, "initial_soc must be in [0, 1]");
  require(internal_resistance >= 0.0, "internal_resistance must be >= 0");
  require(low_voltage_per_cell > 0.0, "low_voltage_per_cell must be > 0");
  require(overcurrent_limit > 0.0, "overcurrent_limit must be > 0");
  require(leak_probes >= 0 && leak_probes <= 4, "leak_probes must be 0..4");
  require(status_period_us > 0 && heartbeat_period_us > 0, "periods must be > 0");
  require(protocol_version <= 15, "protocol_version must be 0..15 (4 bits)");
}

PowerNodeEmulator::PowerNodeEmulator(CanBus& port, Clock& clock, const PowerNodeConfig& config)
    : port_(port), clock_(clock), config_(config) {
  config_.validate();
  remaining_Ah_ = config_.capacity_Ah * config_.initial_soc;
  boot_us_ = last_us_ = next_heartbeat_us_ = clock_.now_us();
  next_status_us_ = boot_us_ + config_.status_period_us / 2;
  const CanFilter f = CanFilter::standard(proto::kEmergencyId);
  port_.set_filters(&f, 1);
}

void PowerNodeEmulator::set_leak(int probe, bool wet) {
  if (probe < 0 || probe >= config_.leak_probes) return;
  const auto bit = static_cast<std::uint8_t>(1U << probe);
  leak_bits_ = static_cast<std::uint8_t>(wet ? (leak_bits_ | bit) : (leak_bits_ & ~bit));
}

double PowerNodeEmulator::terminal_voltage() const {
  return config_.cells_series * li_ion_cell_ocv(soc()) - load_current_ * config_.internal_resistance -
         sag_volts_;
}

void PowerNodeEmulator::integrate_to(std::int64_t t_us) {
  if (t_us <= last_us_) return;
  const double dt_h = static_cast<double>(t_us - last_us_) * 1e-6 / 3600.0;
  remaining_Ah_ = std::clamp(remaining_Ah_ - load_current_ * dt_h, 0.0, config_.capacity_Ah);
  last_us_ = t_us;
}

void PowerNodeEmulator::send_status() {
  proto::PowerStatus s;
  proto::quantize_u16(terminal_voltage(), proto::kBatteryVoltageLsb, s.voltage);
  proto::quantize_i16(load_current_, proto::kBatteryCurrentLsb, s.current);
  proto::quantize_u16(remaining_Ah_, proto::kBatteryChargeLsb_Ah, s.remaining);
  s.leak_probes = leak_bits_;
  s.counter = status_counter_;
  status_counter_ = (status_counter_ + 1) & 0x0F;
  CanFrame f;
  if (proto::encode_power_status(s, f)) port_.send(f);
}

void PowerNodeEmulator::send_heartbeat() {
  proto::Heartbeat h;
  h.state = state_;
  h.faults = fault_bits_;
  h.uptime_ms = static_cast<std::uint32_t>((last_us_ - boot_us_) / 1000);
  h.counter = heartbeat_counter_;
  h.version = config_.protocol_version;
  heartbeat_counter_ = (heartbeat_counter_ + 1) & 0x0F;
  CanFrame f;
  if (proto::encode_heartbeat(proto::NodeId::kPower, h, f)) port_.send(f);
}

void PowerNodeEmulator::update() {
  const std::int64_t now = clock_.now_us();
  CanFrame f;
  while (port_.receive(f) == CanStatus::kOk) {
    if (silent_ || f.error) continue;
    proto::EmergencySurface e;
    if (proto::decode_emergency(f, e) == proto::Decode::kOk) {
      emergency_ = true;
      if (e.flags & proto::kEmergencyDropWeight) drop_weight_released_ = true;  // burn wire fired
    }
  }
  integrate_to(now);
  const double v = terminal_voltage();
  fault_bits_ = static_cast<std::uint8_t>(
      (leak_bits_ ? proto::kFaultLeak : 0) |
      (v < config_.cells_series * config_.low_voltage_per_cell ? proto::kFaultLowVoltage : 0) |
      (load_current_ > config_.overcurrent_limit ? proto::kFaultOvercurrent : 0) |
      (overtemperature_ ? proto::kFaultOvertemperature : 0));
  state_ = emergency_ ? proto::NodeState::kEmergency
                      : (fault_bits_ ? proto::NodeState::kFault : proto::NodeState::kHolding);
  if (silent_) {
    next_status_us_ = now + config_.status_period_us;
    next_heartbeat_us_ = now + config_.heartbeat_period_us;
    return;
  }
  if (take_due(now, next_heartbeat_us_, config_.heartbeat_period_us)) send_heartbeat();
  if (take_due(now, next_status_us_, config_.status_period_us)) send_status();
}

}  // namespace glider::drivers
