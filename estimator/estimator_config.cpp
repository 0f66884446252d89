#include "estimator/estimator_config.h"
#include "model/yaml_strict.h"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>
#include <yaml-cpp/yaml.h>

namespace glider::estimator {
namespace {

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("EstimatorConfig.") + field + ": " + what);
}
void positive(double v, const char* field) { require(std::isfinite(v) && v > 0.0, field, "must be > 0 and finite"); }
void non_negative(double v, const char* field) {
  require(std::isfinite(v) && v >= 0.0, field, "must be >= 0 and finite");
}

}  // namespace

void EstimatorConfig::validate() const {
  positive(gyro_noise_density, "gyro_noise_density");
  non_negative(gyro_bias_random_walk, "gyro_bias_random_walk");
  non_negative(accel_bias_random_walk, "accel_bias_random_walk");
  positive(velocity_process_noise, "velocity_process_noise");
  positive(kinematic_velocity_process_noise, "kinematic_velocity_process_noise");
  require(process_model == ProcessModelKind::kGliderModel || process_model == ProcessModelKind::kKinematic,
          "process_model", "must be glider_model or kinematic");
  positive(steady_velocity_process_noise, "steady_velocity_process_noise");
  positive(sway_velocity_process_noise, "sway_velocity_process_noise");
  non_negative(maneuver_hold, "maneuver_hold");
  positive(still_moving_mass_rate, "still_moving_mass_rate");
  positive(still_ballast_rate, "still_ballast_rate");
  positive(surface_velocity_process_noise, "surface_velocity_process_noise");
  positive(stall_velocity_process_noise, "stall_velocity_process_noise");
  positive(inertial_velocity_noise, "inertial_velocity_noise");
  positive(inertial_max_accel, "inertial_max_accel");
  non_negative(inertial_max_time, "inertial_max_time");
  require(std::isfinite(stall_alpha) && stall_alpha > 0.0 && stall_alpha < M_PI / 2, "stall_alpha", "must be in (0, pi/2) rad");
  require(std::isfinite(surface_depth) && surface_depth >= 0.0 && surface_depth < 10.0, "surface_depth",
          "must be in [0, 10) m");
  non_negative(position_process_noise, "position_process_noise");
  non_negative(current_random_walk, "current_random_walk");
  non_negative(buoyancy_random_walk, "buoyancy_random_walk");
  positive(gyro_fault_rate_noise, "gyro_fault_rate_noise");
  positive(accel_noise, "accel_noise");
  positive(heading_noise, "heading_noise");
  positive(depth_noise, "depth_noise");
  positive(gps_velocity_noise, "gps_velocity_noise");
  positive(rest_velocity_noise, "rest_velocity_noise");
  positive(gps_min_accuracy, "gps_min_accuracy");
  for (auto [v, n] : {std::pair{accel_gate, "accel_gate"}, {mag_gate, "mag_gate"}, {depth_gate, "depth_gate"},
                      {gps_gate, "gps_gate"},
                      {attitude_gate, "attitude_gate"}, {water_velocity_gate, "water_velocity_gate"}})
    require(std::isfinite(v) && v >= 1.0, n, "must be >= 1 sigma");
  require(gate_failures_for_fault >= 1, "gate_failures_for_fault", "must be >= 1");
  require(gps_gate_failures_for_fault >= 1, "gps_gate_failures_for_fault", "must be >= 1");
  require(passes_for_recovery >= 1, "passes_for_recovery", "must be >= 1");
  require(frozen_repeats >= 2, "frozen_repeats", "must be >= 2");
  positive(imu_timeout, "imu_timeout");
  positive(pressure_timeout, "pressure_timeout");
  positive(depth_reset_after, "depth_reset_after");
  positive(gps_reset_after, "gps_reset_after");
  positive(reinit_after, "reinit_after");
  positive(reinit_fix_age, "reinit_fix_age");
  positive(nis_time_constant, "nis_time_constant");
  require(std::isfinite(nis_high_ratio) && nis_high_ratio > 1.0, "nis_high_ratio", "must be > 1");
  require(std::isfinite(declination) && std::abs(declination) <= M_PI, "declination", "must be in [-pi, pi] rad");
  require(hard_iron.allFinite() && hard_iron.norm() < 1e-3, "hard_iron", "must be finite and < 1e-3 T");
  require(soft_iron.allFinite() && soft_iron.determinant() > 1e-6, "soft_iron", "must be finite and invertible (det > 0)");
  positive(water_density, "water_density");
  require(water_density > 900.0 && water_density < 1100.0, "water_density", "must be in (900, 1100) kg/m^3");
  require(density_profile_size >= 0 && density_profile_size <= kMaxDensityPoints, "density_profile",
          "at most 16 samples");
  for (int i = 0; i < density_profile_size; ++i) {
    const DensityPoint& d = density_profile[static_cast<std::size_t>(i)];
    require(std::isfinite(d.depth) && d.density > 900.0 && d.density < 1100.0, "density_profile",
            "density must be in (900, 1100) kg/m^3");
    if (i > 0)
      require(d.depth > density_profile[static_cast<std::size_t>(i - 1)].depth, "density_profile",
              "depths must increase");
  }
  require(std::isfinite(surface_pressure) && surface_pressure > 5e4 && surface_pressure < 1.5e5, "surface_pressure",
          "must be in (50000, 150000) Pa");
  require(std::isfinite(gravity) && gravity > 9.7 && gravity < 9.9, "gravity", "must be in (9.7, 9.9) m/s^2");
  positive(min_sigma, "min_sigma");
  for (auto [v, n] : {std::pair{max_position_sigma, "max_position_sigma"}, {max_attitude_sigma, "max_attitude_sigma"},
                      {max_velocity_sigma, "max_velocity_sigma"}, {max_gyro_bias_sigma, "max_gyro_bias_sigma"},
                      {max_accel_bias_sigma, "max_accel_bias_sigma"}, {max_current_sigma, "max_current_sigma"},
                      {max_buoyancy_sigma, "max_buoyancy_sigma"}})
    require(std::isfinite(v) && v > min_sigma, n, "must be finite and > min_sigma");
  for (auto [v, n] : {std::pair{initial_position_sigma, "initial_position_sigma"},
                      {initial_depth_sigma, "initial_depth_sigma"}, {initial_tilt_sigma, "initial_tilt_sigma"},
                      {initial_heading_sigma, "initial_heading_sigma"}, {initial_velocity_sigma, "initial_velocity_sigma"},
                      {initial_gyro_bias_sigma, "initial_gyro_bias_sigma"},
                      {initial_accel_bias_sigma, "initial_accel_bias_sigma"},
                      {initial_current_sigma, "initial_current_sigma"}, {initial_buoyancy_sigma, "initial_buoyancy_sigma"}})
    positive(v, n);
  require(initial_position_sigma <= max_position_sigma, "initial_position_sigma", "must be <= max_position_sigma");
  require(std::isfinite(fusion_horizon) && fusion_horizon >= 0.0 && fusion_horizon <= 0.5, "fusion_horizon",
          "must be in [0, 0.5] s (the sample buffers hold 0.6 s at 100 Hz)");
  require(std::isfinite(max_step) && max_step > 0.0 && max_step <= 0.1, "max_step", "must be in (0, 0.1] s");
}

