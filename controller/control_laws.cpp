#include "controller/control_laws.h"

#include <algorithm>
#include <cmath>

namespace glider::controller {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

double wrap_pi(double a) {
  if (!std::isfinite(a)) return 0.0;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double PitchControl::step(const GlideSetpoint& g, double theta_d, double theta, double dt, bool integrate) {
  const double gain = g.pitch_per_r_p1 < -1e-3 ? g.pitch_per_r_p1 : k_.default_pitch_per_r_p1;
  double e = std::isfinite(theta) && std::isfinite(theta_d) ? theta_d - theta : 0.0;
  if (std::abs(e) < k_.error_deadband) e = 0.0;
  if (integrate) integral_ = std::clamp(integral_ + k_.k_i * e * dt / gain, -k_.integral_limit, k_.integral_limit);
  const auto& mm = p_->moving_mass;
  const double cmd = std::clamp(g.r_p1 + k_.k_p * e / gain + integral_, mm.r_p1_min, mm.r_p1_max);
  if (!have_command_ || std::abs(cmd - command_) >= k_.command_step) {
    command_ = cmd;
    have_command_ = true;
  }
  return command_;
}

double HeadingControl::slew(double target, double dt) {
  const double lim = p_->rudder.limit;
  target = std::clamp(target, -lim, lim);
  const double step = k_.command_rate * dt;
  command_ += std::clamp(target - command_, -step, step);
  if (std::abs(command_ - sent_) >= k_.command_step || (command_ == 0.0 && sent_ != 0.0)) sent_ = command_;
  return sent_;
}

double HeadingControl::hold(double dt) { return slew(0.0, dt); }

double HeadingControl::step(double psi_d, double psi, double psi_dot, double b, double dt) {
  if (std::abs(b) < 1e-4 || !std::isfinite(psi) || !std::isfinite(psi_d) || !std::isfinite(psi_dot) ||
      !std::isfinite(dt))
    return hold(dt);
  double e = wrap_pi(psi_d - psi);
  // Near +-pi keep turning the way we turn: no flip-flop across the wrap.
  if (std::abs(e) > 2.8 && e * last_error_ < 0.0) e = std::copysign(2.0 * kPi - std::abs(e), last_error_);
  last_error_ = e;
  // The turn opposes the rudder's direct yaw moment K_N_delta: it is made by the bank.
  const bool reversed = b * p_->hydro.K_N_delta < 0.0;
  const double T = reversed ? k_.time_constant_reversed : k_.time_constant;
  const double k_d = reversed ? k_.k_d_reversed : k_.k_d;
  const double r_d = std::clamp(e / T, -k_.max_turn_rate, k_.max_turn_rate);
  const double lim = p_->rudder.limit;
  // The integral is a turn-rate bias learnt in the dives; it is not carried into the reversed
  // phase, where dividing it by the weak b would saturate the rudder.
  const double raw = (r_d + (reversed ? 0.0 : integral_) + k_d * (r_d - psi_dot)) / b;
  // Anti-windup: integrate only while the command is not saturated in the direction of the error.
  const bool saturated = std::abs(raw) >= lim && (raw > 0) == (e / b > 0);
  if (!saturated && !reversed && std::abs(e) >= k_.error_deadband)
    integral_ = std::clamp(integral_ + k_.k_i * e * dt, -k_.integral_limit, k_.integral_limit);
  return slew(raw, dt);
}

double InflectionPlanner::pump_rate(double depth) const {
  const auto& pump = p_->pump;
  const double f = std::clamp(depth / pump.max_depth, 0.0, 1.0);
  return pump.rate_surface + (pump.rate_at_max_depth - pump.rate_surface) * f;
}

double InflectionPlanner::overshoot(bool bottom, double depth, double vertical_speed, double m_b,
                                    double m_b_neutral) const {
  const double t_pump = std::abs(m_b - m_b_neutral) / std::max(pump_rate(depth), 1e-6);
  return std::abs(vertical_speed) * factor(bottom) * (2.0 / 3.0 * t_pump + t_lag_);
}

void InflectionPlanner::learn(bool bottom, double predicted, double measured) {
  if (!(predicted > 0.05) || !std::isfinite(measured)) return;
  double& f = factor_[bottom ? 0 : 1];
  // Half-way to the factor that would have predicted this turn; bounded against outliers.
  const double target = f * std::clamp(measured / predicted, 0.3, 3.0);
  f = std::clamp(0.5 * (f + target), 0.3, 3.0);
}

}  // namespace glider::controller
