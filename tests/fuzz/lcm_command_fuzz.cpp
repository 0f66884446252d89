// LCM decode and command handling: the bytes of one LCM message as they come off the network.
// Byte 0 picks the path, the rest is the message:
//   0: CommandAuthenticator::check on the bytes as received (forged: the MAC must refuse them);
//   1: the same bytes signed in place with the vehicle key (HMAC over the bytes with the mac
//      zeroed, as command_auth.cpp defines it), so that everything behind the MAC is reached:
//      the counter, the age check (against a fixed wall clock), the command codes and arguments;
//   2: signed, with the wall clock a few seconds from the message's own utime;
//   3: decode_exactly of every other LCM type the runtime and its tools read (tick inputs ->
//      from_msg as glider-replay does, run config, tick outputs, command ack, ...).
// Promises checked: an accepted command is refused when replayed, its counter is on disk, a
// decoded message re-encodes to the same length and decodes back to the same bytes.
#include <fcntl.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/telemetry/command_auth.h"
#include "firmware/telemetry/lcm_decode.h"
#include "firmware/telemetry/tick_codec.h"
#include "glider_msgs/actuators_t.hpp"
#include "glider_msgs/command_ack_t.hpp"
#include "glider_msgs/estimate_t.hpp"
#include "glider_msgs/estimator_health_t.hpp"
#include "glider_msgs/gps_t.hpp"
#include "glider_msgs/health_t.hpp"
#include "glider_msgs/imu_t.hpp"
#include "glider_msgs/loop_stats_t.hpp"
#include "glider_msgs/mission_status_t.hpp"
#include "glider_msgs/pressure_t.hpp"
#include "glider_msgs/run_config_t.hpp"
#include "glider_msgs/supervisor_event_t.hpp"
#include "glider_msgs/tick_inputs_t.hpp"
#include "glider_msgs/tick_outputs_t.hpp"
#include "glider_msgs/vehicle_state_t.hpp"
#include "tests/fuzz/fuzz_util.h"

namespace {

using glider::firmware::CommandAuthenticator;
using glider::firmware::CommandKey;
using glider::firmware::decode_exactly;

const CommandKey& key() {
  static const CommandKey k = [] {
    CommandKey v(32);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint8_t>(0xA5 ^ (i * 7));
    return v;
  }();
  return k;
}

// A folder of its own per process on tmpfs (the counter is fsync'ed per accepted command),
// removed at exit.
char g_counter_dir[] = "/dev/shm/glider-fuzz-XXXXXX";

void remove_counter_dir() {
  const std::string dir = g_counter_dir;
  ::unlink((dir + "/command.counter").c_str());
  ::unlink((dir + "/command.counter.tmp").c_str());
  ::rmdir(g_counter_dir);
}

const std::string& counter_file() {
  static const std::string path = [] {
    if (::mkdtemp(g_counter_dir) == nullptr) std::abort();
    std::atexit(remove_counter_dir);
    return std::string(g_counter_dir) + "/command.counter";
  }();
  return path;
}

void sign_in_place(std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 32) return;
  std::vector<std::uint8_t> zeroed = bytes;
  std::memset(zeroed.data() + zeroed.size() - 32, 0, 32);
  unsigned int len = 0;
  HMAC(EVP_sha256(), key().data(), static_cast<int>(key().size()), zeroed.data(), zeroed.size(),
       bytes.data() + bytes.size() - 32, &len);
}

// A decoded message re-encodes to as many bytes as it came in, and that encoding is a fixed point.
template <typename Msg>
void round_trip(const std::uint8_t* data, int size) {
  Msg m;
  if (!decode_exactly(m, data, size)) return;
  const int n = m.getEncodedSize();
  GLIDER_FUZZ_CHECK(n == size);
  std::vector<std::uint8_t> a(static_cast<std::size_t>(n));
  GLIDER_FUZZ_CHECK(m.encode(a.data(), 0, n) == n);
  Msg back;
  GLIDER_FUZZ_CHECK(decode_exactly(back, a.data(), n));
  std::vector<std::uint8_t> b(static_cast<std::size_t>(n));
  GLIDER_FUZZ_CHECK(back.encode(b.data(), 0, n) == n);
  GLIDER_FUZZ_CHECK(a == b);
}

