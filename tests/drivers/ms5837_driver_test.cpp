// The MS5837 driver against its emulator on the simulated bus, in lockstep (ManualClock): the
// command bytes, the truth coming back through the inverted compensation, the early ADC read,
// the refused PROM, and recovery from NACK / timeout / short-read faults.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/clock.h"
#include "drivers/sensors/ms5837.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/ms5837_emulator.h"

namespace glider::drivers {
namespace {

// Polls the driver, moving simulated time to its next due time, until it yields a sample or
// `budget_us` of simulated time has passed.
bool run_until_sample(Ms5837& baro, ManualClock& clock, std::int64_t budget_us = 200000) {
  const std::int64_t end = clock.now_us() + budget_us;
  while (clock.now_us() < end) {
    if (baro.poll()) return true;
    if (baro.next_due_us() > clock.now_us()) clock.set_us(baro.next_due_us());
  }
  return false;
}

// Records every transaction's first written byte, to check the command sequence.
class Recorder final : public I2cEmulatedDevice {
 public:
  explicit Recorder(I2cEmulatedDevice& inner) : inner_(inner) {}
  I2cStatus on_transfer(const std::uint8_t* send, std::size_t n_send, std::uint8_t* recv,
                        std::size_t n_recv, std::int64_t now_us) override {
    if (n_send > 0) commands.push_back(send[0]);
    return inner_.on_transfer(send, n_send, recv, n_recv, now_us);
  }
  std::vector<std::uint8_t> commands;

