#pragma once
// Authentication of operator commands (GLIDER_COMMAND): HMAC-SHA256 (OpenSSL libcrypto) with the
// vehicle's key over the encoded command_t with its mac zeroed, a counter that must exceed every
// counter accepted before (persisted across restarts, written before the command takes effect),
// and an age check against the wall clock. Forged, replayed, stale and malformed messages are
// refused with a reason; nothing here trusts a byte before the MAC has been checked.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "controller/autopilot_io.h"
#include "glider_msgs/command_t.hpp"

namespace glider::firmware {

enum class CommandCode : std::int32_t {
  kStartMission = 1,
  kAbort = 2,
  kClearAbort = 3,
  kSetParameter = 4,
  kLoadMission = 5,
};

struct CommandCheck {
  bool accepted = false;
  std::string reason;        // "ok" or why not
  std::int64_t counter = 0;  // as sent (0 when it did not decode)
  std::int32_t code = 0;
  controller::OperatorCommand command;  // when accepted (kLoadMission: path in mission_path)
  std::string mission_path;
};

using CommandKey = std::vector<std::uint8_t>;

// A key file holds at least 32 bytes: 64+ hex digits (one line) or raw bytes. Throws
// std::runtime_error naming the file; refuses a file others may read (mode & 077).
CommandKey load_command_key(const std::string& path);
// mac = HMAC-SHA256(key, encode(msg with mac zeroed)).
std::array<std::uint8_t, 32> command_mac(const CommandKey& key, const glider_msgs::command_t& msg);
void sign_command(const CommandKey& key, glider_msgs::command_t& msg);

class CommandAuthenticator {
 public:
  // Reads the counter file (absent: 0). Throws std::runtime_error if it exists and is corrupt.
  CommandAuthenticator(CommandKey key, std::string counter_file, double max_age_s);

  CommandCheck check(const void* data, int size, std::int64_t wall_now_us);
  std::int64_t last_counter() const { return last_counter_; }

 private:
  bool persist(std::int64_t counter, std::string& error);

  CommandKey key_;
  std::string counter_file_;
  std::int64_t max_age_us_;
  std::int64_t last_counter_ = 0;
};

}  // namespace glider::firmware
