#include "controller/autopilot.h"

#include <algorithm>
#include <cmath>

namespace glider::controller {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// Fixes further apart than this do not count as GPS time between them (the fix was lost).
constexpr std::int64_t kMaxFixGapUs = 5000000;

double seconds(std::int64_t us) { return static_cast<double>(us) * 1e-6; }

// Glide path angle through the water (rad, < 0 descending) and horizontal speed (m/s) from the
// estimate: v_NED = R(phi, theta, psi) v_body.
void glide_of(const NavState& nav, double& xi, double& horizontal) {
  const double ph = nav.euler.x(), th = nav.euler.y(), ps = nav.euler.z();
  const double cph = std::cos(ph), sph = std::sin(ph), cth = std::cos(th), sth = std::sin(th);
  const double cps = std::cos(ps), sps = std::sin(ps);
  const Eigen::Vector3d& v = nav.velocity_body;
  const double vn = cth * cps * v.x() + (sph * sth * cps - cph * sps) * v.y() + (cph * sth * cps + sph * sps) * v.z();
  const double ve = cth * sps * v.x() + (sph * sth * sps + cph * cps) * v.y() + (cph * sth * sps - sph * cps) * v.z();
  const double vd = -sth * v.x() + sph * cth * v.y() + cph * cth * v.z();
  horizontal = std::hypot(vn, ve);
  xi = std::atan2(-vd, horizontal);
}

}  // namespace

Autopilot::Autopilot(const model::VehicleParams& vehicle, const Mission& mission)
    : vehicle_(vehicle),
      mission_(mission),
      supervisor_(vehicle_, mission_),
      pitch_dive_(vehicle_),
      pitch_climb_(vehicle_),
      heading_(vehicle_),
      planner_(vehicle_) {
  reset_flight();
}

void Autopilot::load_mission(const Mission& m) {
  mission_ = m;
  supervisor_.set_mission(mission_);
  if (mode_ != MissionMode::kAbort) mode_ = MissionMode::kIdle;
  started_once_ = false;
  reset_flight();
}

void Autopilot::reset_flight() {
  leg_ = 0;
  yo_in_leg_ = 0;
  yos_ = 0;
  waypoint_ = 0;
  waypoints_done_ = false;
  turning_ = false;
  buoyancy_bias_ = 0.0;
  glide_trim_[0] = glide_trim_[1] = 0.0;
  speed_sum_ = 0.0;
  speed_n_ = 0;
  surface_arrival_utime_ = -1;
  gps_fix_seen_ = false;
  first_dive_wait_ = false;
  gps_time_ = 0.0;
  last_fix_utime_ = -1;
  pitch_dive_.reset();
  pitch_climb_.reset();
  heading_.reset();
  planner_.reset();
  m_b_cmd_ = vehicle_.pump.m_b_min;
}

bool Autopilot::ready_to_dive(const ControllerInput& in) const {
  const VehicleStatus& v = in.status;
  const ActuatorsFeedback& a = in.actuators;
  // No dive without a depth of its own (the supervisor's depth limit reads the pressure sensor,
  // not the estimate), an IMU, the pump and the moving mass, a dry hull and a battery above the
  // mission's limit.
  return in.nav.valid && in.nav.healthy && !v.imu_stale && !v.imu_faulty && !v.pressure_stale &&
         !v.pressure_faulty && v.depth_measured_valid && a.moving_mass.ok && a.ballast_pump.ok && !v.leak &&
         v.battery_valid && v.battery_voltage > mission_.abort.min_battery_voltage && !v.watchdog_abort;
}

void Autopilot::start(std::int64_t utime) {
  reset_flight();
  started_once_ = true;
  start_utime_ = utime;
  leg_start_utime_ = utime;
  counters_.pump_volume_moved = counters_.moving_mass_travel = counters_.rudder_travel = 0.0;
}

void Autopilot::begin(const ControllerInput& in) {
  if (mission_.surfacing.first_dive_gps_time <= 0.0) {
    enter_descend(in);
    return;
  }
  enter_surface();
  first_dive_wait_ = true;
}

