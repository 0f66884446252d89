#include "firmware/hil/fault_plan.h"

#include <yaml-cpp/yaml.h>

#include "firmware/config/runtime_config.h"
#include "firmware/config/yaml_fields.h"

namespace glider::firmware {
namespace {

struct KindName {
  FaultKind kind;
  const char* name;
};

constexpr KindName kKinds[] = {
    {FaultKind::kLeak, "leak"},
    {FaultKind::kPressureStop, "pressure_stop"},
    {FaultKind::kImuStop, "imu_stop"},
    {FaultKind::kImuFreeze, "imu_freeze"},
    {FaultKind::kI2cNackBurst, "i2c_nack_burst"},
    {FaultKind::kI2cHung, "i2c_hung"},
    {FaultKind::kI2cBitFlips, "i2c_bit_flips"},
    {FaultKind::kPressureSpike, "pressure_spike"},
    {FaultKind::kImuSpike, "imu_spike"},
    {FaultKind::kMagBad, "mag_bad"},
    {FaultKind::kCanBusOff, "can_bus_off"},
    {FaultKind::kCanDisconnect, "can_disconnect"},
    {FaultKind::kActuatorStall, "actuator_stall"},
    {FaultKind::kActuatorSilent, "actuator_silent"},
    {FaultKind::kBatterySag, "battery_sag"},
    {FaultKind::kMalformedCommand, "malformed_command"},
    {FaultKind::kForgedCommand, "forged_command"},
    {FaultKind::kReplayedCommand, "replayed_command"},
    {FaultKind::kWallClockJump, "wall_clock_jump"},
    {FaultKind::kCpuHog, "cpu_hog"},
    {FaultKind::kPromBad, "prom_bad"},
};

FaultTarget parse_node(const YamlFields& p, const char* fallback) {
  std::string n = fallback;
  p.choice("node", n, {"moving_mass", "ballast_pump", "rudder"});
  if (n == "moving_mass") return FaultTarget::kMovingMass;
  if (n == "ballast_pump") return FaultTarget::kBallastPump;
  return FaultTarget::kRudder;
}

FaultTarget parse_device(const YamlFields& p) {
  std::string d = "pressure";
  p.choice("device", d, {"imu", "pressure"});
  return d == "imu" ? FaultTarget::kImu : FaultTarget::kPressure;
}

// Reads the kind's params into f (defaults where a key is absent); refuses other keys.
void parse_params(const YamlFields& p, Fault& f) {
  std::int64_t n = 0;
  switch (f.kind) {
    case FaultKind::kLeak:
      p.only({"probe"});
      p.integer("probe", n, 0, 1);
      f.count = static_cast<int>(n);
      break;
    case FaultKind::kImuFreeze:
      p.only({"value"});
      p.integer("value", n, 0, 255);
      f.count = static_cast<int>(n);
      break;
    case FaultKind::kI2cNackBurst:
      p.only({"device", "count"});
      f.target = parse_device(p);
      n = 20;
      p.integer("count", n, 1, 1000000);
      f.count = static_cast<int>(n);
      break;
    case FaultKind::kI2cBitFlips:
      p.only({"probability"});
      f.value = 1e-3;
      p.number("probability", f.value, 0.0, 1.0);
      break;
    case FaultKind::kPressureSpike:
      p.only({"delta_pa"});
      f.value = 2e5;  // 20 m of sea water
      p.number("delta_pa", f.value, -1e7, 1e7);
      break;
    case FaultKind::kImuSpike:
      p.only({"gyro_rad_s", "accel_m_s2"});
      f.value = 1.0;
      f.value2 = 20.0;
      p.number("gyro_rad_s", f.value, -30.0, 30.0);
      p.number("accel_m_s2", f.value2, -150.0, 150.0);
      break;
    case FaultKind::kMagBad:
      p.only({"field_t"});
      f.value = 60e-6;  // about the Earth's field again, on x
      p.number("field_t", f.value, -4.9e-3, 4.9e-3);
      break;
    case FaultKind::kActuatorStall:
      p.only({"node"});
      f.target = parse_node(p, "moving_mass");
      break;
    case FaultKind::kActuatorSilent:
      p.only({"node"});
      f.target = parse_node(p, "moving_mass");
      break;
    case FaultKind::kBatterySag:
      p.only({"volts"});
      f.value = 5.0;
      p.number("volts", f.value, 0.0, 20.0);
      break;
    case FaultKind::kMalformedCommand:
      p.only({"per_step"});
      n = 1;
      p.integer("per_step", n, 1, 1000);
      f.count = static_cast<int>(n);
      break;
    case FaultKind::kWallClockJump:
      p.only({"jump_s"});
      f.value = 3600.0;
      p.number("jump_s", f.value, -1e9, 1e9);
      break;
    case FaultKind::kCpuHog:
      p.only({"threads"});
      n = 2;
      p.integer("threads", n, 1, 64);
      f.count = static_cast<int>(n);
      break;
    case FaultKind::kPromBad: {
      p.only({"mode"});
      std::string mode = "crc";
      p.choice("mode", mode, {"crc", "zeros"});
      f.count = mode == "zeros" ? 1 : 0;
      break;
    }
    default:
      p.only({});
      break;
  }
}

}  // namespace

const char* to_string(FaultKind k) {
  for (const KindName& n : kKinds)
    if (n.kind == k) return n.name;
  return "?";
}

const std::vector<FaultKind>& all_fault_kinds() {
  static const std::vector<FaultKind> v = [] {
    std::vector<FaultKind> out;
    for (const KindName& n : kKinds) out.push_back(n.kind);
    return out;
  }();
  return v;
}

FaultPlan parse_fault_plan(const std::string& yaml_text, const std::string& file, bool lockstep) {
  const YAML::Node root = load_yaml_strict(yaml_text, file, "not YAML");
  FaultPlan plan;
  plan.file = file;
  const YamlFields top(root, file, "");
  top.only({"faults"});
  const YAML::Node list = top.section("faults");
  if (!list.IsDefined() || list.IsNull()) return plan;
  if (!list.IsSequence()) top.fail("faults", "must be a list of faults");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string at = "faults[" + std::to_string(i) + "]";
    const YamlFields f(item, file, at);
    if (!item.IsMap()) f.fail_at(item, at, "must be a mapping {kind, at_s, duration_s, params}");
    f.only({"kind", "at_s", "duration_s", "params"});
    if (!f.has("kind")) f.fail_at(item, at + ".kind", "missing");
    if (!f.has("at_s")) f.fail_at(item, at + ".at_s", "missing");
    Fault fault;
    fault.line = item.Mark().line + 1;
    std::string kind;
    f.text("kind", kind);
    bool known = false;
    for (const KindName& n : kKinds) {
      if (kind == n.name) {
        fault.kind = n.kind;
        known = true;
      }
    }
    if (!known) {
      std::string names;
      for (const KindName& n : kKinds) names += std::string(names.empty() ? "" : ", ") + n.name;
      f.fail("kind", "unknown fault kind '" + kind + "' (known: " + names + ")");
    }
    if (lockstep && fault.kind == FaultKind::kCpuHog)
      f.fail("kind", "cpu_hog needs real time: in lockstep no tick has a deadline to overrun");
    f.number("at_s", fault.at_s, 0.0, 30.0 * 86400.0);
    f.number("duration_s", fault.duration_s, 0.0, 30.0 * 86400.0);
    const YamlFields params(f.section("params"), file, at + ".params");
    parse_params(params, fault);
    plan.faults.push_back(fault);
  }
  return plan;
}

FaultPlan load_fault_plan(const std::string& file, bool lockstep) {
  return parse_fault_plan(read_text_file(file), file, lockstep);
}

}  // namespace glider::firmware