void other_types(const std::uint8_t* data, int size) {
  glider_msgs::tick_inputs_t ti;
  if (decode_exactly(ti, data, size)) {
    glider::firmware::CoreInputs in;
    if (glider::firmware::from_msg(ti, in)) {
      // Taken as a tick's inputs: it must travel back to the same message (replay relies on it).
      glider_msgs::tick_inputs_t again;
      glider::firmware::to_msg(in, again);
      GLIDER_FUZZ_CHECK(again.getEncodedSize() == ti.getEncodedSize());
    }
  }
  round_trip<glider_msgs::tick_inputs_t>(data, size);
  round_trip<glider_msgs::tick_outputs_t>(data, size);
  round_trip<glider_msgs::run_config_t>(data, size);
  round_trip<glider_msgs::command_t>(data, size);
  round_trip<glider_msgs::command_ack_t>(data, size);
  round_trip<glider_msgs::actuators_t>(data, size);
  round_trip<glider_msgs::estimate_t>(data, size);
  round_trip<glider_msgs::estimator_health_t>(data, size);
  round_trip<glider_msgs::gps_t>(data, size);
  round_trip<glider_msgs::health_t>(data, size);
  round_trip<glider_msgs::imu_t>(data, size);
  round_trip<glider_msgs::loop_stats_t>(data, size);
  round_trip<glider_msgs::mission_status_t>(data, size);
  round_trip<glider_msgs::pressure_t>(data, size);
  round_trip<glider_msgs::supervisor_event_t>(data, size);
  round_trip<glider_msgs::vehicle_state_t>(data, size);
}

std::int64_t persisted_counter() {
  std::ifstream in(counter_file());
  long long v = -1;
  in >> v;
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 8192) return 0;
  const int mode = data[0] % 4;
  std::vector<std::uint8_t> msg(data + 1, data + size);
  const int n = static_cast<int>(msg.size());
  if (mode == 3) {
    other_types(msg.data(), n);
    return 0;
  }
  ::unlink(counter_file().c_str());
  CommandAuthenticator auth(key(), counter_file(), 600.0);
  std::int64_t wall_now_us = 1'766'000'000'000'000;  // December 2025
  if (mode >= 1) sign_in_place(msg);
  if (mode == 2) {
    glider_msgs::command_t m;
    if (decode_exactly(m, msg.data(), n)) {
      const std::int64_t delta_us = static_cast<std::int8_t>(data[0]) * 10'000'000LL;
      if (__builtin_add_overflow(m.utime, delta_us, &wall_now_us)) wall_now_us = m.utime;
    }
  }
  const glider::firmware::CommandCheck r = auth.check(msg.data(), n, wall_now_us);
  if (mode == 0 && r.accepted) {
    // Nobody forges HMAC-SHA256 by mutation: taken as received, it must carry the key's MAC
    // already (the signed seeds do, and a mutation of their mode byte alone keeps it).
    std::vector<std::uint8_t> resigned = msg;
    sign_in_place(resigned);
    GLIDER_FUZZ_CHECK(resigned == msg);
  }
  if (r.accepted) {
    GLIDER_FUZZ_CHECK(r.counter > 0 && auth.last_counter() == r.counter);
    GLIDER_FUZZ_CHECK(persisted_counter() == r.counter);
    if (r.code == static_cast<std::int32_t>(glider::firmware::CommandCode::kLoadMission))
      GLIDER_FUZZ_CHECK(!r.mission_path.empty());
    const glider::firmware::CommandCheck again = auth.check(msg.data(), n, wall_now_us);
    GLIDER_FUZZ_CHECK(!again.accepted);
    // A restart reads the counter back and still refuses the replay.
    CommandAuthenticator restarted(key(), counter_file(), 600.0);
    GLIDER_FUZZ_CHECK(!restarted.check(msg.data(), n, wall_now_us).accepted);
  }
  return 0;
}
