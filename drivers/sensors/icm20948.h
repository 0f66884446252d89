#pragma once
// ICM-20948 9-axis IMU driver over I2C (TDK DS-000189), the AK09916 magnetometer read through
// the ICM's internal I2C master into EXT_SLV_SENS_DATA (AK09916 datasheet). The device is
// injected; the robustness follows PX4's ICM20948::RunImpl: a reset/retry state machine
// (reset -> wait -> WHO_AM_I -> configure -> verify -> magnetometer set-up -> read), the
// configuration registers re-read periodically (a mismatch resets the chip), a sample discarded
// after a bad read, and error counters in health().
//
// Reading (I2C-master mode): one burst of 23 bytes from ACCEL_XOUT_H (accel, gyro, temperature, then ST1, HXL..HZH,
// TMPS, ST2 of the AK09916: ST2 comes last, which releases the magnetometer data). With
// `fifo` set, accel+gyro records come from the FIFO in batches (for ODRs above what one bridge
// transaction per sample allows), and temperature and field from a burst every few polls.
#include <array>
#include <cstdint>

#include "drivers/clock.h"
#include "drivers/i2c/i2c_bus.h"
#include "drivers/i2c/i2c_device.h"
#include "drivers/sensors/icm20948_registers.h"
#include "drivers/sensors/imu_mounting.h"
#include "drivers/sensors/imu_sample.h"

namespace glider::drivers {

// Decodes the 23-byte burst read from ACCEL_XOUT_H: accel, gyro (big-endian int16), TEMP_OUT,
// then the AK09916's ST1, HXL..HZH (little-endian), TMPS, ST2 as copied by the I2C master.
// Chip axes (no mounting rotation). Sets out.raw, specific force, angular rate, temperature;
// the field and mag_fresh = true only when ST1 has DRDY and ST2 no HOFL (otherwise the field is
// left as it was). Returns false on a magnetic overflow (HOFL).
bool icm20948_decode_burst(const std::uint8_t* burst, icm20948::GyroRange gyro_range,
                           icm20948::AccelRange accel_range, ImuSample& out);

struct Icm20948Config {
  std::uint8_t address = icm20948::kAddressLow;
  icm20948::GyroRange gyro_range = icm20948::GyroRange::k500dps;
  icm20948::AccelRange accel_range = icm20948::AccelRange::k4g;
  std::uint8_t gyro_dlpfcfg = 4;     // 23.9 Hz 3-dB bandwidth
  std::uint8_t accel_dlpfcfg = 4;    // 23.9 Hz
  std::uint8_t gyro_smplrt_div = 10;     // 1100 / 11 = 100 Hz
  std::uint16_t accel_smplrt_div = 10;   // 1125 / 11 = 102.3 Hz
  bool magnetometer = true;
  // false: the AK09916 through the ICM's I2C master (one burst per sample); true: bypass mode
  // (INT_PIN_CFG.BYPASS_EN), the AK09916 read directly at 0x0C - a second transaction per sample.
  bool mag_bypass = false;
  std::uint8_t mag_mode = 0x08;      // AK09916 continuous mode 4, 100 Hz
  bool fifo = false;
  int fifo_aux_every = 5;            // FIFO mode: temperature + field burst every n polls
  int config_check_every = 50;       // reads between two configuration-register checks
  int max_consecutive_errors = 5;    // then reset the chip
  std::int64_t reset_wait_us = 20000;     // after DEVICE_RESET, before WHO_AM_I
  std::int64_t mag_reset_wait_us = 2000;  // after the AK09916 soft reset
  std::int64_t retry_backoff_us = 20000;
  // Plausibility (a sample failing it is discarded and counted): no axis at the int16 rail
  // (saturated: the true value is beyond the range), the die temperature inside the rated
  // -40..85 degC, and no single axis constant for max_constant_samples while the others move (a
  // dead axis; real data carry several LSB of noise; all axes constant is the frozen detector's
  // case in firmware/sensor_io.h). max_consecutive_invalid in a row: faulty, and a reset.
  int max_constant_samples = 50;
  int max_consecutive_invalid = 10;
  // Chip-to-body rotation applied to every sample's rate, force and field (imu_mounting.h);
  // identity by default. Validated by the constructor (throws std::invalid_argument).
  ImuMounting mounting;
};

enum class Icm20948State : std::uint8_t { kReset, kWaitReset, kConfigure, kMagConfigure, kRead };

struct Icm20948Health {
  Icm20948State state = Icm20948State::kReset;
  std::uint64_t samples = 0;
  std::uint64_t bus_errors = 0;
  std::uint64_t bad_reads = 0;       // transferred but implausible (stuck bus): discarded
  std::uint64_t discarded = 0;       // samples dropped after a bad read or a (re)configuration
  std::uint64_t config_errors = 0;   // a configuration register read back wrong
  std::uint64_t whoami_errors = 0;
  std::uint64_t mag_errors = 0;      // AK09916 absent or not answering through the master
  std::uint64_t mag_overflows = 0;   // ST2 HOFL
  std::uint64_t fifo_overflows = 0;
  std::uint64_t resets = 0;
  std::uint64_t saturated = 0;             // samples with an axis at the int16 rail
  std::uint64_t temperature_invalid = 0;   // die temperature outside -40..85 degC
  std::uint64_t invalid_samples = 0;       // discarded by the plausibility check (any reason)
  std::uint8_t constant_axes = 0;          // bit a (accel x y z, gyro x y z): axis a stuck
  bool faulty = false;                     // persistent invalid samples (until a valid one)
  std::uint64_t faults = 0;                // times it became faulty
  I2cStatus last_bus_error = I2cStatus::kOk;
};

class Icm20948 {
 public:
  static constexpr int kMaxBatch = 32;  // FIFO records per poll (384 bytes: 7 bridge reports)

