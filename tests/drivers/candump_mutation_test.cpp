// Randomized mutation test of the candump line parser (issue 11): lines of random valid frames,
// mutated at byte level (flip, insert, delete, cut) and at field level (hostile timestamps,
// identifiers with flag bits, data of odd length). Every line must be refused with a reason, or
// parsed to exactly what an independent reference reading of the line (a regular expression and
// long arithmetic here) says it holds. Seeded; 0 crashes, 0 mismatches.
#include <algorithm>
#include <cstdint>
#include <random>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "drivers/can/candump_log.h"

namespace glider::drivers {
namespace {

// The reference: what a well-formed candump line holds, or false.
bool reference(const std::string& in, CanFrame& f, std::string& iface) {
  std::string line = in;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.pop_back();
  static const std::regex re(
      "^\\(([0-9]+)\\.([0-9]{6})\\) ([^ ]+) ([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#((?:[Rr][0-8]?)|(?:[0-9A-Fa-f.]*))$");
  std::smatch m;
  if (!std::regex_match(line, m, re)) return false;
  // Seconds: at most what fits int64 microseconds.
  std::string digits = m[1].str();
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
  if (digits.size() > 13) return false;  // > 9.99e12 s: more than int64 microseconds hold
  const unsigned long long sec = std::stoull(digits);
  const unsigned long long us = sec * 1000000ULL + std::stoull(m[2].str());  // < 1e19: no wrap
  if (us > static_cast<unsigned long long>(INT64_MAX)) return false;
  const std::string id = m[4].str();
  const std::uint32_t raw = static_cast<std::uint32_t>(std::stoul(id, nullptr, 16));
  f = CanFrame{};
  if (id.size() == 3) {
    if (raw > 0x7FF) return false;
    f.id = raw;
  } else {
    if (raw & 0xC0000000u) return false;  // EFF / RTR flag bits: refused
    f.error = (raw & 0x20000000u) != 0;
    f.extended = !f.error;
    f.id = raw & 0x1FFFFFFFu;
  }
  const std::string data = m[5].str();
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    if (f.error) return false;
    f.rtr = true;
    f.dlc = data.size() == 2 ? static_cast<std::uint8_t>(data[1] - '0') : 0;
  } else {
    std::string hex;
    for (char c : data) {
      if (c != '.') hex += c;
    }
    // '.' only between bytes: the parser skips it anywhere a byte may start.
    std::size_t i = 0, n = 0;
    while (i < data.size()) {
      if (data[i] == '.') {
        ++i;
        continue;
      }
      if (i + 1 >= data.size() || data[i + 1] == '.') return false;
      if (n >= 8) return false;
      f.data[n++] = static_cast<std::uint8_t>(std::stoul(data.substr(i, 2), nullptr, 16));
      i += 2;
    }
    f.dlc = static_cast<std::uint8_t>(n);
  }
  f.timestamp_us = static_cast<std::int64_t>(us);
  iface = m[3].str();
  return true;
}

std::string random_line(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 3), byte(0, 255), dlc(0, 8);
  std::uniform_int_distribution<std::int64_t> t(0, 4000000000000000LL);
  CanFrame f;
  const int k = kind(rng);
  if (k == 0) {
    f = CanFrame::standard(static_cast<std::uint32_t>(byte(rng) * 8 % 0x800));
  } else if (k == 1) {
    f = CanFrame::extended_id(static_cast<std::uint32_t>(rng() & 0x1FFFFFFFu));
  } else if (k == 2) {
    f = CanFrame::standard(0x123);
    f.rtr = true;
  } else {
    f.error = true;
    f.id = static_cast<std::uint32_t>(rng() & 0x1FFFFFFFu);
  }
  f.dlc = static_cast<std::uint8_t>(dlc(rng));
  for (int i = 0; i < f.dlc; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(byte(rng));
  f.timestamp_us = t(rng);
  return format_candump_line(f, "can0");
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  static const char* const kFields[] = {"(99999999999999999999.000000)", "(9223372036854.775807)",
                                        "(9223372036853.999999)", "(0.000000)", "(1.5)", "(-1.000000)",
                                        "80000123", "40000123", "20000123", "E0000000", "FFF", "800", "7FF",
                                        "#R9", "#r", "#0", "#00.11.", "#.", "##00", "#0011223344556677889", " ",
                                        "\t", "\r", std::string(1, '\0').c_str()};
  std::uniform_int_distribution<int> kind(0, 5), byte(0, 255);
  std::uniform_int_distribution<std::size_t> at(0, s.empty() ? 0 : s.size() - 1);
  const std::size_t i = at(rng);
  switch (kind(rng)) {
    case 0: s[i] = static_cast<char>(byte(rng)); break;
    case 1: s.insert(s.begin() + static_cast<std::ptrdiff_t>(i), static_cast<char>(byte(rng))); break;
    case 2: s.erase(i, 1); break;
    case 3: s.resize(i); break;
    default: {
      std::uniform_int_distribution<std::size_t> f(0, sizeof kFields / sizeof kFields[0] - 1);
      const std::string field = kFields[f(rng)];
      std::uniform_int_distribution<std::size_t> len(0, 8);
      s.replace(i, std::min(len(rng), s.size() - i), field);
      break;
    }
  }
  return s;
}

TEST(CandumpMutation, EveryLineIsRefusedOrReadExactly) {
  std::mt19937_64 rng(2026);
  int refused = 0, accepted = 0, mismatches = 0;
  for (int k = 0; k < 20000; ++k) {
    const std::string line = k % 10 == 0 ? random_line(rng) : mutate(mutate(random_line(rng), rng), rng);
    CandumpRecord r;
    std::string why;
    CanFrame want;
    std::string iface;
    const bool ok = parse_candump_line(line, r, &why);
    const bool ref = reference(line, want, iface);
    if (!ok) {
      ++refused;
      EXPECT_FALSE(why.empty());
      if (ref && ++mismatches <= 10) ADD_FAILURE() << "refused a good line: '" << line << "': " << why;
      continue;
    }
    ++accepted;
    const bool same = ref && same_content(r.frame, want) && r.frame.timestamp_us == want.timestamp_us &&
                      r.frame.error == want.error && r.interface == iface;
    if (!same && ++mismatches <= 10) ADD_FAILURE() << "line '" << line << "' read as something else";
  }
  std::printf("20000 lines: %d refused, %d read, %d mismatches\n", refused, accepted, mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(refused, 5000);
  EXPECT_GT(accepted, 2000);
}

}  // namespace
}  // namespace glider::drivers
