#pragma once
// gliderd: the loop around the deterministic core. It owns the clock, the buses of the mode (Linux
// on the vehicle, the simulated world in HIL), the drivers, the sensor I/O thread, the telemetry
// thread, the watchdog and the signals; each tick it gathers the newest samples, steps the core,
// commands the actuators and hands the record to telemetry. Lockstep HIL runs the same tick on
// simulated time as fast as the CPU allows.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/clock.h"
#include "firmware/app/hil_summary.h"
#include "firmware/app/latency_histogram.h"
#include "firmware/app/watchdog.h"
#include "firmware/config/runtime_config.h"
#include "firmware/core/tick_core.h"
#include "firmware/hil/fault_injector.h"
#include "firmware/hil/hil_world.h"
#include "firmware/io/gps_input.h"
#include "firmware/io/gps_thread.h"
#include "firmware/io/vehicle_io.h"
#include "drivers/gps/gps_source.h"
#include "firmware/telemetry/telemetry.h"

namespace glider::firmware {

struct RuntimeOptions {
  bool lockstep = false;             // HIL only: simulated time, as fast as possible
  double duration_s = 0.0;           // 0: until the mission ends (HIL) or a signal (hw)
  double linger_after_end_s = 30.0;  // HIL: keep running this long after complete/abort at the surface
  bool progress = false;             // one-line progress on stderr
  bool quiet = false;                // no summary on stdout
  std::string faults_file;           // HIL only: a fault scenario (firmware/hil/fault_plan.h)
  double max_duration_s = 0.0;       // > 0: stop here even if the mission has not ended (a campaign's cap)
};

// A mission loaded and checked against the vehicle, with its text for the log.
struct LoadedMission {
  controller::Mission mission;
  std::string name;
  std::string text;
};

// The vehicle and mission files the config names, checked (ConfigError naming the file).
model::VehicleParams load_vehicle(const RuntimeConfig& config);
LoadedMission load_mission(const RuntimeConfig& config, const model::VehicleParams& vehicle);

class Runtime {
 public:
  // Loads the vehicle and mission named by the config and builds every part of the mode.
  // Throws ConfigError (bad file or value), std::runtime_error (a device that cannot be opened).
  Runtime(const RuntimeConfig& config, const RuntimeOptions& options);
  ~Runtime();

  // Runs until the end condition or stop(); returns the process exit code.
  int run();
  // Async-signal-safe.
  static void request_stop();

  // For tests that drive the loop themselves: begin() starts the telemetry thread, each
  // lockstep_tick() advances simulated time by one period and runs the tick, end() shuts down
  // (actuators safe, log closed). run() is begin + loop + end.
  void begin();
  void lockstep_tick();
  void end();
  const CoreOutputs& last_outputs() const { return core_->outputs(); }
  const HilSummary& summary() const { return summary_; }
  HilWorld* world() { return world_.get(); }
  Telemetry& telemetry() { return *telemetry_; }
  std::int64_t ticks() const { return tick_; }
  std::uint64_t imu_spikes_rejected() const { return io_->imu_spikes_rejected(); }
  // Real time: wake-up lateness against the absolute deadline, the tick's compute time (HIL:
  // with the plant) and the core's alone, over the whole run.
  const LatencyHistogram& lateness() const { return *lateness_; }
  const LatencyHistogram& compute() const { return *compute_; }
  const LatencyHistogram& core_compute() const { return *core_compute_; }
  std::int64_t overruns() const { return overruns_; }
  bool realtime_scheduling() const { return realtime_; }
  std::string timing_report() const;

 private:
  void tick(std::int64_t now_us, double lateness_s);
  bool finished() const;
  void record_fault_events(TickRecord& r);

  RuntimeConfig config_;
  RuntimeOptions options_;
  model::VehicleParams vehicle_;
  LoadedMission mission_;
  std::unique_ptr<drivers::Clock> clock_;
  drivers::ManualClock* manual_clock_ = nullptr;
  std::unique_ptr<HilWorld> world_;
  std::unique_ptr<drivers::I2cBus> linux_i2c_;
  std::unique_ptr<drivers::CanBus> linux_can_;
  std::unique_ptr<drivers::I2cBus> bridge_i2c_;  // HIL with an external plant (glider-plant)
  std::unique_ptr<drivers::CanBus> bridge_can_;
  std::unique_ptr<drivers::CanBus> watchdog_can_;
  drivers::CanBus* watchdog_port_ = nullptr;
  std::unique_ptr<VehicleIo> io_;
  std::unique_ptr<drivers::GpsSource> gps_;  // hw: gpsd on its thread; external plant: LCM; else null
  GpsThread* gps_thread_ = nullptr;          // gps_ when it is the gpsd thread
  GpsInput gps_input_;
  std::unique_ptr<TickCore> core_;
  std::unique_ptr<Telemetry> telemetry_;
  std::unique_ptr<LoopWatchdog> watchdog_;
  struct FaultLogged {
    bool applied = false, removed = false;
  };
  std::vector<FaultLogged> faults_logged_;  // sized at start: what the log has been told
  HilSummary summary_;
  std::unique_ptr<LatencyHistogram> lateness_ = std::make_unique<LatencyHistogram>();
  std::unique_ptr<LatencyHistogram> compute_ = std::make_unique<LatencyHistogram>();
  std::unique_ptr<LatencyHistogram> core_compute_ = std::make_unique<LatencyHistogram>();
  TickRecord record_;
  std::int64_t period_us_ = 20000;
  std::int64_t start_us_ = 0;
  std::int64_t tick_ = 0;
  std::int64_t overruns_ = 0;
  std::uint32_t overruns_in_row_ = 0;
  std::int64_t last_command_us_ = -1;
  bool realtime_ = false;
  bool memory_locked_ = false;
  std::int64_t end_seen_us_ = -1;
  bool begun_ = false;
  bool ended_ = false;
  std::unique_ptr<FaultInjector> faults_;  // HIL with --faults; world_ runs it
};

}  // namespace glider::firmware
