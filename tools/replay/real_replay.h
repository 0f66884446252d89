#pragma once
// The project's EKF (estimator/, kinematic process) run over a real glider log
// (docs/estimator.md, "Real data: comet"): attitude as a measurement, depth from pressure, the
// through-water velocity from a flight model (glider-ident flight --predictions), GPS only at good
// surface fixes. At every surfacing the estimate is taken before the first good fix is given to
// the filter, and compared with that fix and with the vehicle's own dead reckoning.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/estimator_config.h"
#include "tools/replay/real_log.h"

namespace glider::tools::realnav {

// Per-sample speed through water U and angle of attack alpha of a flight model (the CSV that
// `glider-ident flight --predictions` writes: time_s, U_model_mps, alpha_rad; alpha > 0 makes the
// glide path steeper on climbs: gamma = pitch + alpha). Throws std::runtime_error.
struct FlightSpeed {
  std::vector<double> time_s, U_mps, alpha_rad;
};
FlightSpeed load_flight_predictions(const std::string& path);

struct ReplayOptions {
  estimator::EstimatorConfig config;  // process_model must be kinematic
  Eigen::Vector3d attitude_sigma{0.02, 0.02, 0.05};  // rad: roll, pitch, heading (compass)
  // Through-water velocity from the flight model, 1 sigma (u, v, w body): under water ...
  Eigen::Vector3d water_velocity_sigma{0.03, 0.03, 0.03};
  // ... and at the surface, for the first surface_speed_window_s after surfacing (the glide decays
  // to U = 0; after that the hull's drift through the water, windage and the wind-driven surface
  // layer, is unknown: no measurement, the velocity walks with surface_velocity_process_noise).
  // NaN: none given at the surface.
  Eigen::Vector3d surface_water_velocity_sigma{0.1, 0.1, 0.1};
  double surface_speed_window_s = 30.0;
  double surface_depth_m = 1.0;     // shallower: at the surface
  double max_speed_age_s = 10.0;    // the newest flight-model sample at or before t, at most this old
  double gps_sigma_m = 5.0;
  double dive_depth_m = 2.0;        // a dive: deeper than this ...
  double min_dive_s = 120.0;        // ... for at least this long
  // Constant-speed dead reckoning (what a Slocum does on board, without current): this speed
  // through water along the measured pitch and heading. NaN: the mean flight-model U under water.
  double constant_speed_mps = std::numeric_limits<double>::quiet_NaN();
  // Start at the last good fix before the first dive: what comes before it (on deck, under tow, a
  // receiver still settling) is not the glider's drift.
  bool start_at_first_dive = false;
  // Causality check: give the filter nothing at or after this time (s); the filter is then stepped
  // to 1 us before it (as at a fix) and its position returned in ReplayResult::final_ne.
  double stop_at_s = std::numeric_limits<double>::infinity();
  std::string trace_path;  // non-empty: a per-step CSV of the estimate
};

struct Surfacing {
  double dive_fix_time_s = 0.0;  // the last good fix before the dive
  double fix_time_s = 0.0;       // the first good fix after it
  double time_under_s = 0.0;     // fix to fix
  double distance_through_water_m = 0.0;  // the filter's horizontal through-water path, fix to fix
  double distance_over_ground_m = 0.0;    // straight line between the two fixes
  Eigen::Vector2d fix_ne = Eigen::Vector2d::Zero();
  Eigen::Vector2d ekf_ne = Eigen::Vector2d::Zero();  // estimate before the fix was given
  double ekf_error_m = 0.0;
  double ekf_sigma_m = 0.0;     // sqrt(P_NN + P_EE)
  Eigen::Vector2d current_before = Eigen::Vector2d::Zero();  // the filter's current, N E
  double dr_time_s = std::numeric_limits<double>::quiet_NaN();  // vehicle's last DR before the fix
  double dr_error_m = std::numeric_limits<double>::quiet_NaN();
  double constant_speed_error_m = 0.0;
  double ratio() const { return dr_error_m / ekf_error_m; }
};

struct ReplayResult {
  std::vector<Surfacing> surfacings;
  int good_fixes = 0, fixes_given = 0, rows = 0, attitude_samples = 0, water_velocity_samples = 0;
  double constant_speed_mps = 0.0;
  std::uint32_t fault_bits_seen = 0, rejected_bits_seen = 0;
  std::uint32_t skipped_updates = 0;
  bool all_finite = true;
  Eigen::Vector2d final_current = Eigen::Vector2d::Zero();
  Eigen::Vector2d final_ne = Eigen::Vector2d::Zero();  // the estimate at the end (or at stop_at_s)
};

ReplayResult run_replay(const RealLog& log, const FlightSpeed& speed, const ReplayOptions& opt);

}  // namespace glider::tools::realnav