void Autopilot::first_dive_wait(const ControllerInput& in) {
  if (in.status.gps_fix) {
    if (last_fix_utime_ >= 0 && in.utime > last_fix_utime_ && in.utime - last_fix_utime_ <= kMaxFixGapUs)
      gps_time_ += seconds(in.utime - last_fix_utime_);
    last_fix_utime_ = in.utime;
  }
  const Surfacing& s = mission_.surfacing;
  // Without a fix the vehicle still goes, after the fix timeout on top of the GPS time (as a
  // surfacing gives up waiting for its fix).
  const bool enough = gps_time_ >= s.first_dive_gps_time ||
                      seconds(in.utime - surface_arrival_utime_) >= s.gps_fix_timeout + s.first_dive_gps_time;
  if (enough && ready_to_dive(in)) {
    first_dive_wait_ = false;
    enter_descend(in);
  }
}

double Autopilot::ballast_for(const GlideSetpoint& g, double density) const {
  const model::VehicleParams& p = vehicle_;
  const double s = (density > 0.0 && std::isfinite(density) ? density : p.nominal_density) / p.nominal_density;
  // m0 = m_h + m_bar + m_w + m_b - s m  (steady_glide.h), solved for m_b.
  const double m_b = g.m0 - (p.m_h + p.m_bar + p.m_w - s * p.displaced_mass) + buoyancy_bias_;
  return std::clamp(m_b, p.pump.m_b_min, p.pump.m_b_max);
}

void Autopilot::enter_descend(const ControllerInput& in) {
  const Leg& leg = mission_.legs[static_cast<std::size_t>(leg_)];
  mode_ = MissionMode::kDescend;
  phase_start_utime_ = in.utime;
  speed_sum_ = 0.0;
  speed_n_ = 0;
  m_b_cmd_ = ballast_for(leg.dive, in.nav.water_density);
}

void Autopilot::enter_climb(const ControllerInput& in) {
  const Leg& leg = mission_.legs[static_cast<std::size_t>(leg_)];
  mode_ = MissionMode::kClimb;
  phase_start_utime_ = in.utime;
  speed_sum_ = 0.0;
  speed_n_ = 0;
  m_b_cmd_ = ballast_for(leg.climb, in.nav.water_density);
}

void Autopilot::enter_surface() {
  mode_ = MissionMode::kSurface;
  surface_arrival_utime_ = -1;
  gps_fix_seen_ = false;
  turning_ = false;
  m_b_cmd_ = vehicle_.pump.m_b_min;
}

bool Autopilot::leg_done(std::int64_t utime) const {
  const Leg& leg = mission_.legs[static_cast<std::size_t>(leg_)];
  if (leg.yos > 0 && yo_in_leg_ >= leg.yos) return true;
  if (leg.duration > 0.0 && seconds(utime - leg_start_utime_) >= leg.duration) return true;
  if (!leg.waypoints.empty() && waypoints_done_) return true;
  return false;
}

void Autopilot::next_leg(const ControllerInput& in) {
  ++leg_;
  leg_start_utime_ = in.utime;
  if (leg_ >= static_cast<int>(mission_.legs.size())) {
    leg_ = static_cast<int>(mission_.legs.size()) - 1;
    mode_ = MissionMode::kComplete;
    m_b_cmd_ = vehicle_.pump.m_b_min;
    return;
  }
  yo_in_leg_ = 0;
  waypoint_ = 0;
  waypoints_done_ = false;
  enter_descend(in);
}

