// Fault scenarios (firmware/hil/fault_plan.h) are refused with file:line:key when bad, and the
// injector's faults reach the real drivers: in lockstep HIL each fault the supervisor must catch
// trips its own condition within that condition's persistence (controller/mission.h) plus the
// sensor's or node's reporting latency, and starts the abort.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/runtime.h"
#include "firmware/config/yaml_fields.h"
#include "firmware/hil/fault_plan.h"
#include "glider_msgs/hil_fault_t.hpp"
#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

std::string refusal(const std::string& yaml, bool lockstep = true) {
  try {
    parse_fault_plan(yaml, "f.yaml", lockstep);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultPlan, ReadsEveryKindWithItsParameters) {
  const FaultPlan p = parse_fault_plan(
      "faults:\n"
      "  - {kind: leak, at_s: 10, params: {probe: 1}}\n"
      "  - {kind: i2c_nack_burst, at_s: 5.5, duration_s: 1, params: {device: imu, count: 7}}\n"
      "  - {kind: actuator_stall, at_s: 20, params: {node: ballast_pump}}\n"
      "  - {kind: battery_sag, at_s: 30, duration_s: 60, params: {volts: 4.5}}\n"
      "  - {kind: forged_command, at_s: 40}\n",
      "f.yaml", true);
  ASSERT_EQ(p.faults.size(), 5u);
  EXPECT_EQ(p.faults[0].kind, FaultKind::kLeak);
  EXPECT_EQ(p.faults[0].count, 1);
  EXPECT_EQ(p.faults[0].duration_s, 0.0);
  EXPECT_EQ(p.faults[1].target, FaultTarget::kImu);
  EXPECT_EQ(p.faults[1].count, 7);
  EXPECT_DOUBLE_EQ(p.faults[1].at_s, 5.5);
  EXPECT_EQ(p.faults[2].target, FaultTarget::kBallastPump);
  EXPECT_DOUBLE_EQ(p.faults[3].value, 4.5);
  EXPECT_EQ(p.faults[4].line, 6);
  for (FaultKind k : all_fault_kinds()) EXPECT_STRNE(to_string(k), "?");
}

TEST(FaultPlan, RefusesBadScenariosNamingFileLineAndKey) {
  EXPECT_EQ(refusal("faults:\n  - {kind: flood, at_s: 1}\n").rfind("f.yaml:2: faults[0].kind: unknown fault kind", 0),
            0u) << refusal("faults:\n  - {kind: flood, at_s: 1}\n");
  EXPECT_NE(refusal("faults:\n  - {kind: leak, at_s: -1}\n").find("f.yaml:2: faults[0].at_s: value -1 outside"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {kind: leak, at_s: 1, params: {probe: 3}}\n").find("faults[0].params.probe"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {kind: leak, at_s: 1, params: {volts: 3}}\n").find("params.volts: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {kind: leak}\n").find("faults[0].at_s: missing"), std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {kind: leak, at_s: 1, when: 2}\n").find("faults[0].when: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("faults: {kind: leak}\n").find("faults: must be a list"), std::string::npos);
  EXPECT_NE(refusal("fault:\n  - {kind: leak, at_s: 1}\n").find("fault: unknown key"), std::string::npos);
  EXPECT_NE(refusal("faults: [").find("f.yaml:1: not YAML"), std::string::npos);
  EXPECT_NE(refusal("faults:\n  - {kind: actuator_stall, at_s: 1, params: {node: pump}}\n").find("'pump' is not one of"),
            std::string::npos);
  // A CPU hog has nothing to overrun in lockstep; at real time it is a fault like the others.
  EXPECT_NE(refusal("faults:\n  - {kind: cpu_hog, at_s: 1}\n").find("needs real time"), std::string::npos);
  EXPECT_EQ(refusal("faults:\n  - {kind: cpu_hog, at_s: 1}\n", false), "");
}

struct Outcome {
  bool aborted = false;
  controller::AbortCondition reason = controller::AbortCondition::kNone;
  double abort_after_fault_s = -1.0;
};

// A lockstep runtime on the test mission in `dir` with the scenario `faults_yaml` (the text of
// its `faults:` list).
std::unique_ptr<Runtime> runtime_with(const std::string& dir, const std::string& faults_yaml, int lcm_offset) {
  const std::string plan = dir + "/faults.yaml";
  std::ofstream(plan) << "faults:\n" << faults_yaml;
  RuntimeOptions o;
  o.lockstep = true;
  o.quiet = true;
  o.faults_file = plan;
  return std::make_unique<Runtime>(testing::hil_config(dir, testing::test_lcm_url(lcm_offset)), o);
}

// Flies the test mission in lockstep with one fault at t = 60 s (the vehicle is diving) and
// returns the first abort.
Outcome fly_with(const std::string& fault_yaml, double max_s = 120.0) {
  auto rtp = runtime_with(testing::temp_dir("fault"), "  - " + fault_yaml + "\n", 40);
  Runtime& rt = *rtp;
  rt.begin();
  Outcome out;
  const int ticks = static_cast<int>(max_s * 50);
  for (int i = 0; i < ticks && !out.aborted; ++i) {
    rt.lockstep_tick();
    const auto& c = rt.last_outputs().control;
    if (c.aborted) {
      out.aborted = true;
      out.reason = c.abort_reason;
      out.abort_after_fault_s = static_cast<double>(rt.ticks()) / 50.0 - 60.0;
    }
  }
  rt.end();
  return out;
}

TEST(FaultInjection, LeakAbortsWithinItsPersistence) {
  const Outcome o = fly_with("{kind: leak, at_s: 60, params: {probe: 0}}");
  ASSERT_TRUE(o.aborted);
  EXPECT_EQ(o.reason, controller::AbortCondition::kLeak);
  // leak_persistence 1 s + the power node's 10 Hz status.
  EXPECT_GE(o.abort_after_fault_s, 1.0);
  EXPECT_LE(o.abort_after_fault_s, 1.0 + 0.1 + 0.1);
}

TEST(FaultInjection, PressureSensorThatStopsAbortsAsStale) {
  const Outcome o = fly_with("{kind: pressure_stop, at_s: 60}");
  ASSERT_TRUE(o.aborted);
  EXPECT_EQ(o.reason, controller::AbortCondition::kPressureStale);
  // sensor_stale_persistence 5 s after the sample goes stale (0.25 s) and the driver gives up.
  EXPECT_GE(o.abort_after_fault_s, 5.0);
  EXPECT_LE(o.abort_after_fault_s, 5.0 + 1.5);
}

TEST(FaultInjection, BatterySagAbortsAsBatteryLow) {
  // 16.6 V - 5 V is below the mission's 13 V.
  const Outcome o = fly_with("{kind: battery_sag, at_s: 60, params: {volts: 5}}");
  ASSERT_TRUE(o.aborted);
  EXPECT_EQ(o.reason, controller::AbortCondition::kBatteryLow);
  EXPECT_GE(o.abort_after_fault_s, 10.0);
  EXPECT_LE(o.abort_after_fault_s, 10.0 + 0.3);
}

TEST(FaultInjection, SilentActuatorAbortsAsActuatorFault) {
  const Outcome o = fly_with("{kind: actuator_silent, at_s: 60, params: {node: rudder}}");
  ASSERT_TRUE(o.aborted);
  EXPECT_EQ(o.reason, controller::AbortCondition::kActuatorFault);
  EXPECT_GE(o.abort_after_fault_s, 5.0);
  EXPECT_LE(o.abort_after_fault_s, 5.0 + 1.5);
}

// A short IMU spike (a knock on the hull, a glitch on the bus) is not a reason to surface: the
// spike is left out and the estimate stays healthy. (Before, the gyro spike was integrated into the
// attitude and the filter went unhealthy 50-215 s later, or the vehicle overshot its dive.)
TEST(FaultInjection, ShortImuSpikeIsRiddenOut) {
  // The first is what made a campaign mission (seed 2026, imu_spike-000) abort 177 s later.
  for (const char* spike : {"{kind: imu_spike, at_s: 70.84, duration_s: 0.173, params: {gyro_rad_s: 0.877, accel_m_s2: 11.68}}",
                            "{kind: imu_spike, at_s: 60, duration_s: 0.3, params: {gyro_rad_s: 2.0, accel_m_s2: 30}}",
                            "{kind: imu_spike, at_s: 120, duration_s: 0.05, params: {gyro_rad_s: 0.5, accel_m_s2: 8}}"}) {
    SCOPED_TRACE(spike);
    const Outcome o = fly_with(spike, 600.0);
    EXPECT_FALSE(o.aborted) << controller::to_string(o.reason) << " " << o.abort_after_fault_s << " s after";
  }
}

// A PROM that fails at start (CRC wrong, or all zeros that pass CRC-4): the driver refuses it and
// retries; while it has no depth the vehicle does not leave the surface (before, the autostart
// dived on the estimate alone), and once the chip answers a good PROM the mission flies. (A
// pressure sensor stale for the supervisor's 5 s persistence aborts even at the surface.)
TEST(FaultInjection, BadPromAtStartKeepsTheVehicleUpUntilAGoodOneIsRead) {
  for (const char* mode : {"crc", "zeros"}) {
    SCOPED_TRACE(mode);
    for (double duration : {0.0, 2.0}) {
      auto rtp = runtime_with(testing::temp_dir("prom"),
                              "  - {kind: prom_bad, at_s: 0, duration_s: " + std::to_string(duration) +
                                  ", params: {mode: " + mode + "}}\n",
                              44);
      Runtime& rt = *rtp;
      rt.begin();
      double max_depth = 0.0;
      bool descended = false;
      for (int i = 0; i < 200 * 50; ++i) {
        rt.lockstep_tick();
        max_depth = std::max(max_depth, rt.world()->plant().state().position.z());
        descended = descended || rt.last_outputs().control.mission.mode == controller::MissionMode::kDescend;
      }
      rt.end();
      if (duration == 0.0) {
        EXPECT_FALSE(descended) << "dived without a depth sensor";
        EXPECT_LT(max_depth, 3.0);  // the start transient only: it floats down until the pump is full
      } else {
        EXPECT_GT(max_depth, 10.0) << "the mission did not fly after the good PROM";
        EXPECT_FALSE(rt.last_outputs().control.aborted);
      }
    }
  }
}

TEST(FaultInjection, ShortNackBurstIsRiddenOut) {
  const Outcome o = fly_with("{kind: i2c_nack_burst, at_s: 60, duration_s: 1, params: {device: pressure, count: 5}}",
                             90.0);
  EXPECT_FALSE(o.aborted) << controller::to_string(o.reason);
}

}  // namespace
}  // namespace glider::firmware

