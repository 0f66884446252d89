#pragma once
// The water the glider flies in: density, current, temperature, gravity, surface pressure,
// magnetic field, and the free surface. Profiles are set at configuration time; the look-ups
// called from the dynamics are allocation-free and never throw.

#include <vector>

#include <Eigen/Core>

namespace glider::model {

struct DensitySample { double depth; double density; };             // m (z, down), kg/m^3
struct CurrentSample { double depth; Eigen::Vector3d current_ned; }; // m, m/s (NED)
struct TemperatureSample { double depth; double temperature; };     // m, deg C

class Environment {
 public:
  // Constant density 1025 kg/m^3, no current, 10 deg C, g = 9.81, p_surface = 101325 Pa,
  // magnetic field (N, E, D) = (2.0e-5, 0, 4.5e-5) T.
  Environment() = default;

  // Profiles: samples sorted by increasing depth (throws std::invalid_argument otherwise or if
  // empty / density <= 0). Values between samples are linearly interpolated; above the first or
  // below the last sample the end value holds. A single sample is a constant. Layered (piecewise
  // constant) profiles: give two samples at nearly the same depth at each layer boundary.
  void set_density(double density);  // constant
  void set_density_profile(std::vector<DensitySample> samples);
  void set_current(const Eigen::Vector3d& current_ned);  // constant
  void set_current_profile(std::vector<CurrentSample> samples);
  void set_temperature(double temperature_c);
  void set_temperature_profile(std::vector<TemperatureSample> samples);
  void set_gravity(double g);                         // m/s^2, >= 0 (0 for the conservation tests)
  void set_surface_pressure(double p);                // Pa
  void set_magnetic_field(const Eigen::Vector3d& b_ned);  // T
  // Heave damping while the hull crosses the surface (N s/m at full waterplane), a stand-in for
  // wave-radiation damping so that a floating vehicle settles. Default 100 N s/m.
  void set_surface_heave_damping(double c);
  // Disable the free surface (the water fills all space): for conservation-law tests.
  void set_free_surface(bool enabled);

  double density(double depth) const;                 // kg/m^3
  Eigen::Vector3d current(double depth) const;        // m/s NED
  // True when the current is zero at every depth (every sample zero): then the velocity through
  // the water is the body velocity and the plant skips rotating the current into the body frame.
  bool still_water() const { return still_water_; }
  double temperature(double depth) const;             // deg C
  double gravity() const { return g_; }
  double surface_pressure() const { return p_surface_; }
  // Absolute pressure at depth (Pa): p_surface + integral of rho g over [0, depth]; above the
  // surface p_surface.
  double pressure(double depth) const;
  const Eigen::Vector3d& magnetic_field() const { return b_ned_; }
  double surface_heave_damping() const { return heave_damping_; }
  bool free_surface() const { return free_surface_; }

  // Submerged fraction (0..1) of a horizontal circular cylinder of diameter D whose axis is at
  // depth z (area fraction of the circle below z = 0). Always 1 if the free surface is disabled.
  double submerged_fraction(double z, double diameter) const;

 private:
  std::vector<DensitySample> density_{{0.0, 1025.0}};
  std::vector<CurrentSample> current_{{0.0, Eigen::Vector3d::Zero()}};
  bool still_water_ = true;
  std::vector<TemperatureSample> temperature_{{0.0, 10.0}};
  double g_ = 9.81;
  double p_surface_ = 101325.0;
  Eigen::Vector3d b_ned_{2.0e-5, 0.0, 4.5e-5};
  double heave_damping_ = 100.0;
  bool free_surface_ = true;
};

}  // namespace glider::model
