#include "drivers/sensors/ms5837_math.h"

#include <algorithm>

#include <cmath>
#include <stdexcept>
#include <string>

namespace glider::drivers {
namespace {

// floor(x / 2^n) for signed x, independent of how the compiler shifts negative numbers.
constexpr std::int64_t floor_shift(std::int64_t x, int n) {
  const std::int64_t d = std::int64_t{1} << n;
  return x >= 0 ? x / d : -((-x + d - 1) / d);
}

}  // namespace

std::uint8_t ms5837_crc4(const Ms5837Prom& prom) {
  std::uint16_t words[8];
  for (int i = 0; i < 7; ++i) words[i] = prom[static_cast<std::size_t>(i)];
  words[0] = static_cast<std::uint16_t>(words[0] & 0x0FFF);  // the CRC nibble counts as zero
  words[7] = 0;
  std::uint16_t rem = 0;
  for (int cnt = 0; cnt < 16; ++cnt) {
    const std::uint16_t w = words[cnt >> 1];
    rem = static_cast<std::uint16_t>(rem ^ ((cnt & 1) ? (w & 0x00FF) : (w >> 8)));
    for (int bit = 0; bit < 8; ++bit) {
      rem = (rem & 0x8000) ? static_cast<std::uint16_t>((rem << 1) ^ 0x3000)
                           : static_cast<std::uint16_t>(rem << 1);
    }
  }
  return static_cast<std::uint8_t>((rem >> 12) & 0x0F);
}

bool ms5837_prom_crc_ok(const Ms5837Prom& prom) {
  return ms5837_crc4(prom) == ((prom[0] >> 12) & 0x0F);
}

bool ms5837_prom_plausible(const Ms5837Prom& prom) {
  constexpr std::uint16_t kExample[6] = {34982, 36352, 20328, 22354, 26646, 26146};
  for (std::size_t i = 0; i < 6; ++i) {
    const std::uint32_t c = prom[i + 1];
    if (c < kExample[i] / 2u || c > std::min<std::uint32_t>(2u * kExample[i], 0xFFFEu)) return false;
  }
  return true;
}

std::int64_t ms5837_conversion_time_us(Ms5837Osr osr) {
  static constexpr std::int64_t kMaxUs[6] = {600, 1170, 2280, 4540, 9040, 18080};
  return kMaxUs[static_cast<int>(osr)];
}

double ms5837_pressure_resolution_pa(Ms5837Osr osr) {
  const int halvings = 5 - static_cast<int>(osr);
  return 20.0 * std::pow(std::sqrt(2.0), halvings);
}

double ms5837_temperature_resolution_degc(Ms5837Osr osr) {
  const int halvings = 5 - static_cast<int>(osr);
  return 0.002 * std::pow(std::sqrt(2.0), halvings);
}

Ms5837Osr ms5837_osr_from_ratio(int ratio) {
  switch (ratio) {
    case 256: return Ms5837Osr::k256;
    case 512: return Ms5837Osr::k512;
    case 1024: return Ms5837Osr::k1024;
    case 2048: return Ms5837Osr::k2048;
    case 4096: return Ms5837Osr::k4096;
    case 8192: return Ms5837Osr::k8192;
    default:
      throw std::invalid_argument("MS5837 oversampling ratio " + std::to_string(ratio) +
                                  " is not one of 256, 512, 1024, 2048, 4096, 8192");
  }
}

namespace {

struct FirstOrder {
  std::int64_t dT, temp, off, sens;
};

FirstOrder first_order(const Ms5837Prom& c, std::uint32_t d2) {
  FirstOrder f{};
  f.dT = static_cast<std::int64_t>(d2) - (static_cast<std::int64_t>(c[5]) << 8);
  f.temp = 2000 + floor_shift(f.dT * c[6], 23);
  f.off = (static_cast<std::int64_t>(c[2]) << 16) + floor_shift(c[4] * f.dT, 7);
  f.sens = (static_cast<std::int64_t>(c[1]) << 15) + floor_shift(c[3] * f.dT, 8);
  return f;
}

std::int64_t pressure(std::int64_t d1, std::int64_t sens, std::int64_t off) {
  // d1 < 2^24 and |sens| < 2^35: the product fits in 64 bits.
  return floor_shift(floor_shift(d1 * sens, 21) - off, 13);
}

}  // namespace

Ms5837Compensated ms5837_compensate_first_order(const Ms5837Prom& c, std::uint32_t d1,
                                                std::uint32_t d2) {
  const FirstOrder f = first_order(c, d2);
  return {static_cast<std::int32_t>(f.temp),
          static_cast<std::int32_t>(pressure(d1, f.sens, f.off))};
}

Ms5837Compensated ms5837_compensate(const Ms5837Prom& c, std::uint32_t d1, std::uint32_t d2) {
  const FirstOrder f = first_order(c, d2);
  std::int64_t ti = 0, offi = 0, sensi = 0;
  const std::int64_t t20 = f.temp - 2000;
  if (f.temp < 2000) {
    // Low temperature.
    ti = floor_shift(3 * f.dT * f.dT, 33);
    offi = floor_shift(3 * t20 * t20, 1);
    sensi = floor_shift(5 * t20 * t20, 3);
    if (f.temp < -1500) {
      // Very low temperature.
      const std::int64_t t15 = f.temp + 1500;
      offi += 7 * t15 * t15;
      sensi += 4 * t15 * t15;
    }
  } else {
    // High temperature.
    ti = floor_shift(2 * f.dT * f.dT, 37);
    offi = floor_shift(t20 * t20, 4);
    sensi = 0;
  }
  const std::int64_t off2 = f.off - offi;
  const std::int64_t sens2 = f.sens - sensi;
  return {static_cast<std::int32_t>(f.temp - ti),
          static_cast<std::int32_t>(pressure(d1, sens2, off2))};
}

}  // namespace glider::drivers
