#include "tools/replay/real_replay.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "estimator/ekf.h"
#include "model/geodesy.h"
#include "model/identification/flight_log.h"

namespace glider::tools::realnav {
namespace {

namespace mi = glider::model::identification;
std::int64_t to_us(double t, double t0) { return static_cast<std::int64_t>(std::llround((t - t0) * 1e6)); }

}  // namespace

FlightSpeed load_flight_predictions(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  const mi::CsvTable t = mi::parse_csv(f, path);
  FlightSpeed s;
  s.time_s = t.at("time_s", path);
  s.U_mps = t.at("U_model_mps", path);
  s.alpha_rad = t.at("alpha_rad", path);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string at = path + ":" + std::to_string(t.lines[i]) + ": column ";
    if (!std::isfinite(s.time_s[i]) || (i > 0 && s.time_s[i] < s.time_s[i - 1]))
      throw std::runtime_error(at + "'time_s': empty or going back in time");
    if (std::isfinite(s.U_mps[i]) && (s.U_mps[i] < 0.0 || s.U_mps[i] > 5.0))
      throw std::runtime_error(at + "'U_model_mps': outside [0, 5] m/s");
    if (std::isfinite(s.alpha_rad[i]) && std::abs(s.alpha_rad[i]) > M_PI)
      throw std::runtime_error(at + "'alpha_rad': outside [-pi, pi] rad");
  }
  return s;
}

