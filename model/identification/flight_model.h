#pragma once
// Flight model of a buoyancy-driven glider in its vertical plane, as identified from flight logs:
// the steady-state model of Merckelbach et al. (2019, JTECH 36, 281-296; "M19" below) and the
// same force balance with the glider's (added) inertia integrated in time (M19's dynamic model).
//
// Forces (M19 section 2), per sample:
//   net buoyancy  F_B = g ( rho (V_g (1 - epsilon P + alpha_T (T - T_ref)) + dV_b + V_air P_atm / (P_atm + P)) - m )
//                 (> 0 up; the thermal term as the Seaglider basestation's therm_expan, 0 where T is not logged)
//   lift          L   = 1/2 rho S U^2 (a_w + a_h) alpha
//   drag          D   = 1/2 rho S U^2 (C_D0 + C_D1 alpha^2),  C_D1 = a_w^2 / (pi e AR) + C_D1_hull
//   wing lift slope (Whicker & Fehlner, as used by M19): a_w = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 Omega) + 4))
// Angles: theta pitch (> 0 nose up) = pitch_scale * theta_sensor + pitch_offset; glide angle
// gamma = theta + alpha (> 0 climbing); alpha has the sign of theta. Velocities: u horizontal
// (forward), w vertical (> 0 up), U = |(u, w)| the speed through water.
//
// Steady state: alpha solves  C_D0 + C_D1 alpha^2 = (a_w + a_h) alpha tan(theta + alpha)
// (the lift-to-drag balance along the path), then U^2 = 2 F_B sin(gamma) / (rho S C_D(alpha)).
// Dynamic: the body-frame mass diag(m (1 + k1), m (1 + k2)) (k1, k2 added-mass fractions along and
// across the hull, M19's values) accelerates under F_B, L and D; pitch comes from the log.
#include <vector>

#include "model/identification/flight_log.h"

namespace glider::model::identification {

struct FlightParams {
  // Fitted by default.
  double C_D0 = 0.15;        // - parasitic drag coefficient (M19: ~0.15 for a Slocum)
  double V_g = 0.0697;       // m^3 vehicle volume at zero pressure, ballast at 0
  // Fittable.
  double a_h = 3.8;          // 1/rad hull lift slope (M19 / gliderflight default 3.8)
  double epsilon = 5e-10;    // 1/Pa hull compressibility (M19: 5e-10)
  double pitch_scale = 1.0;  // - theta = pitch_scale * sensor + pitch_offset
  double pitch_offset = 0.0; // rad
  double V_air = 0.0;        // m^3 free air trapped outside the pressure hull (fairings, wet tail
                             // cone), at the surface; it compresses isothermally: V_air P_atm/(P_atm + P)
  double alpha_T = 0.0;      // 1/K volumetric thermal expansion of the hull (aluminium: 7e-5; the
                             // Seaglider basestation's therm_expan 7.05e-5); 0: not modelled
  double T_ref = 10.0;       // deg C temperature at which the volume is V_g (fixed)
  // Fixed (vehicle description).
  double mass = 70.0;        // kg vehicle mass (scale weight)
  double S = 0.1;            // m^2 reference (wing) area
  double aspect_ratio = 7.0; // - wing aspect ratio AR
  double sweep = 0.7505;     // rad wing sweep Omega (43 deg)
  double oswald = 0.8;       // - Oswald efficiency e
  double C_D1_hull = 9.7;    // 1/rad^2 hull induced drag (M19)
  double k1 = 0.2;           // - added mass along the hull, fraction of mass (M19)
  double k2 = 0.92;          // - added mass across the hull, fraction of mass (M19)

  double a_w() const;        // 1/rad wing lift slope
  double lift_slope() const { return a_w() + a_h; }
  double C_D1() const;       // 1/rad^2
};

// One steady glide. valid is false when no glide is possible: pitch too shallow for the lift
// balance (stall) or net buoyancy and pitch of opposite sense; then U = u = w = 0.
struct SteadyGlide {
  double alpha = 0.0;  // rad
  double U = 0.0;      // m/s
  double u = 0.0;      // m/s horizontal
  double w = 0.0;      // m/s vertical, > 0 up
  bool valid = false;
};

// Angle of attack from the lift balance for pitch theta (rad, already corrected), safeguarded
// Newton on [0, 0.35] rad in |alpha|. Returns NaN when no root exists (|theta| too small).
double angle_of_attack(const FlightParams& p, double theta);

// Net buoyancy force (N, > 0 up) at gauge pressure P (Pa), density rho, engine volume dV_b (m^3) and
// water temperature (deg C; NaN: no thermal term).
double net_buoyancy(const FlightParams& p, double pressure_pa, double rho, double ballast_m3,
                    double temperature_degc = kNaN);

SteadyGlide steady_glide(const FlightParams& p, double theta, double net_buoyancy_n, double rho);

enum class FlightModelKind { kSteady, kDynamic };

struct FlightPrediction {
  std::vector<double> w;      // m/s, > 0 up
  std::vector<double> U;      // m/s speed through water
  std::vector<double> alpha;  // rad
};

// Runs the model over the log. Dynamic: RK4 with steps <= max_step_s (the glide relaxes in ~10 s), inputs linear between
// samples; the state is reset to rest shallower than surface_depth_m and after gaps longer than
// max_gap_s (then restarted from the steady glide when under water). Pre-condition: s cleaned.
FlightPrediction predict(const FlightParams& p, const FlightSeries& s, FlightModelKind kind,
                         double surface_depth_m = 0.5, double max_step_s = 1.0,
                         double max_gap_s = 30.0);

}  // namespace glider::model::identification
