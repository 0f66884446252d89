#pragma once
// Steady spirals (Graver 2005 ch. 5; Zhang et al. 2012 "Spiraling motion of underwater gliders"):
// the 6-DOF equilibrium of the plant's dynamics (model/plant.h) at fixed controls r_p1, m_b,
// delta_r, in still water.
//
// On a steady spiral the body velocity v and angular velocity omega are constant in the body frame,
// the internal masses are still, and omega is aligned with gravity: omega = Omega R^T e_z, so the
// vehicle turns about the vertical at the rate psi_dot = Omega while phi and theta stay constant.
// The unknowns x = (u, v, w, phi, theta, Omega) solve the six equations v_dot(x) = 0,
// omega_dot(x) = 0 of the full model (Plant::accelerations: added mass, Munk moment, internal
// masses, eq. 21-22 + rudder with the rate damping in the vehicle file's hydro.rate_damping_frame;
// the Munk moment cancelled by the hydrodynamic wrench when hydro.static_moments_include_munk, as
// in the plant). Newton's method with a finite-difference Jacobian and a
// backtracking line search, seeded from the wings-level steady glide at the same r_p1 and m_b
// (solve_glide_from_controls) and continued in the rudder angle from 0 to delta_r.
//
// The NED path is a helix: horizontal speed V_h = |(R v)_xy| around a vertical axis at radius
// V_h / |Omega|, descending at (R v)_z.

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "model/plant.h"
#include "model/state.h"

namespace glider::model {

class SteadySpiralError : public std::invalid_argument {
 public:
  explicit SteadySpiralError(const std::string& what) : std::invalid_argument(what) {}
};

struct SpiralControls {
  double r_p1 = 0.0;     // m
  double m_b = 0.0;      // kg
  double delta_r = 0.0;  // rad (> 0 turns to starboard)
};

struct SteadySpiralOptions {
  double depth = 50.0;            // m, where the spiral is flown (density, free surface)
  int continuation_steps = 8;     // rudder continuation steps from 0 to delta_r
  int max_iterations = 60;        // Newton iterations per continuation step
  double tolerance = 1e-11;       // max |v_dot|, |omega_dot| (m/s^2, rad/s^2) accepted
};

struct SteadySpiral {
  double V = 0.0;          // speed through the water, m/s
  double alpha = 0.0;      // angle of attack, rad
  double beta = 0.0;       // sideslip, rad
  double phi = 0.0;        // roll, rad
  double theta = 0.0;      // pitch, rad
  double turn_rate = 0.0;  // psi_dot = Omega, rad/s (> 0 to starboard)
  double radius = 0.0;     // m; +inf when turn_rate = 0
  double xi = 0.0;         // glide path angle, rad (< 0 descending)
  double horizontal_speed = 0.0;  // m/s
  double vertical_speed = 0.0;    // m/s (> 0 descending)
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // body velocity, m/s
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  // body angular velocity, rad/s
  SpiralControls controls;
  double residual = 0.0;   // max |v_dot|, |omega_dot| at the solution
  int iterations = 0;      // Newton iterations used in all
};

// Solves the steady spiral of `plant`'s vehicle and environment at the given controls (clamped
// to the actuator travel like the plant does). Throws SteadySpiralError when the seed glide does
// not exist, when the water moves (current), or when Newton does not converge.
SteadySpiral solve_steady_spiral(const Plant& plant, const SpiralControls& controls,
                                 const SteadySpiralOptions& options = {});

// A plant State on the spiral at `position` (NED, m) and heading psi (rad).
State steady_spiral_state(const VehicleParams& p, const SteadySpiral& s, const Eigen::Vector3d& position,
                          double psi = 0.0);

}  // namespace glider::model
