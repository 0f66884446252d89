#include "firmware/hil/fault_injector.h"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <limits>

#include "firmware/config/yaml_fields.h"
#include "firmware/hil/hil_world.h"
#include "firmware/telemetry/command_auth.h"
#include "glider_msgs/command_t.hpp"

namespace glider::firmware {
namespace {

bool is_command_fault(FaultKind k) {
  return k == FaultKind::kMalformedCommand || k == FaultKind::kForgedCommand ||
         k == FaultKind::kReplayedCommand || k == FaultKind::kWallClockJump;
}

std::int64_t wall_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

drivers::ActuatorNodeEmulator& node(HilWorld& w, FaultTarget t) {
  switch (t) {
    case FaultTarget::kBallastPump: return w.nodes().ballast_pump();
    case FaultTarget::kRudder: return w.nodes().rudder();
    default: return w.nodes().moving_mass();
  }
}

drivers::SimCanPort* host_port(HilWorld& w) { return dynamic_cast<drivers::SimCanPort*>(&w.can_host()); }

std::int64_t to_us(double s) { return static_cast<std::int64_t>(s * 1e6 + 0.5); }

}  // namespace

FaultInjector::FaultInjector(FaultPlan plan, HilWorld& world, const RuntimeConfig& config, std::int64_t t0_us)
    : plan_(std::move(plan)),
      world_(world),
      imu_address_(static_cast<std::uint8_t>(config.sensors.imu_address)),
      pressure_address_(static_cast<std::uint8_t>(config.sensors.pressure_address)),
      t0_us_(t0_us),
      states_(plan_.faults.size()) {
  bool commands = false;
  for (const Fault& f : plan_.faults) commands = commands || is_command_fault(f.kind);
  if (commands) {
    const std::string& url = config.telemetry.lcm_url;
    if (url.rfind("udpm://", 0) != 0)
      throw ConfigError(plan_.file + ": command-channel faults reach the runtime only over udpm:// (the "
                        "telemetry URL is " + url + ")");
    lcm_ = std::make_unique<lcm::LCM>(url);
    if (!lcm_->good()) throw ConfigError(plan_.file + ": cannot open LCM " + url + " for command faults");
    try {
      key_ = load_command_key(config.security.key_file);
    } catch (const std::exception& e) {
      throw ConfigError(plan_.file + ": command faults need the command key: " + e.what());
    }
    buf_.resize(4096);
    replay_.reserve(4096);
    pending_.reserve(4 * plan_.faults.size());
  }
}

FaultInjector::~FaultInjector() { stop_hog(); }

void FaultInjector::update(std::int64_t t_us) {
  const std::int64_t t = t_us - t0_us_;
  bool offsets_changed = false;
  for (std::size_t i = 0; i < plan_.faults.size(); ++i) {
    const Fault& f = plan_.faults[i];
    State& s = states_[i];
    if (!s.applied && t >= to_us(f.at_s)) {
      s.applied = true;
      s.applied_us = t_us;
      apply(i, true, t_us);
      offsets_changed = true;
    }
    if (s.applied && !s.removed && f.duration_s > 0.0 && t >= to_us(f.at_s + f.duration_s)) {
      s.removed = true;
      s.removed_us = t_us;
      apply(i, false, t_us);
      offsets_changed = true;
    }
    if (s.applied && !s.removed) while_active(i, t_us);
  }
  if (offsets_changed) refresh_offsets();
  if (!pending_.empty()) send_due(t_us);
}

void FaultInjector::send_due(std::int64_t t_us) {
  for (std::size_t k = 0; k < pending_.size();) {
    const PendingSend p = pending_[k];
    if (t_us < p.due_us) {
      ++k;
      continue;
    }
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(k));
    const Fault& f = plan_.faults[p.fault];
    if (p.resend) {
      lcm_->publish("GLIDER_COMMAND", replay_.data(), static_cast<unsigned int>(replay_.size()));
    } else if (f.kind == FaultKind::kForgedCommand) {
      publish_command(static_cast<std::int32_t>(CommandCode::kAbort), 0, false);
    } else if (f.kind == FaultKind::kWallClockJump) {
      publish_command(static_cast<std::int32_t>(CommandCode::kClearAbort), -to_us(f.value), true);
    }
    std::fprintf(stderr, "gliderd: fault %zu %s %s utime=%" PRId64 "\n", p.fault, to_string(f.kind),
                 p.resend ? "resent" : "sent again", t_us);
  }
}

