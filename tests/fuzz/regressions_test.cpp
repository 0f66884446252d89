// The fuzz harnesses (tests/fuzz/*_fuzz.cpp) built with the normal compiler and flags, their entry
// points renamed glider_fuzz_<name>: every seed in corpus/<name>/ and every input of
// corpus/regressions/<name>/ (each a finding of the fuzzers, fixed since; docs/fuzzing.md) must
// go through its harness cleanly -- refused the parser's documented way or taken, every promise
// the harness checks kept (a broken one aborts the test binary).
#include <algorithm>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/sensors/icm20948.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/icm20948_emulator.h"
#include "firmware/config/runtime_config.h"
#include "firmware/telemetry/command_auth.h"
#include "firmware/telemetry/lcm_decode.h"
#include "glider_msgs/command_t.hpp"
#include "glider_msgs/estimate_t.hpp"
#include "glider_msgs/tick_outputs_t.hpp"

#define GLIDER_FUZZ_HARNESS(name) extern "C" int glider_fuzz_##name(const std::uint8_t*, std::size_t);
GLIDER_FUZZ_HARNESS(lcm_command)
GLIDER_FUZZ_HARNESS(runtime_config)
GLIDER_FUZZ_HARNESS(mission)
GLIDER_FUZZ_HARNESS(vehicle_file)
GLIDER_FUZZ_HARNESS(scenario)
GLIDER_FUZZ_HARNESS(can_status)
GLIDER_FUZZ_HARNESS(candump)
GLIDER_FUZZ_HARNESS(sensor_registers)

namespace {

namespace fs = std::filesystem;
using Harness = int (*)(const std::uint8_t*, std::size_t);

struct Target {
  const char* name;
  Harness run;
};
const Target kTargets[] = {
    {"lcm_command", glider_fuzz_lcm_command},   {"runtime_config", glider_fuzz_runtime_config},
    {"mission", glider_fuzz_mission},           {"vehicle_file", glider_fuzz_vehicle_file},
    {"scenario", glider_fuzz_scenario},         {"can_status", glider_fuzz_can_status},
    {"candump", glider_fuzz_candump},           {"sensor_registers", glider_fuzz_sensor_registers},
};

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs every file under dir through the harness; returns how many.
int run_all(const fs::path& dir, Harness run) {
  int n = 0;
  if (!fs::is_directory(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::vector<std::uint8_t> bytes = read_bytes(e.path());
    SCOPED_TRACE(e.path().string());
    EXPECT_EQ(run(bytes.data(), bytes.size()), 0);
    ++n;
  }
  return n;
}

const fs::path kCorpus = fs::path(GLIDER_SOURCE_DIR) / "tests" / "fuzz" / "corpus";

TEST(FuzzSeeds, EveryTargetHasSeedsAndEachRunsCleanly) {
  for (const Target& t : kTargets) {
    SCOPED_TRACE(t.name);
    EXPECT_GE(run_all(kCorpus / t.name, t.run), 2) << "a target without seeds starts from nothing";
  }
}

TEST(FuzzRegressions, EveryFindingRunsCleanly) {
  int n = 0;
  for (const Target& t : kTargets) n += run_all(kCorpus / "regressions" / t.name, t.run);
  // Each regressions/<name>/ folder also has a gtest of its own naming the fix (see below).
  SUCCEED() << n << " regression inputs";
}

// lcm_command, regressions/lcm_command/estimate_array_length_2e9: a 200-byte estimate_t whose
// n_states said 606 million made lcm-gen 1.3.1's decoder allocate 4.8 GB before it found the
// bytes missing (a corrupt flight log would take glider-ident or glider-replay down). The length
// must be refused against the bytes left before anything is allocated (tools/msgs/bound_arrays.cmake).
template <typename Msg>
void expect_long_array_refused_before_allocation() {
  Msg m;
  m.n_states = 3;
  m.covariance_diagonal = {1.0, 2.0, 3.0};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  // The length field: big-endian 3 followed by the big-endian 1.0 of the first element.
  const std::uint8_t pattern[] = {0, 0, 0, 3, 0x3F, 0xF0, 0, 0, 0, 0, 0, 0};
  const auto at = std::search(bytes.begin(), bytes.end(), std::begin(pattern), std::end(pattern));
  ASSERT_NE(at, bytes.end());
  for (const std::int32_t n : {1'000'000, 0x7FFFFFFF, -5}) {
    at[0] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(n) >> 24);
    at[1] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(n) >> 16);
    at[2] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(n) >> 8);
    at[3] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(n));
    Msg back;
    EXPECT_LT(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0) << n;
    EXPECT_EQ(back.covariance_diagonal.capacity(), 0u) << n << ": allocated before the check";
    EXPECT_FALSE(glider::firmware::decode_exactly(back, bytes.data(), static_cast<int>(bytes.size())));
  }
}

