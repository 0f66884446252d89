#pragma once
// Vehicle parameters of a Graver / Leonard-Graver glider (paper eq. 1-11, 21-22) and the
// vehicle-file loader. Every key of the file is documented in model/vehicles/README.md.
//
// Frames: body x forward, y starboard, z down, origin at the centre of buoyancy (CB).
// Units: SI everywhere (kg, m, s, rad, kg m^2).

#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace glider::model {

// Viscous hydrodynamic coefficients, paper eq. 21-22 (Table 4 for the UPPGlider), in the
// Leonard & Graver sign convention:
//   D  = (K_D0 + K_D alpha^2) V^2        drag (acts along -x of the flow frame)
//   SF = K_beta beta V^2 + K_SF_delta delta_r V^2     side force (flow-frame y)
//   L  = (K_L0 + K_alpha alpha) V^2      lift (acts along -z of the flow frame)
//   T1 = (K_MR beta + K_p p) V^2         roll moment
//   T2 = (K_M0 + K_M alpha + K_q q) V^2  pitch moment
//   T3 = (K_MY beta + K_r r) V^2 + K_N_delta delta_r V^2   yaw moment
// (see model/hydrodynamics.h for the frames and the large-angle taper).
// The coefficients are those at the file's nominal_density; forces scale with rho / rho_nominal.
// The frame of the rate-damping terms K_p p, K_q q, K_r r V^2 of eq. 22 (model/hydrodynamics.h).
enum class RateDampingFrame {
  kFlow,  // the literature's form: the whole moment vector of eq. 22 is in the flow frame and is
          // rotated by R_BW (Graver 2005; Zhang et al., Seawing); for coefficients fitted in that form
  kBody,  // K_p p, K_q q, K_r r about the body axes, only the rest of eq. 22 rotated by R_BW
};

struct HydroCoefficients {
  double K_D0 = 0.0;        // kg/m
  double K_D = 0.0;         // kg/m/rad^2
  double K_beta = 0.0;      // kg/m/rad
  double K_L0 = 0.0;        // kg/m
  double K_alpha = 0.0;     // kg/m/rad
  double K_MR = 0.0;        // kg/rad
  double K_p = 0.0;         // kg s/rad
  double K_M0 = 0.0;        // kg
  double K_M = 0.0;         // kg/rad
  double K_q = 0.0;         // kg s/rad
  double K_MY = 0.0;        // kg/rad
  double K_r = 0.0;         // kg s/rad
  double K_SF_delta = 0.0;  // kg/m/rad: rudder side force per rad per V^2 (< 0: tail pushed to port)
  double K_N_delta = 0.0;   // kg/rad: rudder yaw moment per rad per V^2 (> 0: delta_r > 0 yaws to starboard)
  // Lower bound on the drag coefficient K_D0 + K_D alpha^2 (kg/m). The paper's K_D < 0 makes the
  // drag negative (a thrust) for |alpha| > sqrt(K_D0/|K_D|); a floor of 0 prevents that, a very
  // negative floor (e.g. -1e9) keeps eq. 21 exactly as published.
  double drag_coefficient_floor = 0.0;
  // |alpha|, |beta| (rad) up to which eq. 21-22 are used exactly as published. Beyond it the angle
  // in the coefficient terms tapers smoothly (cosine) to 0 at 90 deg, so that the linear fits are not
  // extrapolated to flow from the side or from behind and the forces stay continuous
  // (see hydrodynamics.h). pi/2 disables the taper.
  double angle_linear_limit = 0.5235987755982988;  // 30 deg
  // Whether the static moment coefficients (K_M0, K_M, K_MR, K_MY) already contain the Munk
  // (potential-flow) moment (M_f v) x v of the added mass. True for coefficients from steady
  // CFD or captive-model runs, which measure the whole moment on a hull held at alpha, beta
  // (UPPGlider, paper section 4.2); false when the Munk term was fitted separately (Leonard &
  // Graver's ROGUE). When true the plant's hydrodynamic moment is eq. 22 minus (M_f v_rel) x v_rel,
  // so that the rigid-body (Kirchhoff) Munk term of eq. 11 is not counted twice; see
  // hydrodynamics.h (plant_hydro_wrench).
  bool static_moments_include_munk = false;
  // Frame of the rate damping (vehicle file: hydro.rate_damping_frame, flow | body).
  RateDampingFrame rate_damping_frame = RateDampingFrame::kFlow;
};

// Which point the added inertia K_pdot, M_qdot, N_rdot is taken about in the file.
enum class AddedMassReference {
  kCentreOfBuoyancy,  // as used by the dynamics
  kNose,              // strip-theory integrals with x measured from the nose (paper eq. 19);
                      // converted to the CB on load (see AddedMass).
};

// Diagonal added mass, paper eq. 12 and Table 3. Values are NEGATIVE (hydrodynamic derivative
// convention); the dynamics use M_f = -diag(X_udot, Y_vdot, Z_wdot), J_f = -diag(K_pdot, M_qdot, N_rdot).
struct AddedMass {
  double X_udot = 0.0;  // kg
  double Y_vdot = 0.0;  // kg
  double Z_wdot = 0.0;  // kg
  double K_pdot = 0.0;  // kg m^2/rad
  double M_qdot = 0.0;  // kg m^2/rad
  double N_rdot = 0.0;  // kg m^2/rad
  // As written in the file. After load_vehicle_file / parse_vehicle_yaml the values above are
  // always about the CB and reference == kCentreOfBuoyancy; the file's choice is kept in
  // reference_in_file. Nose -> CB (parallel axis, added-mass centroid assumed at the CB):
  //   M_qdot_cb = M_qdot_nose - x_cb^2 Z_wdot,  N_rdot_cb = N_rdot_nose - x_cb^2 Y_vdot.
  AddedMassReference reference = AddedMassReference::kCentreOfBuoyancy;
  AddedMassReference reference_in_file = AddedMassReference::kCentreOfBuoyancy;
  double nose_to_cb = 0.0;  // m, distance from the nose to the CB along -x (used for kNose)
};