// The truth offsets are the sum over the active faults, so faults that overlap add up and each
// one's removal takes away only its own part.
void FaultInjector::refresh_offsets() {
  HilSensorOffsets o;
  for (std::size_t i = 0; i < plan_.faults.size(); ++i) {
    if (!states_[i].applied || states_[i].removed) continue;
    const Fault& f = plan_.faults[i];
    switch (f.kind) {
      case FaultKind::kPressureSpike: o.pressure_pa += f.value; break;
      case FaultKind::kImuSpike:
        o.angular_rate_rad_s += Eigen::Vector3d(f.value, f.value, f.value);
        o.specific_force_m_s2 += Eigen::Vector3d(f.value2, 0.0, 0.0);
        break;
      case FaultKind::kMagBad: o.magnetic_field_t += Eigen::Vector3d(f.value, 0.0, 0.0); break;
      default: break;
    }
  }
  world_.sensor_offsets() = o;
}

void FaultInjector::apply(std::size_t i, bool on, std::int64_t t_us) {
  const Fault& f = plan_.faults[i];
  drivers::I2cSimBus& i2c = world_.i2c_sim();
  const std::uint8_t dev = f.target == FaultTarget::kImu ? imu_address_ : pressure_address_;
  switch (f.kind) {
    case FaultKind::kLeak: world_.nodes().power().set_leak(f.count, on); break;
    case FaultKind::kPressureStop:
      i2c.inject_nack_burst(pressure_address_, on ? std::numeric_limits<int>::max() : 0);
      break;
    case FaultKind::kImuStop:
      i2c.inject_nack_burst(imu_address_, on ? std::numeric_limits<int>::max() : 0);
      break;
    case FaultKind::kImuFreeze:
      if (on) {
        i2c.set_stuck_data(imu_address_, static_cast<std::uint8_t>(f.count));
      } else {
        i2c.clear_stuck_data(imu_address_);
      }
      break;
    case FaultKind::kI2cNackBurst:
      // The burst is a count of transfers; its duration only marks the fault's window.
      if (on) i2c.inject_nack_burst(dev, f.count);
      break;
    case FaultKind::kI2cHung: i2c.set_hung(on); break;
    case FaultKind::kI2cBitFlips: i2c.set_bit_flip_probability(on ? f.value : 0.0); break;
    case FaultKind::kPressureSpike:
    case FaultKind::kImuSpike:
    case FaultKind::kMagBad: break;  // refresh_offsets()
    case FaultKind::kCanBusOff:
    case FaultKind::kCanDisconnect:
      if (drivers::SimCanPort* p = host_port(world_)) {
        drivers::SimCanFaults c;
        if (on && f.kind == FaultKind::kCanBusOff) c.tx_corrupt_probability = 1.0;
        if (on && f.kind == FaultKind::kCanDisconnect) c.disconnected = true;
        p->set_faults(c);
      }
      break;
    case FaultKind::kActuatorStall:
    case FaultKind::kActuatorSilent: {
      drivers::ActuatorNodeEmulator& n = node(world_, f.target);
      drivers::ActuatorNodeFaults nf = n.faults();
      (f.kind == FaultKind::kActuatorStall ? nf.jammed : nf.silent) = on;
      n.set_faults(nf);
      break;
    }
    case FaultKind::kBatterySag: world_.nodes().power().set_voltage_sag(on ? f.value : 0.0); break;
    case FaultKind::kMalformedCommand: break;  // while_active()
    case FaultKind::kForgedCommand:
      if (on) {
        publish_command(static_cast<std::int32_t>(CommandCode::kAbort), 0, false);
        for (int k = 1; k <= 2; ++k) pending_.push_back({t_us + k * 2000000, i, false});
      }
      break;
    case FaultKind::kReplayedCommand:
      if (on) {
        publish_command(static_cast<std::int32_t>(CommandCode::kClearAbort), 0, true);
        for (int k = 1; k <= 3; ++k) pending_.push_back({t_us + k * 2000000, i, true});
      }
      break;
    case FaultKind::kWallClockJump:
      // The vehicle's wall clock is off by jump_s: the same as an operator's command whose time is
      // off by -jump_s. The loop runs on CLOCK_MONOTONIC (or simulated time) and does not see it.
      if (on) {
        publish_command(static_cast<std::int32_t>(CommandCode::kClearAbort), -to_us(f.value), true);
        for (int k = 1; k <= 2; ++k) pending_.push_back({t_us + k * 2000000, i, false});
      }
      break;
    case FaultKind::kCpuHog:
      if (on) {
        start_hog(f.count);
      } else {
        stop_hog();
      }
      break;
    case FaultKind::kPromBad: {
      // What the driver reads at its next reset: a CRC-4 that does not match (a bit flipped in
      // C3), or all zeros (CRC-4 0 matches; no real chip has such coefficients).
      drivers::Ms5837Prom prom = drivers::ms5837_example_prom();
      if (on && f.count == 1) prom.fill(0);
      if (on && f.count == 0) prom[3] ^= 0x0100;
      world_.pressure_chip().set_prom(prom);
      break;
    }
  }
  std::fprintf(stderr, "gliderd: fault %zu %s %s utime=%" PRId64 "\n", i, to_string(f.kind),
               on ? "applied" : "removed", t_us);
}