 private:
  I2cEmulatedDevice& inner_;
};

struct Rig {
  explicit Rig(Ms5837EmulatorConfig ecfg = {}, Ms5837Config dcfg = {},
               I2cBridge bridge = I2cBridge::kNative)
      : bus(clock, I2cLatencyProfile::for_bridge(bridge), 11), emulator(ecfg), recorder(emulator),
        baro(bus, clock, dcfg) {
    bus.attach(kMs5837Address, recorder);
  }
  ManualClock clock{1000000};
  I2cSimBus bus;
  Ms5837Emulator emulator;
  Recorder recorder;
  Ms5837 baro;
};

Ms5837EmulatorConfig quiet() {
  Ms5837EmulatorConfig c;
  c.noise = false;
  return c;
}

TEST(Ms5837Driver, CommandSequenceIsResetPromThenD2D1) {
  Rig rig(quiet());
  ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
  const std::vector<std::uint8_t> expected = {0x1E, 0xA0, 0xA2, 0xA4, 0xA6, 0xA8, 0xAA, 0xAC,
                                              0x58, 0x00, 0x48, 0x00};  // OSR 4096
  EXPECT_EQ(rig.recorder.commands, expected);
  EXPECT_TRUE(rig.baro.health().prom_valid);
  EXPECT_EQ(rig.baro.prom(), ms5837_example_prom());
  EXPECT_EQ(rig.baro.health().early_reads, 0u);
}

TEST(Ms5837Driver, ReturnsTheTruthOverPressureAndTemperatureRange) {
  Rig rig(quiet());
  // 0..~290 m of water; 30, 20 (edge), 5, -16 and -19.5 degC cover both second-order branches
  // (-19.5, not -25: below the rated -20 degC a reading is now refused as no measurement).
  for (double t : {30.0, 20.0, 5.0, -16.0, -19.5}) {
    for (double p : {101325.0, 250000.0, 1.0e6, 2.0e6, 2.99e6}) {
      rig.emulator.set_truth(p, t);
      ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
      const PressureSample& s = rig.baro.sample();
      EXPECT_NEAR(s.pressure_pa, p, 5.0 + 1e-9) << "p " << p << " t " << t;  // half a 0.1 mbar count
      EXPECT_NEAR(s.temperature_degc, t, 0.005 + 1e-9) << "p " << p << " t " << t;
    }
  }
  EXPECT_EQ(rig.baro.health().early_reads, 0u);
  EXPECT_EQ(rig.baro.health().bus_errors, 0u);
}

TEST(Ms5837Driver, NoiseMatchesTheOsrResolution) {
  Ms5837EmulatorConfig ecfg;
  ecfg.seed = 5;
  ecfg.pressure_bias_pa = 150.0;
  Ms5837Config dcfg;
  dcfg.osr = Ms5837Osr::k1024;
  Rig rig(ecfg, dcfg);
  const double truth = 500000.0;
  rig.emulator.set_truth(truth, 12.0);
  const int n = 400;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
    const double e = rig.baro.sample().pressure_pa - truth;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // Datasheet: 0.2 mbar RMS at OSR 8192; averaging white noise, sigma ~ 1/sqrt(OSR). Spelled
  // out here rather than taken from ms5837_pressure_resolution_pa(), which the emulator uses.
  const double sigma = 20.0 * std::sqrt(8192.0 / 1024.0);  // 56.6 Pa
  EXPECT_NEAR(mean, 150.0, 4.0 * sigma / std::sqrt(n) + 5.0);
  EXPECT_NEAR(sd, sigma, 0.2 * sigma);
}

TEST(Ms5837Driver, TimestampIsMidConversionAndIncreasing) {
  Rig rig(quiet(), {}, I2cBridge::kCp2112);
  std::int64_t last = 0;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
    const std::int64_t t = rig.baro.sample().utime;
    EXPECT_GT(t, last);
    EXPECT_LT(t, rig.clock.now_us());
    last = t;
  }
}

TEST(Ms5837Driver, EarlyAdcReadIsDetectedCountedAndRestarts) {
  Ms5837Config dcfg;
  dcfg.conversion_wait_us = 100;  // far below the 9 ms of OSR 4096
  Rig rig(quiet(), dcfg);
  EXPECT_FALSE(run_until_sample(rig.baro, rig.clock, 100000));
  const auto& h = rig.baro.health();
  EXPECT_GT(h.early_reads, 10u);
  EXPECT_EQ(h.samples, 0u);
  EXPECT_EQ(rig.emulator.counters().early_reads, h.early_reads);
  // Every early read is followed by a fresh convert command (the cycle restarts).
  const auto& cmds = rig.recorder.commands;
  for (std::size_t i = 8; i + 1 < cmds.size(); ++i) {
    if (cmds[i] == 0x00) {
      EXPECT_EQ(cmds[i + 1], 0x58) << "at " << i;
    }
  }
}

TEST(Ms5837Driver, EmulatorAnswersZeroWhenReadEarlyAtByteLevel) {
  ManualClock clock;
  Ms5837Emulator chip(quiet());
  std::uint8_t cmd = 0x4A;  // D1, OSR 8192
  std::uint8_t adc = 0x00;
  std::uint8_t out[3] = {0xFF, 0xFF, 0xFF};
  ASSERT_EQ(chip.on_transfer(&cmd, 1, nullptr, 0, 0), I2cStatus::kOk);
  ASSERT_EQ(chip.on_transfer(&adc, 1, out, 3, 10000), I2cStatus::kOk);  // 10 of 18 ms
  EXPECT_EQ(out[0] | out[1] | out[2], 0);
  ASSERT_EQ(chip.on_transfer(&cmd, 1, nullptr, 0, 20000), I2cStatus::kOk);
  ASSERT_EQ(chip.on_transfer(&adc, 1, out, 3, 40000), I2cStatus::kOk);
  EXPECT_NE(out[0] | out[1] | out[2], 0);
  ASSERT_EQ(chip.on_transfer(&adc, 1, out, 3, 41000), I2cStatus::kOk);  // read repeated
  EXPECT_EQ(out[0] | out[1] | out[2], 0);
}

TEST(Ms5837Driver, CorruptedPromIsRefused) {
  Ms5837EmulatorConfig ecfg = quiet();
  ecfg.prom[3] = static_cast<std::uint16_t>(ecfg.prom[3] ^ 0x0100);  // one flipped bit in C3
  Rig rig(ecfg);
  EXPECT_FALSE(run_until_sample(rig.baro, rig.clock, 3000000));
  EXPECT_FALSE(rig.baro.health().prom_valid);
  EXPECT_GE(rig.baro.health().crc_errors, 5u);  // retried after each back-off, refused each time
  EXPECT_EQ(rig.baro.health().samples, 0u);
}

TEST(Ms5837Driver, BitFlipInPromReadIsRefusedThenRecovers) {
  Rig rig(quiet());
  rig.bus.set_bit_flip_probability(0.5);
  EXPECT_FALSE(run_until_sample(rig.baro, rig.clock, 10000));
  EXPECT_GE(rig.baro.health().crc_errors, 1u);
  rig.bus.clear_faults();
  ASSERT_TRUE(run_until_sample(rig.baro, rig.clock, 2000000));
  EXPECT_TRUE(rig.baro.health().prom_valid);
}

TEST(Ms5837Driver, RecoversFromNackTimeoutAndShortRead) {
  Rig rig(quiet(), {}, I2cBridge::kCp2112);
  rig.emulator.set_truth(300000.0, 10.0);
  ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));

  rig.bus.inject_nack_burst(kMs5837Address, 3);
  ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
  EXPECT_EQ(rig.baro.health().last_bus_error, I2cStatus::kNack);
  EXPECT_NEAR(rig.baro.sample().pressure_pa, 300000.0, 5.0);

  rig.bus.inject_short_reads(kMs5837Address, 1);
  ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
  EXPECT_EQ(rig.baro.health().last_bus_error, I2cStatus::kShortRead);

  const auto resets_before = rig.baro.health().resets;
  rig.bus.set_hung(true);
  EXPECT_FALSE(run_until_sample(rig.baro, rig.clock, 500000));
  EXPECT_EQ(rig.baro.health().last_bus_error, I2cStatus::kTimeout);
  rig.bus.set_hung(false);
  ASSERT_TRUE(run_until_sample(rig.baro, rig.clock));
  EXPECT_GT(rig.baro.health().resets, resets_before) << "long outage: chip reset and PROM re-read";
  EXPECT_NEAR(rig.baro.sample().pressure_pa, 300000.0, 5.0);
  EXPECT_GE(rig.baro.health().bus_errors, 5u);
}

}  // namespace
}  // namespace glider::drivers