double Autopilot::heading_target(const ControllerInput& in, double horizontal) {
  const Leg& leg = mission_.legs[static_cast<std::size_t>(leg_)];
  if (leg.has_heading) return leg.heading;
  if (leg.waypoints.empty()) return in.nav.euler.z();
  const Eigen::Vector2d pos = in.nav.position_ned.head<2>();
  // The last waypoint before a surfacing is given up early enough to surface at it.
  const bool surfacing_next = leg.surface_after || leg_ + 1 >= static_cast<int>(mission_.legs.size());
  const double surface_run = std::max(in.nav.position_ned.z(), 0.0) / std::tan(mission_.surfacing_glide_angle);
  auto radius = [&](int k) {
    return k + 1 == static_cast<int>(leg.waypoints.size()) && surfacing_next
               ? std::max(mission_.waypoint_radius, surface_run)
               : mission_.waypoint_radius;
  };
  while (!waypoints_done_ &&
         (leg.waypoints[static_cast<std::size_t>(waypoint_)].north_east - pos).norm() < radius(waypoint_)) {
    if (waypoint_ + 1 < static_cast<int>(leg.waypoints.size())) {
      ++waypoint_;
    } else {
      waypoints_done_ = true;
    }
  }
  if (waypoints_done_) return last_heading_target_;
  const Eigen::Vector2d d = leg.waypoints[static_cast<std::size_t>(waypoint_)].north_east - pos;
  const double bearing = std::atan2(d.y(), d.x());
  double psi_d = bearing;
  if (mission_.current_correction && horizontal > 0.05) {
    // Ground velocity U (cos psi, sin psi) + c along the bearing: U sin(psi - beta) + c . n = 0.
    const double c_perp = -std::sin(bearing) * in.nav.current_ne.x() + std::cos(bearing) * in.nav.current_ne.y();
    psi_d = bearing - std::asin(std::clamp(c_perp / horizontal, -0.9, 0.9));
  }
  last_heading_target_ = wrap_pi(psi_d);
  return last_heading_target_;
}

void Autopilot::count_energy(const ActuatorsFeedback& fb) {
  auto moved = [](const ActuatorFeedback& now, const ActuatorFeedback& before) {
    const double d = now.position - before.position;
    return now.valid && before.valid && std::isfinite(d) ? std::abs(d) : 0.0;
  };
  if (have_fb_) {
    counters_.pump_volume_moved += moved(fb.ballast_pump, last_fb_.ballast_pump);
    counters_.moving_mass_travel += moved(fb.moving_mass, last_fb_.moving_mass);
    counters_.rudder_travel += moved(fb.rudder, last_fb_.rudder);
  }
  last_fb_ = fb;
  have_fb_ = true;
}

