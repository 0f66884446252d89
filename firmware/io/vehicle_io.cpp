#include "firmware/io/vehicle_io.h"

#include <algorithm>
#include <cmath>

#include "drivers/sensors/imu_mounting.h"

namespace glider::firmware {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

drivers::Icm20948Config imu_config(const RuntimeConfig& c) {
  drivers::Icm20948Config ic;
  ic.address = static_cast<std::uint8_t>(c.sensors.imu_address);
  ic.mounting = drivers::imu_mounting_from_rpy(c.sensors.imu_mounting_roll_deg * kDegToRad,
                                               c.sensors.imu_mounting_pitch_deg * kDegToRad,
                                               c.sensors.imu_mounting_yaw_deg * kDegToRad);
  return ic;
}

SensorIoConfig io_config(const RuntimeConfig& c) {
  SensorIoConfig s;
  s.imu_period_us = static_cast<std::int64_t>(std::llround(1e6 / c.sensors.imu_rate_hz));
  s.imu_stale_after_us = static_cast<std::int64_t>(std::llround(c.sensors.imu_stale_after_s * 1e6));
  s.pressure_stale_after_us =
      static_cast<std::int64_t>(std::llround(c.sensors.pressure_stale_after_s * 1e6));
  s.depth.water_density = c.sensors.water_density;
  s.depth.surface_pressure_pa = c.sensors.surface_pressure;
  s.realtime_priority = static_cast<int>(c.loop.io_realtime_priority);
  return s;
}

bool plausible(const std::array<double, 3>& v, double bound) {
  for (double x : v)
    if (!std::isfinite(x) || std::abs(x) > bound) return false;
  return true;
}
}  // namespace

drivers::VehicleActuatorLimits actuator_limits_from_vehicle(const model::VehicleParams& p) {
  drivers::VehicleActuatorLimits l;
  l.moving_mass = {p.moving_mass.r_p1_min, p.moving_mass.r_p1_max, p.moving_mass.rate_max};
  const double rho = p.nominal_density;
  l.ballast_pump = {p.pump.m_b_min / rho, p.pump.m_b_max / rho, p.pump.rate_surface / rho};
  l.rudder = {-p.rudder.limit, p.rudder.limit, p.rudder.rate_max};
  l.validate();
  return l;
}

VehicleIo::VehicleIo(drivers::Clock& clock, drivers::I2cBus& i2c, drivers::CanBus& can,
                     const RuntimeConfig& config, const model::VehicleParams& vehicle)
    : imu_(i2c, clock, imu_config(config)),
      baro_(i2c, clock, drivers::Ms5837Config{}, static_cast<std::uint8_t>(config.sensors.pressure_address)),
      io_(clock, &imu_, &baro_, io_config(config)),
      dispatcher_(can),
      mm_(can, clock, drivers::link_config(actuator_limits_from_vehicle(vehicle).moving_mass)),
      pump_(can, clock, drivers::link_config(actuator_limits_from_vehicle(vehicle).ballast_pump)),
      rudder_(can, clock, drivers::link_config(actuator_limits_from_vehicle(vehicle).rudder)),
      power_(clock),
      emergency_(can),
      ballast_density_(vehicle.nominal_density) {
  dispatcher_.add(mm_);
  dispatcher_.add(pump_);
  dispatcher_.add(rudder_);
  dispatcher_.add(power_);
}

void VehicleIo::poll_can() { dispatcher_.poll(); }

