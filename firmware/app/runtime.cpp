#include "firmware/app/runtime.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>

#include "drivers/gps/gpsd_source.h"
#include "drivers/linux/i2c_linux_bus.h"
#include "drivers/linux/socketcan_bus.h"
#include "drivers/steady_clock.h"
#include "firmware/app/realtime.h"
#include "firmware/hil/lcm_can_bus.h"
#include "firmware/hil/lcm_gps_source.h"
#include "firmware/hil/lcm_i2c_bus.h"
#include "firmware/io/gps_thread.h"
#include "model/geodesy.h"

namespace glider::firmware {

LoadedMission load_mission(const RuntimeConfig& c, const model::VehicleParams& v) {
  LoadedMission m;
  m.name = c.mission_file;
  m.text = read_text_file(c.mission_file);
  try {
    m.mission = controller::parse_mission_yaml(m.text, c.mission_file, v);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  return m;
}

model::VehicleParams load_vehicle(const RuntimeConfig& c) {
  try {
    return model::parse_vehicle_yaml(read_text_file(c.vehicle_file));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.vehicle_file + ": " + e.what());
  }
}

namespace {

std::atomic<bool> g_stop{false};

CoreConfig core_config(const RuntimeConfig& c) {
  CoreConfig k;
  k.water_density = c.sensors.water_density;
  k.surface_pressure = c.sensors.surface_pressure;
  return k;
}

glider_msgs::run_config_t run_config_msg(const RuntimeConfig& c, const LoadedMission& m,
                                         std::int64_t utime, bool lockstep) {
  glider_msgs::run_config_t r;
  r.utime = utime;
  r.version = "gliderd 0.1.0";
  r.mode = c.mode == RunMode::kHardware ? "hw" : lockstep ? "hil-lockstep" : "hil";
  r.config_name = c.file;
  r.config_yaml = c.text;
  r.vehicle_name = c.vehicle_file;
  r.vehicle_yaml = read_text_file(c.vehicle_file);
  r.mission_name = m.name;
  r.mission_yaml = m.text;
  return r;
}

std::unique_ptr<CommandAuthenticator> make_authenticator(const RuntimeConfig& c) {
  CommandKey key;
  try {
    key = load_command_key(c.security.key_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gliderd: warning: %s: every operator command will be refused\n", e.what());
    return nullptr;
  }
  return std::make_unique<CommandAuthenticator>(std::move(key), c.security.counter_file,
                                                c.security.max_command_age_s);
}

}  // namespace

void Runtime::request_stop() { g_stop.store(true, std::memory_order_relaxed); }

Runtime::Runtime(const RuntimeConfig& config, const RuntimeOptions& options)
    : config_(config), options_(options), vehicle_(load_vehicle(config)), mission_(load_mission(config, vehicle_)) {
  period_us_ = static_cast<std::int64_t>(std::llround(1e6 / config_.loop.rate_hz));
  const bool hil = config_.mode == RunMode::kHil;
  const bool external = hil && config_.hil.external_plant;
  if (!hil) options_.lockstep = false;
  if (external && options_.lockstep)
    throw ConfigError(config_.file + ": hil.plant: external runs at real time (glider-plant keeps its own "
                      "clock); lockstep needs hil.plant: internal");
  if (external && !options_.faults_file.empty())
    throw ConfigError(options_.faults_file + ": fault scenarios need hil.plant: internal");
  // The HIL sea is the vehicle file's nominal density (hil_world.cpp); a filter told another water
  // misreads the float line and the depth, and floats degrees off in attitude (docs/estimator.md).
  constexpr double kDensityWarnFraction = 0.01;  // about 10 kg/m^3, more than surface seawater varies
  const double rho_filter = config_.estimator.density_at(0.0);
  if (hil && std::abs(rho_filter - vehicle_.nominal_density) > kDensityWarnFraction * vehicle_.nominal_density)
    std::fprintf(stderr,
                 "gliderd: warning: the estimator's water is %.1f kg/m^3 (sensors.water_density or estimator) but the "
                 "HIL sea is the vehicle's nominal %.1f kg/m^3 (%s)\n",
                 rho_filter, vehicle_.nominal_density, config_.vehicle_file.c_str());
  if (options_.lockstep) {
    // Simulated time starts at 1 s, not 0, so that nothing may take 0 for "never".
    auto c = std::make_unique<drivers::ManualClock>(1000000);
    manual_clock_ = c.get();
    clock_ = std::move(c);
  } else {
    clock_ = std::make_unique<drivers::SteadyClock>();
  }
  drivers::I2cBus* i2c = nullptr;
  drivers::CanBus* can = nullptr;
  if (external) {
    // The buses of the vehicle, carried to glider-plant over LCM; the drivers above are the same.
    const std::string& url = config_.telemetry.lcm_url;
    bridge_i2c_ = std::make_unique<LcmI2cBus>(url);
    bridge_can_ = std::make_unique<LcmCanBus>(*clock_, url);
    watchdog_can_ = std::make_unique<LcmCanBus>(*clock_, url);
    i2c = bridge_i2c_.get();
    can = bridge_can_.get();
    watchdog_port_ = watchdog_can_.get();
    gps_ = std::make_unique<LcmGpsSource>(*clock_, url);
  } else if (hil) {
    world_ = std::make_unique<HilWorld>(*clock_, vehicle_, config_);
    i2c = &world_->i2c();
    can = &world_->can_host();
    watchdog_port_ = &world_->nodes().bus().attach("watchdog");
  } else {
    linux_i2c_ = std::make_unique<drivers::LinuxI2cBus>(config_.sensors.i2c_device);
    linux_can_ = std::make_unique<drivers::SocketCanBus>(*clock_, config_.can.interface);
    watchdog_can_ = std::make_unique<drivers::SocketCanBus>(*clock_, config_.can.interface);
    i2c = linux_i2c_.get();
    can = linux_can_.get();
    watchdog_port_ = watchdog_can_.get();
    if (config_.gps.source == "gpsd") {
      // Opened (and reopened) on its own thread: a vehicle whose gpsd is not up yet still flies,
      // and gets fixes once it is.
      const drivers::GpsdConfig g{config_.gps.host, config_.gps.port};
      drivers::Clock* clock = clock_.get();
      auto t = std::make_unique<GpsThread>(
          [clock, g]() -> std::unique_ptr<drivers::GpsSource> { return std::make_unique<drivers::GpsdSource>(*clock, g); });
      gps_thread_ = t.get();
      gps_ = std::move(t);
    }
  }
  io_ = std::make_unique<VehicleIo>(*clock_, *i2c, *can, config_, vehicle_);
  if (mission_.mission.has_origin) gps_input_ = GpsInput(mission_.mission.origin);
  core_ = std::make_unique<TickCore>(vehicle_, config_.estimator, mission_.mission, core_config(config_));
  start_us_ = clock_->now_us();
  telemetry_ = std::make_unique<Telemetry>(config_, vehicle_,
                                           run_config_msg(config_, mission_, start_us_, options_.lockstep),
                                           make_authenticator(config_));
  if (!options_.lockstep)
    watchdog_ = std::make_unique<LoopWatchdog>(*watchdog_port_,
                                               static_cast<std::int64_t>(config_.loop.watchdog_timeout_s * 1e6));
  if (!options_.faults_file.empty()) {
    if (!world_) throw ConfigError(options_.faults_file + ": fault scenarios need HIL mode");
    faults_ = std::make_unique<FaultInjector>(load_fault_plan(options_.faults_file, options_.lockstep), *world_,
                                              config_, start_us_);
    world_->set_fault_injector(faults_.get());
    faults_logged_.assign(faults_->plan().faults.size(), FaultLogged{});
  }
}

Runtime::~Runtime() {
  end();
  if (watchdog_) watchdog_->stop();
  if (io_) io_->sensor_io().stop();
  if (gps_thread_) gps_thread_->stop();
  if (telemetry_) telemetry_->stop();
}

void Runtime::tick(std::int64_t now_us, double lateness_s) {
  const std::int64_t t_begin = monotonic_us();
  TickRecord& r = record_;
  CoreInputs& in = r.in;
  io_->poll_can();
  io_->gather(now_us, in);
  in.tick = tick_;
  in.loop_overruns_in_row = overruns_in_row_;
  in.watchdog_abort = watchdog_ && watchdog_->tripped();
  // At most one operator command a tick, already authenticated by the telemetry thread.
  AcceptedCommand cmd;
  in.command = {};
  if (telemetry_->pop_command(cmd)) {
    if (cmd.has_mission) {
      if (auto m = telemetry_->take_mission()) core_->load_mission(*m);
    }
    in.command = cmd.command;
    last_command_us_ = now_us;
  }
  in.operator_link_age_us = last_command_us_ < 0 ? -1 : now_us - last_command_us_;
  in.gps_new = false;
  r.has_truth = false;
  drivers::GpsFix receiver_fix;
  if (gps_ && gps_->poll(receiver_fix) && gps_input_.to_measurement(receiver_fix, in.gps)) {
    in.gps_new = true;
    r.gps_lat_deg = receiver_fix.lat_deg;
    r.gps_lon_deg = receiver_fix.lon_deg;
  }
  if (world_) {
    const HilGpsFix fix = world_->gps(now_us);
    if (fix.valid) {
      in.gps_new = true;
      in.gps = fix.fix;
      model::local_to_geodetic(mission_.mission.origin, fix.fix.north_east, r.gps_lat_deg, r.gps_lon_deg);
    }
    r.has_truth = true;
    r.truth = world_->plant().state();
  }
  r.n_fault_events = 0;
  if (faults_) record_fault_events(r);

  const std::int64_t t_core = monotonic_us();
  const CoreOutputs& out = core_->step(in);
  r.timing.core = static_cast<double>(monotonic_us() - t_core) * 1e-6;
  io_->apply(out.control.setpoints);
  r.out = out;

  const SensorSnapshot& snap = io_->last_snapshot();
  r.imu_temperature = snap.imu.temperature_degc;
  r.imu_errors = static_cast<std::int32_t>(snap.imu_health.bad_reads + snap.imu_health.discarded +
                                          io_->imu_spikes_rejected());
  r.depth_measured = snap.depth_m;
  r.pressure_errors = static_cast<std::int32_t>(snap.pressure_health.crc_errors);
  r.actuator_command[0] = io_->moving_mass().commanded_position();
  r.actuator_command[1] = io_->pump().commanded_volume() * io_->ballast_density();
  r.actuator_command[2] = io_->rudder().commanded_angle();
  r.actuator_faults[0] = io_->moving_mass().health().faults;
  r.actuator_faults[1] = io_->pump().health().faults;
  r.actuator_faults[2] = io_->rudder().health().faults;
  r.actuator_current[0] = io_->moving_mass().reading().current;
  r.actuator_current[1] = io_->pump().reading().current;
  r.actuator_current[2] = io_->rudder().reading().current;
  r.battery_current = io_->power().reading().battery_current;
  r.timing.lateness = lateness_s;
  r.timing.compute = static_cast<double>(monotonic_us() - t_begin) * 1e-6;
  lateness_->add(lateness_s);
  compute_->add(r.timing.compute);
  core_compute_->add(r.timing.core);
  r.timing.overruns = overruns_;
  r.timing.overruns_in_row = overruns_in_row_;
  r.timing.realtime = realtime_;
  r.timing.memory_locked = memory_locked_;
  if (options_.lockstep) {
    telemetry_->push_wait(r);
  } else {
    telemetry_->push(r);
  }
  if (world_) summary_.add(r);
  ++tick_;
}

void Runtime::lockstep_tick() {
  const std::int64_t t = start_us_ + (tick_ + 1) * period_us_;
  // The plant and the sensor I/O advance together in steps of at most 5 ms; the I2C transfers
  // themselves move the simulated clock.
  while (clock_->now_us() < t) {
    const std::int64_t target = std::min(t, clock_->now_us() + 5000);
    world_->advance_to(target);
    io_->sensor_io().run_until(target);
  }
  world_->advance_to(clock_->now_us());
  tick(t, 0.0);
}

// Each fault of the scenario applied or removed since the last tick goes into the record, and so
// into the flight log (HIL_FAULT). Four per tick at most; the rest wait for the next tick.
void Runtime::record_fault_events(TickRecord& r) {
  const auto& states = faults_->states();
  for (std::size_t i = 0; i < states.size() && r.n_fault_events < 4; ++i) {
    FaultLogged& l = faults_logged_[i];
    const bool apply = states[i].applied && !l.applied;
    const bool remove = !apply && states[i].removed && !l.removed;
    if (!apply && !remove) continue;
    FaultEventRecord& e = r.fault_events[r.n_fault_events++];
    e.index = static_cast<std::int32_t>(i);
    e.kind = static_cast<std::int32_t>(faults_->plan().faults[i].kind);
    e.applied = apply;
    e.utime = apply ? states[i].applied_us : states[i].removed_us;
    (apply ? l.applied : l.removed) = true;
  }
}

bool Runtime::finished() const {
  if (g_stop.load(std::memory_order_relaxed)) return true;
  const std::int64_t elapsed = static_cast<std::int64_t>(tick_) * period_us_;
  if (options_.duration_s > 0.0 && elapsed >= static_cast<std::int64_t>(options_.duration_s * 1e6)) return true;
  if (options_.max_duration_s > 0.0 && elapsed >= static_cast<std::int64_t>(options_.max_duration_s * 1e6))
    return true;
  return false;
}

void Runtime::begin() {
  if (begun_) return;
  begun_ = true;
  if (!options_.lockstep) {
    std::string w;
    if (config_.loop.lock_memory) {
      memory_locked_ = lock_memory(w);
      if (!w.empty()) std::fprintf(stderr, "gliderd: warning: %s\n", w.c_str());
    }
    w.clear();
    realtime_ = set_thread_fifo(static_cast<int>(config_.loop.realtime_priority), w);
    if (!w.empty()) std::fprintf(stderr, "gliderd: warning: %s\n", w.c_str());
  }
  telemetry_->start();
}

int Runtime::run() {
  std::signal(SIGINT, [](int) { request_stop(); });
  std::signal(SIGTERM, [](int) { request_stop(); });
  std::signal(SIGPIPE, SIG_IGN);
  // A file-size limit (ulimit -f) would kill the process on the log's next write; ignored, the
  // write fails with EFBIG like a full disk, and the flight log counts what it drops.
  std::signal(SIGXFSZ, SIG_IGN);
  begin();
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  if (options_.lockstep) {
    while (!finished()) {
      lockstep_tick();
      const auto mode = core_->outputs().control.mission.mode;
      const bool ended = mode == controller::MissionMode::kComplete ||
                         (mode == controller::MissionMode::kAbort && summary_.surfaced_at_end());
      if (options_.duration_s <= 0.0 && ended) {
        if (end_seen_us_ < 0) end_seen_us_ = tick_ * period_us_;
        if ((tick_ * period_us_ - end_seen_us_) > static_cast<std::int64_t>(options_.linger_after_end_s * 1e6)) break;
      }
      // A terminal gets a line that redraws every 10 s simulated; a pipe a line per 100 s.
      if (options_.progress && tick_ % (tty ? 500 : 5000) == 0)
        std::fprintf(stderr, tty ? "\r%s" : "%s\n", summary_.progress_line().c_str());
    }
  } else {
    io_->sensor_io().start();
    if (gps_thread_) gps_thread_->start();
    watchdog_->start();
    notify_ready();
    std::int64_t deadline = monotonic_us() + period_us_;
    std::int64_t last_progress = 0;
    while (!finished()) {
      sleep_until_us(deadline);
      const std::int64_t woke = monotonic_us();
      if (world_) world_->advance_to(clock_->now_us());
      tick(clock_->now_us(), static_cast<double>(woke - deadline) * 1e-6);
      watchdog_->kick(monotonic_us());
      deadline += period_us_;
      const std::int64_t done = monotonic_us();
      if (done > deadline) {
        // Overrun: count it and skip the deadlines already missed rather than run a burst.
        ++overruns_;
        ++overruns_in_row_;
        while (deadline < done) deadline += period_us_;
      } else {
        overruns_in_row_ = 0;
      }
      if (world_ && options_.duration_s <= 0.0) {
        const auto mode = core_->outputs().control.mission.mode;
        if (mode == controller::MissionMode::kComplete) {
          if (end_seen_us_ < 0) end_seen_us_ = done;
          if (done - end_seen_us_ > static_cast<std::int64_t>(options_.linger_after_end_s * 1e6)) break;
        }
      }
      if (options_.progress && done - last_progress > 1000000) {
        last_progress = done;
        std::fprintf(stderr, tty ? "\r%s" : "%s\n", summary_.progress_line().c_str());
      }
    }
  }
  if (options_.progress && tty) std::fprintf(stderr, "\n");
  end();
  if (world_ && !options_.quiet) std::printf("%s", summary_.report().c_str());
  if (!options_.quiet) std::printf("%s", timing_report().c_str());
  const FlightLogStats ls = telemetry_->log_stats();
  if (config_.log.enabled && !options_.quiet)
    std::printf("  flight log          %s (%lld files, %.1f MB, %lld records dropped)\n",
                config_.log.folder.c_str(), static_cast<long long>(ls.files), static_cast<double>(ls.bytes) / 1e6,
                static_cast<long long>(ls.dropped));
  const TelemetryStats ts = telemetry_->stats();
  if (!options_.quiet && ts.commands_accepted + ts.commands_rejected > 0)
    std::printf("  commands            %lld accepted, %lld refused (%lld of them neither logged nor answered: a flood)\n",
                static_cast<long long>(ts.commands_accepted), static_cast<long long>(ts.commands_rejected),
                static_cast<long long>(ts.commands_unlogged));
  return 0;
}

std::string Runtime::timing_report() const {
  char buf[400];
  if (options_.lockstep) {
    std::snprintf(buf, sizeof buf, "  loop (lockstep)     %lld ticks; tick compute p50 %.0f us, p99.9 %.0f us (core %.0f / %.0f us)\n",
                  static_cast<long long>(tick_), compute_->quantile(0.5) * 1e6, compute_->quantile(0.999) * 1e6,
                  core_compute_->quantile(0.5) * 1e6, core_compute_->quantile(0.999) * 1e6);
  } else {
    std::snprintf(buf, sizeof buf,
                  "  loop (%s)  %lld ticks, %lld overruns; wake-up lateness p50 %.0f us, p99 %.0f us, max %.0f us;"
                  " tick compute p50 %.0f us, p99.9 %.0f us (core %.0f / %.0f us)\n",
                  realtime_ ? "SCHED_FIFO" : "normal prio", static_cast<long long>(tick_),
                  static_cast<long long>(overruns_), lateness_->quantile(0.5) * 1e6, lateness_->quantile(0.99) * 1e6,
                  lateness_->max() * 1e6, compute_->quantile(0.5) * 1e6, compute_->quantile(0.999) * 1e6,
                  core_compute_->quantile(0.5) * 1e6, core_compute_->quantile(0.999) * 1e6);
  }
  return buf;
}

void Runtime::end() {
  if (!begun_ || ended_) return;
  ended_ = true;
  notify_stopping();
  if (watchdog_) watchdog_->stop();
  // Actuators to their safe state; a few CAN exchanges so the frames leave and the nodes answer.
  io_->safe_state();
  for (int i = 0; i < 5; ++i) {
    if (manual_clock_) {
      manual_clock_->advance_us(period_us_);
      if (world_) world_->advance_to(clock_->now_us());
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(period_us_));
    }
    io_->poll_can();
  }
  io_->sensor_io().stop();
  telemetry_->stop();
}

}  // namespace glider::firmware
