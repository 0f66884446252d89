// glider-command: signs an operator command with the vehicle's key, sends it on GLIDER_COMMAND and
// waits for the vehicle's answer on GLIDER_COMMAND_ACK.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>

#include "firmware/telemetry/command_auth.h"
#include "glider_msgs/command_ack_t.hpp"
#include "glider_msgs/command_t.hpp"

namespace {
std::int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace glider::firmware;
  CLI::App app{"glider-command: send an authenticated operator command to gliderd"};
  std::string key_file, url = "udpm://239.255.76.67:7667?ttl=0", argument;
  std::int64_t counter = 0;
  double wait_s = 3.0;
  app.add_option("--key", key_file, "the vehicle's command key file")->required()->check(CLI::ExistingFile);
  app.add_option("--lcm-url", url, "LCM URL");
  app.add_option("--counter", counter, "command counter (default: the wall clock in us, always increasing)")
      ->check(CLI::PositiveNumber);
  app.add_option("--wait", wait_s, "seconds to wait for the acknowledgement")->check(CLI::Range(0.0, 600.0));
  app.require_subcommand(1);
  auto* start = app.add_subcommand("start", "start the mission");
  auto* abort = app.add_subcommand("abort", "abort to the surface");
  auto* clear = app.add_subcommand("clear-abort", "clear a latched abort (vehicle surfaced)");
  auto* set = app.add_subcommand("set", "set a parameter");
  set->add_option("assignment", argument, "NAME=VALUE (SI)")->required();
  auto* load = app.add_subcommand("load-mission", "load a mission file that is on the vehicle");
  load->add_option("path", argument, "path on the vehicle")->required();
  CLI11_PARSE(app, argc, argv);

  glider_msgs::command_t cmd{};
  cmd.utime = wall_us();
  cmd.counter = counter > 0 ? counter : cmd.utime;
  cmd.argument = argument;
  if (*start) cmd.command = static_cast<std::int32_t>(CommandCode::kStartMission);
  if (*abort) cmd.command = static_cast<std::int32_t>(CommandCode::kAbort);
  if (*clear) cmd.command = static_cast<std::int32_t>(CommandCode::kClearAbort);
  if (*set) cmd.command = static_cast<std::int32_t>(CommandCode::kSetParameter);
  if (*load) cmd.command = static_cast<std::int32_t>(CommandCode::kLoadMission);
  try {
    sign_command(load_command_key(key_file), cmd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glider-command: %s\n", e.what());
    return 2;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "glider-command: cannot open LCM %s\n", url.c_str());
    return 1;
  }
  struct Ack {
    bool got = false;
    glider_msgs::command_ack_t msg;
  } ack;
  lcm.subscribeFunction("GLIDER_COMMAND_ACK",
                        +[](const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::command_ack_t* m,
                            Ack* a) {
                          if (!a->got) {
                            a->msg = *m;
                            a->got = true;
                          }
                        },
                        &ack);
  if (lcm.publish("GLIDER_COMMAND", &cmd) != 0) {
    std::fprintf(stderr, "glider-command: publish failed\n");
    return 1;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < until) {
    lcm.handleTimeout(50);
    if (ack.got && ack.msg.counter == cmd.counter) break;
    if (ack.got) ack.got = false;  // someone else's acknowledgement
  }
  if (!ack.got) {
    std::fprintf(stderr, "glider-command: no acknowledgement within %.1f s\n", wait_s);
    return 1;
  }
  std::printf("glider-command: %s (%s)\n", ack.msg.accepted ? "accepted" : "REFUSED", ack.msg.reason.c_str());
  return ack.msg.accepted ? 0 : 1;
}
