#include "drivers/sensors/icm20948.h"

#include "drivers/byte_order.h"

#include <algorithm>
#include <cmath>

namespace glider::drivers {

using namespace icm20948;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kG0 = 9.80665;
constexpr std::size_t kBurstBytes = 23;  // accel 6, gyro 6, temp 2, AK09916 ST1..ST2 9
constexpr std::size_t kMotionBytes = 14;
constexpr std::size_t kFifoRecordBytes = 12;  // accel 6 + gyro 6
using bytes::load_be16_signed;
using bytes::load_le16_signed;
}  // namespace

Icm20948::Icm20948(I2cBus& bus, Clock& clock, Icm20948Config config)
    : dev_(bus, config.address), mag_dev_(bus, ak09916::kAddress), clock_(clock), config_(config) {
  next_due_us_ = clock_.now_us();
  sample_period_us_ =
      static_cast<std::int64_t>(std::llround((1.0 + config_.gyro_smplrt_div) * 1e6 / 1100.0));
  if (config_.fifo_aux_every < 1) config_.fifo_aux_every = 1;
  config_.mounting.validate();
}

void Icm20948::rotate_to_body(ImuSample& s) const {
  s.angular_rate_rad_s = config_.mounting.to_body(s.angular_rate_rad_s);
  s.specific_force_m_s2 = config_.mounting.to_body(s.specific_force_m_s2);
  s.magnetic_field_t = config_.mounting.to_body(s.magnetic_field_t);
}

int Icm20948::config_registers(std::array<RegisterValue, kMaxConfigRegisters>& out) const {
  int n = 0;
  std::uint8_t user = 0;
  if (via_master()) user |= USER_CTRL_I2C_MST_EN;
  if (config_.fifo) user |= USER_CTRL_FIFO_EN;
  const auto cfg1 = [](std::uint8_t dlpf, std::uint8_t fs) {
    return static_cast<std::uint8_t>(((dlpf & 7) << 3) | ((fs & 3) << 1) | 0x01);  // FCHOICE=1
  };
  out[static_cast<std::size_t>(n++)] = {0, PWR_MGMT_1, PWR_MGMT_1_CLKSEL_AUTO};  // awake
  out[static_cast<std::size_t>(n++)] = {0, PWR_MGMT_2, 0x00};  // accel and gyro on
  out[static_cast<std::size_t>(n++)] = {0, USER_CTRL, user};
  if (config_.magnetometer && config_.mag_bypass) {
    out[static_cast<std::size_t>(n++)] = {0, INT_PIN_CFG, INT_PIN_CFG_BYPASS_EN};
  }
  out[static_cast<std::size_t>(n++)] = {2, GYRO_SMPLRT_DIV, config_.gyro_smplrt_div};
  out[static_cast<std::size_t>(n++)] = {
      2, GYRO_CONFIG_1, cfg1(config_.gyro_dlpfcfg, static_cast<std::uint8_t>(config_.gyro_range))};
  out[static_cast<std::size_t>(n++)] = {2, ACCEL_SMPLRT_DIV_1,
                                        static_cast<std::uint8_t>((config_.accel_smplrt_div >> 8) & 0x0F)};
  out[static_cast<std::size_t>(n++)] = {2, ACCEL_SMPLRT_DIV_2,
                                        static_cast<std::uint8_t>(config_.accel_smplrt_div & 0xFF)};
  out[static_cast<std::size_t>(n++)] = {
      2, ACCEL_CONFIG, cfg1(config_.accel_dlpfcfg, static_cast<std::uint8_t>(config_.accel_range))};
  if (via_master()) {
    // Stop between reads (I2C_MST_P_NSR), 345.6 kHz (I2C_MST_CLK = 7, datasheet's recommendation).
    out[static_cast<std::size_t>(n++)] = {3, I2C_MST_CTRL, 0x17};
  }
  if (config_.fifo) {
    out[static_cast<std::size_t>(n++)] = {0, FIFO_EN_2,
                                          static_cast<std::uint8_t>(FIFO_EN_2_ACCEL | FIFO_EN_2_GYRO_XYZ)};
  }
  return n;
}