TEST(FuzzRegressions, LcmArrayLengthBeyondTheMessageIsRefusedBeforeAllocating) {
  expect_long_array_refused_before_allocation<glider_msgs::estimate_t>();
  expect_long_array_refused_before_allocation<glider_msgs::tick_outputs_t>();
}

// lcm_command, regressions/lcm_command/command_string_length_int32_min: a command_t whose
// argument length (NUL included, so >= 1 in any real message) was INT32_MIN made lcm-gen 1.3.1's
// decoder compute INT32_MIN - 1 (a signed overflow, UBSan), and a length of 0 or -1 threw
// std::length_error out of decode(). Each must be a plain refusal, -1.
TEST(FuzzRegressions, LcmStringLengthBelowOneIsRefusedWithoutThrowing) {
  glider_msgs::command_t m;
  m.utime = 1;
  m.counter = 2;
  m.command = 3;
  m.argument = "abc";
  std::memset(m.mac, 0, sizeof m.mac);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  // Layout: hash 8, utime 8, counter 8, command 4, then the argument's length (big-endian 4).
  const std::size_t at = 28;
  ASSERT_EQ(bytes[at + 3], 4);  // "abc" and its NUL
  for (const std::int32_t n : {static_cast<std::int32_t>(INT32_MIN), -1, 0}) {
    const auto u = static_cast<std::uint32_t>(n);
    for (int i = 0; i < 4; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
    glider_msgs::command_t back;
    int r = 0;
    EXPECT_NO_THROW(r = back.decode(bytes.data(), 0, static_cast<int>(bytes.size()))) << n;
    EXPECT_LT(r, 0) << n;
  }
}

// lcm_command, regressions/lcm_command/mission_status_nul_in_string: LCM strings are C strings
// on the wire (strlen() bytes, then a NUL), but the decoder took a NUL inside the string and
// ignored the terminator, so the message did not re-encode to its own bytes and a path read from
// it would end early for open() but not in the log. Both are refused now.
TEST(FuzzRegressions, LcmStringWithANulInsideOrNoTerminatorIsRefused) {
  glider_msgs::command_t m;
  m.command = 5;
  m.argument = "/a/b";
  std::memset(m.mac, 0, sizeof m.mac);
  std::vector<std::uint8_t> good(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(good.data(), 0, static_cast<int>(good.size())), static_cast<int>(good.size()));
  const std::size_t text = 32;  // after hash 8, utime 8, counter 8, command 4, length 4
  ASSERT_EQ(good[text], '/');
  glider_msgs::command_t back;
  ASSERT_EQ(back.decode(good.data(), 0, static_cast<int>(good.size())), static_cast<int>(good.size()));
  EXPECT_EQ(back.argument, "/a/b");
  std::vector<std::uint8_t> inner = good;
  inner[text + 2] = 0;  // "/a\0b"
  EXPECT_LT(back.decode(inner.data(), 0, static_cast<int>(inner.size())), 0);
  std::vector<std::uint8_t> unterminated = good;
  unterminated[text + 4] = 'x';  // the terminator
  EXPECT_LT(back.decode(unterminated.data(), 0, static_cast<int>(unterminated.size())), 0);
}

// runtime_config, regressions/runtime_config/complex_key_in_*.yaml: a YAML complex key
// ("? [rate_hz]") in a config section threw yaml-cpp's bare "bad conversion" (no file, no key)
// out of load_runtime_config, past gliderd's ConfigError handler (exit 2 with the file and line).
TEST(FuzzRegressions, ConfigComplexKeyIsAConfigErrorNamingFileLineAndSection) {
  const std::string head = "vehicle: v.yaml\nmission: m.yaml\n";
  for (const char* section : {"loop", "sensors", "estimator"}) {
    const std::string text = head + section + ":\n  ? [rate_hz]\n  : 50\n";
    try {
      glider::firmware::parse_runtime_config(text, "/etc/gliderd/g.yaml");
      ADD_FAILURE() << section << ": taken";
    } catch (const glider::firmware::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("/etc/gliderd/g.yaml:4"), std::string::npos) << what;
      EXPECT_NE(what.find(section), std::string::npos) << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << section << ": not a ConfigError: " << e.what();
    }
  }
}

