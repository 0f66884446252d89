#pragma once
// MS5837-30BA arithmetic from the TE datasheet (MS5837-30BA, "Pressure and temperature
// calculation" and "Second order temperature compensation"; PROM CRC-4 of AN520): exact 64-bit
// integer math. Divisions by powers of two are floor divisions (arithmetic shifts), which is what
// reproduces the datasheet's worked example (TEMP = 1981, not 1982).
// Known public-driver bugs avoided here: dT*dT in int32 (overflows for |dT| > 46340), the
// high-temperature OFFi term (1*(TEMP-2000)^2/16, not the 02BA's), and the 30BA's unit
// (P counts 0.1 mbar = 10 Pa; the 02BA's counts 0.01 mbar).
#include <array>
#include <cstdint>

namespace glider::drivers {

// PROM words 0..6 as read (0xA0..0xAC). Word 0: CRC-4 in bits 15..12, product type in 11..5;
// words 1..6: C1..C6.
using Ms5837Prom = std::array<std::uint16_t, 7>;

// The CRC-4 over the 7 PROM words with word 0's CRC nibble taken as zero (AN520, x^4 + x + 1).
std::uint8_t ms5837_crc4(const Ms5837Prom& prom);
// True when word 0's top nibble equals the computed CRC-4.
bool ms5837_prom_crc_ok(const Ms5837Prom& prom);
// True when C1..C6 could come from a real chip: each within a factor of two of the datasheet's
// example part (34982, 36352, 20328, 22354, 26646, 26146; real parts scatter by some 20 %). An
// all-zero PROM (a dead bus reads zeros) has CRC-4 0 and passes the CRC; this refuses it, and
// all-ones too.
bool ms5837_prom_plausible(const Ms5837Prom& prom);

// The 30BA's rated range (datasheet "Operating pressure range" 0-30 bar, "Operating temperature"
// -20..+85 degC), in the chip's units. A compensated value outside it is not a measurement.
constexpr std::int32_t kMs5837MaxPressureDeciMbar = 300000;  // 30 bar
constexpr std::int32_t kMs5837MinPressureDeciMbar = 0;
constexpr std::int32_t kMs5837MinTempCentiDegc = -2000;
constexpr std::int32_t kMs5837MaxTempCentiDegc = 8500;

// Oversampling ratio; the numeric value is the step added to the 0x40 / 0x50 convert commands
// divided by two.
enum class Ms5837Osr : std::uint8_t { k256 = 0, k512, k1024, k2048, k4096, k8192 };

constexpr std::uint8_t kMs5837CmdReset = 0x1E;
constexpr std::uint8_t kMs5837CmdAdcRead = 0x00;
constexpr std::uint8_t kMs5837CmdPromRead = 0xA0;  // + 2 * word index
constexpr std::uint8_t ms5837_cmd_convert_d1(Ms5837Osr osr) {
  return static_cast<std::uint8_t>(0x40 + 2 * static_cast<int>(osr));
}
constexpr std::uint8_t ms5837_cmd_convert_d2(Ms5837Osr osr) {
  return static_cast<std::uint8_t>(0x50 + 2 * static_cast<int>(osr));
}
// Maximum conversion time of the datasheet, microseconds (0.6 .. 18.08 ms).
std::int64_t ms5837_conversion_time_us(Ms5837Osr osr);
// RMS pressure resolution, Pa: 0.2 mbar at OSR 8192 (datasheet), sqrt(2) worse per halving.
double ms5837_pressure_resolution_pa(Ms5837Osr osr);
// RMS temperature resolution, degC: 0.002 degC at OSR 8192, sqrt(2) worse per halving.
double ms5837_temperature_resolution_degc(Ms5837Osr osr);
// Ms5837Osr for an oversampling ratio 256..8192 (a power of two); throws std::invalid_argument.
Ms5837Osr ms5837_osr_from_ratio(int ratio);

struct Ms5837Compensated {
  std::int32_t temp_centi_degc = 0;     // TEMP, 0.01 degC
  std::int32_t pressure_deci_mbar = 0;  // P, 0.1 mbar (= 10 Pa)
};

// First-order compensation only (the datasheet's flow chart). C = PROM words (C[1]..C[6] used).
Ms5837Compensated ms5837_compensate_first_order(const Ms5837Prom& c, std::uint32_t d1,
                                                std::uint32_t d2);
// First plus second-order compensation (TEMP2, P2): what the driver reports.
Ms5837Compensated ms5837_compensate(const Ms5837Prom& c, std::uint32_t d1, std::uint32_t d2);

}  // namespace glider::drivers
