// glider-real-replay: the project's EKF (kinematic process) over a real glider log, with the
// flight model's speed through water; the position error at every surfacing against the first
// good GPS fix, beside the vehicle's own dead reckoning (docs/estimator.md, "Real data: comet").
// Bad input: a message naming the file (line, column or key) and exit status 2.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "estimator/estimator_config.h"
#include "tools/replay/real_log.h"
#include "tools/replay/real_replay.h"

namespace rn = glider::tools::realnav;

int main(int argc, char** argv) {
  CLI::App app{"Replay the navigation EKF over a real glider log (Slocum nav CSV, Seaglider, SeaExplorer)"};
  std::string log_path, speed_path, config_path, gps_path, csv_out;
  double decl_deg = NAN, pitch_scale = 1.0, pitch_offset = 0.0, max_fix_depth = 1.0, const_speed = NAN;
  double sigma_roll = 0.02, sigma_pitch = 0.02, sigma_heading = 0.05, sigma_speed = 0.03, gps_sigma = 5.0;
  app.add_option("log", log_path, "the log CSV")->required();
  app.add_option("--speed", speed_path, "flight-model predictions (glider-ident flight --predictions)")->required();
  app.add_option("--config", config_path, "estimator config YAML (process_model: kinematic)")->required();
  app.add_option("--gps", gps_path, "Seaglider: GPS CSV (default: beside the log)");
  app.add_option("--declination-deg", decl_deg, "true = magnetic + declination (default: the log's own)");
  app.add_option("--pitch-scale", pitch_scale, "pitch = scale * logged + offset")->capture_default_str();
  app.add_option("--pitch-offset", pitch_offset, "rad")->capture_default_str();
  app.add_option("--max-fix-depth", max_fix_depth, "a fix logged deeper than this (m) is not used")->capture_default_str();
  app.add_option("--constant-speed", const_speed, "m/s of the constant-speed DR (default: mean flight-model U)");
  app.add_option("--sigma-roll", sigma_roll, "rad")->capture_default_str();
  app.add_option("--sigma-pitch", sigma_pitch, "rad")->capture_default_str();
  app.add_option("--sigma-heading", sigma_heading, "rad")->capture_default_str();
  app.add_option("--sigma-speed", sigma_speed, "m/s per body axis, under water")->capture_default_str();
  app.add_option("--gps-sigma", gps_sigma, "m")->capture_default_str();
  app.add_option("--csv", csv_out, "write the per-surfacing table here");
  std::string trace_out;
  bool start_at_dive = false;
  app.add_flag("--start-at-first-dive", start_at_dive, "start at the last good fix before the first dive");
  double water_density = NAN;
  app.add_option("--water-density", water_density, "kg/m^3, overrides the config's water_density");
  double sigma_surface_speed = 0.1, surface_window = 30.0;
  app.add_option("--sigma-surface-speed", sigma_surface_speed, "m/s per axis at the surface (nan: none given)")
      ->capture_default_str();
  app.add_option("--surface-speed-window", surface_window, "s after surfacing that the speed is still given")
      ->capture_default_str();
  app.add_option("--trace", trace_out, "write the estimate at every step here (CSV)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    rn::LoadOptions lo;
    lo.declination_rad = std::isfinite(decl_deg) ? decl_deg * M_PI / 180.0 : NAN;
    lo.pitch_scale = pitch_scale;
    lo.pitch_offset = pitch_offset;
    lo.max_fix_depth_m = max_fix_depth;
    lo.gps_file = gps_path;
    const rn::RealLog log = rn::load_real_log(log_path, lo);
    const rn::FlightSpeed speed = rn::load_flight_predictions(speed_path);
    rn::ReplayOptions ro;
    YAML::Node node;
    try {
      node = YAML::LoadFile(config_path);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(config_path + ": " + e.what());
    }
    ro.config = glider::estimator::parse_estimator_config(node, config_path);
    if (std::isfinite(water_density)) {
      ro.config.water_density = water_density;
      ro.config.validate();
    }
    ro.attitude_sigma = Eigen::Vector3d(sigma_roll, sigma_pitch, sigma_heading);
    ro.water_velocity_sigma = Eigen::Vector3d::Constant(sigma_speed);
    ro.gps_sigma_m = gps_sigma;
    ro.constant_speed_mps = const_speed;
    ro.trace_path = trace_out;
    ro.start_at_first_dive = start_at_dive;
    ro.surface_water_velocity_sigma = Eigen::Vector3d::Constant(sigma_surface_speed);
    ro.surface_speed_window_s = surface_window;
    if (!(ro.attitude_sigma.minCoeff() > 0.0 && sigma_speed > 0.0 && gps_sigma > 0.0))
      throw std::runtime_error("sigmas must be > 0");
    const rn::ReplayResult r = rn::run_replay(log, speed, ro);

    int good = 0;
    for (const auto& f : log.fixes) good += f.good;
    std::printf("%s log %s: %zu rows, %zu fixes (%d good), %zu on-board DR samples, declination %.4f rad\n",
                rn::format_name(log.format), log.source.c_str(), log.rows(), log.fixes.size(), good,
                log.dead_reckoning.size(), log.declination_rad);
    if (!log.notes.empty()) std::printf("note: %s\n", log.notes.c_str());
    std::printf("attitude samples %d, water-velocity samples %d, fixes given %d, constant-speed DR at %.3f m/s\n",
                r.attitude_samples, r.water_velocity_samples, r.fixes_given, r.constant_speed_mps);
    std::printf("%-3s %12s %8s %9s %9s %9s %9s %9s %6s %9s %7s %16s\n", "#", "fix_time_s", "under_s", "dist_tw_m",
                "dist_og_m", "ekf_err_m", "ekf_sig_m", "dr_err_m", "dr_age", "const_m", "ratio", "current_NE_mps");
    std::ofstream csv;
    if (!csv_out.empty()) {
      csv.open(csv_out);
      csv << "fix_time_s,time_under_s,distance_through_water_m,distance_over_ground_m,ekf_error_m,ekf_sigma_m,"
             "dr_error_m,constant_speed_error_m,ratio,current_n_mps,current_e_mps\n";
    }
    int k = 0;
    for (const auto& s : r.surfacings) {
      std::printf("%-3d %12.1f %8.0f %9.1f %9.1f %9.1f %9.1f %9.1f %6.0f %9.1f %7.2f %7.3f %8.3f\n", ++k, s.fix_time_s,
                  s.time_under_s, s.distance_through_water_m, s.distance_over_ground_m, s.ekf_error_m, s.ekf_sigma_m,
                  s.dr_error_m, s.fix_time_s - s.dr_time_s, s.constant_speed_error_m, s.ratio(), s.current_before.x(), s.current_before.y());
      if (csv)
        csv << std::fixed << s.fix_time_s << "," << s.time_under_s << "," << s.distance_through_water_m << ","
            << s.distance_over_ground_m << "," << s.ekf_error_m << "," << s.ekf_sigma_m << "," << s.dr_error_m << ","
            << s.constant_speed_error_m << "," << s.ratio() << "," << s.current_before.x() << ","
            << s.current_before.y() << "\n";
    }
    std::printf("final current N %.3f E %.3f m/s; fault bits seen 0x%x, rejected 0x%x, skipped updates %u%s\n",
                r.final_current.x(), r.final_current.y(), r.fault_bits_seen, r.rejected_bits_seen, r.skipped_updates,
                r.all_finite ? "" : ", NON-FINITE estimate");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "glider-real-replay: " << e.what() << "\n";
    return 2;
  }
}