// sensor_registers, regressions/sensor_registers/fifo_temperature_out_of_range: in FIFO mode the
// die temperature comes from an aux burst every few polls and was stamped on the FIFO records
// unchecked, so an ICM-20948 reading 130 degC handed out samples as valid (the burst mode refused
// them: drivers/sensors/icm20948.h, plausibility). Every record it is stamped on is refused now.
TEST(FuzzRegressions, Icm20948FifoSamplesWithATemperatureOutOfRangeAreRefused) {
  using namespace glider::drivers;
  ManualClock clock(5'000'000);
  I2cSimBus bus(clock, I2cLatencyProfile::for_bridge(I2cBridge::kNative), 21);
  Icm20948Emulator chip;
  bus.attach(icm20948::kAddressLow, chip);
  Icm20948Config cfg;
  cfg.fifo = true;
  Icm20948 imu(bus, clock, cfg);
  const auto run = [&](int polls, double& max_temp) {
    int got = 0;
    for (int k = 0; k < polls; ++k) {
      const int n = imu.poll();
      for (int i = 0; i < n; ++i) max_temp = std::max(max_temp, imu.batch()[i].temperature_degc);
      got += n;
      clock.set_us(std::max(imu.next_due_us(), clock.now_us() + 10000));
    }
    return got;
  };
  double max_temp = -1e9;
  ASSERT_GT(run(60, max_temp), 20) << "the premise: FIFO mode delivers samples";
  ImuTruth hot;
  hot.temperature_degc = 130.0;
  chip.set_truth(hot);
  max_temp = -1e9;
  run(60, max_temp);
  EXPECT_LE(max_temp, 85.0) << "a sample stamped with an out-of-range die temperature went out";
  EXPECT_GT(imu.health().temperature_invalid, 0u);
  chip.set_truth(ImuTruth{});
  max_temp = -1e9;
  EXPECT_GT(run(80, max_temp), 10) << "it recovers when the temperature does";
}

// lcm_command, regressions/lcm_command/signed_command_utime_near_int64_min: the age check
// computed wall_now - utime, a signed overflow (UBSan) for a signed command whose utime is near
// INT64_MIN or INT64_MAX (a sender's broken clock). Such a command is stale; so is one just past
// the age limit either way, and one inside it is taken. (Without UBSan the old code refused these
// too, by the accident of the wrap-around: GLIDER_SANITIZE or the fuzzer shows the difference.)
TEST(FuzzRegressions, CommandWithAnImpossibleTimeIsStaleWithoutOverflow) {
  using namespace glider::firmware;
  const CommandKey key(32, 0x5A);
  char dir[] = "/tmp/glider-fuzz-regression-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string counter_file = std::string(dir) + "/counter";
  CommandAuthenticator auth(key, counter_file, 600.0);
  const std::int64_t now_us = 1'766'000'000'000'000;
  std::int64_t counter = 0;
  const auto check = [&](std::int64_t utime) {
    glider_msgs::command_t m;
    m.utime = utime;
    m.counter = ++counter;
    m.command = static_cast<std::int32_t>(CommandCode::kAbort);
    sign_command(key, m);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return auth.check(bytes.data(), static_cast<int>(bytes.size()), now_us);
  };
  for (const std::int64_t t : std::initializer_list<std::int64_t>{INT64_MIN, INT64_MIN + 1, -9'221'606'036'854'775'807, INT64_MAX}) {
    const CommandCheck r = check(t);
    EXPECT_FALSE(r.accepted) << t;
    EXPECT_NE(r.reason.find("stale"), std::string::npos) << t << ": " << r.reason;
  }
  EXPECT_FALSE(check(now_us - 601'000'000).accepted);
  EXPECT_FALSE(check(now_us + 601'000'000).accepted);
  EXPECT_TRUE(check(now_us - 599'000'000).accepted);
  std::filesystem::remove_all(dir);
}

}  // namespace
