#include "firmware/telemetry/tick_codec.h"

#include <cstring>

namespace glider::firmware {
namespace {
template <typename V>
void put3(const V& v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
template <typename V>
void get3(const double* in, V& v) {
  for (int i = 0; i < 3; ++i) v[i] = in[i];
}
}  // namespace

void to_msg(const CoreInputs& in, glider_msgs::tick_inputs_t& m) {
  m.utime = in.utime;
  m.tick = in.tick;
  m.imu_new = in.imu_new;
  m.imu_utime = in.imu.utime;
  put3(in.imu.angular_rate, m.angular_rate);
  put3(in.imu.specific_force, m.specific_force);
  put3(in.imu.magnetic_field, m.magnetic_field);
  m.mag_fresh = in.imu.mag_fresh;
  m.imu_valid = in.imu.valid;
  m.imu_stale = in.imu_stale;
  m.imu_frozen = in.imu_frozen;
  m.pressure_new = in.pressure_new;
  m.pressure_utime = in.pressure.utime;
  m.pressure = in.pressure.pressure;
  m.water_temperature = in.pressure.temperature;
  m.pressure_valid = in.pressure.valid;
  m.pressure_stale = in.pressure_stale;
  m.pressure_frozen = in.pressure_frozen;
  m.gps_new = in.gps_new;
  m.gps_utime = in.gps.utime;
  for (int i = 0; i < 2; ++i) {
    m.gps_north_east[i] = in.gps.north_east[i];
    m.gps_velocity_ne[i] = in.gps.velocity_ne[i];
  }
  m.gps_accuracy = in.gps.horizontal_accuracy;
  m.gps_valid = in.gps.valid;
  m.gps_velocity_valid = in.gps.velocity_valid;
  m.actuators_utime = in.actuators_utime;
  for (int i = 0; i < kActuatorCount; ++i) {
    m.actuator_position[i] = in.actuator_position[i];
    m.actuator_valid[i] = in.actuator_valid[i];
    m.actuator_ok[i] = in.actuator_ok[i];
  }
  m.battery_voltage = in.battery_voltage;
  m.battery_valid = in.battery_valid;
  m.leak = in.leak;
  m.loop_overruns_in_row = static_cast<std::int32_t>(in.loop_overruns_in_row);
  m.operator_link_age_us = in.operator_link_age_us;
  m.watchdog_abort = in.watchdog_abort;
  m.command = static_cast<std::int32_t>(in.command.kind);
  m.command_name.assign(in.command.name.data(), strnlen(in.command.name.data(), in.command.name.size()));
  m.command_value = in.command.value;
}

bool from_msg(const glider_msgs::tick_inputs_t& m, CoreInputs& in) {
  if (m.command < 0 || m.command > static_cast<std::int32_t>(controller::OperatorCommandKind::kLoadMission))
    return false;
  if (m.command_name.size() >= in.command.name.size()) return false;
  if (m.loop_overruns_in_row < 0) return false;
  in.utime = m.utime;
  in.tick = m.tick;
  in.imu_new = m.imu_new;
  in.imu.utime = m.imu_utime;
  get3(m.angular_rate, in.imu.angular_rate);
  get3(m.specific_force, in.imu.specific_force);
  get3(m.magnetic_field, in.imu.magnetic_field);
  in.imu.mag_fresh = m.mag_fresh;
  in.imu.valid = m.imu_valid;
  in.imu_stale = m.imu_stale;
  in.imu_frozen = m.imu_frozen;
  in.pressure_new = m.pressure_new;
  in.pressure.utime = m.pressure_utime;
  in.pressure.pressure = m.pressure;
  in.pressure.temperature = m.water_temperature;
  in.pressure.valid = m.pressure_valid;
  in.pressure_stale = m.pressure_stale;
  in.pressure_frozen = m.pressure_frozen;
  in.gps_new = m.gps_new;
  in.gps.utime = m.gps_utime;
  for (int i = 0; i < 2; ++i) {
    in.gps.north_east[i] = m.gps_north_east[i];
    in.gps.velocity_ne[i] = m.gps_velocity_ne[i];
  }
  in.gps.horizontal_accuracy = m.gps_accuracy;
  in.gps.valid = m.gps_valid;
  in.gps.velocity_valid = m.gps_velocity_valid;
  in.actuators_utime = m.actuators_utime;
  for (int i = 0; i < kActuatorCount; ++i) {
    in.actuator_position[i] = m.actuator_position[i];
    in.actuator_valid[i] = m.actuator_valid[i];
    in.actuator_ok[i] = m.actuator_ok[i];
  }
  in.battery_voltage = m.battery_voltage;
  in.battery_valid = m.battery_valid;
  in.leak = m.leak;
  in.loop_overruns_in_row = static_cast<std::uint32_t>(m.loop_overruns_in_row);
  in.operator_link_age_us = m.operator_link_age_us;
  in.watchdog_abort = m.watchdog_abort;
  in.command.kind = static_cast<controller::OperatorCommandKind>(m.command);
  in.command.name.fill('\0');
  std::memcpy(in.command.name.data(), m.command_name.data(), m.command_name.size());
  in.command.value = m.command_value;
  return true;
}

void to_msg(const CoreOutputs& out, glider_msgs::tick_outputs_t& m) {
  const auto& sp = out.control.setpoints;
  const auto& e = out.estimate;
  m.utime = out.utime;
  m.tick = out.tick;
  m.setpoint[0] = sp.r_p1;
  m.setpoint[1] = sp.m_b;
  m.setpoint[2] = sp.delta_r;
  m.emergency_surface = sp.emergency_surface;
  m.nav_initialised = e.initialised;
  m.nav_healthy = out.nav_health.healthy;
  put3(e.position_ned, m.position_ned);
  m.quaternion[0] = e.attitude.w();
  m.quaternion[1] = e.attitude.x();
  m.quaternion[2] = e.attitude.y();
  m.quaternion[3] = e.attitude.z();
  put3(e.velocity_body, m.velocity_body);
  put3(e.omega_body, m.omega_body);
  m.current_ne[0] = e.current_ne[0];
  m.current_ne[1] = e.current_ne[1];
  m.buoyancy_offset = e.buoyancy_offset;
  m.n_states = e.n_states;
  m.covariance_diagonal.assign(e.covariance_diagonal.begin(), e.covariance_diagonal.begin() + e.n_states);
  m.nav_fault_bits = static_cast<std::int32_t>(out.nav_health.fault_bits);
  m.mode = static_cast<std::int32_t>(out.control.mission.mode);
  m.leg = out.control.mission.leg;
  m.yo = out.control.mission.yo;
  m.aborted = out.control.aborted;
  m.abort_reason = static_cast<std::int32_t>(out.control.abort_reason);
  m.n_events = out.control.n_events;
}

}  // namespace glider::firmware