void VehicleIo::gather(std::int64_t now_us, CoreInputs& in) {
  snap_ = io_.latest(now_us);
  in.utime = now_us;

  const drivers::ImuSample& s = snap_.imu;
  in.imu_new = snap_.imu_valid && s.utime != last_imu_utime_;
  if (in.imu_new) last_imu_utime_ = s.utime;
  in.imu.utime = s.utime;
  for (int i = 0; i < 3; ++i) {
    in.imu.angular_rate[i] = s.angular_rate_rad_s[i];
    in.imu.specific_force[i] = s.specific_force_m_s2[i];
    in.imu.magnetic_field[i] = s.magnetic_field_t[i];
  }
  in.imu.mag_fresh = s.mag_fresh;
  in.imu_stale = snap_.imu_stale;
  in.imu_frozen = snap_.imu_frozen;
  // Beyond the configured ranges (500 dps, 4 g) the chip saturates: not a measurement.
  in.imu.valid = snap_.imu_valid && !snap_.imu_stale && !snap_.imu_frozen &&
                 plausible(s.angular_rate_rad_s, 8.7) && plausible(s.specific_force_m_s2, 39.0);
  // A new sample that jumps further than a hull can move in one period is left out.
  if (in.imu_new && in.imu.valid && !spike_gate_.accept(s.angular_rate_rad_s, s.specific_force_m_s2))
    in.imu.valid = false;

  const drivers::PressureSample& p = snap_.pressure;
  in.pressure_new = snap_.pressure_valid && p.utime != last_pressure_utime_;
  if (in.pressure_new) last_pressure_utime_ = p.utime;
  in.pressure.utime = p.utime;
  in.pressure.pressure = p.pressure_pa;
  in.pressure.temperature = p.temperature_degc;
  in.pressure_stale = snap_.pressure_stale;
  in.pressure_frozen = snap_.pressure_frozen;
  // MS5837-30BA: 0-30 bar absolute, -20..85 degC operating.
  in.pressure.valid = snap_.pressure_valid && !snap_.pressure_stale && !snap_.pressure_frozen &&
                      std::isfinite(p.pressure_pa) && p.pressure_pa > 0.0 && p.pressure_pa < 3.1e6 &&
                      p.temperature_degc > -20.0 && p.temperature_degc < 85.0;

  const drivers::ActuatorReading* r[kActuatorCount] = {&mm_.reading(), &pump_.reading(), &rudder_.reading()};
  const drivers::ActuatorHealth h[kActuatorCount] = {mm_.health(), pump_.health(), rudder_.health()};
  in.actuators_utime = std::max({r[0]->utime, r[1]->utime, r[2]->utime});
  for (int i = 0; i < kActuatorCount; ++i) {
    in.actuator_position[i] = r[i]->position;
    in.actuator_valid[i] = r[i]->position_valid && !h[i].status_stale;
    // A node latched in the emergency state that this runtime broadcast is doing what it was told:
    // healthy, unless a fault has disabled its motor. (Counting it as failed made every abort trip
    // an actuator fault 5 s later, and no abort could be cleared.)
    const bool obeying = emergency_sent_ && h[i].state == drivers::proto::NodeState::kEmergency &&
                         h[i].heard && !h[i].status_stale && !h[i].heartbeat_stale &&
                         (h[i].faults & drivers::proto::kMotorDisablingFaults) == 0;
    in.actuator_ok[i] = h[i].ok() || obeying;
  }
  in.actuator_position[kBallastPump] *= ballast_density_;  // V_b [m^3] -> m_b [kg]

  const drivers::PowerHealth ph = power_.health();
  in.battery_valid = ph.heard && !ph.status_stale;
  in.battery_voltage = power_.reading().battery_voltage;
  in.leak = power_.reading().leak_detected();
}

void VehicleIo::apply(const controller::ActuatorSetpoints& sp) {
  if (sp.emergency_surface) {
    // A few broadcasts (a lost frame must not matter), then the nodes hold their latched state.
    if (emergency_repeats_ < 5) {
      emergency_.send(sp.drop_weight);
      ++emergency_repeats_;
    }
    emergency_sent_ = true;
  } else if (emergency_sent_) {
    mm_.clear_faults();
    pump_.clear_faults();
    rudder_.clear_faults();
    emergency_sent_ = false;
    emergency_repeats_ = 0;
  }
  mm_.command_position(sp.r_p1);
  pump_.command_ballast_mass(sp.m_b, ballast_density_);
  rudder_.command_angle(sp.delta_r);
  mm_.tick();
  pump_.tick();
  rudder_.tick();
}

void VehicleIo::safe_state() {
  emergency_.send(false);
  mm_.go_safe();
  pump_.go_safe();
  rudder_.go_safe();
}

}  // namespace glider::firmware
