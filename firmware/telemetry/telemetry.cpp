#include "firmware/telemetry/telemetry.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "controller/autopilot_io.h"
#include "firmware/hil/fault_plan.h"
#include "firmware/telemetry/tick_codec.h"
#include "firmware/telemetry/truth_msg.h"
#include "glider_msgs/actuators_t.hpp"
#include "glider_msgs/command_ack_t.hpp"
#include "glider_msgs/estimate_t.hpp"
#include "glider_msgs/estimator_health_t.hpp"
#include "glider_msgs/gps_t.hpp"
#include "glider_msgs/hil_fault_t.hpp"
#include "glider_msgs/health_t.hpp"
#include "glider_msgs/imu_t.hpp"
#include "glider_msgs/loop_stats_t.hpp"
#include "glider_msgs/mission_status_t.hpp"
#include "glider_msgs/pressure_t.hpp"
#include "glider_msgs/supervisor_event_t.hpp"
#include "glider_msgs/vehicle_state_t.hpp"

namespace glider::firmware {
namespace {


std::int64_t period_us(double rate_hz) { return static_cast<std::int64_t>(std::llround(1e6 / rate_hz)); }

// Decimation on a fixed schedule: due when a period has passed since the last slot, which then
// moves on by one period (not to t, or the tick's jitter would stretch every interval).
bool due(std::int64_t t, std::int64_t& last, std::int64_t period) {
  if (t - last < period) return false;
  last = t - last >= 2 * period ? t : last + period;
  return true;
}

std::int64_t wall_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Telemetry::Telemetry(const RuntimeConfig& config, const model::VehicleParams& vehicle,
                     glider_msgs::run_config_t run_config, std::unique_ptr<CommandAuthenticator> authenticator)
    : config_(config),
      vehicle_(vehicle),
      lcm_(config.telemetry.lcm_url),
      auth_(std::move(authenticator)),
      run_config_(std::move(run_config)) {
  if (!lcm_.good()) throw std::runtime_error("LCM: cannot open " + config.telemetry.lcm_url);
  lockstep_ = run_config_.mode == "hil-lockstep";
  if (config.log.enabled) {
    log_ = std::make_unique<FlightLog>(config.log.folder, config.log.name, config.log.rotate_bytes,
                                       config.log.flush_interval_s);
    std::vector<std::uint8_t> header(static_cast<std::size_t>(run_config_.getEncodedSize()));
    run_config_.encode(header.data(), 0, static_cast<int>(header.size()));
    log_->set_header("GLIDER_RUN_CONFIG", std::move(header), run_config_.utime);
  }
  lcm_.subscribeFunction("GLIDER_COMMAND",
                         +[](const lcm::ReceiveBuffer* rbuf, const std::string& channel, Telemetry* self) {
                           self->on_command(rbuf, channel);
                         },
                         this);
}

Telemetry::~Telemetry() { stop(); }

void Telemetry::start() {
  emit("GLIDER_RUN_CONFIG", run_config_, run_config_.utime, true);
  thread_ = std::thread(&Telemetry::thread_main, this);
}

void Telemetry::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  thread_.join();
  if (log_) {
    log_->close();
    std::lock_guard<std::mutex> lock(stats_mutex_);
    log_stats_ = log_->stats();
  }
}

bool Telemetry::push(const TickRecord& r) {
  if (ring_.try_push(r)) return true;
  dropped_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void Telemetry::push_wait(const TickRecord& r) {
  while (!ring_.try_push(r)) std::this_thread::sleep_for(std::chrono::microseconds(50));
}

bool Telemetry::pop_command(AcceptedCommand& out) {
  const AcceptedCommand* c = commands_.front();
  if (!c) return false;
  out = *c;
  commands_.pop();
  return true;
}

std::optional<controller::Mission> Telemetry::take_mission() {
  std::unique_lock<std::mutex> lock(mission_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !pending_mission_) return std::nullopt;
  std::optional<controller::Mission> m = std::move(pending_mission_);
  pending_mission_.reset();
  return m;
}

TelemetryStats Telemetry::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  TelemetryStats s = stats_;
  s.dropped_records = dropped_.load(std::memory_order_relaxed);
  return s;
}

FlightLogStats Telemetry::log_stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return log_stats_;
}