void FaultInjector::while_active(std::size_t i, std::int64_t) {
  const Fault& f = plan_.faults[i];
  if (f.kind != FaultKind::kMalformedCommand || !lcm_) return;
  // Every advance: per_step messages of random length and bytes (a truncated or foreign message
  // decodes to nothing; the runtime must count it and drop it).
  for (int k = 0; k < f.count; ++k) {
    noise_ ^= noise_ << 13;
    noise_ ^= noise_ >> 7;
    noise_ ^= noise_ << 17;
    const std::size_t n = 1 + static_cast<std::size_t>(noise_ % 120);
    std::uint64_t x = noise_;
    for (std::size_t b = 0; b < n; ++b) {
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;
      buf_[b] = static_cast<std::uint8_t>(x >> 56);
    }
    lcm_->publish("GLIDER_COMMAND", buf_.data(), static_cast<unsigned int>(n));
  }
}

void FaultInjector::publish_command(std::int32_t code, std::int64_t utime_offset_us, bool good_key) {
  if (!lcm_) return;
  glider_msgs::command_t m{};
  m.utime = wall_now_us() + utime_offset_us;
  m.counter = wall_now_us();
  m.command = code;
  m.argument = "";
  if (good_key) {
    sign_command(key_, m);
  } else {
    CommandKey wrong(32, 0x5A);
    sign_command(wrong, m);
  }
  const int n = m.getEncodedSize();
  if (n <= 0 || static_cast<std::size_t>(n) > buf_.size()) return;
  m.encode(buf_.data(), 0, n);
  lcm_->publish("GLIDER_COMMAND", buf_.data(), static_cast<unsigned int>(n));
  replay_.assign(buf_.begin(), buf_.begin() + n);
}

void FaultInjector::start_hog(int threads) {
  stop_hog();
  hog_stop_.store(false);
  for (int k = 0; k < threads; ++k) {
    hog_.emplace_back([this] {
      volatile std::uint64_t x = 0;
      while (!hog_stop_.load(std::memory_order_relaxed)) x = x + 1;
    });
  }
}

void FaultInjector::stop_hog() {
  hog_stop_.store(true);
  for (std::thread& t : hog_) t.join();
  hog_.clear();
}

}  // namespace glider::firmware
