#pragma once
// glider-plant: the simulated world of HIL (HilWorld: the plant of model/, the register-level
// sensor emulators, the actuator node emulators, the GPS) as its own process, serving the buses of
// an external gliderd over LCM (lcm_bridge.h). It runs at real time on CLOCK_MONOTONIC: the plant
// is stepped to the present every plant step, each I2C request is answered from the emulators as
// the chip would, CAN frames pass both ways through the nodes' bus, fixes go out at the surface
// and the truth on GLIDER_TRUTH. One thread; the bench watches both sides in lcm-spy.
#include <atomic>
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "drivers/steady_clock.h"
#include "firmware/config/runtime_config.h"
#include "firmware/hil/hil_world.h"
#include "glider_msgs/hil_can_frame_t.hpp"
#include "glider_msgs/hil_i2c_request_t.hpp"
#include "model/geodesy.h"

namespace glider::firmware {

struct PlantServerCounters {
  std::uint64_t i2c_requests = 0;
  std::uint64_t i2c_refused = 0;  // malformed requests (lengths that do not fit): answered kInvalidArgument
  std::uint64_t can_to_nodes = 0;
  std::uint64_t can_from_nodes = 0;
  std::uint64_t can_refused = 0;  // frames no bus could carry
  std::uint64_t gps_fixes = 0;
  std::uint64_t plant_errors = 0;  // plant steps that did not succeed
};

class PlantServer {
 public:
  // The GPS fixes are given in latitude and longitude about `origin` (the mission's). Throws
  // ConfigError or std::runtime_error (LCM cannot open the URL).
  PlantServer(const RuntimeConfig& config, const model::VehicleParams& vehicle, const model::GeoOrigin& origin);

  // Serves until duration_s of real time has passed (0: until request_stop()). Returns 0.
  int run(double duration_s);
  static void request_stop();

  const PlantServerCounters& counters() const { return counters_; }
  const HilWorld& world() const { return world_; }

 private:
  void on_i2c(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_i2c_request_t* m);
  void on_can(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_can_frame_t* m);
  void step_world(std::int64_t now_us);

  RuntimeConfig config_;
  drivers::SteadyClock clock_;
  HilWorld world_;
  model::GeoOrigin origin_;
  lcm::LCM lcm_;
  std::int32_t sender_;
  std::int64_t step_us_;
  std::int64_t truth_period_us_;
  std::int64_t next_truth_us_ = 0;
  PlantServerCounters counters_;
};

}  // namespace glider::firmware