double EstimatorConfig::density_at(double depth) const {
  if (density_profile_size == 0) return water_density;
  const auto& p = density_profile;
  if (depth <= p[0].depth) return p[0].density;
  for (int i = 1; i < density_profile_size; ++i) {
    const DensityPoint& a = p[static_cast<std::size_t>(i - 1)];
    const DensityPoint& b = p[static_cast<std::size_t>(i)];
    if (depth <= b.depth) return a.density + (b.density - a.density) * (depth - a.depth) / (b.depth - a.depth);
  }
  return p[static_cast<std::size_t>(density_profile_size - 1)].density;
}

double EstimatorConfig::depth_from_pressure(double pressure) const {
  const double gauge = pressure - surface_pressure;
  if (density_profile_size == 0 || gauge <= 0.0) return gauge / (density_at(0.0) * gravity);
  // Walk the piecewise-linear profile: in each layer the pressure gained is g * integral of rho.
  double z = 0.0, p = 0.0;
  const auto& d = density_profile;
  for (int i = 0; i <= density_profile_size; ++i) {
    const double z_next = i < density_profile_size ? std::max(d[static_cast<std::size_t>(i)].depth, 0.0)
                                                   : std::numeric_limits<double>::infinity();
    if (z_next <= z) continue;
    const double rho0 = density_at(z);
    if (!std::isfinite(z_next)) return z + (gauge - p) / (rho0 * gravity);
    const double rho1 = density_at(z_next);
    const double dp = 0.5 * (rho0 + rho1) * gravity * (z_next - z);
    if (p + dp >= gauge) {
      // rho linear in the layer: p(h) = g (rho0 h + k h^2 / 2), solve for h.
      const double k = (rho1 - rho0) / (z_next - z);
      const double r = gauge - p;
      const double h = std::abs(k) < 1e-12 ? r / (rho0 * gravity)
                                           : (-rho0 + std::sqrt(rho0 * rho0 + 2.0 * k * r / gravity)) / k;
      return z + h;
    }
    p += dp;
    z = z_next;
  }
  return z;
}