std::string Telemetry::log_path() const { return log_ ? log_->current_path() : std::string(); }

std::int64_t Telemetry::mono_us() const {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

template <typename Msg>
void Telemetry::emit(const char* channel, const Msg& m, std::int64_t utime, bool publish) {
  const int n = m.getEncodedSize();
  if (buf_.size() < static_cast<std::size_t>(n)) buf_.resize(static_cast<std::size_t>(n));
  m.encode(buf_.data(), 0, n);
  if (publish && lockstep_) {
    // Lockstep runs hundreds of times faster than real time: every record on the network would
    // only fill the receive buffers of this host's LCM sockets (gliderd's own included, where the
    // commands arrive). A viewer gets each channel at most every 20 ms of wall time; events,
    // command answers and faults always; the flight log everything.
    const std::string ch(channel);
    const bool always = ch == "GLIDER_COMMAND_ACK" || ch == "GLIDER_SUPERVISOR_EVENT" || ch == "HIL_FAULT" ||
                        ch == "GLIDER_RUN_CONFIG";
    const std::int64_t now = mono_us();
    auto it = last_wall_publish_us_.try_emplace(ch, INT64_MIN / 2).first;
    if (!always && now - it->second < 20000) publish = false;
    if (publish) it->second = now;
  }
  if (publish) {
    lcm_.publish(channel, buf_.data(), static_cast<unsigned int>(n));
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.published;
  }
  if (log_) log_->write(channel, buf_.data(), n, utime, mono_us());
}

void Telemetry::thread_main() {
  for (;;) {
    bool any = false;
    for (int i = 0; i < 64; ++i) {
      const TickRecord* r = ring_.front();
      if (!r) break;
      handle_record(*r);
      ring_.pop();
      any = true;
    }
    // Every datagram waiting, not one a pass: on a busy group (this host's telemetry comes back on
    // the same socket) one a pass lets the kernel's buffer fill and drop the commands.
    if (lcm_.handleTimeout(any ? 0 : 2) > 0)
      for (int k = 0; k < 1024 && lcm_.handleTimeout(0) > 0; ++k) {
      }
    if (unlogged_in_window_ > 0) roll_refusal_window(mono_us());  // the last second of a flood
    if (log_) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      log_stats_ = log_->stats();
    }
    if (stop_.load(std::memory_order_acquire) && ring_.front() == nullptr) break;
  }
}

