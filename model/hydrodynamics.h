#pragma once
// Viscous hydrodynamic forces and moments, paper eq. 21-22 (Leonard & Graver 2001 form), plus a
// rudder term. All functions are allocation-free and never throw. The pieces are exposed
// separately so that the identification code can regress on the same terms.

#include <Eigen/Core>

#include "model/vehicle_params.h"

namespace glider::model {

// Angle of attack and sideslip of the velocity relative to the water, expressed in the body frame
// (paper section 4.2): alpha = atan(V3 / V1), beta = asin(V2 / V), V = |v_rel|.
// alpha uses atan2(V3, V1) so that the flow frame always points along the velocity (the paper's
// atan for V1 > 0). For V < 1e-9 m/s all are 0.
struct FlowAngles {
  double alpha = 0.0;  // rad
  double beta = 0.0;   // rad
  double V = 0.0;      // m/s
};
FlowAngles flow_angles(const Eigen::Vector3d& v_rel_body);

// Rotation flow (wind) frame -> body, R_BW: v_rel_body = R_BW (V, 0, 0)^T =
// (V cos(alpha) cos(beta), V sin(beta), V sin(alpha) cos(beta)).
Eigen::Matrix3d flow_to_body(double alpha, double beta);

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // N m, about the CB
};

// Large-angle taper (an assumption: the paper's fits come from CFD at small angles). The weight
// w(x) = 1 for |x| <= limit, (1 + cos(pi (|x| - limit) / (pi/2 - limit))) / 2 up to |x| = pi/2, and
// 0 beyond (flow from the side or from behind). The coefficient terms use alpha_e = alpha w(alpha),
// beta_e = beta w(beta), and the constant and rudder terms are multiplied by w: for
// |alpha|, |beta| <= limit this is exactly eq. 21-22; flow from behind meets drag only (a glider
// does not glide tail first). Continuous everywhere.
double angle_weight(double angle, double linear_limit);
inline double effective_angle(double angle, double linear_limit) {
  return angle * angle_weight(angle, linear_limit);
}

// The individual terms of eq. 21-22 (each already multiplied by V^2 and its variable), as the paper
// writes them in the flow frame. `damping` = (K_p p, K_q q, K_r r) V^2 is part of T1..T3; its frame
// in the body-frame wrench is k.rate_damping_frame (see hydro_body_wrench).
struct HydroTerms {
  double alpha_e = 0.0;     // effective angles used (rad)
  double beta_e = 0.0;
  double weight = 1.0;      // w(alpha) w(beta): applied to K_L0, K_M0 and the rudder terms
  double drag = 0.0;        // D = max(K_D0 + K_D alpha_e^2, floor) V^2        (N, force is -D along x_w)
  double side_force = 0.0;  // SF = (K_beta beta_e + w K_SF_delta delta_r) V^2 (N, along y_w)
  double lift = 0.0;        // L = (w K_L0 + K_alpha alpha_e) V^2                (N, force is -L along z_w)
  double roll = 0.0;        // T1 = (K_MR beta_e + K_p p) V^2                    (N m)
  double pitch = 0.0;       // T2 = (w K_M0 + K_M alpha_e + K_q q) V^2           (N m)
  double yaw = 0.0;         // T3 = (K_MY beta_e + K_r r + w K_N_delta delta_r) V^2 (N m)
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();  // (K_p p, K_q q, K_r r) V^2, part of T1..T3
};

// Eq. 21-22. omega_body = (p, q, r). scale multiplies everything (density ratio times the
// submerged fraction).
HydroTerms hydro_terms(const FlowAngles& flow, const Eigen::Vector3d& omega_body, double delta_r,
                       const HydroCoefficients& k, double scale = 1.0);
// Eq. 21-22 as vectors in the flow frame: force (-D, SF, -L), moment (T1, T2, T3).
Wrench flow_frame_wrench(const HydroTerms& terms);

// Body-frame hydrodynamic force and moment about the CB, F_b = R_BW (-D, SF, -L) and, with
// k.rate_damping_frame:
//  - kFlow (the literature's form: Graver 2005, Zhang et al.'s Seawing model; the
//    form their K_p, K_q, K_r were fitted in): the whole eq. 22 vector rotated from the flow frame,
//      M_b = R_BW(alpha, beta) ((T1, T2, T3) - damping) + R_BW(alpha_e, beta_e) damping.
//    Within the linear limit alpha_e = alpha, beta_e = beta and this is exactly M_b = R_BW (T1, T2, T3).
//    Beyond it the damping is rotated only by the tapered angles (|alpha_e| <= 38.4 deg for a
//    30 deg limit, 0 at 90 deg and beyond), so that flow from behind (R_BW x_w = -x_b) does not turn
//    the roll damping into anti-damping: there the damping acts about the body axes. For the
//    damping to dissipate (omega . M <= 0) at a rotation alpha_e about y it needs
//    tan^2(alpha_e) < 4 K_p K_r / (K_p - K_r)^2, true up to 52 deg for the UPPGlider, 90 for ROGUE.
//  - kBody: K_p p, K_q q, K_r r about the body axes, the rest rotated,
//      M_b = R_BW ((T1, T2, T3) - damping) + damping,
//    for coefficients measured as body-axis rate derivatives (rotating-arm or forced-oscillation
//    tests, Fossen's K_p, M_q, N_r): damping about the body axes whatever the flow direction.
// The two differ by O(alpha, beta) damping (R_BW - I) damping: a few percent of the turn rate.
// v_rel_body is the CB velocity relative to the water in body axes.
Wrench hydro_body_wrench(const Eigen::Vector3d& v_rel_body, const Eigen::Vector3d& omega_body,
                         double delta_r, const HydroCoefficients& k, double scale = 1.0);

// Munk (potential-flow) moment of the added mass M_f = -diag(X_udot, Y_vdot, Z_wdot) at body
// velocity v = (u, v, w) (paper eq. 11's (M v) x v; the hull's own m_h I contributes nothing):
//   (M_f v) x v = ((M_f22 - M_f33) v w, (M_f33 - M_f11) u w, (M_f11 - M_f22) u v)   (N m)
Eigen::Vector3d munk_moment(const Eigen::Vector3d& v_body, const AddedMass& added_mass);

// The hydrodynamic wrench the plant adds to the rigid-body equations (model/plant.h):
// hydro_body_wrench(v_rel, omega, delta_r, k, scale), and when k.static_moments_include_munk
// (coefficients from steady CFD, which already contain the Munk moment) its moment minus
// munk_scale * munk_moment(v_rel): the rigid-body equations keep their (M v) x v (Kirchhoff),
// and the total moment in a steady flow is eq. 22 alone. The plant passes munk_scale = the
// submerged fraction: its added mass does not scale with density, so at full submersion the
// subtraction cancels its Munk term exactly (total = rho/rho_nominal times eq. 22, the CFD moment
// at that density), and near the surface it fades with the rest of the hydrodynamics.
// Allocation-free, never throws.
Wrench plant_hydro_wrench(const Eigen::Vector3d& v_rel_body, const Eigen::Vector3d& omega_body, double delta_r,
                          const HydroCoefficients& k, const AddedMass& added_mass, double scale,
                          double munk_scale);

}  // namespace glider::model