  // Throws std::invalid_argument on a bad config.mounting (configuration time only).
  Icm20948(I2cBus& bus, Clock& clock, Icm20948Config config = {});

  // Runs one step of the state machine if due. Returns the number of new samples in batch()
  // (0 or 1 without FIFO). Never throws, never allocates.
  int poll();
  std::int64_t next_due_us() const { return next_due_us_; }
  const ImuSample* batch() const { return batch_.data(); }
  const ImuSample& latest() const { return latest_; }
  const Icm20948Health& health() const { return health_; }
  const Icm20948Config& config() const { return config_; }

  // The register writes of the configuration, in order (bank, register, value); also what the
  // periodic check compares against. Exposed for the byte-level tests.
  struct RegisterValue {
    int bank;
    std::uint8_t reg;
    std::uint8_t value;
  };
  static constexpr int kMaxConfigRegisters = 12;
  int config_registers(std::array<RegisterValue, kMaxConfigRegisters>& out) const;

 private:
  I2cStatus select_bank(int bank);
  I2cStatus write(int bank, std::uint8_t reg, std::uint8_t value);
  I2cStatus read(int bank, std::uint8_t reg, std::uint8_t* out, std::size_t n, bool increment = true);
  I2cStatus mag_write(std::uint8_t reg, std::uint8_t value);
  I2cStatus mag_read(std::uint8_t reg, std::uint8_t& value);
  void fail(I2cStatus status);
  void restart(std::int64_t backoff_us);
  int read_burst();
  int read_fifo();
  bool check_config_register();
  bool start_reading();
  void decode_aux(const std::uint8_t* bytes, ImuSample& s);
  void rotate_to_body(ImuSample& s) const;
  bool plausible(const ImuSample& s, bool fresh_temperature);

  bool via_master() const { return config_.magnetometer && !config_.mag_bypass; }
  bool read_mag_direct(std::uint8_t* st1_to_st2);

  I2cDevice dev_;
  I2cDevice mag_dev_;  // bypass mode only
  Clock& clock_;
  Icm20948Config config_;
  Icm20948Health health_;
  std::array<ImuSample, kMaxBatch> batch_{};
  ImuSample latest_;
  std::int64_t next_due_us_ = 0;
  int bank_ = -1;  // cached REG_BANK_SEL; -1 unknown
  int consecutive_errors_ = 0;
  int reads_since_check_ = 0;
  int check_index_ = 0;
  int discard_next_ = 0;
  int polls_ = 0;
  std::array<double, 3> last_field_t_{};
  double last_temperature_degc_ = 0.0;
  std::int64_t sample_period_us_ = 10000;
  std::int64_t last_fifo_utime_ = 0;
  bool have_fifo_time_ = false;
  std::array<std::int16_t, 6> last_raw_{};
  std::array<int, 6> constant_count_{};
  int consecutive_invalid_ = 0;
};

}  // namespace glider::drivers
