#include "drivers/sensors/ms5837.h"
#include "drivers/byte_order.h"

namespace glider::drivers {

Ms5837::Ms5837(I2cBus& bus, Clock& clock, Ms5837Config config, std::uint8_t address)
    : dev_(bus, address), clock_(clock), config_(config) {
  if (config_.temperature_every_n < 1) config_.temperature_every_n = 1;
  next_due_us_ = clock_.now_us();
}

std::int64_t Ms5837::wait_us() const {
  return config_.conversion_wait_us > 0
             ? config_.conversion_wait_us
             : ms5837_conversion_time_us(config_.osr) + config_.conversion_margin_us;
}

void Ms5837::on_bus_error(I2cStatus status, std::int64_t now_us) {
  ++health_.bus_errors;
  health_.last_bus_error = status;
  next_due_us_ = now_us + config_.retry_backoff_us;
  if (++consecutive_errors_ >= config_.max_consecutive_errors) {
    consecutive_errors_ = 0;
    health_.state = Ms5837State::kReset;
  } else if (health_.state == Ms5837State::kReadD1 || health_.state == Ms5837State::kReadD2 ||
             health_.state == Ms5837State::kStartD1 || health_.state == Ms5837State::kStartD2) {
    // A conversion cycle broken by a bus error starts over from its temperature reading.
    health_.state = have_d2_ ? Ms5837State::kStartD1 : Ms5837State::kStartD2;
  }
}

bool Ms5837::read_adc(std::uint32_t& value) {
  std::uint8_t cmd = kMs5837CmdAdcRead;
  std::uint8_t buf[3] = {0, 0, 0};
  const I2cStatus status = dev_.transfer(&cmd, 1, buf, 3);
  if (status != I2cStatus::kOk) {
    on_bus_error(status, clock_.now_us());
    return false;
  }
  value = bytes::load_be24(buf);
  return true;
}

bool Ms5837::poll() {
  const std::int64_t now = clock_.now_us();
  if (now < next_due_us_) return false;

  switch (health_.state) {
    case Ms5837State::kReset: {
      const I2cStatus status = dev_.write_command(kMs5837CmdReset);
      ++health_.resets;
      health_.prom_valid = false;
      have_d2_ = false;
      if (status != I2cStatus::kOk) {
        ++health_.bus_errors;
        health_.last_bus_error = status;
        next_due_us_ = clock_.now_us() + config_.retry_backoff_us;
        return false;
      }
      health_.state = Ms5837State::kReadProm;
      next_due_us_ = clock_.now_us() + config_.reset_wait_us;
      return false;
    }
    case Ms5837State::kReadProm: {
      Ms5837Prom prom{};
      for (std::size_t i = 0; i < prom.size(); ++i) {
        std::uint8_t cmd = static_cast<std::uint8_t>(kMs5837CmdPromRead + 2 * i);
        std::uint8_t buf[2];
        const I2cStatus status = dev_.transfer(&cmd, 1, buf, 2);
        if (status != I2cStatus::kOk) {
          ++health_.bus_errors;
          health_.last_bus_error = status;
          health_.state = Ms5837State::kReset;
          next_due_us_ = clock_.now_us() + config_.retry_backoff_us;
          return false;
        }
        prom[i] = bytes::load_be16(buf);
      }
      if (!ms5837_prom_crc_ok(prom)) {
        // Refused: compensating with wrong coefficients gives plausible, wrong depths.
        ++health_.crc_errors;
        health_.state = Ms5837State::kReset;
        next_due_us_ = clock_.now_us() + config_.bad_prom_backoff_us;
        return false;
      }
      if (!ms5837_prom_plausible(prom)) {
        // Passes the CRC (all zeros does) but no chip has these coefficients: refused, retried.
        ++health_.implausible_prom;
        health_.state = Ms5837State::kReset;
        next_due_us_ = clock_.now_us() + config_.bad_prom_backoff_us;
        return false;
      }
      prom_ = prom;
      health_.prom_valid = true;
      consecutive_errors_ = 0;
      cycle_ = 0;
      health_.state = Ms5837State::kStartD2;
      next_due_us_ = clock_.now_us();
      return false;
    }
    case Ms5837State::kStartD2:
    case Ms5837State::kStartD1: {
      const bool d1 = health_.state == Ms5837State::kStartD1;
      const I2cStatus status =
          dev_.write_command(d1 ? ms5837_cmd_convert_d1(config_.osr) : ms5837_cmd_convert_d2(config_.osr));
      const std::int64_t after = clock_.now_us();
      if (status != I2cStatus::kOk) {
        on_bus_error(status, after);
        return false;
      }
      // The command reached the chip no later than `after`: waiting from there is safe.
      conversion_start_us_ = after;
      health_.state = d1 ? Ms5837State::kReadD1 : Ms5837State::kReadD2;
      next_due_us_ = after + wait_us();
      return false;
    }
    case Ms5837State::kReadD2: {
      std::uint32_t d2 = 0;
      if (!read_adc(d2)) return false;
      if (d2 == 0) {
        ++health_.early_reads;
        health_.state = Ms5837State::kStartD2;
        next_due_us_ = clock_.now_us();
        return false;
      }
      consecutive_errors_ = 0;
      d2_ = d2;
      have_d2_ = true;
      health_.state = Ms5837State::kStartD1;
      next_due_us_ = clock_.now_us();
      return false;
    }
    case Ms5837State::kReadD1: {
      std::uint32_t d1 = 0;
      if (!read_adc(d1)) return false;
      if (d1 == 0) {
        ++health_.early_reads;
        health_.state = Ms5837State::kStartD1;
        next_due_us_ = clock_.now_us();
        return false;
      }
      consecutive_errors_ = 0;
      const Ms5837Compensated c = ms5837_compensate(prom_, d1, d2_);
      ++cycle_;
      health_.state = (cycle_ % config_.temperature_every_n == 0) ? Ms5837State::kStartD2
                                                                   : Ms5837State::kStartD1;
      next_due_us_ = clock_.now_us();
      if (c.pressure_deci_mbar < kMs5837MinPressureDeciMbar || c.pressure_deci_mbar > kMs5837MaxPressureDeciMbar ||
          c.temp_centi_degc < kMs5837MinTempCentiDegc || c.temp_centi_degc > kMs5837MaxTempCentiDegc) {
        // Outside the rated range (a saturated ADC, a corrupted reading): not a measurement.
        ++health_.invalid_samples;
        if (++consecutive_invalid_ >= config_.max_consecutive_invalid) {
          if (!health_.faulty) ++health_.faults;
          health_.faulty = true;
          consecutive_invalid_ = 0;
          health_.state = Ms5837State::kReset;  // the PROM may be what went wrong
        }
        return false;
      }
      consecutive_invalid_ = 0;
      health_.faulty = false;
      sample_.utime = conversion_start_us_ + ms5837_conversion_time_us(config_.osr) / 2;
      sample_.pressure_deci_mbar = c.pressure_deci_mbar;
      sample_.temp_centi_degc = c.temp_centi_degc;
      sample_.pressure_pa = 10.0 * c.pressure_deci_mbar;
      sample_.temperature_degc = 0.01 * c.temp_centi_degc;
      sample_.d1 = d1;
      sample_.d2 = d2_;
      ++health_.samples;
      return true;
    }
  }
  return false;
}

}  // namespace glider::drivers