void Telemetry::handle_record(const TickRecord& r) {
  const std::int64_t t = r.in.utime;
  latest_tick_utime_ = t;
  // Every tick: the core's inputs and outputs, for replay (log only).
  {
    glider_msgs::tick_inputs_t m;
    to_msg(r.in, m);
    emit("GLIDER_TICK_INPUTS", m, t, false);
    glider_msgs::tick_outputs_t o;
    to_msg(r.out, o);
    emit("GLIDER_TICK_OUTPUTS", o, t, false);
  }
  const auto& ctl = r.out.control;
  const auto& est = r.out.estimate;
  const auto& nh = r.out.nav_health;

  if (due(t, last_sensor_us_, period_us(config_.telemetry.sensor_rate_hz))) {
    glider_msgs::imu_t imu{};
    imu.utime = r.in.imu.utime;
    for (int i = 0; i < 3; ++i) {
      imu.specific_force[i] = r.in.imu.specific_force[i];
      imu.angular_rate[i] = r.in.imu.angular_rate[i];
      imu.magnetic_field[i] = r.in.imu.magnetic_field[i];
    }
    imu.temperature = r.imu_temperature;
    imu.mag_valid = r.in.imu.mag_fresh;
    imu.error_count = r.imu_errors;
    emit("GLIDER_IMU", imu, t);
    glider_msgs::pressure_t p{};
    p.utime = r.in.pressure.utime;
    p.pressure = r.in.pressure.pressure;
    p.temperature = r.in.pressure.temperature;
    p.depth = r.depth_measured;
    p.error_count = r.pressure_errors;
    emit("GLIDER_PRESSURE", p, t);
    glider_msgs::actuators_t a{};
    a.utime = r.in.actuators_utime;
    a.moving_mass_cmd = r.actuator_command[0];
    a.moving_mass = r.in.actuator_position[kMovingMass];
    a.ballast_cmd = r.actuator_command[1];
    a.ballast = r.in.actuator_position[kBallastPump];
    a.rudder_cmd = r.actuator_command[2];
    a.rudder = r.in.actuator_position[kRudder];
    for (int i = 0; i < 3; ++i) {
      a.fault_bits[i] = r.actuator_faults[i];
      a.current[i] = r.actuator_current[i];
    }
    emit("GLIDER_ACTUATORS", a, t);
    if (r.has_truth) {
      glider_msgs::vehicle_state_t s{};
      fill_truth_msg(r.truth, Eigen::Vector3d(config_.hil.current_north, config_.hil.current_east, 0.0), t, s);
      emit("GLIDER_TRUTH", s, t);
    }
  }

  if (due(t, last_estimate_us_, period_us(config_.telemetry.estimate_rate_hz))) {
    glider_msgs::estimate_t e{};
    e.utime = est.utime;
    for (int i = 0; i < 3; ++i) {
      e.position_ned[i] = est.position_ned[i];
      e.euler[i] = est.euler[i];
      e.velocity_body[i] = est.velocity_body[i];
      e.omega_body[i] = est.omega_body[i];
    }
    e.n_states = std::clamp(est.n_states, 0, estimator::kMaxStates);
    e.covariance_diagonal.assign(est.covariance_diagonal.begin(), est.covariance_diagonal.begin() + e.n_states);
    e.health_bits = static_cast<std::int32_t>(nh.fault_bits);
    emit("GLIDER_ESTIMATE", e, t);
    glider_msgs::estimator_health_t h{};
    h.utime = t;
    h.initialised = est.initialised;
    h.healthy = nh.healthy;
    h.fault_bits = static_cast<std::int32_t>(nh.fault_bits);
    h.rejected_bits = static_cast<std::int32_t>(nh.rejected_bits);
    for (int i = 0; i < 5; ++i) {
      h.test_ratio[i] = nh.test_ratio[static_cast<std::size_t>(i)];
      h.nis[i] = nh.nis[static_cast<std::size_t>(i)];
    }
    h.covariance_bound_exceeded = nh.covariance_bound_exceeded;
    h.nis_high = nh.nis_high;
    h.skipped_updates = static_cast<std::int32_t>(nh.skipped_updates);
    h.numeric_failures = static_cast<std::int32_t>(nh.numeric_failures);
    h.inertial_time = nh.inertial_time;
    h.depth_resets = static_cast<std::int32_t>(nh.depth_resets);
    h.position_resets = static_cast<std::int32_t>(nh.position_resets);
    h.reinitialisations = static_cast<std::int32_t>(nh.reinitialisations);
    emit("GLIDER_ESTIMATOR_HEALTH", h, t);
    glider_msgs::mission_status_t m{};
    const auto& ms = ctl.mission;
    m.utime = t;
    m.mode = static_cast<std::int32_t>(ms.mode);
    m.mode_name = mission_mode_name(ms.mode);
    m.leg = ms.leg;
    m.yo = ms.yo;
    m.target_depth = ms.target_depth;
    m.target_pitch = ms.target_pitch;
    m.target_heading = ms.target_heading;
    m.target_glide_angle = ms.target_glide_angle;
    m.pump_volume_moved = ms.pump_volume_moved;
    m.moving_mass_travel = ms.moving_mass_travel;
    m.rudder_travel = ms.rudder_travel;
    m.aborted = ctl.aborted;
    m.abort_reason = static_cast<std::int32_t>(ctl.abort_reason);
    m.abort_reason_name = controller::to_string(ctl.abort_reason);
    emit("GLIDER_MISSION", m, t);
  }

  for (int i = 0; i < ctl.n_events && i < controller::kMaxEventsPerTick; ++i) {
    const controller::SupervisorEvent& ev = ctl.events[static_cast<std::size_t>(i)];
    glider_msgs::supervisor_event_t m{};
    m.utime = ev.utime;
    m.condition = static_cast<std::int32_t>(ev.condition);
    m.condition_name = controller::to_string(ev.condition);
    m.tripped = ev.tripped;
    m.aborting = ev.aborting;
    m.uses_pump = ev.uses_pump;
    m.uses_moving_mass = ev.uses_moving_mass;
    emit("GLIDER_SUPERVISOR_EVENT", m, t);
  }

  for (std::int32_t k = 0; k < r.n_fault_events && k < 4; ++k) {
    const FaultEventRecord& f = r.fault_events[k];
    glider_msgs::hil_fault_t m;
    m.utime = f.utime;
    m.index = f.index;
    m.kind = to_string(static_cast<FaultKind>(f.kind));
    m.applied = f.applied;
    emit("HIL_FAULT", m, t);
  }
  if (r.in.gps_new) {
    glider_msgs::gps_t g{};
    g.utime = r.in.gps.utime;
    g.latitude_deg = r.gps_lat_deg;
    g.longitude_deg = r.gps_lon_deg;
    for (int i = 0; i < 2; ++i) {
      g.north_east[i] = r.in.gps.north_east[i];
      g.velocity_ne[i] = r.in.gps.velocity_ne[i];
    }
    g.accuracy = r.in.gps.horizontal_accuracy;
    g.valid = r.in.gps.valid;
    emit("GLIDER_GPS", g, t);
  }

  // Loop statistics and health: 1 Hz (health also on a change of mode or abort reason).
  lat_max_ = std::max(lat_max_, r.timing.lateness);
  lat_sum_ += r.timing.lateness;
  comp_max_ = std::max(comp_max_, r.timing.compute);
  comp_sum_ += r.timing.compute;
  ++stat_n_;
  const bool changed = static_cast<std::int32_t>(ctl.mission.mode) != last_health_mode_ ||
                       static_cast<std::int32_t>(ctl.abort_reason) != last_abort_reason_;
  if (changed || t - last_health_us_ >= 1000000) {
    const bool second = t - last_health_us_ >= 1000000;
    last_health_us_ = t;
    last_health_mode_ = static_cast<std::int32_t>(ctl.mission.mode);
    last_abort_reason_ = static_cast<std::int32_t>(ctl.abort_reason);
    glider_msgs::health_t h{};
    h.utime = t;
    h.mode = last_health_mode_;
    h.abort_reason = last_abort_reason_;
    h.sensor_status_bits = (r.in.imu_stale ? 1 : 0) | (r.in.imu_frozen ? 2 : 0) |
                           (!r.in.imu.valid ? 4 : 0) | (r.in.pressure_stale ? 8 : 0) |
                           (r.in.pressure_frozen ? 16 : 0) | (!r.in.pressure.valid ? 32 : 0);
    h.tick_overruns = r.timing.overruns;
    h.tick_max_lateness = lat_max_;
    h.leak_detected = r.in.leak ? 1.0 : 0.0;
    h.battery_voltage = r.in.battery_voltage;
    emit("GLIDER_HEALTH", h, t);
    if (second) {
      glider_msgs::loop_stats_t l{};
      l.utime = t;
      l.ticks = r.in.tick;
      l.period = 1.0 / config_.loop.rate_hz;
      l.lateness_max = lat_max_;
      l.lateness_mean = stat_n_ ? lat_sum_ / static_cast<double>(stat_n_) : 0.0;
      l.compute_max = comp_max_;
      l.compute_mean = stat_n_ ? comp_sum_ / static_cast<double>(stat_n_) : 0.0;
      l.overruns = r.timing.overruns;
      l.overruns_in_row = static_cast<std::int32_t>(r.timing.overruns_in_row);
      l.realtime_scheduling = r.timing.realtime;
      l.memory_locked = r.timing.memory_locked;
      if (log_) {
        l.log_bytes = log_->stats().bytes;
        l.log_dropped = log_->stats().dropped;
      }
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        l.lcm_decode_errors = stats_.decode_errors;
      }
      emit("GLIDER_LOOP", l, t);
      lat_max_ = lat_sum_ = comp_max_ = comp_sum_ = 0.0;
      stat_n_ = 0;
    }
  }
}