// --- YAML ---
namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Mark& m, const std::string& key, const std::string& what) {
  std::ostringstream os;
  os << file << ":" << (m.line >= 0 ? m.line + 1 : 0) << ": " << key << ": " << what;
  throw std::invalid_argument(os.str());
}

double as_double(const YAML::Node& v, const std::string& file, const std::string& key) {
  if (!v.IsScalar()) fail(file, v.Mark(), key, "expected a number");
  double d = 0.0;
  // Untagged and unquoted ('3' and !!str 3 are text), and finite (model/yaml_strict.h).
  if (!model::strict::plain_number(v, d)) fail(file, v.Mark(), key, "expected a number, got '" + v.Scalar() + "'");
  return d;
}

int as_int(const YAML::Node& v, const std::string& file, const std::string& key) {
  if (!v.IsScalar() || v.Tag() != "?") fail(file, v.Mark(), key, "expected an integer");
  try {
    return v.as<int>();
  } catch (const YAML::Exception&) {
    fail(file, v.Mark(), key, "expected an integer, got '" + v.Scalar() + "'");
  }
}

std::vector<double> as_list(const YAML::Node& v, const std::string& file, const std::string& key, std::size_t n) {
  if (!v.IsSequence() || v.size() != n) fail(file, v.Mark(), key, "expected a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const auto& e : v) out.push_back(as_double(e, file, key));
  return out;
}

}  // namespace

