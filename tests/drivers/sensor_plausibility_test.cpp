// Issue 11 for the sensors and nodes: data that pass the bus checks but cannot be real are
// refused. MS5837: a PROM with a right CRC-4 but impossible coefficients (all zeros has CRC 0) is
// refused and the reset + PROM read retried; a compensated value outside the rated 0-30 bar /
// -20..85 degC is no sample, counted, and persistently so makes the sensor faulty. ICM-20948: an
// axis at the int16 rail, a single dead axis, a die temperature out of range, the same way. The
// power monitor refuses a node of another protocol version as the actuator links do.
#include <gtest/gtest.h>

#include "drivers/can/can_dispatcher.h"
#include "drivers/clock.h"
#include "drivers/power/power_monitor.h"
#include "drivers/sensors/icm20948.h"
#include "drivers/sensors/ms5837.h"
#include "drivers/sim/can_sim_bus.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/icm20948_emulator.h"
#include "drivers/sim/ms5837_emulator.h"
#include "drivers/sim/power_node_emulator.h"

namespace glider::drivers {
namespace {

// --- MS5837 ---------------------------------------------------------------------------------

struct BaroRig {
  explicit BaroRig(Ms5837EmulatorConfig ecfg) : bus(clock, I2cLatencyProfile::for_bridge(I2cBridge::kNative), 3), chip(ecfg), baro(bus, clock) {
    bus.attach(kMs5837Address, chip);
  }
  // Polls until a sample or budget_us of simulated time.
  bool sample(std::int64_t budget_us = 200000) {
    const std::int64_t end = clock.now_us() + budget_us;
    while (clock.now_us() < end) {
      if (baro.poll()) return true;
      if (baro.next_due_us() > clock.now_us()) clock.set_us(baro.next_due_us());
    }
    return false;
  }
  ManualClock clock{1000000};
  I2cSimBus bus;
  Ms5837Emulator chip;
  Ms5837 baro;
};

Ms5837EmulatorConfig quiet_baro(const Ms5837Prom& prom = ms5837_example_prom()) {
  Ms5837EmulatorConfig c;
  c.noise = false;
  c.prom = prom;
  return c;
}

Ms5837Prom with_crc(Ms5837Prom p) {
  p[0] = static_cast<std::uint16_t>(p[0] & 0x0FFF);
  p[0] = static_cast<std::uint16_t>(p[0] | (ms5837_crc4(p) << 12));
  return p;
}

TEST(Ms5837Plausibility, AllZeroPromPassesCrcButIsRefusedAndRetried) {
  const Ms5837Prom zeros{};
  ASSERT_TRUE(ms5837_prom_crc_ok(zeros)) << "the premise: CRC-4 of all zeros is 0";
  BaroRig rig(quiet_baro(zeros));
  EXPECT_FALSE(rig.sample(3000000));
  EXPECT_FALSE(rig.baro.health().prom_valid);
  EXPECT_GE(rig.baro.health().implausible_prom, 3u);  // reset + PROM read retried after each back-off
  EXPECT_GE(rig.baro.health().resets, 3u);
  EXPECT_EQ(rig.baro.health().samples, 0u);
  // The chip comes back (a connector reseated): the next retry takes it.
  rig.chip.set_prom(ms5837_example_prom());
  rig.chip.set_truth(200000.0, 10.0);
  ASSERT_TRUE(rig.sample(2000000));
  EXPECT_NEAR(rig.baro.sample().pressure_pa, 200000.0, 10.0);
}

TEST(Ms5837Plausibility, CoefficientsNoChipHasAreRefusedDespiteTheirCrc) {
  Ms5837Prom p = ms5837_example_prom();
  p[5] = 2000;  // T_REF / 256: a reference temperature code no 30BA has
  p = with_crc(p);
  ASSERT_TRUE(ms5837_prom_crc_ok(p));
  EXPECT_FALSE(ms5837_prom_plausible(p));
  EXPECT_TRUE(ms5837_prom_plausible(ms5837_example_prom()));
  BaroRig rig(quiet_baro(p));
  EXPECT_FALSE(rig.sample(1500000));
  EXPECT_GE(rig.baro.health().implausible_prom, 1u);
}

TEST(Ms5837Plausibility, OutOfRatedRangeIsInvalidCountedThenFaulty) {
  BaroRig rig(quiet_baro());
  rig.chip.set_truth(300000.0, 10.0);  // 3 bar: fine
  ASSERT_TRUE(rig.sample());
  EXPECT_FALSE(rig.baro.health().faulty);
  rig.chip.set_truth(45.0e5, 10.0);    // 45 bar: the ADC saturates beyond the rated 30 bar
  EXPECT_FALSE(rig.sample(500000));
  const Ms5837Health& h = rig.baro.health();
  EXPECT_GE(h.invalid_samples, 5u);
  EXPECT_TRUE(h.faulty);
  EXPECT_EQ(h.faults, 1u);
  EXPECT_NEAR(rig.baro.sample().pressure_pa, 300000.0, 10.0) << "the last valid sample stays";
  rig.chip.set_truth(300000.0, 10.0);
  ASSERT_TRUE(rig.sample(1000000));
  EXPECT_FALSE(rig.baro.health().faulty);
}

TEST(Ms5837Plausibility, TemperatureOutsideTheRatedRangeIsInvalid) {
  BaroRig rig(quiet_baro());
  rig.chip.set_truth(200000.0, 100.0);  // rated to 85 degC
  EXPECT_FALSE(rig.sample(300000));
  EXPECT_GE(rig.baro.health().invalid_samples, 1u);
}

// --- ICM-20948 ------------------------------------------------------------------------------

struct ImuRig {
  explicit ImuRig(Icm20948EmulatorConfig ecfg = {})
      : bus(clock, I2cLatencyProfile::for_bridge(I2cBridge::kNative), 21), chip(ecfg), imu(bus, clock) {
    bus.attach(Icm20948Config{}.address, chip);
  }
  int run(int polls) {
    int got = 0;
    for (int k = 0; k < polls; ++k) {
      got += imu.poll();
      clock.set_us(std::max(imu.next_due_us(), clock.now_us() + 10000));
    }
    return got;
  }
  ManualClock clock{5000000};
  I2cSimBus bus;
  Icm20948Emulator chip;
  Icm20948 imu;
};

TEST(Icm20948Plausibility, SaturatedAxisIsInvalidThenFaulty) {
  ImuRig rig;
  ASSERT_GT(rig.run(50), 20);
  ImuTruth t;
  t.specific_force_m_s2 = {100.0, 0.0, 9.8};  // ~10 g on a 4 g range: x at the rail
  rig.chip.set_truth(t);
  const auto before = rig.imu.health().samples;
  rig.run(30);
  const Icm20948Health& h = rig.imu.health();
  EXPECT_GE(h.saturated, 10u);
  EXPECT_EQ(h.samples, before) << "a clipped reading was delivered as a measurement";
  EXPECT_TRUE(h.faulty);
  rig.chip.set_truth(ImuTruth{});
  EXPECT_GT(rig.run(50), 10);
  EXPECT_FALSE(rig.imu.health().faulty);
}

TEST(Icm20948Plausibility, DeadAxisIsFoundWhileTheOthersMove) {
  ImuRig rig;  // with noise: every live axis moves
  ASSERT_GT(rig.run(50), 20);
  rig.chip.set_stuck_axis(4, 17);  // gyro y reads 17 LSB for ever
  rig.run(120);
  const Icm20948Health& h = rig.imu.health();
  EXPECT_EQ(h.constant_axes, 1u << 4);
  EXPECT_TRUE(h.faulty);
  EXPECT_GE(h.invalid_samples, 10u);
  rig.chip.set_stuck_axis(-1);
  EXPECT_GT(rig.run(50), 10);
  EXPECT_EQ(rig.imu.health().constant_axes, 0u);
}

TEST(Icm20948Plausibility, TemperatureOutOfRangeIsInvalid) {
  ImuRig rig;
  ASSERT_GT(rig.run(20), 5);
  ImuTruth t;
  t.temperature_degc = 130.0;
  rig.chip.set_truth(t);
  rig.run(20);
  EXPECT_GE(rig.imu.health().temperature_invalid, 10u);
  EXPECT_TRUE(rig.imu.health().faulty);
}

// --- power monitor --------------------------------------------------------------------------

TEST(PowerMonitorPlausibility, NodeOfAnotherProtocolVersionIsRefused) {
  ManualClock clock(0);
  SimCanBus bus(clock, {});
  SimCanPort& host = bus.attach("host");
  SimCanPort& node_port = bus.attach("power");
  PowerNodeConfig cfg;
  cfg.protocol_version = static_cast<std::uint8_t>(proto::kProtocolVersion + 1);
  PowerNodeEmulator node(node_port, clock, cfg);
  CanDispatcher dispatcher(host);
  PowerMonitor monitor(clock);
  dispatcher.add(monitor);
  for (int i = 0; i < 100; ++i) {  // 1 s
    clock.advance_us(10000);
    node.update();
    dispatcher.poll();
  }
  const PowerHealth h = monitor.health();
  EXPECT_GE(h.version_mismatch, 4u);
  EXPECT_EQ(h.node_version, proto::kProtocolVersion + 1);
  EXPECT_TRUE(h.heartbeat_stale) << "a node we cannot understand was taken as alive";
}

}  // namespace
}  // namespace glider::drivers
