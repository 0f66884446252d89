#pragma once
// MS5837-30BA emulator at command level (STYLE.md: ArduPilot SITL SIM_MS5XXX): reset, PROM read,
// D1/D2 conversions that take the datasheet's time, the 24-bit ADC read that answers 0 when the
// conversion is not done (and spoils it), and the PROM with its CRC-4. It is fed physical truth
// (pressure in Pa, temperature in degC) and INVERTS the datasheet compensation to produce the D1
// and D2 codes the real driver decodes back to that truth (within one output count), plus the
// datasheet's RMS resolution per OSR as white noise, and configurable biases. Seeded.
#include <cstdint>
#include <mutex>
#include <random>

#include "drivers/sensors/ms5837_math.h"
#include "drivers/sim/i2c_sim_bus.h"

namespace glider::drivers {

// The datasheet's example coefficients C1..C6 in a PROM with the 30BA product code (word 0 bits
// 11..5 = 0011010) and a correct CRC-4.
Ms5837Prom ms5837_example_prom();

struct Ms5837EmulatorConfig {
  Ms5837Prom prom = ms5837_example_prom();
  double pressure_bias_pa = 0.0;
  double temperature_bias_degc = 0.0;
  bool noise = true;                    // the datasheet's RMS resolution for the commanded OSR
  std::uint64_t seed = 1;
  std::int64_t reset_time_us = 2800;    // NACKs while reloading the PROM after a reset
  double conversion_time_fraction = 0.92;  // actual / datasheet-maximum conversion time (typ.)
};

struct Ms5837EmulatorCounters {
  std::uint64_t conversions = 0;
  std::uint64_t adc_reads = 0;
  std::uint64_t early_reads = 0;  // ADC read during a conversion or without one: answered 0
  std::uint64_t resets = 0;
};

// Codes (D1, D2) whose second-order compensation with `prom` gives the smallest P >= p and
// TEMP >= t (so exactly p and t where the codes can reach them). Returns false if out of range.
bool ms5837_invert(const Ms5837Prom& prom, std::int32_t pressure_deci_mbar,
                   std::int32_t temp_centi_degc, std::uint32_t& d1, std::uint32_t& d2);

class Ms5837Emulator final : public I2cEmulatedDevice {
 public:
  explicit Ms5837Emulator(Ms5837EmulatorConfig config = {});

  // Physical truth; thread-safe (the plant thread sets it while the bus thread reads).
  void set_truth(double pressure_pa, double temperature_degc);
  // Fault injection: the PROM the chip answers from now on (e.g. all zeros, which passes CRC-4).
  void set_prom(const Ms5837Prom& prom);

  I2cStatus on_transfer(const std::uint8_t* send, std::size_t n_send, std::uint8_t* recv,
                        std::size_t n_recv, std::int64_t now_us) override;

  Ms5837EmulatorCounters counters() const;

 private:
  enum class Output : std::uint8_t { kNone, kAdc, kProm };
  std::uint32_t convert(bool d1, Ms5837Osr osr);

  mutable std::mutex mutex_;
  Ms5837EmulatorConfig config_;
  std::mt19937_64 rng_;
  double pressure_pa_ = 101325.0;
  double temperature_degc_ = 20.0;
  std::int64_t reset_until_us_ = 0;
  // The conversion in progress or finished and not yet read.
  bool converting_ = false;
  bool spoiled_ = false;
  std::int64_t conversion_end_us_ = 0;
  std::uint32_t conversion_code_ = 0;
  // What the next read phase returns.
  Output output_ = Output::kNone;
  std::uint32_t output_value_ = 0;
  Ms5837EmulatorCounters counters_;
};

}  // namespace glider::drivers
