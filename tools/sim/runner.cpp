#include "runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace glider::sim {

namespace {

// An initial actuator position the vehicle cannot have is refused, not clamped without a word.
void check_initial(const std::optional<double>& x, double lo, double hi, const char* key, const char* unit) {
  if (!x || (*x >= lo && *x <= hi)) return;
  char buf[200];
  std::snprintf(buf, sizeof buf, "initial_state.%s: value %.9g %s is outside the vehicle's range [%.9g, %.9g] %s", key,
                *x, unit, lo, hi, unit);
  throw std::invalid_argument(buf);
}

}  // namespace

model::Plant make_plant(const model::VehicleParams& p, const Scenario& sc) {
  check_initial(sc.initial_r_p1, p.moving_mass.r_p1_min, p.moving_mass.r_p1_max, "r_p1", "m");
  check_initial(sc.initial_m_b, p.pump.m_b_min, p.pump.m_b_max, "m_b", "kg");
  check_initial(sc.initial_delta_r, -p.rudder.limit, p.rudder.limit, "delta_r", "rad");
  model::IntegratorSettings st;
  st.method = sc.integrator;
  st.dt_max = sc.step;
  st.adaptive = sc.adaptive;
  model::Environment env = sc.environment;
  if (!sc.density_given) env.set_density(p.nominal_density);  // no density in the scenario: the vehicle's
  model::Plant plant(p, env, st);
  model::State s = sc.initial;
  const model::ActuatorCommands c0 = sc.commands(0.0);
  s.r_p = Eigen::Vector3d(sc.initial_r_p1.value_or(c0.r_p1), p.moving_mass.r_p2, p.moving_mass.r_p3);
  s.r_p_dot.setZero();
  s.m_b = sc.initial_m_b.value_or(c0.m_b);
  s.delta_r = sc.initial_delta_r.value_or(c0.delta_r);
  plant.set_state(s);
  plant.set_time(0.0);
  return plant;
}

RunSummary run_scenario(model::Plant& plant, const Scenario& sc, const SampleSink& sink) {
  RunSummary sum;
  const long n = std::lround(sc.duration / sc.step);
  const long every = std::max(1L, std::lround(sc.output_interval / sc.step));
  const double t0 = plant.time();
  Eigen::Vector3d last = plant.state().position;
  sum.min_depth = sum.max_depth = last.z();
  auto track = [&](const model::State& s) {
    const Eigen::Vector3d e = model::euler_from_quaternion(s.attitude);
    sum.max_abs_roll = std::max(sum.max_abs_roll, std::abs(e(0)));
    sum.max_abs_pitch = std::max(sum.max_abs_pitch, std::abs(e(1)));
    sum.distance_travelled += (s.position - last).norm();
    last = s.position;
    sum.min_depth = std::min(sum.min_depth, s.position.z());
    sum.max_depth = std::max(sum.max_depth, s.position.z());
  };
  track(plant.state());
  if (sink) sink(0.0, plant);
  for (long i = 1; i <= n; ++i) {
    // Time from the step count, not by accumulation, so that schedule switches land on the step.
    const double t = t0 + (i - 1) * sc.step;
    const model::StepStatus st = plant.step(sc.step, sc.commands(t));
    if (st != model::StepStatus::kOk) {
      sum.status = st;
      break;
    }
    plant.set_time(t0 + i * sc.step);
    ++sum.steps;
    track(plant.state());
    if (sink && (i % every == 0 || i == n)) sink(plant.time() - t0, plant);
  }
  sum.duration = plant.time() - t0;
  sum.final_position = plant.state().position;
  return sum;
}

}  // namespace glider::sim
