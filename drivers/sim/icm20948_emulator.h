#pragma once
// ICM-20948 emulator at register level (TDK DS-000189): four banks behind REG_BANK_SEL, reset
// values, DEVICE_RESET and SLEEP, gyro/accel full scale, DLPF setting and sample-rate dividers,
// big-endian data registers updated at the output data rate, TEMP_OUT, the internal I2C master
// (SLV0 periodic read of the AK09916 into EXT_SLV_SENS_DATA, SLV4 single transactions with
// I2C_MST_STATUS), and the FIFO (accel + gyro records, stream mode, FIFO_COUNT, FIFO_R_W).
// Fed physical truth (ImuTruth) with the datasheet's noise densities over the configured DLPF's
// noise bandwidth, plus configurable biases. Every register write is logged for byte-level tests.
// Simplifications (docs/sensors.md): one sample clock (the gyro ODR) drives accel, gyro and the
// I2C master; the DLPF's delay is not modelled, only its noise bandwidth.
#include <array>
#include <cstdint>
#include <deque>
#include <mutex>
#include <random>
#include <vector>

#include "drivers/sim/ak09916_emulator.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/imu_truth.h"

namespace glider::drivers {

struct Icm20948EmulatorConfig {
  bool noise = true;
  double gyro_noise_dps_rthz = 0.015;   // datasheet: rate noise spectral density
  double accel_noise_ug_rthz = 230.0;   // datasheet: noise power spectral density
  double mag_noise_t = 0.0;             // per-sample, tesla (0: quantisation only)
  std::array<double, 3> gyro_bias_rad_s{0.0, 0.0, 0.0};
  std::array<double, 3> accel_bias_m_s2{0.0, 0.0, 0.0};
  std::array<double, 3> mag_bias_t{0.0, 0.0, 0.0};
  std::uint64_t seed = 1;
  std::uint8_t who_am_i = 0xEA;         // another value emulates a wrong chip at the address
  std::int64_t reset_time_us = 1000;    // NACKs this long after DEVICE_RESET
};

struct Icm20948RegisterWrite {
  int bank = 0;
  std::uint8_t reg = 0;
  std::uint8_t value = 0;
  friend bool operator==(const Icm20948RegisterWrite& a, const Icm20948RegisterWrite& b) {
    return a.bank == b.bank && a.reg == b.reg && a.value == b.value;
  }
};

class Icm20948Emulator final : public I2cEmulatedDevice {
 public:
  explicit Icm20948Emulator(Icm20948EmulatorConfig config = {});

  void set_truth(const ImuTruth& truth);  // thread-safe
  // Fault injection (thread-safe): raw axis a (accel x y z = 0..2, gyro x y z = 3..5) reads
  // `value` in every sample from now on; a < 0 clears it.
  void set_stuck_axis(int axis, std::int16_t value = 0);

  I2cStatus on_transfer(const std::uint8_t* send, std::size_t n_send, std::uint8_t* recv,
                        std::size_t n_recv, std::int64_t now_us) override;

  // Test access (thread-safe). The log keeps the first kMaxWriteLog writes (set-up and
  // recoveries) so a long HIL run does not grow it without bound.
  static constexpr std::size_t kMaxWriteLog = 4096;
  std::vector<Icm20948RegisterWrite> write_log() const;
  void clear_write_log();
  std::uint8_t peek(int bank, std::uint8_t reg) const;
  // Fault: a register upset (e.g. an ESD event) the driver's periodic check must catch.
  void poke(int bank, std::uint8_t reg, std::uint8_t value);
  // Fault: a brown-out, all registers back to their reset values.
  void power_cycle();
  std::uint64_t samples_generated() const;

  // The AK09916 as seen on the outer bus: attach it at 0x0C. It answers only in bypass mode
  // (INT_PIN_CFG.BYPASS_EN set, I2C_MST_EN clear); otherwise it NACKs, as the real part is
  // then behind the ICM's auxiliary bus.
  I2cEmulatedDevice& bypass_port() { return bypass_port_; }
  std::uint64_t fifo_overflows() const;

 private:
  void reset_registers();
  int bank() const { return (regs_[0][0x7F] >> 4) & 0x3; }
  std::int64_t sample_period_us() const;
  void advance(std::int64_t now_us);
  void generate_sample();
  void run_master_slv0();
  void write_register(std::uint8_t reg, std::uint8_t value, std::int64_t now_us);
  std::uint8_t read_register(std::uint8_t reg);
  void put_be16(std::uint8_t reg, double value);

  class BypassPort final : public I2cEmulatedDevice {
   public:
    explicit BypassPort(Icm20948Emulator& chip) : chip_(chip) {}
    I2cStatus on_transfer(const std::uint8_t* send, std::size_t n_send, std::uint8_t* recv,
                          std::size_t n_recv, std::int64_t now_us) override {
      return chip_.bypass_transfer(send, n_send, recv, n_recv, now_us);
    }

   private:
    Icm20948Emulator& chip_;
  };
  I2cStatus bypass_transfer(const std::uint8_t* send, std::size_t n_send, std::uint8_t* recv,
                            std::size_t n_recv, std::int64_t now_us);

  mutable std::mutex mutex_;
  BypassPort bypass_port_{*this};
  Icm20948EmulatorConfig config_;
  std::mt19937_64 rng_;
  ImuTruth truth_;
  std::array<std::array<std::uint8_t, 128>, 4> regs_{};
  std::uint8_t pointer_ = 0;
  std::int64_t reset_until_us_ = 0;
  std::int64_t next_sample_us_ = 0;
  bool sampling_ = false;
  std::deque<std::uint8_t> fifo_;
  Ak09916Emulator mag_;
  std::vector<Icm20948RegisterWrite> log_;
  std::uint64_t samples_ = 0;
  std::uint64_t fifo_overflows_ = 0;
  int stuck_axis_ = -1;
  std::int16_t stuck_value_ = 0;
};

}  // namespace glider::drivers