EstimatorConfig parse_estimator_config(const YAML::Node& node, const std::string& file) {
  EstimatorConfig c;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) fail(file, node.Mark(), "<root>", "expected a mapping");

  // Scalars with their [lo, hi] range.
  struct Real {
    double* value;
    double lo, hi;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::map<std::string, Real> reals = {
      {"gyro_noise_density", {&c.gyro_noise_density, 1e-7, 1.0}},
      {"gyro_bias_random_walk", {&c.gyro_bias_random_walk, 0.0, 1.0}},
      {"accel_bias_random_walk", {&c.accel_bias_random_walk, 0.0, 1.0}},
      {"velocity_process_noise", {&c.velocity_process_noise, 1e-7, 10.0}},
      {"steady_velocity_process_noise", {&c.steady_velocity_process_noise, 1e-7, 10.0}},
      {"sway_velocity_process_noise", {&c.sway_velocity_process_noise, 1e-7, 10.0}},
      {"maneuver_hold", {&c.maneuver_hold, 0.0, 3600.0}},
      {"still_moving_mass_rate", {&c.still_moving_mass_rate, 1e-7, 1.0}},
      {"still_ballast_rate", {&c.still_ballast_rate, 1e-7, 1.0}},
      {"surface_velocity_process_noise", {&c.surface_velocity_process_noise, 1e-7, 10.0}},
      {"surface_depth", {&c.surface_depth, 0.0, 9.99}},
      {"stall_velocity_process_noise", {&c.stall_velocity_process_noise, 1e-7, 10.0}},
      {"stall_alpha", {&c.stall_alpha, 0.01, 1.57}},
      {"inertial_velocity_noise", {&c.inertial_velocity_noise, 1e-7, 10.0}},
      {"inertial_max_accel", {&c.inertial_max_accel, 0.01, 50.0}},
      {"inertial_max_time", {&c.inertial_max_time, 0.0, 3600.0}},

      {"position_process_noise", {&c.position_process_noise, 0.0, 10.0}},
      {"current_random_walk", {&c.current_random_walk, 0.0, 1.0}},
      {"buoyancy_random_walk", {&c.buoyancy_random_walk, 0.0, 1.0}},
      {"gyro_fault_rate_noise", {&c.gyro_fault_rate_noise, 1e-6, 10.0}},
      {"accel_noise", {&c.accel_noise, 1e-6, 10.0}},
      {"heading_noise", {&c.heading_noise, 1e-6, 1.0}},
      {"depth_noise", {&c.depth_noise, 1e-6, 10.0}},
      {"gps_velocity_noise", {&c.gps_velocity_noise, 1e-6, 10.0}},
      {"rest_velocity_noise", {&c.rest_velocity_noise, 1e-4, 1.0}},
      {"gps_min_accuracy", {&c.gps_min_accuracy, 1e-3, 1000.0}},
      {"accel_gate", {&c.accel_gate, 1.0, 100.0}},
      {"mag_gate", {&c.mag_gate, 1.0, 100.0}},
      {"depth_gate", {&c.depth_gate, 1.0, 100.0}},
      {"gps_gate", {&c.gps_gate, 1.0, 100.0}},
      {"attitude_gate", {&c.attitude_gate, 1.0, 100.0}},
      {"water_velocity_gate", {&c.water_velocity_gate, 1.0, 100.0}},
      {"kinematic_velocity_process_noise", {&c.kinematic_velocity_process_noise, 1e-7, 10.0}},
      {"imu_timeout", {&c.imu_timeout, 1e-3, 60.0}},
      {"pressure_timeout", {&c.pressure_timeout, 1e-3, 60.0}},
      {"depth_reset_after", {&c.depth_reset_after, 0.1, 3600.0}},
      {"gps_reset_after", {&c.gps_reset_after, 1.0, 86400.0}},
      {"reinit_after", {&c.reinit_after, 1.0, 86400.0}},
      {"reinit_fix_age", {&c.reinit_fix_age, 0.1, 3600.0}},
      {"nis_time_constant", {&c.nis_time_constant, 0.1, 3600.0}},
      {"nis_high_ratio", {&c.nis_high_ratio, 1.0001, 1000.0}},
      {"declination", {&c.declination, -M_PI, M_PI}},
      {"water_density", {&c.water_density, 900.0, 1100.0}},
      {"surface_pressure", {&c.surface_pressure, 5e4, 1.5e5}},
      {"gravity", {&c.gravity, 9.7, 9.9}},
      {"min_sigma", {&c.min_sigma, 1e-12, 1.0}},
      {"max_position_sigma", {&c.max_position_sigma, 1e-3, 1e7}},
      {"max_attitude_sigma", {&c.max_attitude_sigma, 1e-6, 10.0}},
      {"max_velocity_sigma", {&c.max_velocity_sigma, 1e-6, 100.0}},
      {"max_gyro_bias_sigma", {&c.max_gyro_bias_sigma, 1e-6, 10.0}},
      {"max_accel_bias_sigma", {&c.max_accel_bias_sigma, 1e-6, 100.0}},
      {"max_current_sigma", {&c.max_current_sigma, 1e-6, 100.0}},
      {"max_buoyancy_sigma", {&c.max_buoyancy_sigma, 1e-6, 100.0}},
      {"initial_position_sigma", {&c.initial_position_sigma, 1e-3, 1e7}},
      {"initial_depth_sigma", {&c.initial_depth_sigma, 1e-4, 100.0}},
      {"initial_tilt_sigma", {&c.initial_tilt_sigma, 1e-5, 3.2}},
      {"initial_heading_sigma", {&c.initial_heading_sigma, 1e-5, 3.2}},
      {"initial_velocity_sigma", {&c.initial_velocity_sigma, 1e-5, 100.0}},
      {"initial_gyro_bias_sigma", {&c.initial_gyro_bias_sigma, 1e-7, 10.0}},
      {"initial_accel_bias_sigma", {&c.initial_accel_bias_sigma, 1e-7, 100.0}},
      {"initial_current_sigma", {&c.initial_current_sigma, 1e-5, 100.0}},
      {"initial_buoyancy_sigma", {&c.initial_buoyancy_sigma, 1e-6, 100.0}},
      {"fusion_horizon", {&c.fusion_horizon, 0.0, 0.5}},
      {"max_step", {&c.max_step, 1e-4, 0.1}},
  };
  const std::map<std::string, int*> ints = {
      {"gate_failures_for_fault", &c.gate_failures_for_fault},
      {"gps_gate_failures_for_fault", &c.gps_gate_failures_for_fault},
      {"passes_for_recovery", &c.passes_for_recovery},
      {"frozen_repeats", &c.frozen_repeats},
  };
  (void)inf;

  std::set<std::string> seen;
  for (const auto& kv : node) {
    // A complex key ("? [a]") has no name; as<std::string>() would throw a bare yaml-cpp error.
    if (!kv.first.IsScalar()) fail(file, kv.first.Mark(), "estimator", "a key must be a plain name, not a list or a mapping");
    const std::string key = kv.first.as<std::string>();
    const YAML::Mark mark = kv.first.Mark();
    if (!seen.insert(key).second) fail(file, mark, key, "duplicate key");
    const YAML::Node& v = kv.second;
    if (auto it = reals.find(key); it != reals.end()) {
      const double d = as_double(v, file, key);
      if (d < it->second.lo || d > it->second.hi) {
        std::ostringstream os;
        os << d << " out of range [" << it->second.lo << ", " << it->second.hi << "]";
        fail(file, v.Mark(), key, os.str());
      }
      *it->second.value = d;
    } else if (auto jt = ints.find(key); jt != ints.end()) {
      const int i = as_int(v, file, key);
      if (i < 1 || i > 100000) fail(file, v.Mark(), key, std::to_string(i) + " out of range [1, 100000]");
      *jt->second = i;
    } else if (key == "stall_inertial") {
      const std::string b = v.IsScalar() ? v.Scalar() : std::string();
      if (b == "true") c.stall_inertial = true;
      else if (b == "false") c.stall_inertial = false;
      else fail(file, v.Mark(), key, "expected true or false, got '" + b + "'");
    } else if (key == "process_model") {
      const std::string m = v.IsScalar() ? v.Scalar() : std::string();
      if (m == "glider_model") c.process_model = ProcessModelKind::kGliderModel;
      else if (m == "kinematic") c.process_model = ProcessModelKind::kKinematic;
      else fail(file, v.Mark(), key, "expected glider_model or kinematic, got '" + m + "'");
    } else if (key == "hard_iron") {
      const auto l = as_list(v, file, key, 3);
      c.hard_iron = Eigen::Vector3d(l[0], l[1], l[2]);
      if (c.hard_iron.norm() >= 1e-3) fail(file, v.Mark(), key, "must be < 1e-3 T (tesla, not uT?)");
    } else if (key == "soft_iron") {
      const auto l = as_list(v, file, key, 9);
      for (int i = 0; i < 9; ++i) c.soft_iron(i / 3, i % 3) = l[static_cast<std::size_t>(i)];
      if (!(c.soft_iron.determinant() > 1e-6)) fail(file, v.Mark(), key, "must be invertible with det > 0");
    } else if (key == "density_profile") {
      if (!v.IsSequence() || v.size() < 1 || v.size() > EstimatorConfig::kMaxDensityPoints)
        fail(file, v.Mark(), key, "expected a list of 1 to 16 [depth m, density kg/m^3] pairs");
      int i = 0;
      for (const auto& e : v) {
        const auto l = as_list(e, file, key, 2);
        if (l[1] <= 900.0 || l[1] >= 1100.0) fail(file, e.Mark(), key, "density must be in (900, 1100) kg/m^3");
        if (i > 0 && l[0] <= c.density_profile[static_cast<std::size_t>(i - 1)].depth)
          fail(file, e.Mark(), key, "depths must increase");
        c.density_profile[static_cast<std::size_t>(i++)] = {l[0], l[1]};
      }
      c.density_profile_size = i;
    } else {
      fail(file, mark, key, "unknown key");
    }
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    fail(file, node.Mark(), "<config>", e.what());
  }
  return c;
}

}  // namespace glider::estimator
