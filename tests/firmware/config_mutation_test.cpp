// Randomized mutation test (issue 11) of the runtime's own input files: the runtime config
// (firmware/config/hil.yaml), a mission (tools/missions/waypoint_box.yaml) and a hull file
// (tools/ident/data/remus100_hull.yaml, the Myring shape). Each seeded mutation -- a number
// replaced by a hostile token, a line given twice, an unknown key, a byte flipped, inserted,
// deleted or the text cut -- is refused with a message naming the file, or read to exactly the
// values written (the fingerprint of every value, compared with the same file with the number
// written canonically). The harness is tests/tools/mutation_harness.h. Then a sample of the
// refused configs and missions goes through `gliderd --check-config`: exit 2, the file named.
#include "../tools/mutation_harness.h"

#include "controller/mission.h"
#include "firmware/config/runtime_config.h"
#include "model/identification/added_mass.h"
#include "model/identification/hull_geometry.h"
#include "model/vehicle_params.h"

namespace {

namespace gf = glider::firmware;
namespace gc = glider::controller;
namespace gi = glider::model::identification;

const std::string kNumber = "[:,\\[] *(-?[0-9][0-9.eE+-]*)[,}\\] ]?";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

Verdict parse_config(const std::string& path) {
  try {
    const gf::RuntimeConfig c = gf::parse_runtime_config(read(path), path);
    std::vector<std::pair<std::string, double>> f;
    const auto& l = c.loop;
    for (double v : {l.rate_hz, l.watchdog_timeout_s, static_cast<double>(l.realtime_priority),
                     static_cast<double>(l.io_realtime_priority), l.lock_memory ? 1.0 : 0.0})
      put(f, "loop", v);
    const auto& s = c.sensors;
    for (double v : {static_cast<double>(s.imu_address), static_cast<double>(s.pressure_address), s.imu_rate_hz,
                     s.imu_mounting_roll_deg, s.imu_mounting_pitch_deg, s.imu_mounting_yaw_deg, s.imu_stale_after_s,
                     s.pressure_stale_after_s, s.water_density, s.surface_pressure})
      put(f, "sensors", v);
    put(f, "estimate_rate_hz", c.telemetry.estimate_rate_hz);
    put(f, "sensor_rate_hz", c.telemetry.sensor_rate_hz);
    put(f, "rotate_bytes", static_cast<double>(c.log.rotate_bytes));
    put(f, "flush_interval_s", c.log.flush_interval_s);
    put(f, "max_command_age_s", c.security.max_command_age_s);
    const auto& h = c.hil;
    for (double v : {static_cast<double>(h.seed), h.current_north, h.current_east, h.plant_dt_s, h.start_depth,
                     h.gps_accuracy, h.gps_velocity_accuracy, h.external_plant ? 1.0 : 0.0})
      put(f, "hil", v);
    return {true, c.vehicle_file + "|" + c.mission_file + "|" + c.telemetry.lcm_url + "|" + c.log.folder + "|" +
                      c.sensors.i2c_device + "|" + print(f)};
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
}

const glider::model::VehicleParams& uppglider() {
  static const glider::model::VehicleParams v =
      glider::model::load_vehicle_file(kRoot + "/model/vehicles/uppglider.yaml");
  return v;
}

void put_glide(std::vector<std::pair<std::string, double>>& f, const gc::GlideSetpoint& g) {
  for (double v : {g.xi, g.theta, g.alpha, g.V, g.m0, g.m_b, g.r_p1, g.vertical_speed}) put(f, "glide", v);
}

Verdict parse_mission(const std::string& path) {
  try {
    const gc::Mission m = gc::parse_mission_yaml(read(path), path, uppglider());
    std::vector<std::pair<std::string, double>> f;
    put(f, "autostart", m.autostart ? 1.0 : 0.0);
    put(f, "current_correction", m.current_correction ? 1.0 : 0.0);
    put(f, "waypoint_radius", m.waypoint_radius);
    put(f, "origin", m.has_origin ? m.origin.lat_deg : -999.0);
    put(f, "origin", m.has_origin ? m.origin.lon_deg : -999.0);
    for (double v : {m.surfacing.depth, m.surfacing.gps_fix_timeout, m.surfacing.interval}) put(f, "surfacing", v);
    const auto& a = m.abort;
    for (double v : {a.max_depth, a.max_dive_time, a.max_mission_time, a.stall_time, a.stall_depth_change,
                     a.min_battery_voltage, static_cast<double>(a.max_loop_overruns), a.operator_link_timeout,
                     a.depth_persistence, a.leak_persistence, a.sensor_stale_persistence, a.estimator_persistence,
                     a.actuator_persistence, a.battery_persistence})
      put(f, "abort", v);
    for (const gc::Leg& l : m.legs) {
      for (double v : {l.dive_depth, l.dive_altitude, l.climb_depth, l.glide_angle,
                       static_cast<double>(l.speed_spec), l.speed_value, l.has_heading ? l.heading : -999.0,
                       static_cast<double>(l.yos), l.duration, l.surface_after ? 1.0 : 0.0})
        put(f, "leg", v);
      put_glide(f, l.dive);
      put_glide(f, l.climb);
      for (const gc::Waypoint& w : l.waypoints) {
        put(f, "wp", w.lat_deg);
        put(f, "wp", w.lon_deg);
      }
    }
    return {true, m.name + "|" + print(f)};
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
}

Verdict parse_hull(const std::string& path) {
  try {
    const gi::HullGeometry h = gi::load_hull_geometry(path);
    std::vector<std::pair<std::string, double>> f;
    // Every value read enters the geometry or the added mass, or is the reference table itself.
    put(f, "length", h.length());
    put(f, "rho", h.rho);
    put(f, "alpha_f", h.alpha_f);
    put(f, "x_cb", h.has_x_cb ? h.x_cb : -999.0);
    for (double x = 0.0; x <= h.length(); x += h.length() / 64.0) put(f, "r", h.radius(x));
    for (const gi::FinSet& s : h.fins)
      for (double v : {static_cast<double>(s.orientation), s.a_fin, s.x_leading_edge, s.chord}) put(f, s.name.c_str(), v);
    const auto am = gi::strip_theory_added_mass(h, glider::model::AddedMassReference::kCentreOfBuoyancy);
    for (double v : {am.X_udot, am.Y_vdot, am.Z_wdot, am.K_pdot, am.M_qdot, am.N_rdot}) put(f, "added_mass", v);
    std::string ref = "none";
    if (h.reference) {
      const auto& r = *h.reference;
      ref = r.name;
      for (const auto& v : {r.X_udot, r.Y_vdot, r.Z_wdot, r.K_pdot, r.M_qdot, r.N_rdot}) put(f, "ref", v.value_or(-999.0));
      put(f, "about_nose", r.about_nose ? 1.0 : 0.0);
      put(f, "paper_fins", r.paper_fin_convention ? 1.0 : 0.0);
    }
    return {true, ref + "|" + print(f)};
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
}

TEST(ConfigMutation, RuntimeConfig) {
  // The bench config with its paths made absolute (the mutated copies live in the build tree).
  std::string text = read(kRoot + "/firmware/config/hil.yaml");
  text = replace_all(text, "../../", kRoot + "/");
  // The LCM URL is a text with numbers in it (a port): out of the value mutations' way.
  text.erase(text.find("  lcm_url:"), text.find('\n', text.find("  lcm_url:")) - text.find("  lcm_url:") + 1);
  Target tg{"runtime_config", text, std::regex(kNumber), "zz_unknown_key: 1.0", parse_config, nullptr, nullptr, nullptr};
  const Tally t = mutate(tg, 1500, 21);
  EXPECT_EQ(t.failures, 0);
  EXPECT_GT(t.refused, 300);
  EXPECT_GT(t.accepted, 100);
  check_cli(t, kBin + "/firmware/gliderd --check-config --config", "");
}

TEST(ConfigMutation, MissionFile) {
  Target tg{"mission", read(kRoot + "/tools/missions/waypoint_box.yaml"), std::regex(kNumber), "zz_unknown_key: 1.0",
            parse_mission, nullptr, nullptr, nullptr};
  // A list item given twice is one more item: a waypoint line twice is one more waypoint.
  tg.after_dup_row = [](const std::string& base, const std::string& mutated) {
    const auto count = [](const std::string& x) {
      std::size_t n = 0;
      for (std::size_t at = x.find("wp="); at != std::string::npos; at = x.find("wp=", at + 3)) ++n;
      return n;
    };
    return count(mutated) == count(base) + 2;
  };
  const Tally t = mutate(tg, 1500, 22);
  EXPECT_EQ(t.failures, 0);
  EXPECT_GT(t.refused, 300);
  EXPECT_GT(t.accepted, 100);
  // Through gliderd: the bench config with this mission.
  std::string cfg = read(kRoot + "/firmware/config/hil.yaml");
  cfg = replace_all(cfg, "../../", kRoot + "/");
  const std::string cfg_path = kBin + "/mutation_mission/gliderd.yaml";
  write(cfg_path, cfg);
  check_cli(t, kBin + "/firmware/gliderd --check-config --config " + cfg_path + " --mission", "");
}

TEST(ConfigMutation, HullFile) {
  Target tg{"hull", read(kRoot + "/tools/ident/data/remus100_hull.yaml"), std::regex(kNumber), "zz_unknown_key: 1.0",
            parse_hull, nullptr, nullptr, nullptr};
  const Tally t = mutate(tg, 1500, 23);
  EXPECT_EQ(t.failures, 0);
  EXPECT_GT(t.refused, 300);
  EXPECT_GT(t.accepted, 100);
  check_cli(t, kBin + "/tools/ident/glider-ident added-mass --hull", "");
}

}  // namespace
