#pragma once
// A glider-sim scenario: initial state, duration, step, integrator, environment and actuator
// command schedules. File format (YAML): docs/simulation.md. Numbers are SI unless the key says
// otherwise (`_deg`).

#include <optional>
#include <stdexcept>
#include <string>

#include "model/environment.h"
#include "model/integrators.h"
#include "model/state.h"
#include "schedule.h"

namespace glider::sim {

// Error in a scenario file. what() names the key (dotted path, e.g. "commands.r_p1.square.period").
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& key, const std::string& problem)
      : std::runtime_error("scenario: key '" + key + "': " + problem), key_(key), problem_(problem) {}
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string key_;
  std::string problem_;
};

struct Scenario {
  std::string name;
  double duration = 0.0;         // s
  double step = 0.01;            // s (RK4: fixed step; dopri45: the interval between commands)
  double output_interval = 0.1;  // s, CSV / LCM sample period (a multiple of step)
  model::IntegratorMethod integrator = model::IntegratorMethod::kRk4;
  model::AdaptiveSettings adaptive;
  // Initial kinematic state. Actuator positions: r_p1, m_b, delta_r given, or (unset) the value
  // of the command at t = 0; r_p2 and r_p3 always come from the vehicle.
  model::State initial;
  std::optional<double> initial_r_p1;
  std::optional<double> initial_m_b;
  std::optional<double> initial_delta_r;
  // Water density: `environment.density` or `density_profile` when the file gives one
  // (density_given); otherwise make_plant flies the vehicle's nominal density.
  model::Environment environment;
  bool density_given = false;
  CommandSchedule r_p1 = CommandSchedule::constant(0.0);     // m
  CommandSchedule m_b = CommandSchedule::constant(0.0);      // kg
  CommandSchedule delta_r = CommandSchedule::constant(0.0);  // rad

  model::ActuatorCommands commands(double t) const;
};

// Parses scenario YAML text. Throws ScenarioError naming the key on a missing or unknown key, a
// value of the wrong kind, or a value out of range; malformed YAML gives key "<file>".
Scenario parse_scenario_yaml(const std::string& text);
// Reads and parses a file (unreadable: ScenarioError with key "<file>").
Scenario load_scenario_file(const std::string& path);

}  // namespace glider::sim
