#pragma once
// Runs a scenario on the plant: fixed output interval, commands from the scenario's schedules
// (sampled at the start of each step, held over it), and a summary of the run.

#include <functional>

#include <Eigen/Core>

#include "model/plant.h"
#include "model/vehicle_params.h"
#include "scenario.h"

namespace glider::sim {

struct RunSummary {
  double duration = 0.0;                                     // s simulated
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();  // m NED
  double max_abs_roll = 0.0;                                 // rad
  double max_abs_pitch = 0.0;                                // rad
  double distance_travelled = 0.0;                           // m, length of the 3-D path
  double min_depth = 0.0;                                    // m (z of the CB)
  double max_depth = 0.0;                                    // m
  long steps = 0;
  model::StepStatus status = model::StepStatus::kOk;         // first failure, if any
};

// Called at t = 0, every output_interval and at the end, with the time and the plant.
using SampleSink = std::function<void(double t, const model::Plant& plant)>;

// The plant for a scenario: its integrator, step and environment (with the vehicle's nominal
// density when the scenario gives none: Scenario::density_given); the initial state with actuator
// positions from the scenario (or its commands at t = 0). Throws std::invalid_argument when the
// plant refuses the configuration (e.g. an RK4 step above the stability limit).
model::Plant make_plant(const model::VehicleParams& p, const Scenario& sc);

// Runs the scenario to its end or to the first failed step (summary.status says which).
RunSummary run_scenario(model::Plant& plant, const Scenario& sc, const SampleSink& sink);

}  // namespace glider::sim
