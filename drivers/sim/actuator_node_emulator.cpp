#include "drivers/sim/actuator_node_emulator.h"
#include "drivers/sim/periodic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace glider::drivers {

using proto::Command;
using proto::NodeState;

namespace {
constexpr std::uint8_t kLiveFaults = proto::kFaultLeak | proto::kFaultLowVoltage;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("actuator node config: ") + what);
}
}  // namespace

void ActuatorNodeConfig::validate() const {
  require(travel_min < travel_max, "travel_min must be below travel_max");
  require(max_rate > 0.0, "max_rate must be > 0");
  require(deadband >= 0.0, "deadband must be >= 0");
  require(safe_position >= travel_min && safe_position <= travel_max, "safe_position outside travel");
  require(emergency_position >= travel_min && emergency_position <= travel_max,
          "emergency_position outside travel");
  require(initial_position >= travel_min && initial_position <= travel_max,
          "initial_position outside travel");
  require(command_timeout_us > 0 && status_period_us > 0 && heartbeat_period_us > 0 &&
              stall_detect_us > 0,
          "periods and timeouts must be > 0");
  require(idle_current >= 0.0 && moving_current >= 0.0 && stall_current >= 0.0 &&
              overcurrent_limit > 0.0,
          "currents must be >= 0 and the overcurrent limit > 0");
  std::int16_t probe = 0;
  require(proto::quantize_i16(travel_min, scale.position_lsb, probe) == proto::Quantize::kOk &&
              proto::quantize_i16(travel_max, scale.position_lsb, probe) == proto::Quantize::kOk,
          "travel does not fit the protocol's position scale");
}

ActuatorNodeEmulator::ActuatorNodeEmulator(CanBus& port, Clock& clock, const ActuatorNodeConfig& config)
    : port_(port), clock_(clock), config_(config) {
  config_.validate();
  position_ = target_ = config_.initial_position;
  current_ = config_.idle_current;
  boot_us_ = last_us_ = last_command_us_ = clock_.now_us();
  next_heartbeat_us_ = boot_us_;
  next_status_us_ = boot_us_ + config_.status_period_us / 2;  // phase status off the heartbeat
  const CanFilter filters[2] = {
      CanFilter::standard(proto::can_id(proto::Function::kSetpoint, config_.node)),
      CanFilter::standard(proto::kEmergencyId)};
  port_.set_filters(filters, 2);
}

double ActuatorNodeEmulator::rate_limit(int /*direction*/) const { return config_.max_rate; }

double ActuatorNodeEmulator::motor_current(double /*rate*/) const { return config_.moving_current; }

void ActuatorNodeEmulator::set_target(double target, bool force_start) {
  target_ = std::clamp(target, config_.travel_min, config_.travel_max);
  if (force_start || motor_on_ || std::abs(target_ - position_) > config_.deadband)
    motor_on_ = std::abs(target_ - position_) > 0.0;
}

void ActuatorNodeEmulator::handle(const CanFrame& f) {
  if (f.id == proto::kEmergencyId) {
    proto::EmergencySurface e;
    if (proto::decode_emergency(f, e) != proto::Decode::kOk) {
      ++frames_rejected_;
      return;
    }
    emergency_ = true;
    safe_ = false;
    set_target(config_.emergency_position, true);
    return;
  }
  proto::Setpoint sp;
  if (proto::decode_setpoint(config_.node, f, sp) != proto::Decode::kOk) {
    ++frames_rejected_;
    return;
  }
  last_command_us_ = f.timestamp_us;
  got_setpoint_ = true;
  fault_bits_ &= static_cast<std::uint8_t>(~proto::kFaultCommandTimeout);
  switch (sp.command) {
    case Command::kGoto: {
      if (emergency_) break;  // latched until kClearFaults
      safe_ = false;
      const double wanted = sp.value * config_.scale.position_lsb;
      // A setpoint at the travel end arrives rounded to the wire's LSB: within half an LSB it is
      // the end itself, not beyond it.
      const double tol = 0.5 * config_.scale.position_lsb;
      const bool out_of_travel = wanted < config_.travel_min - tol || wanted > config_.travel_max + tol;
      if (out_of_travel)
        fault_bits_ |= proto::kFaultTravelLimit;
      else
        fault_bits_ &= static_cast<std::uint8_t>(~proto::kFaultTravelLimit);
      commanded_rate_ = sp.max_rate * config_.scale.rate_lsb;
      set_target(wanted, false);
      break;
    }
    case Command::kHold:
      if (emergency_) break;
      safe_ = false;
      target_ = position_;
      motor_on_ = false;
      break;
    case Command::kSafe:
      if (emergency_) break;
      safe_ = true;
      commanded_rate_ = 0.0;
      set_target(config_.safe_position, true);
      break;
    case Command::kClearFaults:
      fault_bits_ &= kLiveFaults;
      emergency_ = false;
      safe_ = false;
      stall_us_ = 0;
      target_ = position_;
      motor_on_ = false;
      break;
  }
}

