#include "model/environment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace glider::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <typename S>
void check_sorted(const std::vector<S>& s, const char* what) {
  if (s.empty()) throw std::invalid_argument(std::string(what) + " profile: no samples");
  for (std::size_t i = 1; i < s.size(); ++i)
    if (!(s[i].depth > s[i - 1].depth))
      throw std::invalid_argument(std::string(what) + " profile: depths must increase strictly");
}

// Linear interpolation in a depth-sorted profile; end values hold outside it.
template <typename S, typename Get>
auto interpolate(const std::vector<S>& s, double depth, Get get) {
  if (s.size() == 1 || depth <= s.front().depth) return get(s.front());
  if (depth >= s.back().depth) return get(s.back());
  const auto it = std::upper_bound(s.begin(), s.end(), depth,
                                   [](double d, const S& x) { return d < x.depth; });
  const S& hi = *it;
  const S& lo = *(it - 1);
  const double f = (depth - lo.depth) / (hi.depth - lo.depth);
  return decltype(get(lo))(get(lo) + f * (get(hi) - get(lo)));
}

}  // namespace

void Environment::set_density(double density) { set_density_profile({{0.0, density}}); }

void Environment::set_density_profile(std::vector<DensitySample> samples) {
  check_sorted(samples, "density");
  for (const auto& s : samples)
    if (!(s.density > 0.0)) throw std::invalid_argument("density profile: density must be > 0");
  density_ = std::move(samples);
}

void Environment::set_current(const Eigen::Vector3d& c) { set_current_profile({{0.0, c}}); }

void Environment::set_current_profile(std::vector<CurrentSample> samples) {
  check_sorted(samples, "current");
  current_ = std::move(samples);
  still_water_ = std::all_of(current_.begin(), current_.end(),
                             [](const CurrentSample& c) { return c.current_ned.isZero(0.0); });
}

void Environment::set_temperature(double t) { set_temperature_profile({{0.0, t}}); }

void Environment::set_temperature_profile(std::vector<TemperatureSample> samples) {
  check_sorted(samples, "temperature");
  temperature_ = std::move(samples);
}

void Environment::set_gravity(double g) {
  if (!(g >= 0.0)) throw std::invalid_argument("gravity must be >= 0");
  g_ = g;
}

void Environment::set_surface_pressure(double p) {
  if (!(p >= 0.0)) throw std::invalid_argument("surface pressure must be >= 0");
  p_surface_ = p;
}

void Environment::set_magnetic_field(const Eigen::Vector3d& b) { b_ned_ = b; }

void Environment::set_surface_heave_damping(double c) {
  if (!(c >= 0.0)) throw std::invalid_argument("surface heave damping must be >= 0");
  heave_damping_ = c;
}

void Environment::set_free_surface(bool enabled) { free_surface_ = enabled; }

double Environment::density(double depth) const {
  return interpolate(density_, depth, [](const DensitySample& s) { return s.density; });
}

Eigen::Vector3d Environment::current(double depth) const {
  return interpolate(current_, depth, [](const CurrentSample& s) -> Eigen::Vector3d { return s.current_ned; });
}

double Environment::temperature(double depth) const {
  return interpolate(temperature_, depth, [](const TemperatureSample& s) { return s.temperature; });
}

double Environment::pressure(double depth) const {
  if (depth <= 0.0) return p_surface_;
  // Exact integral of the piecewise-linear density over [0, depth] (trapezoids between samples).
  double integral = 0.0;
  double z0 = 0.0;
  double rho0 = density(0.0);
  for (const auto& s : density_) {
    if (s.depth <= z0) continue;
    if (s.depth >= depth) break;
    integral += 0.5 * (rho0 + s.density) * (s.depth - z0);
    z0 = s.depth;
    rho0 = s.density;
  }
  integral += 0.5 * (rho0 + density(depth)) * (depth - z0);
  return p_surface_ + g_ * integral;
}

double Environment::submerged_fraction(double z, double diameter) const {
  if (!free_surface_) return 1.0;
  const double r = 0.5 * diameter;
  if (z >= r) return 1.0;
  if (z <= -r) return 0.0;
  // The dry part is the circular segment of height r - z above the surface.
  const double c = std::clamp(z / r, -1.0, 1.0);  // cos of the half-angle of the dry segment
  const double dry = std::acos(c) - c * std::sqrt(1.0 - c * c);  // dry segment area / r^2
  return 1.0 - dry / kPi;
}

}  // namespace glider::model