bool Autopilot::fly(const ControllerInput& in, double dt, ControllerOutput& out) {
  const Leg& leg = mission_.legs[static_cast<std::size_t>(leg_)];
  const NavState& nav = in.nav;
  const double z = nav.position_ned.z();
  // Non-finite estimates are taken as "no information" (the supervisor deals with a bad estimator).
  const double w = std::isfinite(nav.depth_rate) ? nav.depth_rate : 0.0;
  const double theta = nav.euler.y();
  double xi = 0.0, horizontal = 0.0;
  glide_of(nav, xi, horizontal);
  const bool glide_known = std::isfinite(xi) && std::isfinite(horizontal);
  if (!glide_known) horizontal = 0.0;
  if (!leg.waypoints.empty()) {
    (void)heading_target(in, horizontal);
    if (waypoints_done_) {
      // The last waypoint reached: surface here (or go on with the next leg), not a yo further on.
      turning_ = false;
      if (leg.surface_after || leg_ + 1 >= static_cast<int>(mission_.legs.size())) {
        enter_surface();
        return true;
      }
      next_leg(in);
      return false;  // fly the new leg
    }
  }
  const double m_b_now = in.actuators.ballast_pump.valid && std::isfinite(in.actuators.ballast_pump.position)
                             ? in.actuators.ballast_pump.position
                             : m_b_cmd_;
  GlideSetpoint neutral = leg.dive;
  neutral.m0 = 0.0;
  const double m_b_neutral = ballast_for(neutral, nav.water_density);
  const bool descending = mode_ == MissionMode::kDescend;
  const GlideSetpoint& g = descending ? leg.dive : leg.climb;
  MissionStatus& st = out.mission;

  // End of a turn: the vertical speed has reversed to half its steady value.
  if (turning_) {
    extreme_depth_ = descending ? std::min(extreme_depth_, z) : std::max(extreme_depth_, z);
    if ((descending && w > 0.5 * g.vertical_speed) || (!descending && w < 0.5 * g.vertical_speed)) {
      turning_ = false;
      planner_.learn(!descending, predicted_overshoot_, std::abs(extreme_depth_ - switch_depth_));
    }
  }
  const bool settled = !turning_ && seconds(in.utime - phase_start_utime_) > kGlideSettleTime;
  const double speed = nav.velocity_body.norm();
  if (settled && glide_known && std::isfinite(speed)) {
    speed_sum_ += speed;
    ++speed_n_;
    double& trim = glide_trim_[descending ? 0 : 1];
    trim = std::clamp(trim + (g.xi - xi) * dt / 200.0, -5.0 * kDeg, 5.0 * kDeg);
  }

  // Inflections, anticipated with the pump's depth-dependent rate.
  if (!turning_) {
    if (descending) {
      const double over = planner_.overshoot(true, z, std::max(w, 0.0), m_b_now, m_b_neutral);
      const bool at_bottom = z + over >= leg.dive_depth ||
                             (leg.dive_altitude > 0.0 && nav.altitude >= 0.0 && nav.altitude - over <= leg.dive_altitude);
      if (at_bottom) {
        if (speed_n_ > 0) {
          // Seaglider-style buoyancy trim from the speed: V^2 ~ m0 at a fixed glide angle.
          const double v_mean = speed_sum_ / speed_n_;
          const double m0_est = g.m0 * (v_mean * v_mean) / (g.V * g.V);
          const double span = vehicle_.pump.m_b_max - vehicle_.pump.m_b_min;
          buoyancy_bias_ = std::clamp(buoyancy_bias_ - 0.5 * (m0_est - g.m0), -0.1 * span, 0.1 * span);
        }
        turning_ = true;
        switch_depth_ = z;
        extreme_depth_ = z;
        predicted_overshoot_ = over;
        enter_climb(in);
      }
    } else {
      const double over = planner_.overshoot(false, z, std::max(-w, 0.0), m_b_now, m_b_neutral);
      if (z - over <= leg.climb_depth) {
        ++yo_in_leg_;
        ++yos_;
        const bool done = leg_done(in.utime);
        if (done && (leg.surface_after || leg_ + 1 >= static_cast<int>(mission_.legs.size()))) {
          enter_surface();
        } else {
          turning_ = true;
          switch_depth_ = z;
          extreme_depth_ = z;
          predicted_overshoot_ = over;
          if (done) {
            next_leg(in);
          } else {
            enter_descend(in);
          }
        }
      }
    }
  }
  if (mode_ != MissionMode::kDescend && mode_ != MissionMode::kClimb) return true;  // surfacing

  const Leg& lg = mission_.legs[static_cast<std::size_t>(leg_)];
  const bool dive = mode_ == MissionMode::kDescend;
  const GlideSetpoint& gs = dive ? lg.dive : lg.climb;
  PitchControl& pc = dive ? pitch_dive_ : pitch_climb_;
  const double theta_d = gs.theta + glide_trim_[dive ? 0 : 1];
  // Feed-forward alone (plus the integral learnt) until the glide has settled after a turn: the
  // pitch is still swinging onto the new glide and feedback would only move the mass twice.
  const bool settled_now = !turning_ && seconds(in.utime - phase_start_utime_) > kGlideSettleTime;
  out.setpoints.r_p1 = settled_now ? pc.step(gs, theta_d, theta, dt, true) : pc.step(gs, theta, theta, dt, false);
  out.setpoints.m_b = m_b_cmd_;

  const double psi_d = heading_target(in, horizontal);
  const double phi = nav.euler.x();
  const double psi_dot =
      (nav.omega_body.y() * std::sin(phi) + nav.omega_body.z() * std::cos(phi)) / std::max(std::cos(theta), 0.1);
  const bool steady_dive = dive && theta < -5.0 * kDeg && w > 0.02;
  const bool steady_climb = !dive && theta > 5.0 * kDeg && w < -0.02;
  const bool steer = (lg.has_heading || !lg.waypoints.empty()) && !turning_ && (steady_dive || steady_climb);
  out.setpoints.delta_r = steer ? heading_.step(psi_d, nav.euler.z(), psi_dot, gs.turn_rate_per_rudder, dt)
                                : heading_.hold(dt);
  st.target_depth = dive ? lg.dive_depth : lg.climb_depth;
  st.target_pitch = theta_d;
  st.target_heading = psi_d;
  st.target_glide_angle = gs.xi;
  return true;
}

