// Mission files: the shipped ones load, the feed-forward is the vehicle's steady glide, and each
// class of bad input is refused with file:line: key.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "closed_loop.h"
#include "controller/mission.h"
#include "model/steady_glide.h"

namespace glider::controller {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const model::VehicleParams& upp() {
  static const model::VehicleParams p = sim::vehicle("uppglider");
  return p;
}
const model::VehicleParams& rogue() {
  static const model::VehicleParams p = sim::vehicle("rogue");
  return p;
}

// A valid mission; line numbers: name 1, abort 2, its keys 3-9, legs 10, the leg's keys 11-16.
std::string base() {
  return "name: t\n"
         "abort:\n"
         "  max_depth: 50\n"
         "  max_dive_time: 3600\n"
         "  max_mission_time: 7200\n"
         "  stall_time: 120\n"
         "  min_battery_voltage: 13\n"
         "  max_loop_overruns: 10\n"
         "  operator_link_timeout: 0\n"
         "legs:\n"
         "  - dive_depth: 40\n"
         "    climb_depth: 5\n"
         "    glide_angle_deg: 25\n"
         "    net_buoyancy: 0.2\n"
         "    heading_deg: 90\n"
         "    yos: 3\n";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  if (i != std::string::npos) s.replace(i, from.size(), to);
  return s;
}

// The error message of parsing `text`, "" if it parsed.
std::string error_of(const std::string& text, const model::VehicleParams& p = upp()) {
  try {
    parse_mission_yaml(text, "m.yaml", p);
  } catch (const MissionError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(text, where, what)                        \
  do {                                                           \
    const std::string msg_ = error_of(text);                     \
    EXPECT_NE(msg_.find(where), std::string::npos) << msg_;      \
    EXPECT_NE(msg_.find(what), std::string::npos) << msg_;       \
  } while (0)

TEST(MissionFile, BaseParsesWithTheSteadyGlideAsFeedForward) {
  const Mission m = parse_mission_yaml(base(), "m.yaml", upp());
  ASSERT_EQ(m.legs.size(), 1u);
  const Leg& l = m.legs[0];
  EXPECT_DOUBLE_EQ(l.dive_depth, 40.0);
  EXPECT_DOUBLE_EQ(l.climb_depth, 5.0);
  EXPECT_NEAR(l.heading, 90.0 * kDeg, 1e-12);
  EXPECT_EQ(l.yos, 3);
  EXPECT_FALSE(m.autostart);
  // The feed-forward is the model's steady glide for these numbers (glide angle, |m0|).
  const model::SteadyGlide g = model::solve_steady_glide_for_buoyancy(upp(), -25.0 * kDeg, 0.2);
  EXPECT_NEAR(l.dive.xi, -25.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.dive.r_p1, g.r_p1, 1e-12);
  EXPECT_NEAR(l.dive.m_b, g.m_b, 1e-12);
  EXPECT_NEAR(l.climb.xi, 25.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.climb.m0, -0.2, 1e-9);
  // Forward moving mass pitches the nose down (DESIGN.md signs).
  EXPECT_LT(l.dive.pitch_per_r_p1, 0.0);
  EXPECT_LT(l.climb.pitch_per_r_p1, 0.0);
  // docs/simulation.md: the UPPGlider turns with the rudder in dives and against it in climbs.
  EXPECT_GT(l.dive.turn_rate_per_rudder, 0.0);
  EXPECT_LT(l.climb.turn_rate_per_rudder, 0.0);
}

TEST(MissionFile, ShippedMissionsLoad) {
  for (const char* name : {"survey_100m", "paper_section5", "waypoint_box", "surface_test", "demo"}) {
    SCOPED_TRACE(name);
    const Mission m = load_mission_file(sim::mission_path(name), upp());
    EXPECT_FALSE(m.legs.empty());
    EXPECT_EQ(m.name, name);
  }
  const Mission r = load_mission_file(sim::mission_path("rogue_survey"), rogue());
  EXPECT_EQ(r.legs[0].yos, 10);
  const Mission demo = load_mission_file(sim::mission_path("demo"), upp());
  EXPECT_TRUE(demo.autostart);
  const Mission box = load_mission_file(sim::mission_path("waypoint_box"), upp());
  ASSERT_EQ(box.legs[0].waypoints.size(), 4u);
  // The box's first corner is 200 m north of the origin (model/geodesy.h).
  EXPECT_NEAR(box.legs[0].waypoints[0].north_east.x(), 200.0, 0.5);
  EXPECT_NEAR(box.legs[0].waypoints[0].north_east.y(), 0.0, 0.5);
  EXPECT_NEAR(box.legs[0].waypoints[1].north_east.y(), 200.0, 0.5);
}

TEST(MissionFile, OtherSpeedSpecsAndOptionalKeys) {
  std::string t = replace(base(), "    net_buoyancy: 0.2\n", "    speed: 0.4\n");
  t = replace(t, "name: t\n", "name: t\nautostart: true\nsurfacing: {depth: 0.5, interval: 10}\n");
  const Mission m = parse_mission_yaml(t, "m.yaml", upp());
  EXPECT_NEAR(m.legs[0].dive.V, 0.4, 1e-9);
  EXPECT_TRUE(m.autostart);
  EXPECT_DOUBLE_EQ(m.surfacing.depth, 0.5);
  EXPECT_DOUBLE_EQ(m.surfacing.gps_fix_timeout, 300.0);  // default kept
  const Mission v = parse_mission_yaml(replace(base(), "    net_buoyancy: 0.2\n", "    vertical_speed: 0.15\n"),
                                       "m.yaml", upp());
  EXPECT_NEAR(v.legs[0].dive.vertical_speed, 0.15, 1e-9);
  EXPECT_NEAR(v.legs[0].climb.vertical_speed, -0.15, 1e-9);
}

TEST(MissionFile, MalformedYaml) { EXPECT_REFUSED("name: [unclosed\n", "m.yaml:", "malformed YAML"); }

TEST(MissionFile, DuplicateKeys) {
  EXPECT_REFUSED(replace(base(), "name: t\n", "name: t\nname: u\n"), "m.yaml:2: name:", "key given twice (first at line");
  EXPECT_REFUSED(replace(base(), "    yos: 3\n", "    yos: 3\n    yos: 4\n"), "m.yaml:17: legs[0].yos:",
                 "key given twice (first at line");
  EXPECT_REFUSED(replace(base(), "  stall_time: 120\n", "  stall_time: 120\n  stall_time: 100\n"),
                 "m.yaml:7: abort.stall_time:", "key given twice (first at line");
}

TEST(MissionFile, UnknownKeys) {
  EXPECT_REFUSED(base() + "colour: red\n", "m.yaml:17: colour:", "unknown key");
  EXPECT_REFUSED(replace(base(), "    yos: 3\n", "    yos: 3\n    dive_deph: 30\n"), "m.yaml:17: legs[0].dive_deph:",
                 "unknown key");
  EXPECT_REFUSED(replace(base(), "  max_depth: 50\n", "  max_depth: 50\n  max_pitch: 50\n"),
                 "m.yaml:4: abort.max_pitch:", "unknown key");
}

TEST(MissionFile, EveryAbortLimitIsRequired) {
  for (const char* key : {"max_depth", "max_dive_time", "max_mission_time", "stall_time", "min_battery_voltage",
                          "max_loop_overruns", "operator_link_timeout"}) {
    SCOPED_TRACE(key);
    std::string t = base();
    const auto i = t.find(std::string("  ") + key + ":");
    ASSERT_NE(i, std::string::npos);
    t.erase(i, t.find('\n', i) - i + 1);
    EXPECT_REFUSED(t, std::string("m.yaml:3: abort.") + key + ":", "missing");
  }
  const std::string no_abort = base().substr(0, base().find("abort:")) + base().substr(base().find("legs:"));
  EXPECT_REFUSED(no_abort, "abort:", "missing");
}

TEST(MissionFile, ValuesOutOfRangeOrOfTheWrongKind) {
  EXPECT_REFUSED(replace(base(), "glide_angle_deg: 25", "glide_angle_deg: 80"), "m.yaml:13: legs[0].glide_angle_deg:",
                 "out of range");
  EXPECT_REFUSED(replace(base(), "yos: 3", "yos: 0"), "m.yaml:16: legs[0].yos:", "out of range");
  EXPECT_REFUSED(replace(base(), "yos: 3", "yos: 2.5"), "m.yaml:16: legs[0].yos:", "whole number");
  EXPECT_REFUSED(replace(base(), "climb_depth: 5", "climb_depth: -1"), "m.yaml:12: legs[0].climb_depth:",
                 "out of range");
  EXPECT_REFUSED(replace(base(), "dive_depth: 40", "dive_depth: deep"), "m.yaml:11: legs[0].dive_depth:",
                 "finite number");
  EXPECT_REFUSED(replace(base(), "dive_depth: 40", "dive_depth: .nan"), "legs[0].dive_depth:", "finite number");
  EXPECT_REFUSED(replace(base(), "heading_deg: 90", "heading_deg: 400"), "m.yaml:15: legs[0].heading_deg:",
                 "out of range");
  EXPECT_REFUSED(replace(base(), "climb_depth: 5", "climb_depth: 38"), "legs[0].climb_depth:", "at least 3 m");
  EXPECT_REFUSED(replace(base(), "legs:\n", "autostart: maybe\nlegs:\n"), "m.yaml:10: autostart:", "true or false");
  EXPECT_REFUSED(replace(base(), "    net_buoyancy: 0.2\n", ""), "legs[0].net_buoyancy:", "exactly one of");
  EXPECT_REFUSED(replace(base(), "    net_buoyancy: 0.2\n", "    net_buoyancy: 0.2\n    speed: 0.3\n"),
                 "legs[0].net_buoyancy:", "exactly one of");
  EXPECT_REFUSED(replace(base(), "    yos: 3\n", ""), "legs[0].yos:", "give yos or duration");
  EXPECT_REFUSED(replace(base(), "    yos: 3\n", "    yos: 3\n    duration: 100\n"), "legs[0].duration:", "not both");
  EXPECT_REFUSED(replace(base(), "legs:\n  -", "legs: []\nx:\n  -"), "legs:", "");
}

TEST(MissionFile, DeeperThanTheVehicleIsRated) {
  // UPPGlider: rated 100 m (hull.depth_rating, Table 1's operating depth).
  EXPECT_DOUBLE_EQ(vehicle_depth_rating(upp()), 100.0);
  EXPECT_DOUBLE_EQ(vehicle_depth_rating(rogue()), 10.0);  // its tank
  std::string t = replace(base(), "max_depth: 50", "max_depth: 100");
  EXPECT_TRUE(error_of(replace(t, "dive_depth: 40", "dive_depth: 95")).empty());
  EXPECT_REFUSED(replace(t, "dive_depth: 40", "dive_depth: 120"), "m.yaml:11: legs[0].dive_depth:",
                 "deeper than the vehicle's rating 100 m (vehicle 'uppglider', hull.depth_rating)");
  EXPECT_REFUSED(replace(base(), "max_depth: 50", "max_depth: 150"), "m.yaml:3: abort.max_depth:",
                 "deeper than the vehicle's rating 100 m (vehicle 'uppglider', hull.depth_rating)");
  EXPECT_REFUSED(replace(base(), "dive_depth: 40", "dive_depth: 50"), "legs[0].dive_depth:",
                 "not shallower than abort.max_depth");
}

// The rating is the hull's, not the pump's: a hull rated 45 m with a pump rated for 100 m refuses a
// 48 m dive (abort.max_depth at the rating) that the pump could make.
TEST(MissionFile, TheRatingIsTheHullsNotThePumps) {
  model::VehicleParams shallow = upp();
  shallow.depth_rating = 45.0;
  ASSERT_DOUBLE_EQ(shallow.pump.max_depth, 100.0);
  const std::string t = replace(base(), "max_depth: 50", "max_depth: 45");
  EXPECT_TRUE(error_of(replace(t, "dive_depth: 40", "dive_depth: 44"), shallow).empty());
  const std::string deep = replace(t, "dive_depth: 40", "dive_depth: 48");
  EXPECT_NE(error_of(deep, shallow).find("legs[0].dive_depth: 48 m is deeper than the vehicle's rating 45 m "
                                         "(vehicle 'uppglider', hull.depth_rating)"),
            std::string::npos)
      << error_of(deep, shallow);
  EXPECT_TRUE(error_of(replace(base(), "dive_depth: 40", "dive_depth: 48")).empty())
      << "the same dive is fine for the 100 m hull";
}

// The vehicle file must state the rating.
TEST(MissionFile, VehicleFileRequiresTheHullsDepthRating) {
  std::ifstream in(std::string(GLIDER_SOURCE_DIR) + "/model/vehicles/uppglider.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string line = "  depth_rating: {value: 100.0, unit: m}\n";
  const auto at = text.find(line);
  ASSERT_NE(at, std::string::npos);
  auto key_of = [](const std::string& t) {
    try {
      model::parse_vehicle_yaml(t);
    } catch (const model::VehicleFileError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  std::string missing = text;
  missing.erase(at, line.size());
  EXPECT_EQ(key_of(missing), "hull.depth_rating");
  for (const char* bad : {"  depth_rating: {value: -5, unit: m}\n", "  depth_rating: {value: 100, unit: bar}\n",
                          "  depth_rating: {value: 20000, unit: m}\n"}) {
    std::string t = text;
    t.replace(at, line.size(), bad);
    EXPECT_EQ(key_of(t), "hull.depth_rating") << bad;
  }
}

TEST(MissionFile, GlidesTheVehicleCannotFly) {
  // The moving mass would have to sit beyond its 0.3 m travel (a steep glide with little ballast).
  EXPECT_REFUSED(replace(replace(base(), "glide_angle_deg: 25", "glide_angle_deg: 40"), "net_buoyancy: 0.2",
                         "net_buoyancy: 0.1"),
                 "m.yaml:13: legs[0].glide_angle_deg:", "moving mass at r_p1");
  // More ballast than the pump holds (+-0.5 kg less the margin).
  EXPECT_REFUSED(replace(base(), "net_buoyancy: 0.2", "net_buoyancy: 0.48"), "legs[0].glide_angle_deg:",
                 "needs ballast");
  // ROGUE cannot glide shallower than its lift/drag allows (16.1 deg, docs/simulation.md).
  std::string r = replace(base(), "glide_angle_deg: 25", "glide_angle_deg: 10");
  r = replace(r, "    heading_deg: 90\n", "");
  r = replace(replace(r, "max_depth: 50", "max_depth: 10"), "dive_depth: 40", "dive_depth: 8");
  r = replace(r, "climb_depth: 5", "climb_depth: 2");
  const std::string msg = error_of(r, rogue());
  EXPECT_NE(msg.find("legs[0].glide_angle_deg:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot fly this dive"), std::string::npos) << msg;
}

TEST(MissionFile, HeadingOnAVehicleThatCannotSteer) {
  std::string r = replace(replace(base(), "max_depth: 50", "max_depth: 10"), "dive_depth: 40", "dive_depth: 8");
  r = replace(replace(r, "climb_depth: 5", "climb_depth: 2"), "glide_angle_deg: 25", "glide_angle_deg: 35");
  const std::string msg = error_of(r, rogue());
  EXPECT_NE(msg.find("legs[0].heading_deg:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot steer"), std::string::npos) << msg;
  EXPECT_TRUE(error_of(replace(r, "    heading_deg: 90\n", ""), rogue()).empty());
}

TEST(MissionFile, Waypoints) {
  const std::string wp = replace(base(), "    heading_deg: 90\n", "    waypoints: [[59.6, 18.9], [59.601, 18.9]]\n");
  EXPECT_REFUSED(wp, "legs[0].waypoints:", "origin");
  const std::string with_origin = replace(wp, "name: t\n", "name: t\norigin: {lat_deg: 59.6, lon_deg: 18.9}\n");
  const Mission m = parse_mission_yaml(with_origin, "m.yaml", upp());
  ASSERT_EQ(m.legs[0].waypoints.size(), 2u);
  EXPECT_NEAR(m.legs[0].waypoints[1].north_east.x(), 111.4, 0.5);  // 0.001 deg of latitude at 59.6 N
  EXPECT_REFUSED(replace(with_origin, "[59.601, 18.9]", "[59.601]"), "legs[0].waypoints[1]:", "[lat_deg, lon_deg]");
  EXPECT_REFUSED(replace(with_origin, "[59.601, 18.9]", "[95, 18.9]"), "legs[0].waypoints[1]:", "out of range");
  EXPECT_REFUSED(replace(with_origin, "[59.601, 18.9]", "[60.6, 18.9]"), "legs[0].waypoints[1]:", "50 km");
  EXPECT_REFUSED(replace(with_origin, "    yos: 3\n", "    yos: 3\n    heading_deg: 10\n"), "legs[0].waypoints:",
                 "not both");
}

TEST(MissionFile, OnlyRegularFilesOfSaneSize) {
  const auto dir = std::filesystem::temp_directory_path() / ("mission_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto refused = [](const std::string& path, const char* what) {
    try {
      load_mission_file(path, upp());
      ADD_FAILURE() << path << " accepted";
    } catch (const MissionError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path + ":0: <file>:"), std::string::npos) << e.what();
    }
  };
  refused(dir.string(), "not a regular file");
  refused((dir / "absent.yaml").string(), "not a regular file");
  const auto big = dir / "big.yaml";
  {
    std::ofstream f(big);
    f << base();
    f << std::string(2 << 20, '#') << "\n";
  }
  refused(big.string(), "larger than");
  const auto good = dir / "good.yaml";
  {
    std::ofstream f(good);
    f << base();
  }
  EXPECT_EQ(load_mission_file(good.string(), upp()).legs.size(), 1u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace glider::controller