I2cStatus Icm20948::select_bank(int bank) {
  if (bank_ == bank) return I2cStatus::kOk;
  const I2cStatus status = dev_.write_register(REG_BANK_SEL, bank_sel_value(bank));
  bank_ = status == I2cStatus::kOk ? bank : -1;
  return status;
}

I2cStatus Icm20948::write(int bank, std::uint8_t reg, std::uint8_t value) {
  I2cStatus status = select_bank(bank);
  if (status == I2cStatus::kOk) status = dev_.write_register(reg, value);
  return status;
}

I2cStatus Icm20948::read(int bank, std::uint8_t reg, std::uint8_t* out, std::size_t n,
                         bool increment) {
  I2cStatus status = select_bank(bank);
  if (status == I2cStatus::kOk) status = dev_.read_registers(reg, out, n, increment);
  return status;
}

// One AK09916 transaction through the ICM's I2C master slave 4; completion from I2C_MST_STATUS.
I2cStatus Icm20948::mag_write(std::uint8_t reg, std::uint8_t value) {
  if (config_.mag_bypass) return mag_dev_.write_register(reg, value);
  I2cStatus s = write(3, I2C_SLV4_ADDR, ak09916::kAddress);
  if (s == I2cStatus::kOk) s = write(3, I2C_SLV4_REG, reg);
  if (s == I2cStatus::kOk) s = write(3, I2C_SLV4_DO, value);
  if (s == I2cStatus::kOk) s = write(3, I2C_SLV4_CTRL, I2C_SLV_EN);
  for (int i = 0; s == I2cStatus::kOk && i < 5; ++i) {
    std::uint8_t status = 0;
    s = read(0, I2C_MST_STATUS, &status, 1);
    if (s != I2cStatus::kOk) break;
    if (status & I2C_MST_STATUS_SLV4_NACK) return I2cStatus::kNack;
    if (status & I2C_MST_STATUS_SLV4_DONE) return I2cStatus::kOk;
  }
  return s == I2cStatus::kOk ? I2cStatus::kTimeout : s;
}

I2cStatus Icm20948::mag_read(std::uint8_t reg, std::uint8_t& value) {
  if (config_.mag_bypass) return mag_dev_.read_register(reg, value);
  I2cStatus s = write(3, I2C_SLV4_ADDR, static_cast<std::uint8_t>(I2C_SLV_RNW | ak09916::kAddress));
  if (s == I2cStatus::kOk) s = write(3, I2C_SLV4_REG, reg);
  if (s == I2cStatus::kOk) s = write(3, I2C_SLV4_CTRL, I2C_SLV_EN);
  bool done = false;
  for (int i = 0; s == I2cStatus::kOk && i < 5 && !done; ++i) {
    std::uint8_t status = 0;
    s = read(0, I2C_MST_STATUS, &status, 1);
    if (s != I2cStatus::kOk) break;
    if (status & I2C_MST_STATUS_SLV4_NACK) return I2cStatus::kNack;
    done = (status & I2C_MST_STATUS_SLV4_DONE) != 0;
  }
  if (s != I2cStatus::kOk) return s;
  if (!done) return I2cStatus::kTimeout;
  return read(3, I2C_SLV4_DI, &value, 1);
}

void Icm20948::restart(std::int64_t backoff_us) {
  health_.state = Icm20948State::kReset;
  bank_ = -1;
  consecutive_errors_ = 0;
  next_due_us_ = clock_.now_us() + backoff_us;
}

