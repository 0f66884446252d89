#include "estimator/ekf.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "estimator/measurement_models.h"
#include "model/state.h"

namespace glider::estimator {
namespace {

constexpr std::uint32_t bit(EstimatorSensor s) { return 1u << static_cast<int>(s); }
constexpr std::size_t idx(EstimatorSensor s) { return static_cast<std::size_t>(s); }
std::int64_t to_us(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }
bool valid_sigma(const Eigen::Vector3d& sigma) { return sigma.minCoeff() > 0.0 && sigma.allFinite(); }

const EstimatorConfig& validated(const EstimatorConfig& c) {
  c.validate();
  return c;
}

}  // namespace

Ekf::Ekf(const model::VehicleParams& vehicle, const EstimatorConfig& config)
    : cfg_(validated(config)), process_(vehicle, cfg_) {
  init_covariances();
}

Ekf::Ekf(const EstimatorConfig& config) : cfg_(validated(config)), process_(cfg_) { init_covariances(); }

void Ekf::init_covariances() {
  auto set = [&](int i, int n, double sigma) {
    for (int k = 0; k < n; ++k) var_max_[static_cast<std::size_t>(i + k)] = sigma * sigma;
  };
  set(kIdxP, 3, cfg_.max_position_sigma);
  set(kIdxTh, 3, cfg_.max_attitude_sigma);
  set(kIdxV, 3, cfg_.max_velocity_sigma);
  set(kIdxBg, 3, cfg_.max_gyro_bias_sigma);
  set(kIdxBa, 3, cfg_.max_accel_bias_sigma);
  set(kIdxC, 2, cfg_.max_current_sigma);
  set(kIdxMb, 1, cfg_.max_buoyancy_sigma);
  reset();
}

void Ekf::reset() {
  initialised_ = false;
  x_ = NavState{};
  P_.setIdentity();
  t_ = 0;
  gyro_held_.setZero();
  accel_held_.setZero();
  accel_held_valid_ = false;
  J_valid_ = false;
  clear_buffers();
  monitors_ = {};
  act_ = {};
  act_held_ = {};
  last_motion_utime_ = 0;
  act_utime_ = 0;
  have_act_ = false;
  resting_ = false;
  rest_from_ = rest_to_ = -1;
  stall_since_ = -1;
  diverged_since_ = -1;
  have_imu_ = have_mag_ = have_pressure_ = have_gps_ = have_attitude_ = false;
  est_ = Estimate{};
  est_.n_states = kN;
  health_ = EstimatorHealth{};
}

ProcessInput Ekf::input(const ActuatorSnapshot& a) const {
  ProcessInput u;
  u.gyro = gyro_held_;
  u.gyro_ok = !monitors_[idx(EstimatorSensor::kGyro)].faulty() && have_imu_;
  u.r_p1 = a.r_p1;
  u.r_p1_dot = a.r_p1_dot;
  u.m_b = a.m_b;
  u.delta_r = a.delta_r;
  u.maneuvering = t_ - last_motion_utime_ < to_us(cfg_.maneuver_hold);
  if (cfg_.stall_inertial && accel_held_valid_ && !process_.kinematic() && x_.p.z() >= cfg_.surface_depth) {
    const Monitor& am = monitors_[idx(EstimatorSensor::kAccel)];
    const bool accel_ok = !am.faulty() && !am.frozen && !am.stopped;
    const bool plausible = process_.inertial_acceleration(x_, accel_held_).norm() <= cfg_.inertial_max_accel;
    const bool fresh = stall_since_ >= 0 && t_ - stall_since_ <= to_us(cfg_.inertial_max_time);
    u.inertial = accel_ok && plausible && fresh && process_.stalled(x_);
    u.specific_force = accel_held_;
  }
  return u;
}

void Ekf::check_frozen(Monitor& m, const Eigen::Vector3d& v) {
  const bool same = m.have_last && v.x() == m.last[0] && v.y() == m.last[1] && v.z() == m.last[2];
  m.last = {v.x(), v.y(), v.z()};
  m.have_last = true;
  if (same) {
    m.changes = 0;
    if (++m.repeats + 1 >= cfg_.frozen_repeats) m.frozen = true;
  } else {
    m.repeats = 0;
    if (m.frozen && ++m.changes >= cfg_.passes_for_recovery) m.frozen = false;
  }
}

void Ekf::ingest(const EstimatorInput& in) {
  if (in.floating_at_rest && !resting_) {
    rest_from_ = in.utime;
    rest_to_ = -1;
  } else if (!in.floating_at_rest && resting_) {
    rest_to_ = in.utime;
  }
  resting_ = in.floating_at_rest;
  const ActuatorMeasurement& am = in.actuators;
  if (am.valid && (!have_act_ || am.utime != act_utime_)) {
    ActuatorSnapshot a;
    a.r_p1 = am.r_p1;
    a.m_b = am.m_b;
    a.delta_r = am.delta_r;
    a.moving = true;
    if (have_act_ && am.utime > act_utime_) {
      const double dt = (am.utime - act_utime_) * 1e-6;
      a.r_p1_dot = (am.r_p1 - act_.r_p1) / dt;
      a.moving = std::abs(a.r_p1_dot) > cfg_.still_moving_mass_rate ||
                 std::abs(am.m_b - act_.m_b) / dt > cfg_.still_ballast_rate;
    }
    act_ = a;
    act_utime_ = am.utime;
    have_act_ = true;
  }
  if (in.imu_new && admit(in.imu.valid, in.imu.utime)) {
    const ImuMeasurement& m = in.imu;
    check_frozen(mon(EstimatorSensor::kGyro), m.angular_rate);
    check_frozen(mon(EstimatorSensor::kAccel), m.specific_force);
    if (m.mag_fresh) check_frozen(mon(EstimatorSensor::kMag), m.magnetic_field);
    mon(EstimatorSensor::kGyro).last_utime = m.utime;
    mon(EstimatorSensor::kAccel).last_utime = m.utime;
    if (m.mag_fresh) mon(EstimatorSensor::kMag).last_utime = m.utime;
    keep(imu_, ImuEntry{m, act_});
    if (!have_imu_ || m.utime >= first_imu_.utime) first_imu_ = m;
    have_imu_ = true;
    if (m.mag_fresh) {
      first_mag_ = m.magnetic_field;
      have_mag_ = true;
    }
  }
  if (in.pressure_new && admit(in.pressure.valid && std::isfinite(in.pressure.pressure), in.pressure.utime)) {
    const PressureMeasurement& m = in.pressure;
    Monitor& pm = mon(EstimatorSensor::kPressure);
    check_frozen(pm, Eigen::Vector3d(m.pressure, 0.0, 0.0));
    pm.last_utime = m.utime;
    keep(pressure_, PressureEntry{m, act_});
    first_pressure_ = m;
    have_pressure_ = true;
  }
  if (in.gps_new && admit(in.gps.valid && in.gps.north_east.allFinite(), in.gps.utime)) {
    const GpsMeasurement& m = in.gps;
    mon(EstimatorSensor::kGps).last_utime = m.utime;
    keep(gps_, GpsEntry{m, act_});
    first_gps_ = m;
    have_gps_ = true;
  }
  const AttitudeMeasurement& att = in.attitude;
  if (in.attitude_new && admit(att.valid && att.euler.allFinite() && valid_sigma(att.sigma), att.utime)) {
    Monitor& atm = mon(EstimatorSensor::kAttitude);
    check_frozen(atm, att.euler);
    atm.last_utime = att.utime;
    keep(attitude_, AttitudeEntry{att});
    first_attitude_ = att;
    have_attitude_ = true;
  }
  const WaterVelocityMeasurement& wv = in.water_velocity;
  if (in.water_velocity_new && admit(wv.valid && wv.v_body.allFinite() && valid_sigma(wv.sigma), wv.utime)) {
    mon(EstimatorSensor::kWaterVelocity).last_utime = wv.utime;
    keep(water_velocity_, WaterVelocityEntry{wv});
  }
}

bool Ekf::admit(bool valid, std::int64_t utime) {
  if (!valid) {
    ++health_.invalid_samples;
    return false;
  }
  if (initialised_ && utime <= t_) {
    ++health_.late_samples;  // never fused as if it were new
    return false;
  }
  return true;
}

void Ekf::try_initialise() {
  // From the IMU (tilt from gravity, heading from the magnetometer) or, without one, from an
  // attitude measurement.
  const bool from_imu = have_imu_ && have_mag_;
  if (!((from_imu || have_attitude_) && have_pressure_)) return;
  double phi = 0.0, theta = 0.0, psi = 0.0;
  std::int64_t t0 = 0;
  if (from_imu) {
    const Eigen::Vector3d f = first_imu_.specific_force;
    if (!(f.norm() > 0.5 * cfg_.gravity)) return;
    // Tilt from gravity: f = -g R^T e3 at rest.
    phi = std::atan2(-f.y(), -f.z());
    theta = std::atan2(f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
    const Eigen::Quaterniond tilt = model::quaternion_from_euler(phi, theta, 0.0);
    const Eigen::Vector3d b = cfg_.soft_iron * (first_mag_ - cfg_.hard_iron);
    psi = heading_from_field(b, tilt, cfg_.declination);
    t0 = first_imu_.utime;
  } else {
    phi = first_attitude_.euler.x();
    theta = first_attitude_.euler.y();
    psi = first_attitude_.euler.z();
    t0 = first_attitude_.utime;
  }
  x_ = NavState{};
  x_.q = model::quaternion_from_euler(phi, theta, psi);
  x_.p.z() = cfg_.depth_from_pressure(first_pressure_.pressure);
  if (have_gps_) x_.p.head<2>() = first_gps_.north_east;
  P_.setZero();
  auto var = [&](int i, int n, double s) {
    for (int k = 0; k < n; ++k) P_(i + k, i + k) = s * s;
  };
  const double s_ne = have_gps_ ? std::max(first_gps_.horizontal_accuracy, cfg_.gps_min_accuracy)
                                : cfg_.initial_position_sigma;
  var(kIdxP, 2, s_ne);
  var(kIdxP + 2, 1, cfg_.initial_depth_sigma);
  var(kIdxTh, 2, cfg_.initial_tilt_sigma);
  // Body-frame attitude error: the heading uncertainty is about NED z; R e_z-body ~ NED z only
  // when level, so spread it over the body axes by R^T e3.
  const Eigen::Vector3d k_b = down_in_body(x_.q);
  P_.block<3, 3>(kIdxTh, kIdxTh) +=
      (cfg_.initial_heading_sigma * cfg_.initial_heading_sigma) * (k_b * k_b.transpose());
  var(kIdxV, 3, cfg_.initial_velocity_sigma);
  var(kIdxBg, 3, cfg_.initial_gyro_bias_sigma);
  var(kIdxBa, 3, cfg_.initial_accel_bias_sigma);
  var(kIdxC, 2, cfg_.initial_current_sigma);
  var(kIdxMb, 1, cfg_.initial_buoyancy_sigma);
  t_ = t0;
  gyro_held_ = from_imu ? first_imu_.angular_rate : Eigen::Vector3d::Zero();
  act_held_ = act_;
  last_motion_utime_ = t_;
  J_valid_ = false;
  clear_buffers();
  initialised_ = true;
  clamp_covariance();
}

void Ekf::clamp_covariance() {
  for (int i = 0; i < kN; ++i)
    for (int j = i + 1; j < kN; ++j) P_(i, j) = P_(j, i) = 0.5 * (P_(i, j) + P_(j, i));
  const double vmin = cfg_.min_sigma * cfg_.min_sigma;
  for (int i = 0; i < kN; ++i) {
    const double v = P_(i, i);
    const double vmax = var_max_[static_cast<std::size_t>(i)];
    if (!(v >= vmin)) {
      P_(i, i) = vmin;  // adding to the diagonal keeps P positive semi-definite (also catches NaN)
    } else if (v > vmax) {
      const double s = std::sqrt(vmax / v);  // scale row and column: P stays PSD, variance = vmax
      P_.row(i) *= s;
      P_.col(i) *= s;
      health_.covariance_bound_exceeded = true;
      if ((i >= kIdxTh && i < kIdxTh + 3) || (i >= kIdxV && i < kIdxV + 3)) nav_at_clamp_ = true;
    }
  }
}

void Ekf::propagate_to(std::int64_t t_us) {
  const std::int64_t max_step = to_us(cfg_.max_step);
  // The actuators as of the last IMU sample fused (held like the gyro): what a sample that
  // arrived late sees is what it would have seen on time.
  const ProcessInput u = input(act_held_);
  while (t_ < t_us) {
    const std::int64_t step = std::min(max_step, t_us - t_);
    const double dt = static_cast<double>(step) * 1e-6;
    const Eigen::Vector3d vd = process_.v_dot(x_, u);
    if (!J_valid_ || J_inertial_ != u.inertial) {
      process_.jacobian(x_, u, vd, J_);
      J_valid_ = true;
      J_inertial_ = u.inertial;
    }
    Covariance F;
    process_.propagate(x_, u, dt, J_, vd, &F);
    P_ = F * P_ * F.transpose();
    process_.add_process_noise(P_, x_, u, dt);
    clamp_covariance();
    if (u.inertial) health_.inertial_time += dt;
    t_ += step;
  }
}

template <int M>
bool Ekf::fuse(EstimatorSensor s, const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, kN>& H,
               const Eigen::Matrix<double, M, 1>& r, double gate, int failures_for_fault, std::int64_t utime) {
  Monitor& m = mon(s);
  using MatM = Eigen::Matrix<double, M, M>;
  const Eigen::Matrix<double, kN, M> PHt = P_ * H.transpose();
  MatM S = H * PHt;
  S.diagonal() += r;
  double ratio = 0.0;
  for (int i = 0; i < M; ++i) {
    if (!(S(i, i) > 0.0) || !std::isfinite(y(i))) {
      ++health_.skipped_updates;
      return false;
    }
    ratio = std::max(ratio, y(i) * y(i) / (gate * gate * S(i, i)));
  }
  const double nis = y.dot(S.inverse() * y);
  health_.test_ratio[idx(s)] = ratio;
  health_.nis[idx(s)] = nis;
  // Running mean of NIS per degree of freedom; one sample counts at most gate^2 and weighs at most
  // 1/5 (a short burst of outliers does not mark the filter unhealthy, a NIS that stays high does).
  const double dt = m.nis_utime > 0 ? std::max(0.0, (utime - m.nis_utime) * 1e-6) : 0.0;
  const double alpha = std::min(0.2, dt / cfg_.nis_time_constant);
  m.nis_avg += alpha * (std::min(nis / M, gate * gate) - m.nis_avg);
  m.nis_utime = utime;

  const bool pass = ratio <= 1.0;
  if (m.gate_fault) {
    if (!pass) health_.rejected_bits |= bit(s);
    m.gate_passes = pass ? m.gate_passes + 1 : 0;
    if (m.gate_passes >= cfg_.passes_for_recovery) {
      m.gate_fault = false;
      m.gate_failures = 0;
    }
    return false;  // left out until consistent again
  }
  if (!pass) {
    health_.rejected_bits |= bit(s);
    if (++m.gate_failures >= failures_for_fault) {
      m.gate_fault = true;
      m.gate_passes = 0;
      m.gate_fault_since = utime;
    }
    return false;
  }
  m.gate_failures = 0;

  // Sequential scalar updates (R diagonal), each in Joseph form expanded for a scalar:
  //   P+ = (I - k h) P (I - k h)^T + k r k^T = P - k m^T - m k^T + s k k^T,  m = P h^T, s = h m + r.
  ErrorVector dx = ErrorVector::Zero();
  for (int i = 0; i < M; ++i) {
    const Eigen::Matrix<double, 1, kN> h = H.row(i);
    const ErrorVector mv = P_ * h.transpose();
    const double si = h.dot(mv) + r(i);
    if (!(si > 0.0)) {
      ++health_.skipped_updates;
      continue;
    }
    const ErrorVector k = mv / si;
    const double yi = y(i) - h.dot(dx);
    dx += k * yi;
    P_ += si * (k * k.transpose()) - k * mv.transpose() - mv * k.transpose();
  }
  x_ = inject(x_, dx);
  clamp_covariance();
  return true;
}

void Ekf::fuse_imu(const ImuEntry& e) {
  propagate_to(e.m.utime);
  if (x_.p.z() >= cfg_.surface_depth && process_.stalled(x_)) {
    if (stall_since_ < 0) stall_since_ = e.m.utime;
  } else {
    stall_since_ = -1;
  }
  act_held_ = e.a;
  if (e.a.moving) last_motion_utime_ = e.m.utime;
  const bool gyro_ok = !mon(EstimatorSensor::kGyro).faulty();
  if (gyro_ok) gyro_held_ = e.m.angular_rate;
  accel_held_ = e.m.specific_force;
  accel_held_valid_ = e.m.specific_force.allFinite();
  const ProcessInput u = input(e.a);
  const Eigen::Vector3d w = GliderProcess::omega(x_, u);
  const Eigen::Vector3d vd = process_.v_dot(x_, u);
  process_.jacobian(x_, u, vd, J_);
  J_valid_ = true;
  J_inertial_ = u.inertial;
  // In the inertial stall mode the accelerometer drives the velocity: fusing it as well would count it twice.
  if (!u.inertial && (!mon(EstimatorSensor::kAccel).faulty() || mon(EstimatorSensor::kAccel).gate_fault)) {
    if (!mon(EstimatorSensor::kAccel).frozen && !mon(EstimatorSensor::kAccel).stopped) {
      MeasJacobian<3> H;
      const Eigen::Vector3d h = accel_model(x_, w, vd, J_, process_.gravity(), &H);
      const Eigen::Vector3d y = e.m.specific_force - h;
      const double r = cfg_.accel_noise * cfg_.accel_noise;
      fuse<3>(EstimatorSensor::kAccel, y, H, Eigen::Vector3d::Constant(r), cfg_.accel_gate,
              cfg_.gate_failures_for_fault, e.m.utime);
    }
  }
  Monitor& mm = mon(EstimatorSensor::kMag);
  if (e.m.mag_fresh && !mm.frozen && !mm.stopped) {
    MeasJacobian<1> H;
    const double psi = heading_model(x_, &H);
    const Eigen::Vector3d b = cfg_.soft_iron * (e.m.magnetic_field - cfg_.hard_iron);
    const double meas = heading_from_field(b, x_.q, cfg_.declination);
    Eigen::Matrix<double, 1, 1> y, r;
    y(0) = wrap_pi(meas - psi);
    r(0) = cfg_.heading_noise * cfg_.heading_noise;
    fuse<1>(EstimatorSensor::kMag, y, H, r, cfg_.mag_gate, cfg_.gate_failures_for_fault, e.m.utime);
  }
}

void Ekf::fuse_pressure(const PressureEntry& e) {
  propagate_to(e.m.utime);
  const Monitor& pm = mon(EstimatorSensor::kPressure);
  if (pm.frozen || pm.stopped) return;
  MeasJacobian<1> H = MeasJacobian<1>::Zero();
  H(0, kIdxP + 2) = 1.0;
  Eigen::Matrix<double, 1, 1> y, r;
  y(0) = cfg_.depth_from_pressure(e.m.pressure) - x_.p.z();
  r(0) = cfg_.depth_noise * cfg_.depth_noise;
  fuse<1>(EstimatorSensor::kPressure, y, H, r, cfg_.depth_gate, cfg_.gate_failures_for_fault, e.m.utime);
  Monitor& m = mon(EstimatorSensor::kPressure);
  if (m.gate_fault && e.m.utime - m.gate_fault_since > to_us(cfg_.depth_reset_after)) {
    // The depth has failed its gate for long and the data are not frozen: reset the depth to it,
    // uncorrelated, and reopen the velocity and buoyancy (which carried the filter off).
    x_.p.z() += y(0);
    P_.row(kIdxP + 2).setZero();
    P_.col(kIdxP + 2).setZero();
    P_(kIdxP + 2, kIdxP + 2) = r(0);
    for (int k = 0; k < 3; ++k) P_(kIdxV + k, kIdxV + k) += cfg_.initial_velocity_sigma * cfg_.initial_velocity_sigma;
    P_(kIdxMb, kIdxMb) += cfg_.initial_buoyancy_sigma * cfg_.initial_buoyancy_sigma;
    m.gate_fault = false;
    m.gate_failures = 0;
    ++health_.depth_resets;
  }
}

void Ekf::fuse_gps(const GpsEntry& e) {
  propagate_to(e.m.utime);
  if (at_rest(e.m.utime)) fuse_rest();
  const double acc = std::max(e.m.horizontal_accuracy, cfg_.gps_min_accuracy);
  MeasJacobian<2> H = MeasJacobian<2>::Zero();
  H(0, kIdxP) = 1.0;
  H(1, kIdxP + 1) = 1.0;
  const Eigen::Vector2d y = e.m.north_east - x_.p.head<2>();
  const bool fused = fuse<2>(EstimatorSensor::kGps, y, H, Eigen::Vector2d::Constant(acc * acc), cfg_.gps_gate,
                             cfg_.gps_gate_failures_for_fault, e.m.utime);
  Monitor& g = mon(EstimatorSensor::kGps);
  if (g.gate_fault && g.gate_passes == 0 && e.m.utime - g.gate_fault_since > to_us(cfg_.gps_reset_after)) {
    // This fix fails too, as every one has since the GPS was declared faulty that long ago: a GPS
    // glitch is over by then, so the filter, not the receiver, is off (PX4 EKF2 resets to GPS the
    // same way). Position reset to the fix, uncorrelated; the current, which carried the position
    // off under water, reopened.
    x_.p.head<2>() = e.m.north_east;
    for (int k = 0; k < 2; ++k) {
      P_.row(kIdxP + k).setZero();
      P_.col(kIdxP + k).setZero();
      P_(kIdxP + k, kIdxP + k) = acc * acc;
      P_(kIdxC + k, kIdxC + k) += cfg_.initial_current_sigma * cfg_.initial_current_sigma;
    }
    g.gate_fault = false;
    g.gate_failures = 0;
    ++health_.position_resets;
  }
  if (fused && e.m.velocity_valid && e.m.velocity_ne.allFinite()) {
    MeasJacobian<2> Hv;
    const Eigen::Vector2d yv = e.m.velocity_ne - gps_velocity_model(x_, &Hv);
    const double rv = cfg_.gps_velocity_noise * cfg_.gps_velocity_noise;
    fuse<2>(EstimatorSensor::kGps, yv, Hv, Eigen::Vector2d::Constant(rv), cfg_.gps_gate,
            cfg_.gps_gate_failures_for_fault, e.m.utime);
  }
}

void Ekf::fuse_attitude(const AttitudeEntry& e) {
  propagate_to(e.m.utime);
  const Monitor& am = mon(EstimatorSensor::kAttitude);
  if (am.frozen || am.stopped) return;
  MeasJacobian<3> H;
  const Eigen::Vector3d h = euler_model(x_, &H);
  Eigen::Vector3d y = e.m.euler - h;
  for (int k = 0; k < 3; ++k) y(k) = wrap_pi(y(k));
  fuse<3>(EstimatorSensor::kAttitude, y, H, e.m.sigma.cwiseAbs2(), cfg_.attitude_gate, cfg_.gate_failures_for_fault,
          e.m.utime);
}

void Ekf::fuse_water_velocity(const WaterVelocityEntry& e) {
  propagate_to(e.m.utime);
  MeasJacobian<3> H;
  const Eigen::Vector3d y = e.m.v_body - water_velocity_model(x_, &H);
  fuse<3>(EstimatorSensor::kWaterVelocity, y, H, e.m.sigma.cwiseAbs2(), cfg_.water_velocity_gate,
          cfg_.gate_failures_for_fault, e.m.utime);
}

bool Ekf::at_rest(std::int64_t utime) const {
  // The flag comes with the tick, the fix at its sample time: a fix inside the span, and on the
  // surface by the filter's own depth.
  return rest_from_ >= 0 && utime >= rest_from_ && (rest_to_ < 0 || utime < rest_to_) &&
         x_.p.z() < cfg_.surface_depth;
}

void Ekf::fuse_rest() {
  // Floating at rest the hull moves with the water: a zero-velocity update through the water, with
  // each fix, so that the fix's velocity and the drift of its positions are the current. A
  // constraint, not a sensor: no monitor; left out where it disagrees with the estimate past the
  // GPS gate (the flag was wrong: the hull is being moved).
  const double r = cfg_.rest_velocity_noise * cfg_.rest_velocity_noise;
  for (int k = 0; k < 3; ++k) {
    const ErrorVector mv = P_.col(kIdxV + k);
    const double si = mv(kIdxV + k) + r;
    const double yi = -x_.v(k);
    if (!(si > 0.0) || yi * yi > cfg_.gps_gate * cfg_.gps_gate * si) continue;
    const ErrorVector kg = mv / si;
    x_ = inject(x_, kg * yi);
    P_ += si * (kg * kg.transpose()) - kg * mv.transpose() - mv * kg.transpose();
  }
  clamp_covariance();
}

void Ekf::clear_buffers() {
  imu_.clear();
  pressure_.clear();
  gps_.clear();
  attitude_.clear();
  water_velocity_.clear();
}

void Ekf::process_events(std::int64_t t_fusion) {
  for (;;) {
    // The oldest buffered sample not newer than the fusion time; ties: IMU, pressure, GPS, attitude, water velocity.
    std::int64_t best = t_fusion + 1;
    int which = -1;
    int id = 0;
    auto consider = [&](const auto& q) {
      if (q.size > 0 && q.front().m.utime < best) {
        best = q.front().m.utime;
        which = id;
      }
      ++id;
    };
    consider(imu_);
    consider(pressure_);
    consider(gps_);
    consider(attitude_);
    consider(water_velocity_);
    if (which < 0) break;
    // Copied out before the pop: the ring reuses the slot.
    auto take = [](auto& q) {
      const auto e = q.front();
      q.pop();
      return e;
    };
    switch (which) {
      case 0: fuse_imu(take(imu_)); break;
      case 1: fuse_pressure(take(pressure_)); break;
      case 2: fuse_gps(take(gps_)); break;
      case 3: fuse_attitude(take(attitude_)); break;
      default: fuse_water_velocity(take(water_velocity_)); break;
    }
  }
  // Without IMU samples (stopped) the filter still moves on, in steps of at least max_step.
  if (t_fusion - t_ > to_us(cfg_.max_step)) {
    act_held_ = act_;
    propagate_to(t_fusion);
  }
}

void Ekf::publish(std::int64_t t_us) {
  // Output prediction: the delayed state brought to the tick over the buffered gyro samples
  // (nominal state only; the model's v_dot taken once).
  NavState xo = x_;
  ProcessInput u = input(act_held_);
  const Eigen::Vector3d vd = process_.v_dot(x_, u);
  std::int64_t t = t_;
  const bool gyro_ok = u.gyro_ok;
  for (int i = 0; i < imu_.size; ++i) {
    const ImuEntry& e = imu_.at(i);
    if (e.m.utime > t_us) break;
    if (e.m.utime > t) {
      process_.propagate(xo, u, (e.m.utime - t) * 1e-6, J_, vd, nullptr);
      t = e.m.utime;
    }
    if (gyro_ok) u.gyro = e.m.angular_rate;
  }
  if (t_us > t) process_.propagate(xo, u, (t_us - t) * 1e-6, J_, vd, nullptr);
  if (!all_finite(xo)) xo = x_;  // v_dot non-finite here (Ekf::step): the delayed state as it is

  est_.utime = t_us;
  est_.initialised = initialised_;
  est_.position_ned = xo.p;
  est_.attitude = xo.q;
  est_.euler = model::euler_from_quaternion(xo.q);
  est_.velocity_body = xo.v;
  est_.omega_body = GliderProcess::omega(xo, u);
  est_.current_ne = xo.c;
  est_.depth_rate = xo.q.toRotationMatrix().row(2).dot(xo.v);
  est_.buoyancy_offset = xo.mb;
  est_.n_states = kN;
  for (int i = 0; i < kN; ++i) est_.covariance_diagonal[static_cast<std::size_t>(i)] = P_(i, i);
}

void Ekf::step(const EstimatorInput& in) {
  health_.rejected_bits = 0;
  health_.covariance_bound_exceeded = false;
  nav_at_clamp_ = false;
  ingest(in);
  if (!initialised_) {
    try_initialise();
    if (!initialised_) {
      est_.utime = in.utime;
      health_.healthy = false;
      return;
    }
  }
  // Stopped sensors.
  Monitor& g = mon(EstimatorSensor::kGyro);
  Monitor& a = mon(EstimatorSensor::kAccel);
  g.stopped = a.stopped = (in.utime - g.last_utime) > to_us(cfg_.imu_timeout);
  Monitor& p = mon(EstimatorSensor::kPressure);
  p.stopped = (in.utime - p.last_utime) > to_us(cfg_.pressure_timeout);

  // The last finite state, for a step that comes out non-finite (a diverged state grows until it
  // overflows, and the model's v_dot there is inf - inf): the estimate published is never NaN, and the health says so. The
  // state is held over the step, not re-flown: the filter time moves on (re-flying from the old
  // time would make every later step longer than the one before).
  const NavState x0 = x_;
  const Covariance P0 = P_;
  process_events(in.utime - to_us(cfg_.fusion_horizon));
  const bool finite = all_finite(x_) && P_.allFinite();
  if (!finite) {
    x_ = x0;
    P_ = P0;
    J_valid_ = false;
    ++health_.numeric_failures;
  }
  publish(in.utime);

  health_.fault_bits = 0;
  bool nis_high = false;
  for (int s = 0; s < kSensors; ++s) {
    const Monitor& m = monitors_[static_cast<std::size_t>(s)];
    if (m.faulty()) health_.fault_bits |= 1u << s;
    else if (m.nis_avg > cfg_.nis_high_ratio) nis_high = true;
  }
  health_.nis_high = nis_high;
  health_.healthy = initialised_ && finite && !health_.covariance_bound_exceeded && !nis_high;

  // A filter gone wrong stays wrong: a step undone as non-finite, or the attitude or velocity
  // variance at its clamp while the gyro and accelerometer are in (they observe both at all
  // times; without an IMU, as in a log replay, a long gap in the attitude samples reaches the
  // clamp honestly). The supervisor brings the vehicle up on its pressure sensor, and afloat, with
  // a fix of the last seconds (or none ever: a tank), the filter starts again from its newest
  // samples as at switch-on. Its counts are kept; its current, learnt again at the surface, is lost.
  const bool imu_in = !mon(EstimatorSensor::kGyro).faulty() && !mon(EstimatorSensor::kAccel).faulty();
  const bool diverged = !finite || (nav_at_clamp_ && imu_in);
  if (!diverged) {
    diverged_since_ = -1;
  } else if (diverged_since_ < 0) {
    diverged_since_ = in.utime;
  }
  const bool afloat = have_pressure_ && cfg_.depth_from_pressure(first_pressure_.pressure) < cfg_.surface_depth;
  const bool fix_fresh = !have_gps_ || in.utime - first_gps_.utime <= to_us(cfg_.reinit_fix_age);
  if (diverged_since_ >= 0 && in.utime - diverged_since_ > to_us(cfg_.reinit_after) && afloat && fix_fresh) {
    initialised_ = false;  // if the newest samples cannot start it now, the next steps try again
    try_initialise();
    diverged_since_ = -1;
    ++health_.reinitialisations;
  }
}

}  // namespace glider::estimator
