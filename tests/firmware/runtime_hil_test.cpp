// gliderd's loop in lockstep HIL, the whole stack (emulated I2C sensors and CAN actuators, EKF,
// controller, supervisor, telemetry, flight log): telemetry arrives over udpm on loopback, the tick
// allocates nothing, the log replays bit for bit, and operator commands are authenticated.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <new>
#include <set>
#include <string>
#include <thread>

#include "firmware/app/runtime.h"
#include "firmware/replay/replay.h"
#include "firmware/telemetry/command_auth.h"
#include "glider_msgs/command_ack_t.hpp"
#include "glider_msgs/command_t.hpp"
#include "glider_msgs/tick_inputs_t.hpp"
#include "runtime_test_util.h"

// Counting allocator: counts allocations made on a thread while it has counting switched on.
// GCC 12 sees lcm-cpp's inlined new[]/delete[] reach this free() and warns of a mismatch that is
// none (both ends are the malloc below).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
thread_local bool g_count = false;
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  if (g_count) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (std::getenv("GLIDER_TRAP_ALLOC")) __builtin_trap();  // for a backtrace under gdb
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace glider::firmware {
namespace {

RuntimeOptions lockstep() {
  RuntimeOptions o;
  o.lockstep = true;
  o.quiet = true;
  return o;
}

TEST(RuntimeHil, TickAllocatesNothingAfterStartUp) {
  const std::string dir = testing::temp_dir("alloc");
  Runtime rt(testing::hil_config(dir, testing::test_lcm_url(1)), lockstep());
  rt.begin();
  for (int i = 0; i < 500; ++i) rt.lockstep_tick();  // start-up: the filter initialises, the dive starts
  g_allocations = 0;
  g_count = true;
  for (int i = 0; i < 3000; ++i) rt.lockstep_tick();  // 60 s of flight
  g_count = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in 3000 ticks";
  rt.end();
}

struct Listener {
  std::map<std::string, int> counts;
  void on(const lcm::ReceiveBuffer*, const std::string& channel) { ++counts[channel]; }
};

TEST(RuntimeHil, TelemetryArrivesOverUdpmOnLoopback) {
  const std::string dir = testing::temp_dir("udpm");
  const std::string url = testing::test_lcm_url(2);
  lcm::LCM rx(url);
  ASSERT_TRUE(rx.good());
  Listener l;
  rx.subscribe("GLIDER_.*", &Listener::on, &l);
  std::atomic<bool> done{false};
  std::thread t([&] {
    while (!done) rx.handleTimeout(20);
  });
  const auto t0 = std::chrono::steady_clock::now();
  {
    Runtime rt(testing::hil_config(dir, url), lockstep());
    rt.begin();
    for (int i = 0; i < 50 * 30; ++i) rt.lockstep_tick();  // 30 s
    rt.end();
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  done = true;
  t.join();
  for (const char* ch : {"GLIDER_IMU", "GLIDER_PRESSURE", "GLIDER_ACTUATORS", "GLIDER_ESTIMATE",
                         "GLIDER_ESTIMATOR_HEALTH", "GLIDER_MISSION", "GLIDER_HEALTH", "GLIDER_LOOP",
                         "GLIDER_TRUTH", "GLIDER_RUN_CONFIG"})
    EXPECT_GT(l.counts[ch], 0) << ch << " never arrived";
  // Lockstep publishes each channel at most every 20 ms of wall time (the log has every record):
  // 30 s simulated in a fraction of a second must not flood the host's sockets.
  EXPECT_LE(l.counts["GLIDER_ESTIMATE"], static_cast<int>(wall_s / 0.02) + 2) << wall_s << " s wall";
  // Tick inputs and outputs go to the log only.
  EXPECT_EQ(l.counts["GLIDER_TICK_INPUTS"], 0);
}

TEST(RuntimeHil, FlightLogReplaysBitForBit) {
  const std::string dir = testing::temp_dir("replay");
  std::int64_t ticks = 0;
  {
    Runtime rt(testing::hil_config(dir, testing::test_lcm_url(3)), lockstep());
    rt.begin();
    for (int i = 0; i < 50 * 120; ++i) rt.lockstep_tick();  // 2 min: start, dive, GPS at the start
    ticks = rt.ticks();
    rt.end();
  }
  const ReplayResult r = replay_logs(run_log_files(dir));
  EXPECT_EQ(r.ticks, ticks);
  EXPECT_EQ(r.identical, ticks);
  EXPECT_EQ(r.different, 0) << "first difference at tick " << r.first_difference_tick << ": " << r.first_difference;
  EXPECT_EQ(r.unmatched, 0);

  // The comparison can fail: one gyro sample changed by one ulp in the log changes the outputs.
  const std::string src = dir + "/run.lcmlog", dst = dir + "/tampered.lcmlog";
  {
    lcm::LogFile in(src, "r"), out(dst, "w");
    int n_inputs = 0;
    while (const lcm::LogEvent* e = in.readNextEvent()) {
      lcm::LogEvent copy = *e;
      std::string bytes(static_cast<const char*>(e->data), static_cast<std::size_t>(e->datalen));
      if (e->channel == "GLIDER_TICK_INPUTS" && ++n_inputs == 1000) {
        glider_msgs::tick_inputs_t m;
        m.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
        m.angular_rate[2] = std::nextafter(m.angular_rate[2], 1.0);
        m.imu_new = true;
        m.imu_valid = true;
        bytes.resize(static_cast<std::size_t>(m.getEncodedSize()));
        m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      }
      copy.data = bytes.data();
      copy.datalen = static_cast<std::int32_t>(bytes.size());
      out.writeEvent(&copy);
    }
  }
  const ReplayResult t = replay_logs({dst});
  EXPECT_GT(t.different, 0);
  EXPECT_GE(t.first_difference_tick, 998);
}

struct Acks {
  std::vector<glider_msgs::command_ack_t> acks;
  void on(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::command_ack_t* m) { acks.push_back(*m); }
};

// An operator on the runtime's group: its own LCM instance, the vehicle's key, the answers it hears.
struct OperatorLink {
  OperatorLink(const std::string& url, const std::string& dir)
      : lcm(url), key(load_command_key(dir + "/command.key")) {
    lcm.subscribe("GLIDER_COMMAND_ACK", &Acks::on, &answers);
  }
  lcm::LCM lcm;
  CommandKey key;
  Acks answers;
};

std::int64_t wall_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

TEST(RuntimeHil, OperatorCommandsAreAuthenticatedOverUdpm) {
  const std::string dir = testing::temp_dir("cmd");
  const std::string url = testing::test_lcm_url(4);
  Runtime rt(testing::hil_config(dir, url), lockstep());
  OperatorLink link(url, dir);
  ASSERT_TRUE(link.lcm.good());
  lcm::LCM& op = link.lcm;
  const CommandKey& key = link.key;
  Acks& acks = link.answers;
  rt.begin();
  for (int i = 0; i < 50 * 20; ++i) rt.lockstep_tick();
  const auto now_us = wall_now_us;
  auto send_and_wait = [&](const glider_msgs::command_t& m, std::size_t n_before) {
    op.publish("GLIDER_COMMAND", &m);
    for (int i = 0; i < 400 && acks.acks.size() <= n_before; ++i) {
      rt.lockstep_tick();
      op.handleTimeout(5);
    }
  };
  glider_msgs::command_t forged{};
  forged.utime = now_us();
  forged.counter = 10;
  forged.command = 2;
  CommandKey wrong = key;
  wrong[3] ^= 0x40;
  sign_command(wrong, forged);
  send_and_wait(forged, 0);
  // Malformed: a message of another type on the command channel.
  glider_msgs::tick_inputs_t junk{};
  op.publish("GLIDER_COMMAND", &junk);
  for (int i = 0; i < 400 && acks.acks.size() < 2; ++i) {
    rt.lockstep_tick();
    op.handleTimeout(5);
  }
  glider_msgs::command_t abort{};
  abort.utime = now_us();
  abort.counter = 11;
  abort.command = 2;
  sign_command(key, abort);
  send_and_wait(abort, 2);
  send_and_wait(abort, 3);  // replayed
  for (int i = 0; i < 50; ++i) rt.lockstep_tick();
  ASSERT_EQ(acks.acks.size(), 4u);
  EXPECT_FALSE(acks.acks[0].accepted);
  EXPECT_EQ(acks.acks[0].reason, "bad mac");
  EXPECT_FALSE(acks.acks[1].accepted);
  EXPECT_NE(acks.acks[1].reason.find("malformed"), std::string::npos);
  EXPECT_TRUE(acks.acks[2].accepted) << acks.acks[2].reason;
  EXPECT_FALSE(acks.acks[3].accepted);
  EXPECT_NE(acks.acks[3].reason.find("replayed"), std::string::npos);
  // Only the authenticated abort reached the supervisor.
  EXPECT_TRUE(rt.last_outputs().control.aborted);
  EXPECT_EQ(rt.last_outputs().control.abort_reason, controller::AbortCondition::kOperatorAbort);
  // The nodes latched in the emergency state the abort broadcast are obeying, not failed: no
  // actuator fault follows the abort.
  for (int i = 0; i < 50 * 60; ++i) rt.lockstep_tick();
  for (const std::string& e : rt.summary().events())
    EXPECT_EQ(e.find("actuator_fault"), std::string::npos) << e;
  rt.end();
}

// A flood on GLIDER_COMMAND from another sender (issue 13): the refusals the log keeps and the
// answers on the network are bounded per second, the rest only counted, and a real command sent
// right after the flood is still taken.
TEST(RuntimeHil, CommandFloodIsBoundedInTheLogAndTheAnswers) {
  const std::string dir = testing::temp_dir("flood");
  const std::string url = testing::test_lcm_url(5);
  Runtime rt(testing::hil_config(dir, url), lockstep());
  OperatorLink link(url, dir);
  ASSERT_TRUE(link.lcm.good());
  lcm::LCM& op = link.lcm;
  const CommandKey& key = link.key;
  Acks& acks = link.answers;
  rt.begin();
  for (int i = 0; i < 50 * 5; ++i) rt.lockstep_tick();
  const auto now_us = wall_now_us;
  CommandKey wrong = key;
  wrong[0] ^= 0x01;
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kFlood = 3000;
  for (int i = 0; i < kFlood; ++i) {
    glider_msgs::command_t forged{};
    forged.utime = now_us();
    forged.counter = 100 + i;
    forged.command = 2;
    sign_command(wrong, forged);
    op.publish("GLIDER_COMMAND", &forged);
    if (i % 50 == 49) {  // paced so that the receiver sees most of them, not the kernel's drops
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      op.handleTimeout(0);
    }
  }
  // Past the second in which the flood ended: its summary answer goes out.
  for (int i = 0; i < 300; ++i) op.handleTimeout(5);
  const double flood_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  glider_msgs::command_t abort{};
  abort.utime = now_us();
  abort.counter = 10;
  abort.command = 2;
  sign_command(key, abort);
  op.publish("GLIDER_COMMAND", &abort);
  bool accepted = false;
  for (int i = 0; i < 400 && !accepted; ++i) {
    rt.lockstep_tick();
    op.handleTimeout(5);
    for (const auto& a : acks.acks) accepted = accepted || a.accepted;
  }
  for (int i = 0; i < 50; ++i) rt.lockstep_tick();
  const TelemetryStats st = rt.telemetry().stats();
  const std::string log_path = rt.telemetry().log_path();
  rt.end();
  ASSERT_GT(st.commands_rejected, Telemetry::kRefusedLoggedPerSecond * (flood_s + 1.0))
      << "too few of the flood's datagrams arrived to test the bound";
  EXPECT_TRUE(accepted) << "the real command after the flood was not taken";
  EXPECT_EQ(st.commands_accepted, 1);
  EXPECT_GT(st.commands_unlogged, 0);
  // Answers: at most the per-second bound in each second the flood lasted, plus the summaries.
  const double windows = std::ceil(flood_s) + 1.0;
  int refused_answers = 0, summaries = 0;
  std::int64_t summarised = 0;
  for (const auto& a : acks.acks) {
    if (a.accepted) continue;
    if (a.reason.rfind("flood: ", 0) == 0) {
      ++summaries;
      summarised += std::stoll(a.reason.substr(7));
    } else {
      ++refused_answers;
    }
  }
  EXPECT_LE(refused_answers, Telemetry::kRefusedLoggedPerSecond * windows);
  EXPECT_GE(summaries, 1);
  EXPECT_EQ(summarised, st.commands_unlogged) << "every unlogged refusal is in a summary";
  // The log: the accepted command and at most the bound of refusals each second.
  lcm::LogFile log(log_path, "r");
  ASSERT_TRUE(log.good()) << log_path;
  int logged = 0;
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent())
    if (e->channel == "GLIDER_COMMAND") ++logged;
  EXPECT_LE(logged, 1 + Telemetry::kRefusedLoggedPerSecond * windows);
  EXPECT_EQ(logged, st.commands_accepted + st.commands_rejected - st.commands_unlogged);
}

}  // namespace
}  // namespace glider::firmware