ReplayResult run_replay(const RealLog& log, const FlightSpeed& speed, const ReplayOptions& opt) {
  if (opt.config.process_model != estimator::ProcessModelKind::kKinematic)
    throw std::invalid_argument("replay: the estimator config must set process_model: kinematic");
  estimator::Ekf ekf(opt.config);
  ReplayResult res;
  const std::size_t n = log.rows();
  if (n == 0) return res;
  const double t0 = log.time_s.front();

  double t_start = -std::numeric_limits<double>::infinity();
  if (opt.start_at_first_dive) {
    double first_dive = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      if (log.depth_m[i] > opt.dive_depth_m) {
        first_dive = log.time_s[i];
        break;
      }
    for (const GpsFix& f : log.fixes)
      if (f.good && f.time_s < first_dive) t_start = f.time_s;
  }
  const GpsFix* first_good = nullptr;
  for (const GpsFix& f : log.fixes)
    if (f.good && f.time_s >= t_start) {
      first_good = &f;
      break;
    }
  if (first_good == nullptr) throw std::runtime_error(log.source + ": no good GPS fix");
  const model::GeoOrigin origin{first_good->lat_deg, first_good->lon_deg};
  auto ne = [&](double lat, double lon) { return model::geodetic_to_local(origin, lat, lon); };

  // Causal look-up of the flight model: the newest sample at or before t, at most max_speed_age_s old.
  auto speed_at = [&](double t, double& U, double& alpha) {
    const auto it = std::upper_bound(speed.time_s.begin(), speed.time_s.end(), t);
    if (it == speed.time_s.begin()) return false;
    const std::size_t k = static_cast<std::size_t>(it - speed.time_s.begin()) - 1;
    if (t - speed.time_s[k] > opt.max_speed_age_s) return false;
    U = speed.U_mps[k];
    alpha = speed.alpha_rad[k];
    return std::isfinite(U) && std::isfinite(alpha);
  };
  // The constant speed of the comparison DR.
  double U0 = opt.constant_speed_mps;
  if (!std::isfinite(U0)) {
    double sum = 0.0;
    int cnt = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double U = 0.0, a = 0.0;
      if (log.depth_m[i] > opt.dive_depth_m && speed_at(log.time_s[i], U, a)) {
        sum += U;
        ++cnt;
      }
    }
    U0 = cnt > 0 ? sum / cnt : 0.25;
  }
  res.constant_speed_mps = U0;

  std::size_t next_fix = 0;
  bool in_dive = false, dive_counts = false;
  double dive_start = 0.0, last_fix_time = first_good->time_s;
  Eigen::Vector2d last_fix_ne = Eigen::Vector2d::Zero(), cs_ne = Eigen::Vector2d::Zero();
  bool have_fix = false;
  double path_m = 0.0, last_step_t = NAN, last_row_t = NAN;
  double pitch_held = 0.0, heading_held = 0.0, surfaced_at = NAN;

  std::ofstream trace;
  if (!opt.trace_path.empty()) {
    trace.open(opt.trace_path);
    trace << "time_s,n_m,e_m,depth_m,u_mps,v_mps,w_mps,c_n_mps,c_e_mps,sigma_ne_m,sigma_c_mps,fault_bits\n";
  }
  auto after_step = [&](double t) {
    const estimator::Estimate& e = ekf.estimate();
    if (trace && e.initialised) {
      const auto& P = ekf.covariance();
      using estimator::kIdxC;
      using estimator::kIdxP;
      trace << std::fixed << t << "," << e.position_ned.x() << "," << e.position_ned.y() << "," << e.position_ned.z()
            << "," << e.velocity_body.x() << "," << e.velocity_body.y() << "," << e.velocity_body.z() << ","
            << e.current_ne.x() << "," << e.current_ne.y() << "," << std::sqrt(P(kIdxP, kIdxP) + P(kIdxP + 1, kIdxP + 1))
            << "," << std::sqrt(P(kIdxC, kIdxC) + P(kIdxC + 1, kIdxC + 1)) << "," << ekf.health().fault_bits << "\n";
    }
    const estimator::EstimatorHealth& h = ekf.health();
    res.fault_bits_seen |= h.fault_bits;
    res.rejected_bits_seen |= h.rejected_bits;
    res.skipped_updates = h.skipped_updates;
    if (e.initialised) {
      if (!e.position_ned.allFinite() || !e.velocity_body.allFinite()) res.all_finite = false;
      if (std::isfinite(last_step_t) && have_fix) {
        const Eigen::Vector3d v_ned = e.attitude * e.velocity_body;
        path_m += v_ned.head<2>().norm() * (t - last_step_t);
      }
    }
    last_step_t = t;
  };

  // A good fix, with the row of the same time if there is one (its attitude, depth, speed). The
  // estimate compared is taken 1 us before the fix, before the fix (or anything after it) is given.
  auto give_fix = [&](const GpsFix& f, estimator::EstimatorInput in) {
    const Eigen::Vector2d p = ne(f.lat_deg, f.lon_deg);
    const std::int64_t t_us = to_us(f.time_s, t0);
    const double t_before = f.time_s - 1e-6;
    if (t_before > last_step_t) {
      estimator::EstimatorInput before;
      before.utime = t_us - 1;
      ekf.step(before);
      after_step(t_before);
    }
    if (have_fix && dive_counts && ekf.estimate().initialised) {
      Surfacing s;
      s.dive_fix_time_s = last_fix_time;
      s.fix_time_s = f.time_s;
      s.time_under_s = f.time_s - last_fix_time;
      s.distance_through_water_m = path_m;
      s.distance_over_ground_m = (p - last_fix_ne).norm();
      s.fix_ne = p;
      s.ekf_ne = ekf.estimate().position_ned.head<2>();
      s.ekf_error_m = (s.ekf_ne - p).norm();
      const auto& P = ekf.covariance();
      s.ekf_sigma_m = std::sqrt(P(estimator::kIdxP, estimator::kIdxP) + P(estimator::kIdxP + 1, estimator::kIdxP + 1));
      s.current_before = ekf.estimate().current_ne;
      for (const DrSample& d : log.dead_reckoning) {
        if (d.time_s <= last_fix_time) continue;
        if (d.time_s >= f.time_s) break;
        s.dr_time_s = d.time_s;
        s.dr_error_m = (ne(d.lat_deg, d.lon_deg) - p).norm();
      }
      s.constant_speed_error_m = (cs_ne - p).norm();
      res.surfacings.push_back(s);
    }
    in.utime = t_us;
    in.gps_new = true;
    in.gps.utime = t_us;
    in.gps.north_east = p;
    in.gps.horizontal_accuracy = opt.gps_sigma_m;
    ekf.step(in);
    after_step(f.time_s);
    ++res.fixes_given;
    have_fix = true;
    dive_counts = false;
    last_fix_time = f.time_s;
    last_fix_ne = p;
    cs_ne = p;
    path_m = 0.0;
  };

  while (next_fix < log.fixes.size() && log.fixes[next_fix].time_s < t_start) ++next_fix;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = log.time_s[i];
    if (t < t_start) continue;
    if (t >= opt.stop_at_s) break;
    // Good fixes before this row.
    while (next_fix < log.fixes.size() && log.fixes[next_fix].time_s < t && log.fixes[next_fix].time_s < opt.stop_at_s) {
      if (log.fixes[next_fix].good) give_fix(log.fixes[next_fix], estimator::EstimatorInput{});
      ++next_fix;
    }
    ++res.rows;
    estimator::EstimatorInput in;
    in.utime = to_us(t, t0);
    const double depth = log.depth_m[i];
    const double gauge = std::isfinite(log.pressure_pa[i])
                             ? log.pressure_pa[i]
                             : depth * opt.config.density_at(0.0) * opt.config.gravity;
    if (std::isfinite(gauge)) {
      in.pressure_new = true;
      in.pressure.utime = in.utime;
      in.pressure.pressure = gauge + opt.config.surface_pressure;
    }
    const bool surface = !(depth > opt.surface_depth_m);
    if (std::isfinite(log.roll_rad[i]) && std::isfinite(log.pitch_rad[i]) && std::isfinite(log.heading_rad[i])) {
      in.attitude_new = true;
      in.attitude.utime = in.utime;
      in.attitude.euler = Eigen::Vector3d(log.roll_rad[i], log.pitch_rad[i], log.heading_rad[i]);
      in.attitude.sigma = opt.attitude_sigma;
      ++res.attitude_samples;
      pitch_held = log.pitch_rad[i];
      heading_held = log.heading_rad[i];
    }
    double U = 0.0, alpha = 0.0;
    // At the surface the flight model's speed (decaying to 0) is given only for the first
    // surface_speed_window_s: the glide stops there; after it the hull's drift through the water
    // (windage, the wind-driven surface layer) is unknown and the velocity walks free.
    if (!surface) surfaced_at = NAN;
    else if (!std::isfinite(surfaced_at)) surfaced_at = t;
    const bool give_speed = !surface || (opt.surface_water_velocity_sigma.allFinite() &&
                                         t - surfaced_at <= opt.surface_speed_window_s);
    if (give_speed && speed_at(t, U, alpha)) {
      // Body velocity through the water: U along the glide path, gamma = theta + alpha (flight
      // model's sign), so w_body = -U sin(alpha).
      in.water_velocity_new = true;
      in.water_velocity.utime = in.utime;
      in.water_velocity.v_body = Eigen::Vector3d(U * std::cos(alpha), 0.0, -U * std::sin(alpha));
      in.water_velocity.sigma = surface ? opt.surface_water_velocity_sigma : opt.water_velocity_sigma;
      ++res.water_velocity_samples;
    }
    // A good fix of this row's time goes with the row (after the estimate before it is taken).
    bool row_given = false;
    while (next_fix < log.fixes.size() && log.fixes[next_fix].time_s <= t && log.fixes[next_fix].time_s < opt.stop_at_s) {
      if (log.fixes[next_fix].good) {
        give_fix(log.fixes[next_fix], row_given ? estimator::EstimatorInput{} : in);
        row_given = true;
      }
      ++next_fix;
    }
    if (!row_given) {
      ekf.step(in);
      after_step(t);
    }
    // Constant-speed DR (no current) under water.
    if (std::isfinite(last_row_t) && have_fix && !surface)
      cs_ne += U0 * std::cos(pitch_held) * (t - last_row_t) *
               Eigen::Vector2d(std::cos(heading_held), std::sin(heading_held));
    last_row_t = t;
    // Dive bookkeeping.
    if (depth > opt.dive_depth_m) {
      if (!in_dive) dive_start = t;
      in_dive = true;
      if (t - dive_start >= opt.min_dive_s) dive_counts = true;
    } else if (surface) {
      in_dive = false;
    }
  }
  // Fixes after the last row (a Seaglider's GPSE comes after its last dive sample).
  for (; next_fix < log.fixes.size() && log.fixes[next_fix].time_s < opt.stop_at_s; ++next_fix)
    if (log.fixes[next_fix].good) give_fix(log.fixes[next_fix], estimator::EstimatorInput{});
  if (std::isfinite(opt.stop_at_s) && opt.stop_at_s - 1e-6 > last_step_t) {
    estimator::EstimatorInput in;
    in.utime = to_us(opt.stop_at_s, t0) - 1;  // as the estimate before a fix is taken
    ekf.step(in);
    after_step(opt.stop_at_s - 1e-6);
  }
  res.final_ne = ekf.estimate().position_ned.head<2>();
  for (const GpsFix& f : log.fixes) res.good_fixes += f.good ? 1 : 0;
  res.final_current = ekf.estimate().current_ne;
  return res;
}

}  // namespace glider::tools::realnav
