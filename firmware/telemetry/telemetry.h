#pragma once
// The telemetry thread: everything the runtime says goes out from here, never from the tick. It
// takes TickRecords from a lock-free ring, publishes the LCM channels of docs/lcm_channels.md
// (decimated per channel), writes every record and every published message to the flight log,
// and receives GLIDER_COMMAND: each command is authenticated here, answered on
// GLIDER_COMMAND_ACK, logged, and, when accepted, queued for the loop. A message on any channel
// that does not decode is counted, never trusted.
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "controller/mission.h"
#include "firmware/config/runtime_config.h"
#include "firmware/telemetry/command_auth.h"
#include "firmware/telemetry/flight_log.h"
#include "firmware/telemetry/spsc_ring.h"
#include "firmware/telemetry/tick_record.h"
#include "glider_msgs/run_config_t.hpp"
#include "model/vehicle_params.h"

namespace glider::firmware {

struct AcceptedCommand {
  controller::OperatorCommand command;
  bool has_mission = false;  // kLoadMission: a parsed mission waits in take_mission()
};

struct TelemetryStats {
  std::int64_t published = 0;
  std::int64_t dropped_records = 0;  // ring full (real time)
  std::int64_t decode_errors = 0;
  std::int64_t commands_accepted = 0;
  std::int64_t commands_rejected = 0;
  std::int64_t commands_unlogged = 0;  // refused past Telemetry::kRefusedLoggedPerSecond
};

class Telemetry {
 public:
  static constexpr std::size_t kRingSize = 1024;
  // Refused commands logged raw and answered, per second of wall time; past that they are only
  // counted, and a summary answer goes out once a second. A flood on GLIDER_COMMAND must not fill
  // the disk or the operator's link; an accepted command is always logged and answered.
  static constexpr int kRefusedLoggedPerSecond = 50;

  // Opens LCM (throws std::runtime_error when the URL does not work) and the flight log (when
  // enabled). `authenticator` may be null: every command is then refused ("no key").
  Telemetry(const RuntimeConfig& config, const model::VehicleParams& vehicle,
            glider_msgs::run_config_t run_config, std::unique_ptr<CommandAuthenticator> authenticator);
  ~Telemetry();

  void start();
  // Drains the ring, flushes and closes the log.
  void stop();

  // Tick side. Real time: false when the ring is full (the record is dropped and counted).
  bool push(const TickRecord& r);
  // Lockstep: waits for room.
  void push_wait(const TickRecord& r);
  // Tick side: the next accepted command, if any.
  bool pop_command(AcceptedCommand& out);
  // Between ticks: the mission of the newest accepted kLoadMission.
  std::optional<controller::Mission> take_mission();

  TelemetryStats stats() const;
  FlightLogStats log_stats() const;
  std::string log_path() const;

 private:
  void thread_main();
  void handle_record(const TickRecord& r);
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void roll_refusal_window(std::int64_t now_us);  // a new second of refusals; says what it left out
  template <typename Msg>
  void emit(const char* channel, const Msg& m, std::int64_t utime, bool publish = true);
  std::int64_t mono_us() const;

  RuntimeConfig config_;
  model::VehicleParams vehicle_;
  lcm::LCM lcm_;
  std::unique_ptr<FlightLog> log_;
  std::unique_ptr<CommandAuthenticator> auth_;
  glider_msgs::run_config_t run_config_;
  SpscRing<TickRecord, kRingSize> ring_;
  SpscRing<AcceptedCommand, 16> commands_;
  std::mutex mission_mutex_;
  std::optional<controller::Mission> pending_mission_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::vector<std::uint8_t> buf_;
  mutable std::mutex stats_mutex_;
  TelemetryStats stats_;
  FlightLogStats log_stats_;
  std::atomic<std::int64_t> dropped_{0};
  std::int64_t last_estimate_us_ = INT64_MIN / 2;
  std::int64_t last_sensor_us_ = INT64_MIN / 2;
  std::int64_t last_health_us_ = INT64_MIN / 2;
  std::int32_t last_health_mode_ = -1;
  std::int32_t last_abort_reason_ = -1;
  std::int64_t latest_tick_utime_ = 0;
  bool lockstep_ = false;                                   // run_config_.mode "hil-lockstep"
  std::map<std::string, std::int64_t> last_wall_publish_us_;  // lockstep: per channel
  std::int64_t refused_window_us_ = INT64_MIN / 2;  // start of the current second of refusals
  int refused_in_window_ = 0;
  std::int64_t unlogged_in_window_ = 0;
  // Loop statistics over the current second.
  double lat_max_ = 0.0, lat_sum_ = 0.0, comp_max_ = 0.0, comp_sum_ = 0.0;
  std::int64_t stat_n_ = 0;
};

}  // namespace glider::firmware