ControllerOutput Autopilot::step(const ControllerInput& in) {
  ControllerOutput out;
  double dt = have_last_ ? seconds(in.utime - last_utime_) : 0.0;
  if (!(dt >= 0.0) || dt > 10.0) dt = 0.0;  // time going back or a long gap: no integration
  last_utime_ = in.utime;
  have_last_ = true;
  count_energy(in.actuators);

  const bool running = mode_ == MissionMode::kDescend || mode_ == MissionMode::kClimb || mode_ == MissionMode::kSurface;
  SupervisorContext ctx;
  ctx.mission_running = running;
  ctx.should_move = mode_ == MissionMode::kDescend || mode_ == MissionMode::kClimb ||
                    (mode_ == MissionMode::kSurface && surface_arrival_utime_ < 0);
  ctx.mission_start_utime = start_utime_;
  supervisor_.step(in, ctx, out);

  if (supervisor_.aborted()) {
    mode_ = MissionMode::kAbort;
  } else if (mode_ == MissionMode::kAbort) {
    mode_ = MissionMode::kIdle;  // cleared: wait for a new start
    reset_flight();
  } else if (mode_ == MissionMode::kIdle && !mission_.legs.empty() &&
             (in.command.kind == OperatorCommandKind::kStartMission || (mission_.autostart && !started_once_)) &&
             ready_to_dive(in)) {
    // An autostart waits for readiness; an operator's start while not ready is not taken (the
    // vehicle stays at the surface, where the operator sees why in GLIDER_HEALTH).
    start(in.utime);
    begin(in);
  }

  const model::VehicleParams& p = vehicle_;
  MissionStatus& st = out.mission;
  switch (mode_) {
    case MissionMode::kAbort:
      out.setpoints = supervisor_.abort_setpoints(in.actuators);
      heading_.reset();
      break;
    case MissionMode::kDescend:
    case MissionMode::kClimb:
      for (std::size_t i = 0; i <= mission_.legs.size() && !fly(in, dt, out); ++i) {
      }
      if (mode_ == MissionMode::kDescend || mode_ == MissionMode::kClimb) break;
      [[fallthrough]];
    case MissionMode::kSurface:
    case MissionMode::kComplete:
    case MissionMode::kIdle:
      // Surface trim: full buoyancy, nose up, rudder centred.
      out.setpoints.m_b = p.pump.m_b_min;
      out.setpoints.r_p1 = p.moving_mass.r_p1_min;
      out.setpoints.delta_r = heading_.hold(dt);
      st.target_depth = 0.0;
      if (mode_ == MissionMode::kSurface) {
        const bool at_surface = in.nav.position_ned.z() < mission_.surfacing.depth;
        if (at_surface && surface_arrival_utime_ < 0) surface_arrival_utime_ = in.utime;
        if (surface_arrival_utime_ >= 0 && first_dive_wait_) {
          st.at_surface = true;
          first_dive_wait(in);
        } else if (surface_arrival_utime_ >= 0) {
          st.at_surface = true;
          gps_fix_seen_ = gps_fix_seen_ || in.status.gps_fix;
          const double there = seconds(in.utime - surface_arrival_utime_);
          if ((gps_fix_seen_ || there >= mission_.surfacing.gps_fix_timeout) && there >= mission_.surfacing.interval)
            next_leg(in);
        }
      }
      break;
  }
  st.mode = mode_;
  st.leg = leg_;
  st.yo = yos_;
  st.waypoint = waypoint_;
  st.elapsed = started_once_ ? seconds(in.utime - start_utime_) : 0.0;
  st.first_dive_wait = first_dive_wait_ && mode_ == MissionMode::kSurface;
  st.pump_volume_moved = counters_.pump_volume_moved;
  st.moving_mass_travel = counters_.moving_mass_travel;
  st.rudder_travel = counters_.rudder_travel;
  out.aborted = supervisor_.aborted();
  out.abort_reason = supervisor_.reason();
  return out;
}

}  // namespace glider::controller