bool Icm20948::plausible(const ImuSample& s, bool fresh_temperature) {
  bool ok = true;
  bool saturated = false;
  for (const std::int16_t v : s.raw) saturated |= v == INT16_MAX || v == INT16_MIN;
  if (saturated) {
    ++health_.saturated;
    ok = false;
  }
  if (fresh_temperature && !(s.temperature_degc >= -40.0 && s.temperature_degc <= 85.0)) {
    ++health_.temperature_invalid;
    ok = false;
  }
  bool any_moved = false;
  for (std::size_t a = 0; a < 6; ++a) {
    if (s.raw[a] == last_raw_[a]) {
      ++constant_count_[a];
    } else {
      constant_count_[a] = 0;
      any_moved = true;
    }
    last_raw_[a] = s.raw[a];
  }
  if (any_moved) {  // all axes constant is "frozen", judged above the driver
    std::uint8_t mask = 0;
    for (std::size_t a = 0; a < 6; ++a) {
      if (constant_count_[a] >= config_.max_constant_samples) mask = static_cast<std::uint8_t>(mask | (1u << a));
    }
    health_.constant_axes = mask;
  }
  if (health_.constant_axes != 0) ok = false;
  if (ok) {
    consecutive_invalid_ = 0;
    health_.faulty = false;
    return true;
  }
  ++health_.invalid_samples;
  ++health_.discarded;
  if (++consecutive_invalid_ >= config_.max_consecutive_invalid) {
    if (!health_.faulty) ++health_.faults;
    health_.faulty = true;
    consecutive_invalid_ = 0;
    restart(config_.retry_backoff_us);
  }
  return false;
}

void Icm20948::fail(I2cStatus status) {
  ++health_.bus_errors;
  health_.last_bus_error = status;
  bank_ = -1;  // a failed bank write leaves the bank unknown
  if (health_.state != Icm20948State::kRead || ++consecutive_errors_ >= config_.max_consecutive_errors) {
    restart(config_.retry_backoff_us);
  }
}

int Icm20948::poll() {
  const std::int64_t now = clock_.now_us();
  if (now < next_due_us_) return 0;
  ++polls_;
  switch (health_.state) {
    case Icm20948State::kReset: {
      ++health_.resets;
      bank_ = -1;
      const I2cStatus s = write(0, PWR_MGMT_1, PWR_MGMT_1_DEVICE_RESET);
      if (s != I2cStatus::kOk) {
        fail(s);
        return 0;
      }
      bank_ = 0;  // REG_BANK_SEL resets to bank 0
      health_.state = Icm20948State::kWaitReset;
      next_due_us_ = clock_.now_us() + config_.reset_wait_us;
      return 0;
    }
    case Icm20948State::kWaitReset: {
      std::uint8_t regs[7] = {};
      const I2cStatus s = read(0, WHO_AM_I, regs, sizeof regs);
      if (s != I2cStatus::kOk) {
        fail(s);
        return 0;
      }
      if (regs[0] != kWhoAmIValue) {
        ++health_.whoami_errors;
        restart(config_.retry_backoff_us);
        return 0;
      }
      health_.state = Icm20948State::kConfigure;
      next_due_us_ = clock_.now_us();
      return 0;
    }
    case Icm20948State::kConfigure: {
      std::array<RegisterValue, kMaxConfigRegisters> regs{};
      const int n = config_registers(regs);
      for (int i = 0; i < n; ++i) {
        const RegisterValue& r = regs[static_cast<std::size_t>(i)];
        const I2cStatus s = write(r.bank, r.reg, r.value);
        if (s != I2cStatus::kOk) {
          fail(s);
          return 0;
        }
      }
      for (int i = 0; i < n; ++i) {
        const RegisterValue& r = regs[static_cast<std::size_t>(i)];
        std::uint8_t v = 0;
        const I2cStatus s = read(r.bank, r.reg, &v, 1);
        if (s != I2cStatus::kOk) {
          fail(s);
          return 0;
        }
        if (v != r.value) {
          ++health_.config_errors;
          restart(config_.retry_backoff_us);
          return 0;
        }
      }
      if (config_.magnetometer) {
        const I2cStatus s = mag_write(ak09916::CNTL3, 0x01);  // soft reset
        if (s != I2cStatus::kOk) {
          ++health_.mag_errors;
          fail(s);
          return 0;
        }
        health_.state = Icm20948State::kMagConfigure;
        next_due_us_ = clock_.now_us() + config_.mag_reset_wait_us;
        return 0;
      }
      start_reading();
      return 0;
    }
    case Icm20948State::kMagConfigure: {
      std::uint8_t wia2 = 0;
      I2cStatus s = mag_read(ak09916::WIA2, wia2);
      if (s == I2cStatus::kOk && wia2 != ak09916::kWia2Value) s = I2cStatus::kNack;
      if (s == I2cStatus::kOk) s = mag_write(ak09916::CNTL2, config_.mag_mode);
      // Slave 0 reads ST1..ST2 (9 bytes) into EXT_SLV_SENS_DATA_00 at every sample.
      if (s == I2cStatus::kOk && via_master()) s = write(3, I2C_SLV0_ADDR, static_cast<std::uint8_t>(I2C_SLV_RNW | ak09916::kAddress));
      if (s == I2cStatus::kOk && via_master()) s = write(3, I2C_SLV0_REG, ak09916::ST1);
      if (s == I2cStatus::kOk && via_master()) s = write(3, I2C_SLV0_CTRL, static_cast<std::uint8_t>(I2C_SLV_EN | ak09916::kDataBytes));
      if (s != I2cStatus::kOk) {
        ++health_.mag_errors;
        fail(s);
        return 0;
      }
      start_reading();
      return 0;
    }
    case Icm20948State::kRead: {
      if (++reads_since_check_ >= config_.config_check_every) {
        reads_since_check_ = 0;
        if (!check_config_register()) return 0;
      }
      return config_.fifo ? read_fifo() : read_burst();
    }
  }
  return 0;
}

