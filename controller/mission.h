#pragma once
// A mission: legs of sawtooth (yo) flight, surfacing, and the abort limits the supervisor enforces.
// Read from a YAML file (format: docs/controller.md) and checked against the vehicle before launch:
// a dive deeper than the vehicle's rating, a glide the steady-glide solver (model/steady_glide.h)
// cannot reach inside the moving-mass and pump travel, or a missing abort limit is refused.
// The feed-forward (r_p1, m_b of the steady glide) and the heading gain's schedule (turn rate per
// rudder angle of the steady spiral, model/steady_spiral.h) are computed here, once, so that the
// tick only reads them.
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/geodesy.h"
#include "model/vehicle_params.h"

namespace glider::controller {

// Bad mission file: what() is "file:line: key: message" (key as a dotted path, legs[1].dive_depth).
class MissionError : public std::invalid_argument {
 public:
  explicit MissionError(const std::string& what) : std::invalid_argument(what) {}
};

// One direction of a leg's yo at nominal density: the steady glide and its controls.
struct GlideSetpoint {
  double xi = 0.0;              // glide path angle, rad (< 0 descending)
  double theta = 0.0;           // pitch, rad
  double alpha = 0.0;           // angle of attack, rad
  double V = 0.0;               // speed through the water, m/s
  double m0 = 0.0;              // net buoyancy, kg (> 0 heavy)
  double m_b = 0.0;             // ballast at the nominal density, kg
  double r_p1 = 0.0;            // moving mass, m
  double vertical_speed = 0.0;  // m/s (> 0 descending)
  double horizontal_speed = 0.0;  // m/s through the water
  // d theta / d r_p1 of the steady glide at this m0 (rad/m, < 0: forward pitches the nose down).
  double pitch_per_r_p1 = 0.0;
  // Turn rate per rudder angle of the steady spiral about this glide (1/s; rad/s per rad). Its sign
  // flips between dive and climb on the UPPGlider (docs/simulation.md, the climb turn reversal).
  double turn_rate_per_rudder = 0.0;
};

enum class GlideSpeedSpec { kNetBuoyancy, kSpeed, kVerticalSpeed };

struct Waypoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  Eigen::Vector2d north_east = Eigen::Vector2d::Zero();  // m from the mission origin
};

struct Leg {
  double dive_depth = 0.0;     // m: the bottom band edge
  double dive_altitude = 0.0;  // m above the bottom: also inflect there (0: not used)
  double climb_depth = 0.0;    // m: the top band edge
  double glide_angle = 0.0;    // rad, magnitude of the glide path angle, both directions
  GlideSpeedSpec speed_spec = GlideSpeedSpec::kNetBuoyancy;
  double speed_value = 0.0;    // kg | m/s | m/s after speed_spec
  GlideSetpoint dive;
  GlideSetpoint climb;
  bool has_heading = false;
  double heading = 0.0;        // rad (NED, from north to east)
  std::vector<Waypoint> waypoints;  // flown in order when not empty (then has_heading is false)
  int yos = 0;                 // yos to fly (0: until duration / the last waypoint)
  double duration = 0.0;       // s (0: not used): the leg ends at the first climb top after it
  bool surface_after = true;   // surface at the end of the leg (always after the last leg)
  int line = 0;                // line of the leg in the file (for messages)
};

struct Surfacing {
  double depth = 1.0;            // m: at the surface when shallower
  double gps_fix_timeout = 300;  // s: wait at most this long for a fix
  double interval = 60.0;        // s: at least this long at the surface
  // s of GPS fixes at the surface before the first dive (0: dive at the start). A real glider
  // waits there so that its estimator learns the surface drift (the current) before it goes under
  // blind; without it the first dive's dead reckoning carries the whole current error.
  double first_dive_gps_time = 0.0;
};

// Every limit is required in the file (a missing one is refused); persistences have defaults.
struct AbortLimits {
  double max_depth = 0.0;            // m
  double max_dive_time = 0.0;        // s, submerged without surfacing
  double max_mission_time = 0.0;     // s since the start
  double stall_time = 0.0;           // s without stall_depth_change of depth while it should move
  double stall_depth_change = 1.0;   // m
  double min_battery_voltage = 0.0;  // V
  int max_loop_overruns = 0;         // in a row
  double operator_link_timeout = 0.0;  // s; 0: the mission demands no link
  // Persistences (s): a condition must hold this long before it trips.
  double depth_persistence = 2.0;
  double leak_persistence = 1.0;
  double sensor_stale_persistence = 5.0;  // pressure and IMU
  double estimator_persistence = 30.0;
  double actuator_persistence = 5.0;
  double battery_persistence = 10.0;
};

struct Mission {
  // Glide path angle (rad, > 0) of the surfacing trim (m_b_min, r_p1_min) at nominal density:
  // a last waypoint is given up this far ahead (depth / tan) so that the vehicle surfaces at it.
  double surfacing_glide_angle = 1.5707963267948966;
  std::string name;
  std::string file;
  bool has_origin = false;
  model::GeoOrigin origin;
  bool autostart = false;          // start once the estimate is valid and healthy (no command)
  bool current_correction = true;  // steer against NavState::current_ne toward waypoints
  double waypoint_radius = 10.0;   // m
  std::vector<Leg> legs;
  Surfacing surfacing;
  AbortLimits abort;
};

// d theta / d r_p1 of the steady glide at net buoyancy m0 about r_p1 (rad/m; central difference
// on the inverse problem, model/steady_glide.h); 0 when the neighbouring glides do not exist.
double pitch_per_r_p1(const model::VehicleParams& p, double m0, double r_p1);

// The vehicle's depth rating: the vehicle file's hull.depth_rating (the UPPGlider's 100 m
// operating depth, Table 1).
double vehicle_depth_rating(const model::VehicleParams& vehicle);

// Parses and checks a mission; `file` names it in the messages. Throws MissionError.
Mission parse_mission_yaml(const std::string& text, const std::string& file, const model::VehicleParams& vehicle);
// Reads a regular file of at most 1 MiB and parses it. Throws MissionError (line 0 for I/O errors).
Mission load_mission_file(const std::string& path, const model::VehicleParams& vehicle);

}  // namespace glider::controller
