#include "firmware/hil/hil_world.h"

#include <algorithm>
#include <cmath>

#include "firmware/hil/fault_injector.h"
#include "firmware/io/vehicle_io.h"

namespace glider::firmware {
namespace {

model::Environment environment(const RuntimeConfig& c, const model::VehicleParams& v) {
  model::Environment env;
  env.set_density(v.nominal_density);
  env.set_surface_pressure(c.sensors.surface_pressure);
  env.set_current(Eigen::Vector3d(c.hil.current_north, c.hil.current_east, 0.0));
  return env;
}

model::IntegratorSettings integrator(const RuntimeConfig& c) {
  model::IntegratorSettings s;
  s.dt_max = c.hil.plant_dt_s;
  return s;
}

drivers::Icm20948EmulatorConfig icm_config(std::uint64_t seed) {
  drivers::Icm20948EmulatorConfig c;
  c.seed = seed;
  // A turn-on gyro bias of a few tenths of a deg/s per axis (DS-000189 gives +-5 dps untrimmed;
  // a calibrated unit sits well inside it): the estimator has to find it.
  std::mt19937_64 g(seed ^ 0x9E3779B97F4A7C15ULL);
  std::normal_distribution<double> n(0.0, 0.2 * 3.14159265358979323846 / 180.0);
  for (double& b : c.gyro_bias_rad_s) b = n(g);
  // Magnetometer noise of about 2 LSB per axis (AK09916: 0.15 uT/LSB), as the estimator's own
  // emulator tests use. With quantisation alone the field repeats exactly for seconds on a steady
  // glide, the estimator takes the magnetometer for frozen, and the heading drifts on the gyro.
  c.mag_noise_t = 0.3e-6;
  return c;
}

drivers::Ms5837EmulatorConfig ms_config(std::uint64_t seed) {
  drivers::Ms5837EmulatorConfig c;
  c.seed = seed + 17;
  return c;
}

// afloat: the mechanisms start in surface trim (moving mass aft, pump empty), as a glider is put
// in the water; otherwise where the node emulators start by default.
drivers::SimActuatorNodesConfig nodes_config(const model::VehicleParams& v, bool afloat) {
  drivers::SimActuatorNodesConfig c;
  if (afloat) {
    c.moving_mass.initial_position = v.moving_mass.r_p1_min;
    c.ballast_pump.initial_position = v.pump.m_b_min / v.nominal_density;
  }
  drivers::apply_limits(actuator_limits_from_vehicle(v), c);
  // The emulated pump follows the vehicle file's pump curve: the rate falls linearly with depth to
  // rate_at_max_depth at max_depth (model/vehicle_params.h, BallastPump), and the motor may draw
  // what pumping at the rated depth takes (with 30 % margin) before its overcurrent trip;
  // otherwise a pump the vehicle file rates for 100 m would trip at 50 m.
  const double rho = v.nominal_density;
  const double q0 = v.pump.rate_surface / rho;
  const double q_max = v.pump.rate_at_max_depth / rho;
  const double p_max = rho * 9.81 * v.pump.max_depth;
  if (q_max > 0.0 && q_max < q0 && p_max > 0.0) c.pump.stall_pressure = p_max / (1.0 - q_max / q0);
  double i_max = c.ballast_pump.moving_current;
  for (int k = 0; k <= 20; ++k) {  // the current's largest value over the rated depths
    const double p = p_max * k / 20.0;
    const double q = q0 * std::max(1.0 - p / c.pump.stall_pressure, 0.0);
    i_max = std::max(i_max, c.ballast_pump.moving_current + p * q / (c.pump.efficiency * c.pump.bus_voltage));
  }
  c.ballast_pump.overcurrent_limit = std::max(c.ballast_pump.overcurrent_limit, 1.3 * i_max);
  c.ballast_pump.stall_current = std::max(c.ballast_pump.stall_current, 1.2 * i_max);
  return c;
}

std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

HilWorld::HilWorld(drivers::Clock& clock, const model::VehicleParams& vehicle, const RuntimeConfig& config)
    : clock_(clock),
      plant_(vehicle, environment(config, vehicle), integrator(config)),
      mounting_(drivers::imu_mounting_from_rpy(config.sensors.imu_mounting_roll_deg * M_PI / 180.0,
                                               config.sensors.imu_mounting_pitch_deg * M_PI / 180.0,
                                               config.sensors.imu_mounting_yaw_deg * M_PI / 180.0)),
      i2c_(clock, drivers::I2cLatencyProfile::for_bridge(drivers::I2cBridge::kCp2112), config.hil.seed),
      icm_(icm_config(config.hil.seed)),
      ms_(ms_config(config.hil.seed)),
      nodes_(clock, nodes_config(vehicle, config.hil.start_depth <= 0.0)),
      ballast_density_(vehicle.nominal_density),
      dt_(config.hil.plant_dt_s),
      t_us_(clock.now_us()),
      t0_us_(clock.now_us()),
      gps_sigma_(config.hil.gps_accuracy),
      gps_velocity_sigma_(config.hil.gps_velocity_accuracy),
      rng_(config.hil.seed * 7919 + 3) {
  i2c_.attach(static_cast<std::uint8_t>(config.sensors.imu_address), icm_);
  i2c_.attach(static_cast<std::uint8_t>(config.sensors.pressure_address), ms_);
  // At the surface: floating at rest in surface trim, drifting with the water, as a glider is
  // put in the water before its mission (a hull started level from rest rocks and creeps for
  // many minutes, and the GPS wait would learn that creep as current). At a configured depth:
  // level and at rest there, the mechanisms where the emulated nodes start.
  model::State s;
  s.position = Eigen::Vector3d(0.0, 0.0, config.hil.start_depth);
  const drivers::ActuatorTruthState a = nodes_.truth();
  s.r_p = Eigen::Vector3d(a.r_p1, vehicle.moving_mass.r_p2, vehicle.moving_mass.r_p3);
  s.m_b = a.V_b * ballast_density_;
  s.delta_r = a.delta_r;
  plant_.set_state(s);
  if (config.hil.start_depth <= 0.0) plant_.set_floating_at_rest(0.0);  // (a heavy trim has none: as set)
  plant_.set_time(0.0);
  feed_sensors();
}

void HilWorld::feed_sensors() {
  const model::SensorTruth t = plant_.truth();
  drivers::ImuTruth imu;
  imu.angular_rate_rad_s = mounting_.to_chip(arr(t.angular_rate + offsets_.angular_rate_rad_s));
  imu.specific_force_m_s2 = mounting_.to_chip(arr(t.specific_force + offsets_.specific_force_m_s2));
  imu.magnetic_field_t = mounting_.to_chip(arr(t.magnetic_field + offsets_.magnetic_field_t));
  imu.temperature_degc = t.temperature + 5.0;  // the electronics run warmer than the water
  icm_.set_truth(imu);
  ms_.set_truth(t.pressure + offsets_.pressure_pa, t.temperature);
}

void HilWorld::advance_to(std::int64_t t_us) {
  while (t_us_ < t_us) {
    const std::int64_t step_us = std::min<std::int64_t>(t_us - t_us_, std::llround(dt_ * 1e6));
    const drivers::ActuatorTruthState a = nodes_.truth();
    // The power node's burn wire has fired: the weight leaves the plant too (once).
    if (a.drop_weight_released && !plant_.drop_weight_released()) plant_.release_drop_weight();
    // Faster through the water than the RK4 step was sized for (a light vehicle after the drop
    // weight rises at up to ~1.4 m/s): the stable step falls as 1/V^2 (model/plant.h), so the
    // step is split into n parts with the mechanisms' positions interpolated.
    const model::State& s = plant_.state();
    const double V = (s.v - s.attitude.toRotationMatrix().transpose() * plant_.environment().current(s.position.z()))
                         .norm();
    const double ratio = V / plant_.settings().max_speed;
    const int n = ratio > 1.0 ? std::min(64, static_cast<int>(std::ceil(1.2 * ratio * ratio))) : 1;
    const double r0 = s.r_p.x(), mb0 = s.m_b, d0 = s.delta_r, mb1 = a.V_b * ballast_density_;
    const double dt = static_cast<double>(step_us) * 1e-6 / n;
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      status_ = k == n ? plant_.step_with_actuators(dt, a.r_p1, mb1, a.delta_r)
                       : plant_.step_with_actuators(dt, r0 + f * (a.r_p1 - r0), mb0 + f * (mb1 - mb0),
                                                    d0 + f * (a.delta_r - d0));
      if (status_ != model::StepStatus::kOk) break;
    }
    t_us_ += step_us;
  }
  if (faults_) faults_->update(t_us_);
  feed_sensors();
  nodes_.update(plant_.truth().pressure);
}

HilGpsFix HilWorld::gps(std::int64_t now_us) {
  HilGpsFix out;
  // The antenna clears the water only with the hull at the surface (CB within ~10 cm).
  if (plant_.state().position.z() > 0.1 || now_us < next_gps_us_) return out;
  next_gps_us_ = now_us + 1000000;
  std::normal_distribution<double> n(0.0, gps_sigma_), nv(0.0, gps_velocity_sigma_);
  const model::State& x = plant_.state();
  out.valid = true;
  out.fix.utime = now_us;
  out.fix.north_east = x.position.head<2>() + Eigen::Vector2d(n(rng_), n(rng_));
  // Over ground, as a receiver gives it (model::State::v is inertial, in the body frame).
  const Eigen::Vector3d v_ned = x.attitude * x.v;
  out.fix.velocity_ne = v_ned.head<2>() + Eigen::Vector2d(nv(rng_), nv(rng_));
  out.fix.velocity_valid = true;
  out.fix.horizontal_accuracy = gps_sigma_;
  out.fix.valid = true;
  return out;
}

}  // namespace glider::firmware