bool Icm20948::start_reading() {
  // The FIFO is flushed last, so the set-up time (long through a bridge) does not overflow it.
  I2cStatus s = select_bank(0);
  if (config_.fifo) {
    if (s == I2cStatus::kOk) s = write(0, FIFO_RST, 0x1F);
    if (s == I2cStatus::kOk) s = write(0, FIFO_RST, 0x00);
  }
  if (s != I2cStatus::kOk) {
    fail(s);
    return false;
  }
  health_.state = Icm20948State::kRead;
  discard_next_ = 1;
  reads_since_check_ = 0;
  have_fifo_time_ = false;
  next_due_us_ = clock_.now_us();
  return true;
}

bool Icm20948::check_config_register() {
  std::array<RegisterValue, kMaxConfigRegisters> regs{};
  int n = config_registers(regs);
  // Rotate through the configuration list, WHO_AM_I, and the slave-0 set-up.
  const int extra = via_master() ? 4 : 1;
  const int index = check_index_++ % (n + extra);
  RegisterValue expected{};
  if (index < n) {
    expected = regs[static_cast<std::size_t>(index)];
  } else if (index == n) {
    expected = {0, WHO_AM_I, kWhoAmIValue};
  } else if (index == n + 1) {
    expected = {3, I2C_SLV0_ADDR, static_cast<std::uint8_t>(I2C_SLV_RNW | ak09916::kAddress)};
  } else if (index == n + 2) {
    expected = {3, I2C_SLV0_REG, ak09916::ST1};
  } else {
    expected = {3, I2C_SLV0_CTRL, static_cast<std::uint8_t>(I2C_SLV_EN | ak09916::kDataBytes)};
  }
  std::uint8_t v = 0;
  I2cStatus s = read(expected.bank, expected.reg, &v, 1);
  if (s == I2cStatus::kOk) s = select_bank(0);
  if (s != I2cStatus::kOk) {
    fail(s);
    return false;
  }
  if (v != expected.value) {
    if (expected.reg == WHO_AM_I && expected.bank == 0) {
      ++health_.whoami_errors;
    } else {
      ++health_.config_errors;
    }
    restart(config_.retry_backoff_us);
    return false;
  }
  return true;
}

namespace {

void decode_motion(const std::uint8_t* b, GyroRange gyro_range, AccelRange accel_range,
                   ImuSample& s) {
  const double a_scale = kG0 / accel_lsb_per_g(accel_range);
  const double g_scale = kPi / 180.0 / gyro_lsb_per_dps(gyro_range);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::int16_t a = load_be16_signed(b + 2 * i);
    const std::int16_t g = load_be16_signed(b + 6 + 2 * i);
    s.raw[i] = a;
    s.raw[3 + i] = g;
    s.specific_force_m_s2[i] = a * a_scale;
    s.angular_rate_rad_s[i] = g * g_scale;
  }
}

