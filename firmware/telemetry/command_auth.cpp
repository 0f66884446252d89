#include "firmware/telemetry/command_auth.h"

#include "firmware/telemetry/lcm_decode.h"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace glider::firmware {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// "name=value" with a finite value; false otherwise.
bool parse_parameter(const std::string& arg, controller::OperatorCommand& cmd) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq >= cmd.name.size()) return false;
  const std::string name = arg.substr(0, eq);
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
  const std::string value = arg.substr(eq + 1);
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v)) return false;
  cmd.name.fill('\0');
  std::memcpy(cmd.name.data(), name.data(), name.size());
  cmd.value = v;
  return true;
}

}  // namespace

CommandKey load_command_key(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error(path + ": command key: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode) || st.st_size > 4096)
    throw std::runtime_error(path + ": command key: not a regular file of at most 4 KiB");
  if (st.st_mode & 077)
    throw std::runtime_error(path + ": command key: readable by others (chmod 600 it)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string raw = s.str();
  const std::string t = trim(raw);
  CommandKey key;
  bool hex = t.size() % 2 == 0 && !t.empty();
  for (char c : t) hex = hex && hex_value(c) >= 0;
  if (hex) {
    for (std::size_t i = 0; i < t.size(); i += 2)
      key.push_back(static_cast<std::uint8_t>(hex_value(t[i]) * 16 + hex_value(t[i + 1])));
  } else {
    key.assign(raw.begin(), raw.end());
  }
  if (key.size() < 32) throw std::runtime_error(path + ": command key: fewer than 32 bytes");
  return key;
}

namespace {
// HMAC over the bytes as they are, with the mac (the last 32 bytes of a command_t) zeroed.
std::array<std::uint8_t, 32> mac_of_bytes(const CommandKey& key, std::vector<std::uint8_t> bytes) {
  std::memset(bytes.data() + bytes.size() - 32, 0, 32);
  std::array<std::uint8_t, 32> mac{};
  unsigned int len = 0;
  HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), bytes.data(), bytes.size(), mac.data(), &len);
  return mac;
}
}  // namespace

std::array<std::uint8_t, 32> command_mac(const CommandKey& key, const glider_msgs::command_t& msg) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return mac_of_bytes(key, std::move(buf));
}

void sign_command(const CommandKey& key, glider_msgs::command_t& msg) {
  const auto mac = command_mac(key, msg);
  std::memcpy(msg.mac, mac.data(), mac.size());
}

CommandAuthenticator::CommandAuthenticator(CommandKey key, std::string counter_file, double max_age_s)
    : key_(std::move(key)),
      counter_file_(std::move(counter_file)),
      max_age_us_(static_cast<std::int64_t>(max_age_s * 1e6)) {
  std::ifstream in(counter_file_);
  if (!in) return;  // first start: no command accepted yet
  std::string line;
  std::getline(in, line);
  line = trim(line);
  char* end = nullptr;
  const long long v = std::strtoll(line.c_str(), &end, 10);
  if (line.empty() || end != line.c_str() + line.size() || v < 0)
    throw std::runtime_error(counter_file_ + ": command counter file is corrupt ('" + line + "')");
  last_counter_ = v;
}

bool CommandAuthenticator::persist(std::int64_t counter, std::string& error) {
  const std::string tmp = counter_file_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) {
    error = std::strerror(errno);
    return false;
  }
  const std::string text = std::to_string(counter) + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::fsync(fd) == 0;
  if (!ok) error = std::strerror(errno);
  ::close(fd);
  if (ok && ::rename(tmp.c_str(), counter_file_.c_str()) != 0) {
    error = std::strerror(errno);
    return false;
  }
  return ok;
}

CommandCheck CommandAuthenticator::check(const void* data, int size, std::int64_t wall_now_us) {
  CommandCheck r;
  glider_msgs::command_t m;
  if (size <= 0 || size > 4096 || !decode_exactly(m, data, size)) {
    r.reason = "malformed: does not decode as command_t";
    return r;
  }
  r.counter = m.counter;
  r.code = m.command;
  // The MAC covers the bytes received, not a re-encoding: a byte the decoder ignores (a string's
  // terminator) still counts.
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  const auto mac = mac_of_bytes(key_, std::vector<std::uint8_t>(bytes, bytes + size));
  if (CRYPTO_memcmp(mac.data(), m.mac, mac.size()) != 0) {
    r.reason = "bad mac";
    return r;
  }
  if (m.counter <= last_counter_) {
    r.reason = "replayed counter (" + std::to_string(m.counter) + " <= " + std::to_string(last_counter_) + ")";
    return r;
  }
  // The age without overflow: a utime near INT64_MIN or INT64_MAX (a sender's broken clock) made
  // wall_now_us - utime a signed overflow (tests/fuzz); such a time is stale whatever its sign.
  std::int64_t age_us = 0;
  const bool impossible = __builtin_sub_overflow(wall_now_us, m.utime, &age_us);
  if (impossible || age_us > max_age_us_ || age_us < -max_age_us_) {
    r.reason = impossible ? "stale: sent at an impossible time (" + std::to_string(m.utime) + " us)"
                          : "stale: sent " + std::to_string(age_us / 1000000) + " s from now";
    return r;
  }
  using K = controller::OperatorCommandKind;
  switch (static_cast<CommandCode>(m.command)) {
    case CommandCode::kStartMission: r.command.kind = K::kStartMission; break;
    case CommandCode::kAbort: r.command.kind = K::kAbort; break;
    case CommandCode::kClearAbort: r.command.kind = K::kClearAbort; break;
    case CommandCode::kSetParameter:
      r.command.kind = K::kSetParameter;
      if (!parse_parameter(m.argument, r.command)) {
        r.reason = "malformed: set parameter wants name=value, got '" + m.argument.substr(0, 80) + "'";
        return r;
      }
      break;
    case CommandCode::kLoadMission:
      r.command.kind = K::kLoadMission;
      if (m.argument.empty() || m.argument.size() > 1024) {
        r.reason = "malformed: load mission wants a file path";
        return r;
      }
      r.mission_path = m.argument;
      break;
    default:
      r.reason = "malformed: unknown command code " + std::to_string(m.command);
      return r;
  }
  std::string error;
  if (!persist(m.counter, error)) {
    // Without a persisted counter a restart would accept a replay: refuse instead.
    r.reason = "cannot persist the counter to " + counter_file_ + ": " + error;
    r.command = {};
    return r;
  }
  last_counter_ = m.counter;
  r.accepted = true;
  r.reason = "ok";
  return r;
}

}  // namespace glider::firmware
