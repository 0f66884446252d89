#include "drivers/sim/icm20948_emulator.h"
#include "drivers/byte_order.h"

#include <algorithm>
#include <cmath>

#include "drivers/sensors/icm20948_registers.h"

namespace glider::drivers {

using namespace icm20948;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kG0 = 9.80665;
}  // namespace

Icm20948Emulator::Icm20948Emulator(Icm20948EmulatorConfig config)
    : config_(config), rng_(config.seed) {
  log_.reserve(kMaxWriteLog);  // HIL's tick allocates nothing, the emulated chip included
  reset_registers();
}

void Icm20948Emulator::reset_registers() {
  for (auto& b : regs_) b.fill(0);
  regs_[0][WHO_AM_I] = config_.who_am_i;
  regs_[0][PWR_MGMT_1] = PWR_MGMT_1_RESET_VALUE;
  regs_[2][GYRO_CONFIG_1] = GYRO_CONFIG_1_RESET_VALUE;
  regs_[2][ACCEL_CONFIG] = ACCEL_CONFIG_RESET_VALUE;
  pointer_ = 0;
  sampling_ = false;
  fifo_.clear();
  mag_.reset();
}

void Icm20948Emulator::set_truth(const ImuTruth& truth) {
  std::lock_guard<std::mutex> lock(mutex_);
  truth_ = truth;
}

std::vector<Icm20948RegisterWrite> Icm20948Emulator::write_log() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return log_;
}

void Icm20948Emulator::clear_write_log() {
  std::lock_guard<std::mutex> lock(mutex_);
  log_.clear();
}

std::uint8_t Icm20948Emulator::peek(int bank_index, std::uint8_t reg) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return regs_[static_cast<std::size_t>(bank_index & 3)][reg & 0x7F];
}

void Icm20948Emulator::poke(int bank_index, std::uint8_t reg, std::uint8_t value) {
  std::lock_guard<std::mutex> lock(mutex_);
  regs_[static_cast<std::size_t>(bank_index & 3)][reg & 0x7F] = value;
}

void Icm20948Emulator::power_cycle() {
  std::lock_guard<std::mutex> lock(mutex_);
  reset_registers();
}

std::uint64_t Icm20948Emulator::samples_generated() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

std::uint64_t Icm20948Emulator::fifo_overflows() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fifo_overflows_;
}

std::int64_t Icm20948Emulator::sample_period_us() const {
  // Gyro ODR = 1.1 kHz / (1 + GYRO_SMPLRT_DIV).
  return static_cast<std::int64_t>(std::llround((1.0 + regs_[2][GYRO_SMPLRT_DIV]) * 1e6 / 1100.0));
}

void Icm20948Emulator::set_stuck_axis(int axis, std::int16_t value) {
  std::lock_guard<std::mutex> lock(mutex_);
  stuck_axis_ = axis;
  stuck_value_ = value;
}

void Icm20948Emulator::put_be16(std::uint8_t reg, double value) {
  bytes::store_be16(&regs_[0][reg], bytes::saturate_i16(value));
}

