// Sensor register decoding: the ICM-20948 (with the AK09916 behind its I2C master, or in bypass)
// and the MS5837 drivers, run on the simulated I2C bus against their chip emulators, with every
// transfer's outcome and received bytes in the fuzzer's hands. Byte 0 sets the drivers up (ranges,
// FIFO, bypass); then each transfer takes one control byte:
//   0-3 the emulator's answer as it is; 4 the received bytes replaced by input bytes; 5 XORed
//   with input bytes; 6 a NACK; 7 a timeout, bus error or short read.
// The run ends with the input. The decode functions (icm20948_decode_burst, the MS5837 CRC and
// compensation) see the replaced bytes through the drivers, and directly when byte 0 is odd.
// Promises checked (drivers/sensors/*.h): a sample handed out is finite, an IMU temperature
// inside -40..85 degC, a pressure inside the 0-30 bar / -20..85 degC rating.
#include <cmath>
#include <cstring>

#include "drivers/sensors/icm20948.h"
#include "drivers/sensors/ms5837.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/icm20948_emulator.h"
#include "drivers/sim/ms5837_emulator.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

using namespace glider::drivers;

class FuzzI2cBus final : public I2cBus {
 public:
  FuzzI2cBus(I2cBus& inner, glider::fuzz::Bytes& in) : inner_(inner), in_(in) {}
  I2cStatus transfer(std::uint8_t address, const std::uint8_t* send, std::size_t n_send, std::uint8_t* recv,
                     std::size_t n_recv) override {
    const std::uint8_t ctl = in_.u8();
    switch (ctl % 8) {
      case 6: return I2cStatus::kNack;
      case 7: {
        static constexpr I2cStatus kFail[] = {I2cStatus::kTimeout, I2cStatus::kBusError, I2cStatus::kShortRead};
        return kFail[(ctl / 8) % 3];
      }
      default: break;
    }
    const I2cStatus s = inner_.transfer(address, send, n_send, recv, n_recv);
    if (s != I2cStatus::kOk || n_recv == 0) return s;
    if (ctl % 8 == 4) {
      in_.take(recv, n_recv);
    } else if (ctl % 8 == 5) {
      for (std::size_t i = 0; i < n_recv; ++i) recv[i] ^= in_.u8();
    }
    return s;
  }
  std::size_t max_transfer_bytes() const override { return inner_.max_transfer_bytes(); }

 private:
  I2cBus& inner_;
  glider::fuzz::Bytes& in_;
};

void check_imu(const ImuSample& s) {
  for (int i = 0; i < 3; ++i) {
    GLIDER_FUZZ_CHECK(std::isfinite(s.angular_rate_rad_s[static_cast<std::size_t>(i)]));
    GLIDER_FUZZ_CHECK(std::isfinite(s.specific_force_m_s2[static_cast<std::size_t>(i)]));
    GLIDER_FUZZ_CHECK(std::isfinite(s.magnetic_field_t[static_cast<std::size_t>(i)]));
  }
  GLIDER_FUZZ_CHECK(s.temperature_degc >= -40.0 && s.temperature_degc <= 85.0);
}

void check_pressure(const PressureSample& s) {
  GLIDER_FUZZ_CHECK(s.pressure_deci_mbar >= kMs5837MinPressureDeciMbar &&
                    s.pressure_deci_mbar <= kMs5837MaxPressureDeciMbar);
  GLIDER_FUZZ_CHECK(s.temp_centi_degc >= kMs5837MinTempCentiDegc && s.temp_centi_degc <= kMs5837MaxTempCentiDegc);
  GLIDER_FUZZ_CHECK(std::isfinite(s.pressure_pa) && std::isfinite(s.temperature_degc));
}

// The decode functions on their own: bursts of 23 bytes, PROMs with D1/D2.
void decoders(glider::fuzz::Bytes& in) {
  while (!in.empty()) {
    const std::uint8_t sel = in.u8();
    if (sel & 1) {
      std::uint8_t burst[23];
      in.take(burst, sizeof burst);
      ImuSample s;
      icm20948_decode_burst(burst, static_cast<icm20948::GyroRange>((sel >> 1) & 3),
                            static_cast<icm20948::AccelRange>((sel >> 3) & 3), s);
      for (double v : s.angular_rate_rad_s) GLIDER_FUZZ_CHECK(std::isfinite(v));
      for (double v : s.specific_force_m_s2) GLIDER_FUZZ_CHECK(std::isfinite(v));
      GLIDER_FUZZ_CHECK(std::isfinite(s.temperature_degc));
    } else {
      Ms5837Prom prom;
      for (auto& w : prom) w = in.u16();
      const std::uint32_t d1 = in.u32() & 0xFFFFFF;  // 24-bit ADC codes
      const std::uint32_t d2 = in.u32() & 0xFFFFFF;
      ms5837_prom_crc_ok(prom);
      ms5837_prom_plausible(prom);
      ms5837_compensate_first_order(prom, d1, d2);
      ms5837_compensate(prom, d1, d2);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 16384) return 0;
  glider::fuzz::Bytes in(data + 1, size - 1);
  const std::uint8_t setup = data[0];
  if (setup & 1) {
    decoders(in);
    return 0;
  }
  ManualClock clock(1'000'000);
  I2cSimBus sim(clock, I2cLatencyProfile::for_bridge(I2cBridge::kNative), 7);
  Icm20948Emulator imu_chip;
  Ms5837Emulator baro_chip;
  sim.attach(icm20948::kAddressLow, imu_chip);
  sim.attach(ak09916::kAddress, imu_chip.bypass_port());
  sim.attach(kMs5837Address, baro_chip);
  FuzzI2cBus bus(sim, in);
  Icm20948Config icfg;
  icfg.gyro_range = static_cast<icm20948::GyroRange>((setup >> 1) & 3);
  icfg.accel_range = static_cast<icm20948::AccelRange>((setup >> 3) & 3);
  icfg.fifo = (setup & 0x20) != 0;
  icfg.mag_bypass = (setup & 0x40) != 0;
  Icm20948 imu(bus, clock, icfg);
  Ms5837Config bcfg;
  bcfg.temperature_every_n = (setup & 0x80) ? 4 : 1;
  Ms5837 baro(bus, clock, bcfg);
  for (int step = 0; step < 4000 && !in.empty(); ++step) {
    const std::int64_t due = std::min(imu.next_due_us(), baro.next_due_us());
    if (due > clock.now_us()) clock.set_us(due);
    const int n = imu.poll();
    for (int i = 0; i < n; ++i) check_imu(imu.batch()[i]);
    if (baro.poll()) check_pressure(baro.sample());
  }
  return 0;
}
