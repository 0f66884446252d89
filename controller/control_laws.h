#pragma once
// The three control laws of yo flight (docs/controller.md has the equations, gains and reasons).
// Each is a small state machine stepped with dt (s) from the tick; none allocates or throws.
#include "controller/mission.h"
#include "model/vehicle_params.h"

namespace glider::controller {

double wrap_pi(double a);  // to (-pi, pi]

// s after a turn (an inflection, a new leg) before the pitch feedback and the trims learn: until
// then the pitch is still swinging onto the new glide.
constexpr double kGlideSettleTime = 60.0;

// Pitch by the moving mass: r_p1 = r_p1_ff + (k_p e + integral k_i e dt) / (d theta / d r_p1),
// e = theta_d - theta, with a deadband on e and a command step below which the command is held
// (no chatter; the drive's own deadband is 0.5 mm).
class PitchControl {
 public:
  struct Gains {
    double k_p = 0.5;            // of the pitch error corrected at once (through the steady gain)
    double k_i = 1.0 / 40.0;     // 1/s
    double error_deadband = 0.5 * 3.14159265358979 / 180.0;  // rad
    double command_step = 0.002;  // m: smaller changes of the command are not sent
    double integral_limit = 0.05; // m
    double default_pitch_per_r_p1 = -2.0;  // rad/m when the mission has none (no neighbouring glide)
  };
  explicit PitchControl(const model::VehicleParams& p) : p_(&p) {}
  void reset() { integral_ = 0.0; have_command_ = false; }
  // Holds the integral (inflections, surfacing).
  double step(const GlideSetpoint& g, double theta_d, double theta, double dt, bool integrate);

 private:
  const model::VehicleParams* p_;
  Gains k_;
  double integral_ = 0.0;
  double command_ = 0.0;
  bool have_command_ = false;
};

// Heading by the rudder, gain-scheduled on the glide: the desired turn rate
// r_d = clamp(e / T, +-r_max) (e = wrap(psi_d - psi)) plus an integral and a yaw-rate damping term,
// divided by the turn rate per rudder angle b of the steady spiral about the glide flown (its sign
// flips in climbs on the UPPGlider): delta = (r_d + I + k_d (r_d - psi_dot)) / b, rate-limited,
// clamped to the rudder limit, the integral frozen while the command saturates (anti-windup).
// In an inflection (|theta| small or its sign against the depth rate) the rudder is centred and the
// integral held: the sign of b is not known there. Near +-pi the turn keeps its direction.
class HeadingControl {
 public:
  struct Gains {
    double time_constant = 25.0;     // s, T
    double max_turn_rate = 0.03;     // rad/s, r_max
    double k_i = 1.0 / 400.0;        // 1/s^2 on e (into rad/s)
    double k_d = 0.5;
    double integral_limit = 0.01;    // rad/s
    double command_rate = 0.035;     // rad/s of command slew (2 deg/s)
    double command_step = 0.0087;    // rad (0.5 deg): smaller changes are not sent
    double error_deadband = 0.0087;  // rad: inside it (and turning slowly) the integral rests
    // Where the turn comes from the bank, against the rudder's own yaw moment (UPPGlider climbs),
    // the response starts the wrong way (non-minimum phase): a slower loop without rate damping.
    // The integral (a turn-rate bias learnt in the dives) is neither updated nor applied there.
    double time_constant_reversed = 150.0;  // s
    double k_d_reversed = 0.0;
  };
  explicit HeadingControl(const model::VehicleParams& p) : p_(&p) {}
  void reset() { integral_ = 0.0; command_ = 0.0; sent_ = 0.0; last_error_ = 0.0; }
  // b: turn rate per rudder angle (1/s) of the phase flown; 0: no steering (rudder centred).
  double step(double psi_d, double psi, double psi_dot, double b, double dt);
  double hold(double dt);  // centre the rudder at the command rate, integral held

 private:
  double slew(double target, double dt);
  const model::VehicleParams* p_;
  Gains k_;
  double integral_ = 0.0;
  double command_ = 0.0;  // rate-limited command
  double sent_ = 0.0;     // last value sent (quantised by command_step)
  double last_error_ = 0.0;
};

// Where to turn: the depth at which to start an inflection so that the vehicle turns at the band
// edge. The overshoot after the switch is predicted as w (c T_pump + t_lag): w the vertical speed,
// T_pump the time the pump needs to reach neutral buoyancy at the depth-dependent rate of the
// vehicle file, c = 2/3 (w falls as sqrt(m0) while m0 falls linearly) corrected after each turn from
// the overshoot measured (one learned factor for bottom turns, one for top turns).
class InflectionPlanner {
 public:
  explicit InflectionPlanner(const model::VehicleParams& p) : p_(&p) {}
  void reset() { factor_[0] = factor_[1] = 1.0; }
  double pump_rate(double depth) const;  // kg/s, the vehicle file's linear fall with depth
  // Predicted overshoot (m, >= 0) if the pump now moves from m_b to m_b_neutral.
  double overshoot(bool bottom, double depth, double vertical_speed, double m_b, double m_b_neutral) const;
  // After a turn: the overshoot that was predicted and the one measured.
  void learn(bool bottom, double predicted, double measured);
  double factor(bool bottom) const { return factor_[bottom ? 0 : 1]; }

 private:
  const model::VehicleParams* p_;
  double factor_[2] = {1.0, 1.0};
  double t_lag_ = 3.0;  // s: moving mass and the hull's heave added mass
};

}  // namespace glider::controller