void Icm20948Emulator::generate_sample() {
  ++samples_;
  const std::uint8_t gcfg = regs_[2][GYRO_CONFIG_1];
  const std::uint8_t acfg = regs_[2][ACCEL_CONFIG];
  const auto grange = static_cast<GyroRange>((gcfg >> 1) & 0x3);
  const auto arange = static_cast<AccelRange>((acfg >> 1) & 0x3);
  // FCHOICE = 0 bypasses the DLPF: take the widest tabulated bandwidth.
  const double g_nbw = (gcfg & 1) ? kGyroNbwHz[(gcfg >> 3) & 7] : kGyroNbwHz[7];
  const double a_nbw = (acfg & 1) ? kAccelNbwHz[(acfg >> 3) & 7] : kAccelNbwHz[7];
  std::normal_distribution<double> n(0.0, 1.0);
  const double g_sigma_dps = config_.noise ? config_.gyro_noise_dps_rthz * std::sqrt(g_nbw) : 0.0;
  const double a_sigma_g = config_.noise ? config_.accel_noise_ug_rthz * 1e-6 * std::sqrt(a_nbw) : 0.0;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double f_g = (truth_.specific_force_m_s2[k] + config_.accel_bias_m_s2[k]) / kG0 +
                       (a_sigma_g > 0 ? a_sigma_g * n(rng_) : 0.0);
    const double w_dps = (truth_.angular_rate_rad_s[k] + config_.gyro_bias_rad_s[k]) * 180.0 / kPi +
                         (g_sigma_dps > 0 ? g_sigma_dps * n(rng_) : 0.0);
    put_be16(static_cast<std::uint8_t>(ACCEL_XOUT_H + 2 * i), f_g * accel_lsb_per_g(arange));
    put_be16(static_cast<std::uint8_t>(GYRO_XOUT_H + 2 * i), w_dps * gyro_lsb_per_dps(grange));
  }
  if (stuck_axis_ >= 0 && stuck_axis_ < 6) {
    const auto reg = static_cast<std::uint8_t>((stuck_axis_ < 3 ? ACCEL_XOUT_H : GYRO_XOUT_H) + 2 * (stuck_axis_ % 3));
    bytes::store_be16(&regs_[0][reg], static_cast<std::uint16_t>(stuck_value_));
  }
  put_be16(TEMP_OUT_H, (truth_.temperature_degc - kTempOffsetDegc) * kTempSensitivityLsbPerDegc);
  regs_[0][INT_STATUS_1] |= 0x01;

  // AK09916 axes: x as the accel/gyro x, y and z reversed (datasheet figure "orientation of axes").
  std::array<double, 3> b{};
  for (std::size_t k = 0; k < 3; ++k) {
    b[k] = truth_.magnetic_field_t[k] + config_.mag_bias_t[k] +
           (config_.noise && config_.mag_noise_t > 0 ? config_.mag_noise_t * n(rng_) : 0.0);
  }
  mag_.set_field({b[0], -b[1], -b[2]});

  const std::uint8_t user = regs_[0][USER_CTRL];
  if (user & USER_CTRL_I2C_MST_EN) run_master_slv0();

  const std::uint8_t fifo_sel = regs_[0][FIFO_EN_2];
  if ((user & USER_CTRL_FIFO_EN) && fifo_sel != 0) {
    std::vector<std::uint8_t> record;
    if (fifo_sel & FIFO_EN_2_ACCEL) {
      for (int i = 0; i < 6; ++i) record.push_back(regs_[0][ACCEL_XOUT_H + i]);
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (fifo_sel & (0x02 << axis)) {
        record.push_back(regs_[0][GYRO_XOUT_H + 2 * axis]);
        record.push_back(regs_[0][GYRO_XOUT_H + 2 * axis + 1]);
      }
    }
    if (fifo_sel & 0x01) {
      record.push_back(regs_[0][TEMP_OUT_H]);
      record.push_back(regs_[0][TEMP_OUT_H + 1]);
    }
    // Stream mode: a full FIFO drops its oldest bytes.
    if (fifo_.size() + record.size() > static_cast<std::size_t>(kFifoSize)) ++fifo_overflows_;
    while (fifo_.size() + record.size() > static_cast<std::size_t>(kFifoSize)) fifo_.pop_front();
    fifo_.insert(fifo_.end(), record.begin(), record.end());
  }
}

void Icm20948Emulator::run_master_slv0() {
  const std::uint8_t ctrl = regs_[3][I2C_SLV0_CTRL];
  const std::uint8_t addr = regs_[3][I2C_SLV0_ADDR];
  if (!(ctrl & I2C_SLV_EN) || !(addr & I2C_SLV_RNW)) return;
  if ((addr & 0x7F) != ak09916::kAddress) return;  // nobody else on the auxiliary bus
  const int len = ctrl & 0x0F;
  std::uint8_t reg = regs_[3][I2C_SLV0_REG];
  for (int i = 0; i < len; ++i) {
    regs_[0][EXT_SLV_SENS_DATA_00 + i] = mag_.read(reg);
    reg = Ak09916Emulator::next_register(reg);
  }
}

void Icm20948Emulator::advance(std::int64_t now_us) {
  const bool awake = !(regs_[0][PWR_MGMT_1] & PWR_MGMT_1_SLEEP);
  if (!awake) {
    sampling_ = false;
    return;
  }
  const std::int64_t period = sample_period_us();
  if (!sampling_) {
    sampling_ = true;
    next_sample_us_ = now_us + period;
    return;
  }
  // After a long gap only the last FIFO-full of samples matters.
  const std::int64_t max_catch_up = 64;
  if ((now_us - next_sample_us_) / period > max_catch_up) {
    next_sample_us_ += ((now_us - next_sample_us_) / period - max_catch_up) * period;
  }
  while (next_sample_us_ <= now_us) {
    mag_.advance(next_sample_us_);
    generate_sample();
    next_sample_us_ += period;
  }
}

