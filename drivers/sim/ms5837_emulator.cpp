#include "drivers/sim/ms5837_emulator.h"
#include "drivers/byte_order.h"

#include <cmath>

namespace glider::drivers {

Ms5837Prom ms5837_example_prom() {
  Ms5837Prom prom = {static_cast<std::uint16_t>(0x1A << 5), 34982, 36352, 20328, 22354, 26646, 26146};
  prom[0] = static_cast<std::uint16_t>(prom[0] | (ms5837_crc4(prom) << 12));
  return prom;
}

namespace {

constexpr std::uint32_t kAdcMax = (1u << 24) - 1;

// Smallest code in [1, kAdcMax] with value(code) >= target, for value() non-decreasing.
template <typename F>
bool lower_bound_code(F value, std::int64_t target, std::uint32_t& code) {
  std::uint32_t lo = 1, hi = kAdcMax;
  if (value(hi) < target || value(lo) > target) return false;
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    if (value(mid) >= target) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  code = lo;
  return true;
}

}  // namespace

bool ms5837_invert(const Ms5837Prom& prom, std::int32_t pressure_deci_mbar,
                   std::int32_t temp_centi_degc, std::uint32_t& d1, std::uint32_t& d2) {
  // TEMP2 depends on D2 alone and grows with it; P2 grows with D1 at fixed D2.
  if (!lower_bound_code([&](std::uint32_t c) { return ms5837_compensate(prom, 1, c).temp_centi_degc; },
                        temp_centi_degc, d2)) {
    return false;
  }
  return lower_bound_code(
      [&](std::uint32_t c) { return ms5837_compensate(prom, c, d2).pressure_deci_mbar; },
      pressure_deci_mbar, d1);
}

Ms5837Emulator::Ms5837Emulator(Ms5837EmulatorConfig config) : config_(config), rng_(config.seed) {}

void Ms5837Emulator::set_truth(double pressure_pa, double temperature_degc) {
  std::lock_guard<std::mutex> lock(mutex_);
  pressure_pa_ = pressure_pa;
  temperature_degc_ = temperature_degc;
}

void Ms5837Emulator::set_prom(const Ms5837Prom& prom) {
  std::lock_guard<std::mutex> lock(mutex_);
  config_.prom = prom;
}

Ms5837EmulatorCounters Ms5837Emulator::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::uint32_t Ms5837Emulator::convert(bool d1, Ms5837Osr osr) {
  double p = pressure_pa_ + config_.pressure_bias_pa;
  double t = temperature_degc_ + config_.temperature_bias_degc;
  if (config_.noise) {
    std::normal_distribution<double> n(0.0, 1.0);
    p += ms5837_pressure_resolution_pa(osr) * n(rng_);
    t += ms5837_temperature_resolution_degc(osr) * n(rng_);
  }
  const auto p_counts = static_cast<std::int32_t>(std::lround(p / 10.0));  // 0.1 mbar
  const auto t_counts = static_cast<std::int32_t>(std::lround(t * 100.0));  // 0.01 degC
  std::uint32_t code1 = 0, code2 = 0;
  if (!ms5837_invert(config_.prom, p_counts, t_counts, code1, code2)) {
    // Out of the chip's range: the ADC saturates.
    return kAdcMax;
  }
  return d1 ? code1 : code2;
}

I2cStatus Ms5837Emulator::on_transfer(const std::uint8_t* send, std::size_t n_send,
                                      std::uint8_t* recv, std::size_t n_recv,
                                      std::int64_t now_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (now_us < reset_until_us_) return I2cStatus::kNack;

  if (n_send > 0) {
    const std::uint8_t cmd = send[0];
    if (cmd == kMs5837CmdReset) {
      ++counters_.resets;
      reset_until_us_ = now_us + config_.reset_time_us;
      converting_ = false;
      output_ = Output::kNone;
    } else if ((cmd & 0xE0) == 0x40 && (cmd & 0x01) == 0 && (cmd & 0x0F) <= 0x0A) {
      // Convert D1 (0x40..0x4A) or D2 (0x50..0x5A).
      const bool d1 = (cmd & 0x10) == 0;
      const auto osr = static_cast<Ms5837Osr>((cmd & 0x0F) >> 1);
      ++counters_.conversions;
      // A convert command during a running conversion spoils the new result (datasheet).
      spoiled_ = converting_ && now_us < conversion_end_us_;
      converting_ = true;
      conversion_code_ = convert(d1, osr);
      conversion_end_us_ =
          now_us + static_cast<std::int64_t>(config_.conversion_time_fraction *
                                             static_cast<double>(ms5837_conversion_time_us(osr)));
      output_ = Output::kNone;
    } else if (cmd == kMs5837CmdAdcRead) {
      ++counters_.adc_reads;
      output_ = Output::kAdc;
      if (converting_ && now_us >= conversion_end_us_) {
        output_value_ = spoiled_ ? (conversion_code_ ^ 0x00A5A5u) : conversion_code_;
      } else {
        // Not converted, converting, or read already: 0. A read during a conversion spoils it.
        ++counters_.early_reads;
        output_value_ = 0;
      }
      converting_ = false;
    } else if ((cmd & 0xF0) == 0xA0 && (cmd & 0x01) == 0) {
      const std::size_t word = (cmd & 0x0F) >> 1;
      output_ = Output::kProm;
      output_value_ = word < config_.prom.size() ? config_.prom[word] : 0;
    } else {
      return I2cStatus::kNack;
    }
  }

  for (std::size_t i = 0; i < n_recv; ++i) recv[i] = 0;
  if (output_ == Output::kAdc) {
    std::uint8_t b[3];
    bytes::store_be24(b, output_value_);
    for (std::size_t i = 0; i < n_recv && i < 3; ++i) recv[i] = b[i];
  } else if (output_ == Output::kProm) {
    std::uint8_t b[2];
    bytes::store_be16(b, static_cast<std::uint16_t>(output_value_));
    for (std::size_t i = 0; i < n_recv && i < 2; ++i) recv[i] = b[i];
  }
  return I2cStatus::kOk;
}

}  // namespace glider::drivers
