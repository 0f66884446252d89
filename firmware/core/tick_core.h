#pragma once
// The deterministic core of a tick: estimator -> controller (with its supervisor), as one pure
// step. It owns no thread, clock, file or socket and allocates nothing in step(); the vehicle,
// HIL (real time or lockstep) and glider-replay run this same object.
#include "controller/autopilot.h"
#include "controller/mission.h"
#include "estimator/ekf.h"
#include "estimator/estimator_config.h"
#include "firmware/core/core_io.h"
#include "model/vehicle_params.h"

namespace glider::firmware {

struct CoreConfig {
  double water_density = 1025.0;      // kg/m^3: the supervisor's own depth from pressure
  double surface_pressure = 101325.0;  // Pa
  double gravity = 9.80665;
};

class TickCore {
 public:
  // Throws at configuration (bad estimator config or mission); never after.
  TickCore(const model::VehicleParams& vehicle, const estimator::EstimatorConfig& ekf,
           const controller::Mission& mission, const CoreConfig& config = {});

  // outputs = step(inputs). Never throws, never allocates; the same inputs in the same order give
  // bit-identical outputs.
  const CoreOutputs& step(const CoreInputs& in) noexcept;
  // Between ticks only (it may allocate): a mission loaded by operator command.
  void load_mission(const controller::Mission& mission);

  const CoreOutputs& outputs() const { return out_; }
  const controller::Mission& mission() const { return autopilot_.mission(); }

 private:
  CoreConfig config_;
  estimator::Ekf ekf_;
  controller::Autopilot autopilot_;
  estimator::EstimatorInput ekf_in_;
  controller::ControllerInput ctl_in_;
  CoreOutputs out_;
};

}  // namespace glider::firmware
