// Mission file parser and pre-launch feasibility check (format: docs/controller.md).
#include "controller/mission.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "model/plant.h"
#include "model/steady_glide.h"
#include "model/steady_spiral.h"
#include "model/yaml_strict.h"

namespace glider::controller {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr std::uintmax_t kMaxFileBytes = 1 << 20;

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

// A YAML mapping read key by key: duplicate keys refused on entry, leftover keys refused by finish().
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node_.IsMap()) fail_at(node_, path_.empty() ? "<top>" : path_, "must be a mapping");
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (!it->first.IsScalar()) fail_at(it->first, path_.empty() ? "<top>" : path_, "keys must be plain names");
      const std::string k = it->first.as<std::string>();
      if (!seen.insert(k).second) fail_at(it->first, key_path(k), "duplicate key");
    }
  }

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  int line() const { return node_.Mark().line + 1; }

  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& key, const std::string& msg) const {
    const int l = n.Mark().line >= 0 ? n.Mark().line + 1 : line();
    throw MissionError(file_ + ":" + std::to_string(l) + ": " + key + ": " + msg);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    if (has(key)) fail_at(node_[key], key_path(key), msg);
    throw MissionError(file_ + ":" + std::to_string(line()) + ": " + key_path(key) + ": " + msg);
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node take(const std::string& key) {
    const YAML::Node n = node_[key];
    if (!n) fail(key, "missing");
    used_.insert(key);
    return n;
  }

  Section sub(const std::string& key) { return Section(take(key), key_path(key), file_); }

  double number(const std::string& key) {
    const YAML::Node n = take(key);
    double x = 0.0;
    if (!model::strict::plain_number(n, x))  // untagged, unquoted, finite: '3' and !!str 3 are text
      fail_at(n, key_path(key), "must be a finite number");
    return x;
  }
  // A number in [lo, hi] (the unit is said in the message).
  double number_in(const std::string& key, double lo, double hi, const char* unit) {
    const double x = number(key);
    if (!(x >= lo && x <= hi))
      fail(key, "out of range: " + format_number(x) + " not in [" + format_number(lo) + ", " + format_number(hi) +
                    "] " + unit);
    return x;
  }
  double optional_in(const std::string& key, double fallback, double lo, double hi, const char* unit) {
    return has(key) ? number_in(key, lo, hi, unit) : fallback;
  }
  int integer_in(const std::string& key, int lo, int hi) {
    const YAML::Node n = take(key);
    long v = 0;
    if (!n.IsScalar() || n.Tag() != "?" || !YAML::convert<long>::decode(n, v)) fail_at(n, key_path(key), "must be a whole number");
    if (v < lo || v > hi)
      fail(key, "out of range: " + std::to_string(v) + " not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(v);
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const YAML::Node n = take(key);
    bool b = false;
    if (!n.IsScalar() || n.Tag() != "?" || !YAML::convert<bool>::decode(n, b)) fail_at(n, key_path(key), "must be true or false");
    return b;
  }
  std::string text(const std::string& key) {
    const YAML::Node n = take(key);
    if (!n.IsScalar()) fail_at(n, key_path(key), "must be a string");
    return n.as<std::string>();
  }

  void finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (!used_.count(k)) fail_at(it->first, key_path(k), "unknown key");
    }
  }

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

// Turn rate per rudder angle of the steady spiral at these controls (0 if the rudder has no effect
// or the spiral does not solve).
double turn_rate_per_rudder(const model::VehicleParams& p, double r_p1, double m_b, double depth) {
  if (p.hydro.K_N_delta == 0.0 && p.hydro.K_SF_delta == 0.0) return 0.0;
  try {
    model::Environment env;
    env.set_density(p.nominal_density);
    model::IntegratorSettings settings;
    const model::Plant plant(p, env, settings);
    model::SteadySpiralOptions opt;
    opt.depth = depth;
    const double delta = 5.0 * kDeg;
    const model::SteadySpiral s = model::solve_steady_spiral(plant, {r_p1, m_b, delta}, opt);
    return s.turn_rate / delta;
  } catch (const std::exception&) {
    return 0.0;
  }
}

