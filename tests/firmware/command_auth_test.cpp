// Operator commands: only a command signed with the vehicle's key, with a counter above every one
// accepted before (also across a restart), sent recently, and well formed, is accepted.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "firmware/telemetry/command_auth.h"
#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

std::int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::vector<std::uint8_t> encode(const glider_msgs::command_t& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

struct Fixture : ::testing::Test {
  std::string dir = testing::temp_dir("auth");
  CommandKey key = load_command_key(testing::write_key(dir));
  std::string counter_file = dir + "/counter";

  glider_msgs::command_t command(std::int64_t counter, CommandCode code, const std::string& arg = "") {
    glider_msgs::command_t m{};
    m.utime = wall_us();
    m.counter = counter;
    m.command = static_cast<std::int32_t>(code);
    m.argument = arg;
    sign_command(key, m);
    return m;
  }
  CommandCheck check(CommandAuthenticator& a, const glider_msgs::command_t& m) {
    const auto b = encode(m);
    return a.check(b.data(), static_cast<int>(b.size()), wall_us());
  }
};

TEST_F(Fixture, SignedFreshCommandIsAccepted) {
  CommandAuthenticator a(key, counter_file, 600.0);
  const CommandCheck c = check(a, command(5, CommandCode::kAbort));
  EXPECT_TRUE(c.accepted) << c.reason;
  EXPECT_EQ(c.command.kind, controller::OperatorCommandKind::kAbort);
  const CommandCheck p = check(a, command(6, CommandCode::kSetParameter, "heading_deg=90.5"));
  ASSERT_TRUE(p.accepted) << p.reason;
  EXPECT_STREQ(p.command.name.data(), "heading_deg");
  EXPECT_DOUBLE_EQ(p.command.value, 90.5);
}

TEST_F(Fixture, ForgedCommandsAreRefused) {
  CommandAuthenticator a(key, counter_file, 600.0);
  // Signed with another key.
  CommandKey other = key;
  other[0] ^= 1;
  glider_msgs::command_t m = command(10, CommandCode::kAbort);
  sign_command(other, m);
  EXPECT_EQ(check(a, m).reason, "bad mac");
  // A field changed after signing (every field is covered by the MAC).
  glider_msgs::command_t t = command(11, CommandCode::kStartMission);
  t.command = static_cast<std::int32_t>(CommandCode::kClearAbort);
  EXPECT_EQ(check(a, t).reason, "bad mac");
  glider_msgs::command_t u = command(12, CommandCode::kSetParameter, "x=1");
  u.argument = "x=2";
  EXPECT_EQ(check(a, u).reason, "bad mac");
  // A MAC of zeros.
  glider_msgs::command_t z = command(13, CommandCode::kAbort);
  std::fill(std::begin(z.mac), std::end(z.mac), 0);
  EXPECT_EQ(check(a, z).reason, "bad mac");
  EXPECT_EQ(a.last_counter(), 0);
}

TEST_F(Fixture, ReplayedCommandIsRefusedAlsoAfterARestart) {
  const glider_msgs::command_t m = command(100, CommandCode::kAbort);
  {
    CommandAuthenticator a(key, counter_file, 600.0);
    EXPECT_TRUE(check(a, m).accepted);
    EXPECT_NE(check(a, m).reason.find("replayed"), std::string::npos);
    EXPECT_NE(check(a, command(99, CommandCode::kAbort)).reason.find("replayed"), std::string::npos);
  }
  CommandAuthenticator restarted(key, counter_file, 600.0);
  EXPECT_EQ(restarted.last_counter(), 100);
  EXPECT_NE(check(restarted, m).reason.find("replayed"), std::string::npos);
  EXPECT_TRUE(check(restarted, command(101, CommandCode::kAbort)).accepted);
}

TEST_F(Fixture, StaleCommandIsRefused) {
  CommandAuthenticator a(key, counter_file, 60.0);
  glider_msgs::command_t m{};
  m.utime = wall_us() - 3600LL * 1000000;  // an hour old
  m.counter = 7;
  m.command = static_cast<std::int32_t>(CommandCode::kAbort);
  sign_command(key, m);
  EXPECT_NE(check(a, m).reason.find("stale"), std::string::npos);
  // A refused command does not use up its counter.
  EXPECT_EQ(a.last_counter(), 0);
}

TEST_F(Fixture, MalformedMessagesAreRefusedWithoutTrustingAByte) {
  CommandAuthenticator a(key, counter_file, 600.0);
  std::mt19937 rng(42);
  const auto good = encode(command(1000, CommandCode::kAbort));
  int accepted = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> b = good;
    switch (i % 3) {
      case 0: b.resize(rng() % b.size()); break;                      // truncated
      case 1: b[rng() % b.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255); break;  // a flipped byte
      default: for (auto& x : b) x = static_cast<std::uint8_t>(rng()); break;  // noise
    }
    const CommandCheck c = a.check(b.data(), static_cast<int>(b.size()), wall_us());
    accepted += c.accepted;
  }
  EXPECT_EQ(accepted, 0);
  EXPECT_FALSE(a.check(nullptr, 0, wall_us()).accepted);
  // Signed but meaningless: an unknown code, a parameter without a value, a NaN.
  EXPECT_NE(check(a, command(2000, static_cast<CommandCode>(42))).reason.find("unknown command"), std::string::npos);
  EXPECT_NE(check(a, command(2001, CommandCode::kSetParameter, "heading")).reason.find("name=value"),
            std::string::npos);
  EXPECT_NE(check(a, command(2002, CommandCode::kSetParameter, "x=nan")).reason.find("name=value"),
            std::string::npos);
}

TEST_F(Fixture, KeyFilesThatAreShortOrReadableByOthersAreRefused) {
  const std::string shortkey = testing::write_key(dir, "00112233");
  EXPECT_THROW(load_command_key(shortkey), std::runtime_error);
  const std::string open = testing::write_key(dir);
  ::chmod(open.c_str(), 0644);
  EXPECT_THROW(load_command_key(open), std::runtime_error);
  EXPECT_THROW(load_command_key(dir + "/missing"), std::runtime_error);
}

TEST_F(Fixture, CorruptCounterFileIsRefusedAtStart) {
  std::ofstream(counter_file) << "twelve\n";
  EXPECT_THROW(CommandAuthenticator(key, counter_file, 600.0), std::runtime_error);
}

}  // namespace
}  // namespace glider::firmware