namespace glider::firmware {
namespace {

// Every fault of the scenario is in the flight log: applied, and removed when its duration ends.
TEST(FaultInjection, EveryFaultAppliedAndRemovedIsInTheFlightLog) {
  const std::string dir = testing::temp_dir("faultlog");
  {
    auto rt = runtime_with(dir,
                           "  - {kind: i2c_nack_burst, at_s: 5, params: {device: imu, count: 3}}\n"
                           "  - {kind: pressure_spike, at_s: 6, duration_s: 1, params: {delta_pa: 5000}}\n"
                           "  - {kind: battery_sag, at_s: 6, duration_s: 2, params: {volts: 0.5}}\n",
                           41);
    rt->begin();
    for (int i = 0; i < 10 * 50; ++i) rt->lockstep_tick();
    rt->end();
  }
  lcm::LogFile log(dir + "/run.lcmlog", "r");
  ASSERT_TRUE(log.good());
  std::vector<std::string> seen;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != "HIL_FAULT") continue;
    glider_msgs::hil_fault_t m;
    ASSERT_GT(m.decode(ev->data, 0, ev->datalen), 0);
    seen.push_back(std::to_string(m.index) + " " + m.kind + (m.applied ? " applied" : " removed"));
  }
  const std::vector<std::string> want{"0 i2c_nack_burst applied", "1 pressure_spike applied",
                                      "2 battery_sag applied", "1 pressure_spike removed", "2 battery_sag removed"};
  EXPECT_EQ(seen, want);
}

}  // namespace
}  // namespace glider::firmware