GlideSetpoint solve_direction(const model::VehicleParams& p, const Leg& leg, double sign, Section& s,
                              const std::string& angle_key) {
  const double xi = sign * leg.glide_angle;
  const char* dir = sign < 0 ? "dive" : "climb";
  model::SteadyGlide g;
  try {
    switch (leg.speed_spec) {
      case GlideSpeedSpec::kNetBuoyancy: g = model::solve_steady_glide_for_buoyancy(p, xi, leg.speed_value); break;
      case GlideSpeedSpec::kSpeed: g = model::solve_steady_glide(p, xi, leg.speed_value); break;
      case GlideSpeedSpec::kVerticalSpeed:
        g = model::solve_steady_glide(p, xi, leg.speed_value / std::sin(leg.glide_angle));
        break;
    }
  } catch (const model::SteadyGlideError& e) {
    s.fail(angle_key, std::string("the vehicle cannot fly this ") + dir + ": " + e.what());
  }
  // The feed-forward must leave room for the feedback: 5 % of each travel on either side.
  const auto& mm = p.moving_mass;
  const double rm = 0.05 * (mm.r_p1_max - mm.r_p1_min);
  if (g.r_p1 < mm.r_p1_min + rm || g.r_p1 > mm.r_p1_max - rm)
    s.fail(angle_key, std::string("the ") + dir + " needs the moving mass at r_p1 = " + format_number(g.r_p1) +
                          " m, outside its travel [" + format_number(mm.r_p1_min) + ", " +
                          format_number(mm.r_p1_max) + "] m less a 5 % margin (model/steady_glide.h)");
  const double bm = 0.05 * (p.pump.m_b_max - p.pump.m_b_min);
  if (g.m_b < p.pump.m_b_min + bm || g.m_b > p.pump.m_b_max - bm)
    s.fail(angle_key, std::string("the ") + dir + " needs ballast m_b = " + format_number(g.m_b) +
                          " kg, outside the pump's range [" + format_number(p.pump.m_b_min) + ", " +
                          format_number(p.pump.m_b_max) + "] kg less a 5 % margin (model/steady_glide.h)");
  GlideSetpoint out;
  out.xi = g.xi;
  out.theta = g.theta;
  out.alpha = g.alpha;
  out.V = g.V;
  out.m0 = g.m0;
  out.m_b = g.m_b;
  out.r_p1 = g.r_p1;
  out.vertical_speed = g.vertical_speed();
  out.horizontal_speed = g.horizontal_speed();
  out.pitch_per_r_p1 = pitch_per_r_p1(p, g.m0, g.r_p1);
  out.turn_rate_per_rudder = turn_rate_per_rudder(p, g.r_p1, g.m_b, 0.5 * (leg.dive_depth + leg.climb_depth));
  return out;
}