// Moving-mass actuator: r_p1 travels along body x; r_p2, r_p3 are fixed.
// Dynamics: v_des = clamp(position_gain (e - sign(e) deadband/2), +-rate_max), e = cmd - r_p1
//           (0 when |e| <= deadband; the drive then brakes to a stop),
//           r_p1_ddot = (v_des - r_p1_dot) / velocity_time_constant.
struct MovingMassActuator {
  double r_p1_min = 0.0;                 // m
  double r_p1_max = 0.0;                 // m
  double r_p2 = 0.0;                     // m (fixed)
  double r_p3 = 0.0;                     // m (fixed; > 0 puts the mass below the CB)
  double rate_max = 0.0;                 // m/s
  double position_gain = 0.0;            // 1/s
  double velocity_time_constant = 0.0;   // s
  double deadband = 0.0;                 // m
};

// Ballast pump: m_b_dot = clamp(gain (e - sign(e) deadband/2), +-rate(depth)), e = cmd - m_b (0 when
// |e| <= deadband), where the
// rate falls linearly with depth from rate_surface at z = 0 to rate_at_max_depth at z = max_depth
// (and stays there deeper).
struct BallastPump {
  double m_b_min = 0.0;            // kg (may be negative: m_b is relative to the neutral fill)
  double m_b_max = 0.0;            // kg
  double rate_surface = 0.0;       // kg/s
  double rate_at_max_depth = 0.0;  // kg/s
  double max_depth = 0.0;          // m
  double gain = 0.0;               // 1/s
  double deadband = 0.0;           // kg
};

// Rudder: delta_r_dot = clamp(gain (e - sign(e) deadband/2), +-rate_max), e = cmd - delta_r (0 when
// |e| <= deadband), |delta_r| <= limit.
struct RudderActuator {
  double limit = 0.0;     // rad
  double rate_max = 0.0;  // rad/s
  double gain = 0.0;      // 1/s
  double deadband = 0.0;  // rad
};

// Drop weight: a dense weight (lead) that is part of the hull while attached (its mass is inside
// m_h, its volume inside displaced_mass, the hull's CG at the CB with it) and that the power node's
// burn wire releases in an emergency (vehicle file: drop_weight, optional; mass 0 = none). On
// release its mass, first moment and inertia leave the vehicle, and so does the buoyancy of its
// volume (acting at its position): the net buoyancy falls by mass - nominal_density volume.
struct DropWeight {
  double mass = 0.0;                                   // kg (0: the vehicle has none)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, body frame from the CB
  double volume = 0.0;                                 // m^3, the water it displaces
  bool present() const { return mass > 0.0; }
};

struct VehicleParams {
  std::string name;
  // Hull (rigid body incl. wings and tail), centre of gravity at the CB (paper: r_h = 0).
  double m_h = 0.0;                                   // kg
  Eigen::Matrix3d J_h = Eigen::Matrix3d::Zero();      // kg m^2, about the CB, body axes
  // Moving mass m_bar at r_p = (r_p1, r_p2, r_p3), r_p1 driven by its actuator.
  double m_bar = 0.0;                                 // kg
  MovingMassActuator moving_mass;
  // Fixed trim mass m_w at r_w.
  double m_w = 0.0;                                   // kg
  Eigen::Vector3d r_w = Eigen::Vector3d::Zero();      // m
  // Ballast (variable mass) at the fixed tank position r_b.
  Eigen::Vector3d r_b = Eigen::Vector3d::Zero();      // m
  BallastPump pump;
  // Displaced mass m at nominal_density (volume m / nominal_density). m0 = m_v - m,
  // m_v = m_h + m_bar + m_w + m_b.
  double displaced_mass = 0.0;                        // kg
  double nominal_density = 0.0;                       // kg/m^3
  // Hull geometry, for the free surface (submerged fraction of a cylinder of this diameter).
  double hull_length = 0.0;                           // m
  double hull_diameter = 0.0;                         // m
  // The depth the hull is rated for (vehicle file: hull.depth_rating): missions are refused below it.
  double depth_rating = 0.0;                          // m
  AddedMass added_mass;
  HydroCoefficients hydro;
  RudderActuator rudder;
  DropWeight drop_weight;

  double displaced_volume() const { return displaced_mass / nominal_density; }
  // m_v = m_h + m_bar + m_w + m_b.
  double vehicle_mass(double m_b) const { return m_h + m_bar + m_w + m_b; }
};

// Error in a vehicle file. what() names the key (dotted path, e.g. "hydro.K_D0") and the problem.
class VehicleFileError : public std::runtime_error {
 public:
  VehicleFileError(const std::string& key, const std::string& problem)
      : std::runtime_error("vehicle file: key '" + key + "': " + problem), key_(key), problem_(problem) {}
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string key_;
  std::string problem_;
};

// Parses a vehicle file (YAML, format in model/vehicles/README.md). Throws VehicleFileError on a
// missing key, unknown key, wrong unit, negative mass, value out of range or malformed YAML
// (key "<file>" then). Added mass is returned about the CB.
VehicleParams parse_vehicle_yaml(const std::string& text);
// Reads the file and parses it; an unreadable file throws VehicleFileError with key "<file>".
VehicleParams load_vehicle_file(const std::string& path);

}  // namespace glider::model
