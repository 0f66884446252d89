#include "model/identification/flight_model.h"

#include <algorithm>
#include <cmath>

namespace glider::model::identification {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kAlphaMax = 0.35;  // rad: beyond this the linear lift model is meaningless

// Lift-balance residual in |alpha| for |theta|: C_D(a) - (a_w + a_h) a tan(|theta| + a).
double lift_balance(const FlightParams& p, double abs_theta, double a) {
  return p.C_D0 + p.C_D1() * a * a - p.lift_slope() * a * std::tan(abs_theta + a);
}
}  // namespace

double FlightParams::a_w() const {
  const double t = std::tan(sweep);
  return 2.0 * kPi * aspect_ratio /
         (2.0 + std::sqrt(aspect_ratio * aspect_ratio * (1.0 + t * t) + 4.0));
}

double FlightParams::C_D1() const {
  const double aw = a_w();
  return aw * aw / (kPi * oswald * aspect_ratio) + C_D1_hull;
}

double angle_of_attack(const FlightParams& p, double theta) {
  const double th = std::fabs(theta);
  const double hi_limit = std::min(kAlphaMax, 0.5 * kPi - th - 1e-3);
  if (!(hi_limit > 0.0)) return kNaN;
  // The residual is C_D0 > 0 at a = 0 and falls with a; bracket its first root by scanning.
  double lo = 0.0, hi = -1.0;
  const int n_scan = 35;
  for (int k = 1; k <= n_scan; ++k) {
    const double a = hi_limit * k / n_scan;
    if (lift_balance(p, th, a) <= 0.0) {
      hi = a;
      break;
    }
    lo = a;
  }
  if (hi < 0.0) return kNaN;  // stall: pitch too shallow for lift to balance drag
  double a = 0.5 * (lo + hi);
  for (int it = 0; it < 40; ++it) {
    const double f = lift_balance(p, th, a);
    if (f > 0.0) lo = a; else hi = a;
    const double c = std::cos(th + a);
    const double df = 2.0 * p.C_D1() * a - p.lift_slope() * (std::tan(th + a) + a / (c * c));
    double next = (df != 0.0) ? a - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // keep Newton inside the bracket
    if (std::fabs(next - a) < 1e-12) {
      a = next;
      break;
    }
    a = next;
  }
  return theta >= 0.0 ? a : -a;
}

double net_buoyancy(const FlightParams& p, double pressure_pa, double rho, double ballast_m3,
                    double temperature_degc) {
  constexpr double kAtmosphere = 101325.0;  // Pa
  const double air = p.V_air * kAtmosphere / (kAtmosphere + std::max(pressure_pa, 0.0));
  const double thermal = std::isfinite(temperature_degc) ? p.alpha_T * (temperature_degc - p.T_ref) : 0.0;
  return kGravity * (rho * (p.V_g * (1.0 - p.epsilon * pressure_pa + thermal) + ballast_m3 + air) - p.mass);
}

SteadyGlide steady_glide(const FlightParams& p, double theta, double net_buoyancy_n, double rho) {
  SteadyGlide g;
  const double alpha = angle_of_attack(p, theta);
  if (!std::isfinite(alpha)) return g;
  const double gamma = theta + alpha;
  const double cd = p.C_D0 + p.C_D1() * alpha * alpha;
  const double u2 = 2.0 * net_buoyancy_n * std::sin(gamma) / (rho * p.S * cd);
  g.alpha = alpha;
  if (!(u2 > 0.0)) return g;  // buoyancy and pitch disagree: no steady glide
  g.U = std::sqrt(u2);
  g.u = g.U * std::cos(gamma);
  g.w = g.U * std::sin(gamma);
  g.valid = true;
  return g;
}