Leg parse_leg(Section& s, const Mission& m, const model::VehicleParams& p) {
  Leg leg;
  leg.line = s.line();
  const double rating = vehicle_depth_rating(p);
  leg.dive_depth = s.number_in("dive_depth", 1.0, 11000.0, "m");
  if (leg.dive_depth > rating)
    s.fail("dive_depth", format_number(leg.dive_depth) + " m is deeper than the vehicle's rating " +
                             format_number(rating) + " m (vehicle '" + p.name + "', hull.depth_rating)");
  if (leg.dive_depth >= m.abort.max_depth)
    s.fail("dive_depth", format_number(leg.dive_depth) + " m is not shallower than abort.max_depth " +
                             format_number(m.abort.max_depth) + " m: the abort would trip in normal flight");
  leg.climb_depth = s.number_in("climb_depth", 0.0, 11000.0, "m");
  if (leg.dive_depth - leg.climb_depth < 3.0)
    s.fail("climb_depth", "the band from climb_depth to dive_depth must be at least 3 m deep");
  leg.dive_altitude = s.optional_in("dive_altitude", 0.0, 0.0, 1000.0, "m");

  leg.glide_angle = s.number_in("glide_angle_deg", 5.0, 60.0, "deg") * kDeg;
  const int n_speed = s.has("net_buoyancy") + s.has("speed") + s.has("vertical_speed");
  if (n_speed != 1) s.fail("net_buoyancy", "give exactly one of net_buoyancy (kg), speed (m/s), vertical_speed (m/s)");
  if (s.has("net_buoyancy")) {
    leg.speed_spec = GlideSpeedSpec::kNetBuoyancy;
    leg.speed_value = s.number_in("net_buoyancy", 1e-3, p.pump.m_b_max - p.pump.m_b_min, "kg");
  } else if (s.has("speed")) {
    leg.speed_spec = GlideSpeedSpec::kSpeed;
    leg.speed_value = s.number_in("speed", 0.05, 2.0, "m/s");
  } else {
    leg.speed_spec = GlideSpeedSpec::kVerticalSpeed;
    leg.speed_value = s.number_in("vertical_speed", 0.01, 1.0, "m/s");
  }
  leg.dive = solve_direction(p, leg, -1.0, s, "glide_angle_deg");
  leg.climb = solve_direction(p, leg, +1.0, s, "glide_angle_deg");

  if (s.has("heading_deg") && s.has("waypoints")) s.fail("waypoints", "give heading_deg or waypoints, not both");
  if (s.has("heading_deg")) {
    leg.has_heading = true;
    leg.heading = s.number_in("heading_deg", -180.0, 360.0, "deg") * kDeg;
  }
  if (s.has("waypoints")) {
    const YAML::Node w = s.take("waypoints");
    const std::string key = s.key_path("waypoints");
    if (!w.IsSequence() || w.size() == 0 || w.size() > 1000)
      s.fail_at(w, key, "must be a list of 1 to 1000 [lat_deg, lon_deg] pairs");
    if (!m.has_origin) s.fail_at(w, key, "waypoints need the mission's origin: {lat_deg, lon_deg}");
    for (std::size_t i = 0; i < w.size(); ++i) {
      const YAML::Node pt = w[i];
      const std::string kp = key + "[" + std::to_string(i) + "]";
      double lat = 0.0, lon = 0.0;
      if (!pt.IsSequence() || pt.size() != 2 || !YAML::convert<double>::decode(pt[0], lat) ||
          !YAML::convert<double>::decode(pt[1], lon) || !std::isfinite(lat) || !std::isfinite(lon))
        s.fail_at(pt, kp, "must be [lat_deg, lon_deg]");
      if (std::abs(lat) > 90.0 || std::abs(lon) > 180.0) s.fail_at(pt, kp, "latitude or longitude out of range");
      Waypoint wp{lat, lon, model::geodetic_to_local(m.origin, lat, lon)};
      if (wp.north_east.norm() > 50e3) s.fail_at(pt, kp, "more than 50 km from the origin");
      leg.waypoints.push_back(wp);
    }
  }
  if ((leg.has_heading || !leg.waypoints.empty()) && std::abs(leg.dive.turn_rate_per_rudder) < 1e-4 &&
      std::abs(leg.climb.turn_rate_per_rudder) < 1e-4)
    s.fail(leg.has_heading ? "heading_deg" : "waypoints",
           "vehicle '" + p.name + "' cannot steer: its rudder turns it by less than 1e-4 rad/s per rad "
           "(hydro.K_N_delta, K_SF_delta); leave the heading out");

  if (s.has("yos")) leg.yos = s.integer_in("yos", 1, 100000);
  if (s.has("duration")) leg.duration = s.number_in("duration", 1.0, 1e8, "s");
  if (leg.yos == 0 && leg.duration == 0.0 && leg.waypoints.empty())
    s.fail("yos", "missing: give yos or duration (or waypoints)");
  if (leg.yos > 0 && leg.duration > 0.0) s.fail("duration", "give yos or duration, not both");
  leg.surface_after = s.boolean("surface_after", true);
  s.finish();
  return leg;
}

}  // namespace

double pitch_per_r_p1(const model::VehicleParams& p, double m0, double r_p1) {
  const double h = 0.005;
  try {
    const model::SteadyGlide a = model::solve_glide_from_controls(p, m0, r_p1 + h);
    const model::SteadyGlide b = model::solve_glide_from_controls(p, m0, r_p1 - h);
    return (a.theta - b.theta) / (2.0 * h);
  } catch (const model::SteadyGlideError&) {
    return 0.0;
  }
}

double vehicle_depth_rating(const model::VehicleParams& vehicle) { return vehicle.depth_rating; }