void Icm20948Emulator::write_register(std::uint8_t reg, std::uint8_t value, std::int64_t now_us) {
  const int b = bank();
  if (log_.size() < kMaxWriteLog) log_.push_back({b, reg, value});
  if (reg == REG_BANK_SEL) {
    regs_[0][REG_BANK_SEL] = regs_[1][REG_BANK_SEL] = regs_[2][REG_BANK_SEL] =
        regs_[3][REG_BANK_SEL] = static_cast<std::uint8_t>(value & 0x30);
    return;
  }
  if (b == 0 && reg == WHO_AM_I) return;  // read-only
  if (b == 0 && reg == PWR_MGMT_1 && (value & PWR_MGMT_1_DEVICE_RESET)) {
    reset_registers();
    reset_until_us_ = now_us + config_.reset_time_us;
    return;
  }
  auto& r = regs_[static_cast<std::size_t>(b)][reg];
  r = value;
  if (b == 0 && reg == USER_CTRL && (value & USER_CTRL_I2C_MST_RST)) {
    r = static_cast<std::uint8_t>(value & ~USER_CTRL_I2C_MST_RST);  // self-clearing
  }
  if (b == 0 && reg == FIFO_RST && (value & 0x1F)) fifo_.clear();
  if (b == 3 && reg == I2C_SLV4_CTRL && (value & I2C_SLV_EN)) {
    // One transaction on the auxiliary bus, if the master is on.
    r = static_cast<std::uint8_t>(value & ~I2C_SLV_EN);
    if (regs_[0][USER_CTRL] & USER_CTRL_I2C_MST_EN) {
      const std::uint8_t addr = regs_[3][I2C_SLV4_ADDR];
      if ((addr & 0x7F) != ak09916::kAddress) {
        regs_[0][I2C_MST_STATUS] |= I2C_MST_STATUS_SLV4_NACK | I2C_MST_STATUS_SLV4_DONE;
      } else {
        mag_.advance(now_us);
        if (addr & I2C_SLV_RNW) {
          regs_[3][I2C_SLV4_DI] = mag_.read(regs_[3][I2C_SLV4_REG]);
        } else {
          mag_.write(regs_[3][I2C_SLV4_REG], regs_[3][I2C_SLV4_DO], now_us);
        }
        regs_[0][I2C_MST_STATUS] |= I2C_MST_STATUS_SLV4_DONE;
      }
    }
  }
}

std::uint8_t Icm20948Emulator::read_register(std::uint8_t reg) {
  const int b = bank();
  if (b == 0 && reg == FIFO_R_W) {
    if (fifo_.empty()) return 0xFF;
    const std::uint8_t v = fifo_.front();
    fifo_.pop_front();
    return v;
  }
  if (b == 0 && reg == FIFO_COUNTH) return static_cast<std::uint8_t>((fifo_.size() >> 8) & 0x1F);
  if (b == 0 && reg == FIFO_COUNTH + 1) return static_cast<std::uint8_t>(fifo_.size() & 0xFF);
  const std::uint8_t v = regs_[static_cast<std::size_t>(b)][reg];
  if (b == 0 && (reg == I2C_MST_STATUS || reg == INT_STATUS_1)) regs_[0][reg] = 0;  // clear on read
  return v;
}

I2cStatus Icm20948Emulator::bypass_transfer(const std::uint8_t* send, std::size_t n_send,
                                            std::uint8_t* recv, std::size_t n_recv,
                                            std::int64_t now_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool bypass = (regs_[0][INT_PIN_CFG] & INT_PIN_CFG_BYPASS_EN) &&
                      !(regs_[0][USER_CTRL] & USER_CTRL_I2C_MST_EN);
  if (!bypass || now_us < reset_until_us_) return I2cStatus::kNack;
  advance(now_us);  // the field the AK09916 measures follows the truth
  return mag_.on_transfer(send, n_send, recv, n_recv, now_us);
}

I2cStatus Icm20948Emulator::on_transfer(const std::uint8_t* send, std::size_t n_send,
                                        std::uint8_t* recv, std::size_t n_recv,
                                        std::int64_t now_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (now_us < reset_until_us_) return I2cStatus::kNack;
  advance(now_us);
  if (n_send > 0) pointer_ = static_cast<std::uint8_t>(send[0] & 0x7F);
  for (std::size_t i = 1; i < n_send; ++i) {
    write_register(pointer_, send[i], now_us);
    pointer_ = static_cast<std::uint8_t>((pointer_ + 1) & 0x7F);
  }
  for (std::size_t i = 0; i < n_recv; ++i) {
    recv[i] = read_register(pointer_);
    if (!(bank() == 0 && pointer_ == FIFO_R_W)) pointer_ = static_cast<std::uint8_t>((pointer_ + 1) & 0x7F);
  }
  return I2cStatus::kOk;
}

}  // namespace glider::drivers
