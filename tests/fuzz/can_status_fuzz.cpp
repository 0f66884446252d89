// CAN status-frame decoding (drivers/can/actuator_protocol.h) and the host side of every node
// that reads them: the three actuator links and the power monitor, behind one CanDispatcher, as
// gliderd wires them. The input is a stream of received frames, 13 bytes each:
//   flags, id (2 bytes, LE), dlc, data[8], dt (ms to the next frame)
// flags bit 0: put the right CRC-8 in byte 7 (so that the decoders' value checks are reached);
// bit 1 extended, bit 2 remote, bit 3 error frame; bit 4: the id is one of the protocol's (low
// byte picks it) rather than any 11/29-bit value; bit 5: the host sends a setpoint first.
// Promises checked: a frame that decodes re-encodes to the same frame (decode(encode(m)) == m is
// the protocol's; this is its converse for every accepted frame), nothing decoded is non-finite.
#include <cmath>
#include <cstring>

#include "drivers/actuators/ballast_pump_driver.h"
#include "drivers/actuators/moving_mass_driver.h"
#include "drivers/actuators/rudder_driver.h"
#include "drivers/can/actuator_protocol.h"
#include "drivers/can/can_dispatcher.h"
#include "drivers/power/power_monitor.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

using namespace glider::drivers;
namespace proto = glider::drivers::proto;

// Receives what the fuzzer sends; accepts every transmission.
class FuzzCanBus final : public CanBus {
 public:
  CanFrame next;
  bool pending = false;
  CanStatus send(const CanFrame& f) override { return is_valid(f) ? CanStatus::kOk : CanStatus::kInvalidFrame; }
  CanStatus receive(CanFrame& out) override {
    if (!pending) return CanStatus::kNoFrame;
    out = next;
    pending = false;
    return CanStatus::kOk;
  }
  CanStatus receive(CanFrame& out, std::int64_t) override { return receive(out); }
  CanStatus set_filters(const CanFilter*, std::size_t) override { return CanStatus::kOk; }
  CanStatus set_error_mask(std::uint32_t) override { return CanStatus::kOk; }
  CanBusState state() const override { return {}; }
};

constexpr proto::NodeId kNodes[] = {proto::NodeId::kMovingMass, proto::NodeId::kBallastPump,
                                    proto::NodeId::kRudder, proto::NodeId::kPower,
                                    proto::NodeId::kHost, proto::NodeId::kBroadcast};

std::uint32_t protocol_id(std::uint8_t pick) {
  static constexpr proto::Function kFunctions[] = {proto::Function::kEmergency, proto::Function::kSetpoint,
                                                   proto::Function::kStatus, proto::Function::kHeartbeat};
  return proto::can_id(kFunctions[pick % 4], kNodes[(pick / 4) % 6]);
}

void check_round_trips(const CanFrame& f) {
  CanFrame again;
  // Status and setpoints are the actuators' (the power node has its own status layout);
  // heartbeats come from every device node.
  for (int i = 0; i < 4; ++i) {
    const proto::NodeId n = kNodes[i];
    proto::Heartbeat h;
    if (proto::decode_heartbeat(n, f, h) == proto::Decode::kOk) {
      GLIDER_FUZZ_CHECK(proto::encode_heartbeat(n, h, again) && same_content(again, f));
    }
    if (n == proto::NodeId::kPower) continue;
    proto::Status s;
    if (proto::decode_status(n, f, s) == proto::Decode::kOk) {
      GLIDER_FUZZ_CHECK(proto::encode_status(n, s, again) && same_content(again, f));
    }
    proto::Setpoint sp;
    if (proto::decode_setpoint(n, f, sp) == proto::Decode::kOk) {
      GLIDER_FUZZ_CHECK(proto::encode_setpoint(n, sp, again) && same_content(again, f));
    }
  }
  proto::PowerStatus p;
  if (proto::decode_power_status(f, p) == proto::Decode::kOk) {
    GLIDER_FUZZ_CHECK(proto::encode_power_status(p, again) && same_content(again, f));
  }
  proto::EmergencySurface e;
  if (proto::decode_emergency(f, e) == proto::Decode::kOk) {
    GLIDER_FUZZ_CHECK(proto::encode_emergency(e, again) && same_content(again, f));
  }
}

void check_reading(const ActuatorReading& r) {
  if (r.position_valid) GLIDER_FUZZ_CHECK(std::isfinite(r.position) && std::isfinite(r.rate));
  GLIDER_FUZZ_CHECK(std::isfinite(r.current) && r.current >= 0.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glider::fuzz::Bytes in(data, size);
  ManualClock clock(1'000'000);
  FuzzCanBus bus;
  CanDispatcher dispatcher(bus);
  MovingMassDriver moving_mass(bus, clock);
  BallastPumpDriver pump(bus, clock);
  RudderDriver rudder(bus, clock);
  PowerMonitor power(clock);
  dispatcher.add(moving_mass);
  dispatcher.add(pump);
  dispatcher.add(rudder);
  dispatcher.add(power);
  while (!in.empty()) {
    const std::uint8_t flags = in.u8();
    const std::uint16_t raw = in.u16();
    CanFrame f;
    f.extended = (flags & 0x02) != 0;
    f.rtr = (flags & 0x04) != 0;
    f.error = (flags & 0x08) != 0;
    if (flags & 0x10) {
      f.id = protocol_id(static_cast<std::uint8_t>(raw));
    } else {
      f.id = f.extended ? (raw | (static_cast<std::uint32_t>(raw) << 13)) & kCanEffMask : raw & kCanSffMask;
    }
    f.dlc = in.u8();
    in.take(f.data.data(), f.data.size());
    if (flags & 0x01) f.data[7] = proto::frame_crc(f.id, f.data.data());
    if (flags & 0x20) {
      const double target = static_cast<std::int8_t>(f.data[0]) * 1e-3;
      moving_mass.command_position(target);
      pump.command_volume(target * 1e-3);
      rudder.command_angle(target * 10.0);
    }
    clock.advance_us(static_cast<std::int64_t>(in.u8()) * 1000);
    check_round_trips(f);
    f.timestamp_us = clock.now_us();
    if (!is_valid(f)) continue;  // a bus never delivers it (SocketCAN refuses such an id)
    bus.next = f;
    bus.pending = true;
    dispatcher.poll();
    moving_mass.tick();
    pump.tick();
    rudder.tick();
    check_reading(moving_mass.reading());
    check_reading(pump.reading());
    check_reading(rudder.reading());
    const PowerReading& pr = power.reading();
    GLIDER_FUZZ_CHECK(std::isfinite(pr.battery_voltage) && std::isfinite(pr.battery_current) &&
                      std::isfinite(pr.remaining_Ah));
    (void)moving_mass.health();
    (void)power.health();
  }
  return 0;
}