Mission parse_mission_yaml(const std::string& text, const std::string& file, const model::VehicleParams& p) {
  YAML::Node root;
  try {
    root = model::strict::load(text);  // no key twice in any mapping, keys plain names
  } catch (const model::strict::KeyError& e) {
    std::string problem = e.what();  // "line N: problem"
    const std::size_t colon = problem.find(": ");
    if (e.line() > 0 && colon != std::string::npos) problem = problem.substr(colon + 2);
    const std::string key = e.key() == "<file>" ? "<yaml>" : e.key();
    throw MissionError(file + ":" + std::to_string(e.line() > 0 ? e.line() : 1) + ": " + key + ": " + problem);
  }
  Mission m;
  m.file = file;
  Section top(root, "", file);
  m.name = top.text("name");
  m.autostart = top.boolean("autostart", false);
  m.current_correction = top.boolean("current_correction", true);
  m.waypoint_radius = top.optional_in("waypoint_radius", 10.0, 1.0, 1000.0, "m");
  if (top.has("origin")) {
    Section o = top.sub("origin");
    m.has_origin = true;
    m.origin.lat_deg = o.number_in("lat_deg", -90.0, 90.0, "deg");
    m.origin.lon_deg = o.number_in("lon_deg", -180.0, 180.0, "deg");
    o.finish();
  }
  if (top.has("surfacing")) {
    Section s = top.sub("surfacing");
    m.surfacing.depth = s.optional_in("depth", 1.0, 0.2, 10.0, "m");
    m.surfacing.gps_fix_timeout = s.optional_in("gps_fix_timeout", 300.0, 0.0, 86400.0, "s");
    m.surfacing.interval = s.optional_in("interval", 60.0, 0.0, 86400.0, "s");
    m.surfacing.first_dive_gps_time = s.optional_in("first_dive_gps_time", 0.0, 0.0, 3600.0, "s");
    s.finish();
  }
  {
    const double rating = vehicle_depth_rating(p);
    Section a = top.sub("abort");
    AbortLimits& l = m.abort;
    l.max_depth = a.number_in("max_depth", 1.0, 11000.0, "m");
    if (l.max_depth > rating)
      a.fail("max_depth", format_number(l.max_depth) + " m is deeper than the vehicle's rating " + format_number(rating) +
                              " m (vehicle '" + p.name + "', hull.depth_rating)");
    l.max_dive_time = a.number_in("max_dive_time", 10.0, 1e7, "s");
    l.max_mission_time = a.number_in("max_mission_time", 10.0, 1e8, "s");
    l.stall_time = a.number_in("stall_time", 10.0, 1e5, "s");
    l.min_battery_voltage = a.number_in("min_battery_voltage", 0.0, 1000.0, "V");
    l.max_loop_overruns = a.integer_in("max_loop_overruns", 1, 1000000);
    l.operator_link_timeout = a.number_in("operator_link_timeout", 0.0, 1e7, "s");
    l.stall_depth_change = a.optional_in("stall_depth_change", 1.0, 0.05, 100.0, "m");
    l.depth_persistence = a.optional_in("depth_persistence", 2.0, 0.0, 600.0, "s");
    l.leak_persistence = a.optional_in("leak_persistence", 1.0, 0.0, 600.0, "s");
    l.sensor_stale_persistence = a.optional_in("sensor_stale_persistence", 5.0, 0.0, 600.0, "s");
    l.estimator_persistence = a.optional_in("estimator_persistence", 30.0, 0.0, 3600.0, "s");
    l.actuator_persistence = a.optional_in("actuator_persistence", 5.0, 0.0, 600.0, "s");
    l.battery_persistence = a.optional_in("battery_persistence", 10.0, 0.0, 3600.0, "s");
    a.finish();
  }
  const YAML::Node legs = top.take("legs");
  if (!legs.IsSequence() || legs.size() == 0 || legs.size() > 1000)
    top.fail_at(legs, "legs", "must be a list of 1 to 1000 legs");
  for (std::size_t i = 0; i < legs.size(); ++i) {
    Section s(legs[i], "legs[" + std::to_string(i) + "]", file);
    m.legs.push_back(parse_leg(s, m, p));
  }
  top.finish();
  try {
    const double m0 = model::net_buoyancy_of_ballast(p, p.pump.m_b_min);
    const model::SteadyGlide g = model::solve_glide_from_controls(p, m0, p.moving_mass.r_p1_min);
    if (g.xi > 0.0) m.surfacing_glide_angle = g.xi;
  } catch (const model::SteadyGlideError&) {
    // No steady surfacing glide: no anticipation (the vehicle rises where it gives up the waypoint).
  }
  return m;
}

Mission load_mission_file(const std::string& path, const model::VehicleParams& vehicle) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::is_regular_file(st)) throw MissionError(path + ":0: <file>: not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > kMaxFileBytes)
    throw MissionError(path + ":0: <file>: larger than " + std::to_string(kMaxFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissionError(path + ":0: <file>: cannot be read");
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) throw MissionError(path + ":0: <file>: cannot be read");
  return parse_mission_yaml(text, path, vehicle);
}

}  // namespace glider::controller