// m: ST1, HXL, HXH, HYL, HYH, HZL, HZH, TMPS, ST2. Returns false on HOFL.
bool decode_mag(const std::uint8_t* m, ImuSample& s) {
  s.mag_fresh = false;
  if (m[8] & ak09916::ST2_HOFL) return false;
  if (m[0] & ak09916::ST1_DRDY) {
    // AK09916 axes to the accel/gyro axes: x same, y and z reversed.
    constexpr double k = ak09916::kTeslaPerLsb;
    s.magnetic_field_t = {load_le16_signed(m + 1) * k, -load_le16_signed(m + 3) * k,
                          -load_le16_signed(m + 5) * k};
    s.mag_fresh = true;
  }
  return true;
}

double decode_temperature(const std::uint8_t* b) {
  return load_be16_signed(b) / kTempSensitivityLsbPerDegc + kTempOffsetDegc;
}

}  // namespace

bool icm20948_decode_burst(const std::uint8_t* burst, GyroRange gyro_range, AccelRange accel_range,
                           ImuSample& out) {
  decode_motion(burst, gyro_range, accel_range, out);
  out.temperature_degc = decode_temperature(burst + 12);
  return decode_mag(burst + 14, out);
}

void Icm20948::decode_aux(const std::uint8_t* b, ImuSample& s) {
  // b: TEMP_OUT_H, TEMP_OUT_L, then ST1, HXL, HXH, HYL, HYH, HZL, HZH, TMPS, ST2.
  last_temperature_degc_ = decode_temperature(b);
  s.magnetic_field_t = last_field_t_;
  s.mag_fresh = false;
  if (config_.magnetometer) {
    if (!decode_mag(b + 2, s)) ++health_.mag_overflows;
    last_field_t_ = s.magnetic_field_t;
  }
  s.temperature_degc = last_temperature_degc_;
}

bool Icm20948::read_mag_direct(std::uint8_t* m) {
  const I2cStatus s = mag_dev_.read_registers(ak09916::ST1, m, ak09916::kDataBytes);
  if (s != I2cStatus::kOk) {
    ++health_.mag_errors;
    ++health_.bus_errors;
    health_.last_bus_error = s;
    std::fill(m, m + ak09916::kDataBytes, std::uint8_t{0});  // no DRDY: field not fresh
    return false;
  }
  return true;
}

int Icm20948::read_burst() {
  std::uint8_t b[kBurstBytes] = {};
  const std::size_t n = via_master() ? kBurstBytes : kMotionBytes;
  const std::int64_t t0 = clock_.now_us();
  const I2cStatus s = read(0, ACCEL_XOUT_H, b, n);
  const std::int64_t t1 = clock_.now_us();
  if (s != I2cStatus::kOk) {
    fail(s);
    ++health_.discarded;
    return 0;
  }
  // A stuck bus reads one value in every byte; a chip that lost its configuration (asleep)
  // reads all-zero motion data. Neither is a measurement.
  const bool all_same = std::all_of(b, b + n, [&](std::uint8_t v) { return v == b[0]; });
  const bool motion_zero = std::all_of(b, b + 12, [](std::uint8_t v) { return v == 0; });
  if (all_same || motion_zero) {
    ++health_.bad_reads;
    ++health_.discarded;
    if (++consecutive_errors_ >= config_.max_consecutive_errors) restart(config_.retry_backoff_us);
    return 0;
  }
  consecutive_errors_ = 0;
  ImuSample& out = batch_[0];
  out.utime = (t0 + t1) / 2;
  decode_motion(b, config_.gyro_range, config_.accel_range, out);
  std::uint8_t aux[11] = {};
  std::copy(b + 12, b + 12 + (n - 12), aux);
  if (config_.magnetometer && config_.mag_bypass) read_mag_direct(aux + 2);
  decode_aux(aux, out);
  rotate_to_body(out);
  if (discard_next_ > 0) {
    --discard_next_;
    ++health_.discarded;
    return 0;
  }
  if (!plausible(out, /*fresh_temperature=*/true)) return 0;
  latest_ = out;
  ++health_.samples;
  return 1;
}

