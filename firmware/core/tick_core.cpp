#include "firmware/core/tick_core.h"

namespace glider::firmware {

TickCore::TickCore(const model::VehicleParams& vehicle, const estimator::EstimatorConfig& ekf,
                   const controller::Mission& mission, const CoreConfig& config)
    : config_(config), ekf_(vehicle, ekf), autopilot_(vehicle, mission) {}

void TickCore::load_mission(const controller::Mission& mission) { autopilot_.load_mission(mission); }

const CoreOutputs& TickCore::step(const CoreInputs& in) noexcept {
  // Estimator: the measured actuator states drive its process model.
  ekf_in_.utime = in.utime;
  ekf_in_.imu_new = in.imu_new;
  ekf_in_.imu = in.imu;
  ekf_in_.pressure_new = in.pressure_new;
  ekf_in_.pressure = in.pressure;
  ekf_in_.gps_new = in.gps_new;
  ekf_in_.gps = in.gps;
  ekf_in_.actuators.utime = in.actuators_utime;
  ekf_in_.actuators.r_p1 = in.actuator_position[kMovingMass];
  ekf_in_.actuators.m_b = in.actuator_position[kBallastPump];
  ekf_in_.actuators.delta_r = in.actuator_position[kRudder];
  ekf_in_.actuators.valid = in.actuator_valid[kMovingMass] && in.actuator_valid[kBallastPump] &&
                            in.actuator_valid[kRudder];
  // The autopilot's GPS wait before the first dive (its last tick): the hull floats at rest.
  ekf_in_.floating_at_rest = out_.control.mission.first_dive_wait;
  ekf_.step(ekf_in_);
  const estimator::Estimate& est = ekf_.estimate();
  const estimator::EstimatorHealth& health = ekf_.health();

  // Controller and supervisor.
  controller::ControllerInput& c = ctl_in_;
  c.utime = in.utime;
  c.nav.utime = est.utime;
  c.nav.valid = est.initialised;
  c.nav.healthy = health.healthy;
  c.nav.position_ned = est.position_ned;
  c.nav.euler = est.euler;
  c.nav.velocity_body = est.velocity_body;
  c.nav.omega_body = est.omega_body;
  c.nav.current_ne = est.current_ne;
  c.nav.depth_rate = est.depth_rate;
  controller::ActuatorFeedback* fb[kActuatorCount] = {&c.actuators.moving_mass,
                                                      &c.actuators.ballast_pump, &c.actuators.rudder};
  for (int i = 0; i < kActuatorCount; ++i) {
    fb[i]->position = in.actuator_position[i];
    fb[i]->valid = in.actuator_valid[i];
    fb[i]->ok = in.actuator_ok[i];
  }
  controller::VehicleStatus& s = c.status;
  s.imu_stale = in.imu_stale;
  s.imu_faulty = in.imu_frozen;
  s.pressure_stale = in.pressure_stale;
  s.pressure_faulty = in.pressure_frozen || !in.pressure.valid;
  // The supervisor's depth comes from the pressure sensor alone, so that it holds when the
  // estimator does not.
  s.depth_measured_valid = !in.pressure_stale && in.pressure.valid;
  s.depth_measured = (in.pressure.pressure - config_.surface_pressure) /
                     (config_.water_density * config_.gravity);
  s.leak = in.leak;
  s.battery_voltage = in.battery_voltage;
  s.battery_valid = in.battery_valid;
  s.loop_overruns_in_row = in.loop_overruns_in_row;
  s.operator_link_age_us = in.operator_link_age_us;
  s.gps_fix = in.gps_new && in.gps.valid;
  s.watchdog_abort = in.watchdog_abort;
  c.command = in.command;

  out_.utime = in.utime;
  out_.tick = in.tick;
  out_.control = autopilot_.step(c);
  out_.estimate = est;
  out_.nav_health = health;
  return out_;
}

}  // namespace glider::firmware
