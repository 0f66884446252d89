#pragma once
// The power node: battery monitor (pack voltage, current, remaining charge), leak probes, and the
// drop-weight release, on the CAN bus (docs/can_protocol.md: status 0x193 at 10 Hz, heartbeat 0x713
// at 5 Hz; it acts on emergency-surface frames with the drop-weight flag).
//
// Battery: a 4S Li-ion pack (Table 1: 14 V operating), 10 Ah by default. Terminal voltage
// V = 4 * OCV(SOC) - I * R with a typical NMC open-circuit curve (3.0 V empty .. 4.2 V full per
// cell) and R = 0.12 Ohm; the charge is coulomb-counted. The load current is truth input: the
// hotel load (computer, sensors) plus what the actuator emulators draw (set_load_current()).
// Faults: kFaultLowVoltage below 3.1 V per cell, kFaultLeak while any probe is wet,
// kFaultOvercurrent above the limit, kFaultOvertemperature injectable.
#include <cstdint>

#include "drivers/can/actuator_protocol.h"
#include "drivers/can/can_bus.h"
#include "drivers/clock.h"

namespace glider::drivers {

struct PowerNodeConfig {
  int cells_series = 4;
  double capacity_Ah = 10.0;       // [Ah]
  double initial_soc = 1.0;        // [-] 0..1
  double internal_resistance = 0.12;  // [Ohm] pack
  double low_voltage_per_cell = 3.1;  // [V]
  double overcurrent_limit = 10.0;    // [A]
  int leak_probes = 2;                // forward end cap, aft end cap (<= 4)
  std::int64_t status_period_us = 100000;
  std::int64_t heartbeat_period_us = 200000;
  std::uint8_t protocol_version = proto::kProtocolVersion;  // another value: a node of another firmware
  void validate() const;  // throws std::invalid_argument naming the bad field
};

// Open-circuit voltage of one Li-ion (NMC) cell [V] at a state of charge in [0, 1].
double li_ion_cell_ocv(double soc);

class PowerNodeEmulator {
 public:
  PowerNodeEmulator(CanBus& port, Clock& clock, const PowerNodeConfig& config = {});

  void update();

  // Truth inputs.
  void set_load_current(double amps) { load_current_ = amps; }
  void set_leak(int probe, bool wet);
  void set_overtemperature(bool hot) { overtemperature_ = hot; }
  void set_silent(bool silent) { silent_ = silent; }
  // Fault: the terminal voltage sags by this much [V] (a weak cell, a cold pack); 0 clears it.
  void set_voltage_sag(double volts) { sag_volts_ = volts; }

  // Truth outputs.
  double terminal_voltage() const;
  double remaining_Ah() const { return remaining_Ah_; }
  double soc() const { return remaining_Ah_ / config_.capacity_Ah; }
  bool drop_weight_released() const { return drop_weight_released_; }
  std::uint8_t fault_bits() const { return fault_bits_; }
  proto::NodeState state() const { return state_; }

 private:
  void integrate_to(std::int64_t t_us);
  void send_status();
  void send_heartbeat();

  CanBus& port_;
  Clock& clock_;
  PowerNodeConfig config_;
  double load_current_ = 0.0;
  double remaining_Ah_;
  std::uint8_t leak_bits_ = 0;
  bool overtemperature_ = false;
  bool silent_ = false;
  double sag_volts_ = 0.0;
  bool drop_weight_released_ = false;
  bool emergency_ = false;
  std::uint8_t fault_bits_ = 0;
  proto::NodeState state_ = proto::NodeState::kIdle;
  std::int64_t boot_us_, last_us_, next_status_us_, next_heartbeat_us_;
  std::uint8_t status_counter_ = 0, heartbeat_counter_ = 0;
};

}  // namespace glider::drivers