void Telemetry::roll_refusal_window(std::int64_t now) {
  if (now - refused_window_us_ < 1000000) return;
  if (unlogged_in_window_ > 0) {
    glider_msgs::command_ack_t flood{};
    flood.utime = latest_tick_utime_;
    flood.accepted = false;
    flood.reason = "flood: " + std::to_string(unlogged_in_window_) +
                   " refused commands in the last second neither logged nor answered";
    emit("GLIDER_COMMAND_ACK", flood, latest_tick_utime_);
  }
  refused_window_us_ = now;
  refused_in_window_ = 0;
  unlogged_in_window_ = 0;
}

void Telemetry::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  CommandCheck c;
  if (!auth_) {
    c.reason = "no command key configured";
  } else {
    c = auth_->check(rbuf->data, static_cast<int>(rbuf->data_size), wall_now_us());
  }
  AcceptedCommand a;
  if (c.accepted && c.command.kind == controller::OperatorCommandKind::kLoadMission) {
    try {
      controller::Mission m = controller::load_mission_file(c.mission_path, vehicle_);
      run_config_.mission_name = c.mission_path;
      run_config_.mission_yaml = read_text_file(c.mission_path);
      run_config_.utime = latest_tick_utime_;
      emit("GLIDER_RUN_CONFIG", run_config_, latest_tick_utime_, true);
      std::lock_guard<std::mutex> lock(mission_mutex_);
      pending_mission_ = std::move(m);
      a.has_mission = true;
    } catch (const std::exception& e) {
      c.accepted = false;
      c.reason = std::string("mission refused: ") + e.what();
    }
  }
  if (c.accepted) {
    a.command = c.command;
    if (!commands_.try_push(a)) {
      c.accepted = false;
      c.reason = "command queue full";
    }
  }
  const std::int64_t now = mono_us();
  roll_refusal_window(now);
  // The raw message goes into the log, a record of every input that changed something and of the
  // first refusals of each second.
  const bool record = c.accepted || refused_in_window_ < kRefusedLoggedPerSecond;
  if (!c.accepted) {
    if (record) ++refused_in_window_; else ++unlogged_in_window_;
  }
  if (record && log_) log_->write(channel, rbuf->data, static_cast<int>(rbuf->data_size), latest_tick_utime_, now);
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (c.reason.rfind("malformed", 0) == 0) ++stats_.decode_errors;
    if (c.accepted) ++stats_.commands_accepted; else ++stats_.commands_rejected;
    if (!record) ++stats_.commands_unlogged;
  }
  if (!record) return;
  glider_msgs::command_ack_t ack{};
  ack.utime = latest_tick_utime_;
  ack.counter = c.counter;
  ack.command = c.code;
  ack.accepted = c.accepted;
  ack.reason = c.reason;
  emit("GLIDER_COMMAND_ACK", ack, latest_tick_utime_);
}

}  // namespace glider::firmware