namespace {

struct Inputs {
  double theta, fb, rho;
};

// Earth-frame acceleration (du/dt, dw/dt) of the glider in its vertical plane.
void acceleration(const FlightParams& p, const Inputs& in, double u, double w, double& du,
                  double& dw) {
  const double U2 = u * u + w * w;
  double fx = 0.0, fz = in.fb;
  if (U2 > 1e-12) {
    const double gamma = std::atan2(w, u);
    const double alpha = std::clamp(gamma - in.theta, -kAlphaMax, kAlphaMax);
    const double q = 0.5 * in.rho * p.S * U2;
    const double lift = q * p.lift_slope() * alpha;
    const double drag = q * (p.C_D0 + p.C_D1() * alpha * alpha);
    const double cg = std::cos(gamma), sg = std::sin(gamma);
    fx += -cg * drag + sg * lift;
    fz += -cg * lift - sg * drag;
  }
  const double c = std::cos(in.theta), s = std::sin(in.theta);
  const double ax = (c * fx + s * fz) / (p.mass * (1.0 + p.k1));   // along the hull
  const double az = (-s * fx + c * fz) / (p.mass * (1.0 + p.k2));  // across the hull
  du = c * ax - s * az;
  dw = s * ax + c * az;
}

}  // namespace

FlightPrediction predict(const FlightParams& p, const FlightSeries& s, FlightModelKind kind,
                         double surface_depth_m, double max_step_s, double max_gap_s) {
  const std::size_t n = s.size();
  FlightPrediction out;
  out.w.assign(n, 0.0);
  out.U.assign(n, 0.0);
  out.alpha.assign(n, 0.0);
  std::vector<Inputs> in(n);
  for (std::size_t i = 0; i < n; ++i) {
    in[i].theta = p.pitch_scale * s.pitch_rad[i] + p.pitch_offset;
    in[i].rho = s.density_kgm3[i];
    in[i].fb = net_buoyancy(p, s.pressure_pa[i], in[i].rho, s.ballast_m3[i],
                            s.temperature_degc.empty() ? kNaN : s.temperature_degc[i]);
  }
  if (kind == FlightModelKind::kSteady) {
    for (std::size_t i = 0; i < n; ++i) {
      const SteadyGlide g = steady_glide(p, in[i].theta, in[i].fb, in[i].rho);
      out.w[i] = g.w;
      out.U[i] = g.U;
      out.alpha[i] = g.alpha;
    }
    return out;
  }
  auto at_surface = [&](std::size_t i) {
    return s.pressure_pa[i] / (s.density_kgm3[i] * kGravity) < surface_depth_m;
  };
  double u = 0.0, w = 0.0;
  bool restart = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (at_surface(i)) {
      u = w = 0.0;
      restart = false;  // leaving the surface from rest is what the glider does
    } else if (restart) {
      const SteadyGlide g = steady_glide(p, in[i].theta, in[i].fb, in[i].rho);
      u = g.u;
      w = g.w;
      restart = false;
    }
    out.w[i] = w;
    out.U[i] = std::hypot(u, w);
    out.alpha[i] = out.U[i] > 1e-6 ? std::atan2(w, u) - in[i].theta : 0.0;
    if (i + 1 == n) break;
    const double h = s.time_s[i + 1] - s.time_s[i];
    if (h > max_gap_s) {
      restart = true;
      continue;
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(h / max_step_s)));
    const double dt = h / steps;
    auto lerp = [&](double f) {
      return Inputs{in[i].theta + f * (in[i + 1].theta - in[i].theta),
                    in[i].fb + f * (in[i + 1].fb - in[i].fb),
                    in[i].rho + f * (in[i + 1].rho - in[i].rho)};
    };
    for (int k = 0; k < steps; ++k) {
      const double f0 = static_cast<double>(k) / steps, f1 = static_cast<double>(k + 1) / steps;
      const Inputs a = lerp(f0), b = lerp(0.5 * (f0 + f1)), c = lerp(f1);
      double k1u, k1w, k2u, k2w, k3u, k3w, k4u, k4w;
      acceleration(p, a, u, w, k1u, k1w);
      acceleration(p, b, u + 0.5 * dt * k1u, w + 0.5 * dt * k1w, k2u, k2w);
      acceleration(p, b, u + 0.5 * dt * k2u, w + 0.5 * dt * k2w, k3u, k3w);
      acceleration(p, c, u + dt * k3u, w + dt * k3w, k4u, k4w);
      u += dt * (k1u + 2.0 * k2u + 2.0 * k3u + k4u) / 6.0;
      w += dt * (k1w + 2.0 * k2w + 2.0 * k3w + k4w) / 6.0;
    }
  }
  return out;
}

}  // namespace glider::model::identification