void ActuatorNodeEmulator::step(double dt) {
  if (faults_.encoder_failed) fault_bits_ |= proto::kFaultEncoder;
  if (faults_.overtemperature) fault_bits_ |= proto::kFaultOvertemperature;
  fault_bits_ = static_cast<std::uint8_t>(
      (fault_bits_ & ~kLiveFaults) | (faults_.leak ? proto::kFaultLeak : 0) |
      (faults_.low_voltage ? proto::kFaultLowVoltage : 0));
  rate_ = 0.0;
  current_ = config_.idle_current;
  if (fault_bits_ & proto::kMotorDisablingFaults) {
    motor_on_ = false;
    stall_us_ = 0;
  } else if (motor_on_) {
    const double err = target_ - position_;
    const int dir = err > 0.0 ? 1 : -1;
    double r = rate_limit(dir);
    if (commanded_rate_ > 0.0) r = std::min(r, commanded_rate_);
    if (faults_.jammed || !(r > 0.0)) {
      current_ = config_.stall_current;
      stall_us_ += static_cast<std::int64_t>(std::llround(dt * 1e6));
      if (stall_us_ >= config_.stall_detect_us) {
        fault_bits_ |= proto::kFaultStall;
        motor_on_ = false;
      }
    } else {
      stall_us_ = 0;
      const double d = r * dt;
      if (d >= std::abs(err)) {
        position_ = target_;
        rate_ = dt > 0.0 ? err / dt : 0.0;
        motor_on_ = false;
      } else {
        position_ += dir * d;
        rate_ = dir * r;
      }
      current_ = motor_current(rate_);
    }
  }
  current_ += faults_.extra_current;
  if (current_ > config_.overcurrent_limit) {
    fault_bits_ |= proto::kFaultOvercurrent;
    motor_on_ = false;
  }
}

void ActuatorNodeEmulator::integrate_to(std::int64_t t_us) {
  if (t_us <= last_us_) return;
  const std::int64_t t_timeout = last_command_us_ + config_.command_timeout_us;
  const bool timed_out = (fault_bits_ & proto::kFaultCommandTimeout) != 0;
  if (!timed_out && !emergency_ && t_timeout < t_us) {
    if (t_timeout > last_us_) {
      step(static_cast<double>(t_timeout - last_us_) * 1e-6);
      last_us_ = t_timeout;
    }
    fault_bits_ |= proto::kFaultCommandTimeout;
    safe_ = true;
    commanded_rate_ = 0.0;
    if (config_.timeout_holds) {
      target_ = position_;
      motor_on_ = false;
    } else {
      set_target(config_.safe_position, true);
    }
  }
  step(static_cast<double>(t_us - last_us_) * 1e-6);
  last_us_ = t_us;
}

void ActuatorNodeEmulator::refresh_state() {
  if (emergency_)
    state_ = NodeState::kEmergency;
  else if (fault_bits_ & proto::kMotorDisablingFaults)
    state_ = NodeState::kFault;
  else if (safe_)
    state_ = NodeState::kSafe;
  else if (motor_on_)
    state_ = NodeState::kMoving;
  else if (got_setpoint_)
    state_ = NodeState::kHolding;
  else
    state_ = NodeState::kIdle;
}

void ActuatorNodeEmulator::send_status() {
  proto::Status s;
  if (faults_.encoder_failed) {
    s.position = proto::kNotAvailable;
  } else {
    proto::quantize_i16(position_, config_.scale.position_lsb, s.position);
  }
  proto::quantize_i16(rate_, config_.scale.rate_lsb, s.rate);
  proto::quantize_u8(current_, proto::kCurrentLsb, s.current);
  s.faults = fault_bits_;
  s.state = state_;
  s.counter = status_counter_;
  status_counter_ = (status_counter_ + 1) & 0x0F;
  CanFrame f;
  if (proto::encode_status(config_.node, s, f)) port_.send(f);
}

void ActuatorNodeEmulator::send_heartbeat() {
  proto::Heartbeat h;
  h.state = state_;
  h.faults = fault_bits_;
  h.uptime_ms = static_cast<std::uint32_t>((last_us_ - boot_us_) / 1000);
  h.counter = heartbeat_counter_;
  heartbeat_counter_ = (heartbeat_counter_ + 1) & 0x0F;
  CanFrame f;
  if (proto::encode_heartbeat(config_.node, h, f)) port_.send(f);
}

void ActuatorNodeEmulator::update() {
  const std::int64_t now = clock_.now_us();
  CanFrame f;
  while (port_.receive(f) == CanStatus::kOk) {
    if (faults_.silent || f.error) continue;
    integrate_to(std::clamp(f.timestamp_us, last_us_, now));
    handle(f);
  }
  integrate_to(now);
  refresh_state();
  if (faults_.silent) {
    next_status_us_ = now + config_.status_period_us;
    next_heartbeat_us_ = now + config_.heartbeat_period_us;
    return;
  }
  if (take_due(now, next_heartbeat_us_, config_.heartbeat_period_us)) send_heartbeat();
  if (take_due(now, next_status_us_, config_.status_period_us)) send_status();
}

}  // namespace glider::drivers
