#pragma once
// MS5837-30BA pressure sensor driver (TE datasheet MS5837-30BA). The device is injected
// (STYLE.md: ArduPilot AP_Baro_MS5611). Conversions are a non-blocking state machine: poll()
// does at most one bus transaction and says when it wants to be called again (next_due_us()), so
// the I/O thread can interleave IMU reads with the 0.6-18 ms conversion waits.
//
// Cycle: reset -> PROM (CRC-4 and plausibility checked; a bad PROM is refused and the reset and
// PROM read retried after a back-off) ->
// [convert D2 -> read ADC] every temperature_every_n cycles -> convert D1 -> read ADC ->
// compensate (first and second order, ms5837_math.h) -> sample. An ADC read that returns 0 came
// too early (the chip answers 0 while converting, and the running conversion is then wrong):
// it is counted and the cycle restarts. A compensated pressure or temperature outside the rated
// range is no sample: counted, not returned; max_consecutive_invalid of them in a row make the
// sensor faulty (health().faulty, for the supervisor) and reset it. A valid sample clears it.
#include <cstdint>

#include "drivers/clock.h"
#include "drivers/i2c/i2c_bus.h"
#include "drivers/i2c/i2c_device.h"
#include "drivers/sensors/ms5837_math.h"
#include "drivers/sensors/pressure_sample.h"

namespace glider::drivers {

constexpr std::uint8_t kMs5837Address = 0x76;

struct Ms5837Config {
  Ms5837Osr osr = Ms5837Osr::k4096;
  // Wait after a convert command before reading the ADC. <= 0: the datasheet maximum for the OSR
  // plus conversion_margin_us. (Set small only to test the early-read path.)
  std::int64_t conversion_wait_us = 0;
  std::int64_t conversion_margin_us = 200;
  int temperature_every_n = 1;       // D2 once per this many D1 (temperature moves slowly)
  std::int64_t reset_wait_us = 3000;  // PROM reload after reset (datasheet 2.8 ms)
  std::int64_t retry_backoff_us = 10000;
  std::int64_t bad_prom_backoff_us = 500000;
  int max_consecutive_errors = 5;    // then reset the chip
  int max_consecutive_invalid = 5;   // out-of-range samples in a row: faulty, then reset
};

enum class Ms5837State : std::uint8_t {
  kReset,
  kReadProm,
  kStartD2,
  kReadD2,
  kStartD1,
  kReadD1,
};

struct Ms5837Health {
  Ms5837State state = Ms5837State::kReset;
  bool prom_valid = false;
  std::uint64_t samples = 0;
  std::uint64_t early_reads = 0;  // ADC read returned 0
  std::uint64_t crc_errors = 0;   // PROM refused: CRC-4 wrong
  std::uint64_t implausible_prom = 0;  // PROM refused: CRC right, coefficients no real chip has
  std::uint64_t invalid_samples = 0;   // compensated P or TEMP outside the rated range
  bool faulty = false;            // max_consecutive_invalid invalid samples in a row (until a valid one)
  std::uint64_t faults = 0;       // times it became faulty
  std::uint64_t bus_errors = 0;
  std::uint64_t resets = 0;
  I2cStatus last_bus_error = I2cStatus::kOk;
};

class Ms5837 {
 public:
  Ms5837(I2cBus& bus, Clock& clock, Ms5837Config config = {}, std::uint8_t address = kMs5837Address);

  // Runs the state machine if due (clock.now_us() >= next_due_us()): at most one transaction
  // (the PROM state reads its 7 words at once). Returns true when a new sample is ready.
  // Never throws, never allocates.
  bool poll();
  std::int64_t next_due_us() const { return next_due_us_; }

  const PressureSample& sample() const { return sample_; }
  const Ms5837Health& health() const { return health_; }
  const Ms5837Prom& prom() const { return prom_; }
  const Ms5837Config& config() const { return config_; }

 private:
  void on_bus_error(I2cStatus status, std::int64_t now_us);
  std::int64_t wait_us() const;
  bool read_adc(std::uint32_t& value);

  I2cDevice dev_;
  Clock& clock_;
  Ms5837Config config_;
  Ms5837Prom prom_{};
  Ms5837Health health_;
  PressureSample sample_;
  std::int64_t next_due_us_ = 0;
  std::int64_t conversion_start_us_ = 0;
  std::uint32_t d2_ = 0;
  bool have_d2_ = false;
  int cycle_ = 0;
  int consecutive_errors_ = 0;
  int consecutive_invalid_ = 0;
};

}  // namespace glider::drivers