int Icm20948::read_fifo() {
  std::uint8_t cnt[2] = {};
  const std::int64_t t0 = clock_.now_us();
  I2cStatus s = read(0, FIFO_COUNTH, cnt, 2);
  const std::int64_t t1 = clock_.now_us();
  if (s != I2cStatus::kOk) {
    fail(s);
    return 0;
  }
  const std::size_t count = static_cast<std::size_t>(((cnt[0] & 0x1F) << 8) | cnt[1]);
  if (count > static_cast<std::size_t>(kFifoSize) - kFifoRecordBytes) {
    // Overflowed (stream mode dropped data, records may be misaligned): flush.
    ++health_.fifo_overflows;
    s = write(0, FIFO_RST, 0x1F);
    if (s == I2cStatus::kOk) s = write(0, FIFO_RST, 0x00);
    if (s != I2cStatus::kOk) fail(s);
    return 0;
  }
  const std::size_t available = count / kFifoRecordBytes;
  const std::size_t take = std::min<std::size_t>(available, kMaxBatch);
  if (take == 0) return 0;
  std::uint8_t data[kMaxBatch * kFifoRecordBytes] = {};
  s = read(0, FIFO_R_W, data, take * kFifoRecordBytes, /*increment=*/false);
  if (s != I2cStatus::kOk) {
    fail(s);
    return 0;
  }
  consecutive_errors_ = 0;
  if ((polls_ % config_.fifo_aux_every) == 0) {
    std::uint8_t aux[11] = {};
    s = read(0, TEMP_OUT_H, aux, via_master() ? 11 : 2);
    if (s == I2cStatus::kOk && config_.magnetometer && config_.mag_bypass) read_mag_direct(aux + 2);
    if (s == I2cStatus::kOk) {
      ImuSample tmp;
      decode_aux(aux, tmp);
      batch_[0].mag_fresh = tmp.mag_fresh;
    } else {
      fail(s);
    }
  }
  // The newest record in the FIFO was written about when the count was read; the ones taken
  // are the oldest `take` of `available`, one sample period apart.
  // That estimate jitters with the bridge latency (+-1.5 ms through a CP2112, about one 550 Hz
  // period), so the record times follow the sample clock, pulled 1/8 of the way to the estimate
  // each batch, and resynchronised when they drift more than two periods.
  const std::int64_t t_newest = (t0 + t1) / 2;
  const std::int64_t estimate_first =
      t_newest - static_cast<std::int64_t>(available - 1) * sample_period_us_;
  std::int64_t t_first = estimate_first;
  if (have_fifo_time_) {
    const std::int64_t expected = last_fifo_utime_ + sample_period_us_;
    const std::int64_t error = estimate_first - expected;
    if (error > -2 * sample_period_us_ && error < 2 * sample_period_us_) t_first = expected + error / 8;
  }
  int out = 0;
  const bool fresh_mag = batch_[0].mag_fresh;
  for (std::size_t j = 0; j < take; ++j) {
    const std::uint8_t* rec = data + j * kFifoRecordBytes;
    const bool empty = std::all_of(rec, rec + kFifoRecordBytes, [&](std::uint8_t v) { return v == rec[0]; });
    if (empty) {
      ++health_.bad_reads;
      ++health_.discarded;
      continue;
    }
    if (discard_next_ > 0) {
      --discard_next_;
      ++health_.discarded;
      continue;
    }
    ImuSample& smp = batch_[static_cast<std::size_t>(out)];
    smp.utime = t_first + static_cast<std::int64_t>(j) * sample_period_us_;
    last_fifo_utime_ = smp.utime;
    have_fifo_time_ = true;
    decode_motion(rec, config_.gyro_range, config_.accel_range, smp);
    smp.temperature_degc = last_temperature_degc_;
    smp.magnetic_field_t = last_field_t_;
    smp.mag_fresh = (out == 0) && fresh_mag;
    rotate_to_body(smp);
    // The temperature of the newest aux burst is checked on every record it is stamped on: with
    // false here a die temperature out of range went out on every FIFO sample (tests/fuzz).
    if (!plausible(smp, /*fresh_temperature=*/true)) {
      if (health_.state != Icm20948State::kRead) break;  // became faulty: reset
      continue;
    }
    ++out;
  }
  if (out > 0) {
    latest_ = batch_[static_cast<std::size_t>(out - 1)];
    health_.samples += static_cast<std::uint64_t>(out);
  }
  return out;
}

}  // namespace glider::drivers
