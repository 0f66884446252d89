// The EKF over the Slocum "comet" log (docs/estimator.md, "Real data: comet"): at every surfacing
// the position before the first good fix against that fix, beside the Slocum's own on-board dead
// reckoning. The goal (at least 2x smaller than the Slocum's own) is asserted because the
// replay reaches it (the figures and the variants tried are in the doc); the rest are physical
// requirements: finite, causal (the estimate at a fix equals that of a replay stopped before it),
// deterministic, better than a constant-speed DR once the current has been learnt. The loader's
// other formats (SG542, SEA035) and its bad-input messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "estimator/estimator_config.h"
#include "tools/replay/real_log.h"
#include "tools/replay/real_replay.h"

namespace glider::tools::realnav {
namespace {

const std::string kSrc = GLIDER_SOURCE_DIR;
const std::string kBin = GLIDER_BINARY_DIR;
const std::string kData = kSrc + "/../shared/data/real-glider/";

// The real logs live beside the repository (../shared), not in it: without them these tests skip,
// as the other real-data tests do.
#define SKIP_WITHOUT_REAL_LOGS()                                                              \
  if (!std::ifstream(kData + "slocum_comet_2016-06-23_nav.csv").good())                       \
  GTEST_SKIP() << "real glider logs not found at " << kData

std::string tmp(const std::string& name) {
  return kBin + "/real_nav_" + std::to_string(::getpid()) + "_" + name;
}

int run(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  std::string o;
  while (fgets(buf.data(), buf.size(), p)) o += buf.data();
  if (out) *out = o;
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The flight model fitted by glider-ident flight on the first half of comet (the committed
// tools/replay/data/comet_flight_first_half.yaml), applied to the whole log with --params.
const FlightSpeed& comet_speed() {
  static const FlightSpeed s = [] {
    const std::string pred = tmp("comet_pred.csv");
    std::string out;
    const int rc = run("'" + kBin + "/tools/ident/glider-ident' flight --ctd '" + kData +
                           "slocum_comet_2016-06-23_ctd_flight.csv' --params '" + kSrc +
                           "/tools/replay/data/comet_flight_first_half.yaml' --predictions '" + pred + "'",
                       &out);
    EXPECT_EQ(rc, 0) << out;
    FlightSpeed f = load_flight_predictions(pred);
    std::remove(pred.c_str());
    return f;
  }();
  return s;
}

const RealLog& comet_log() {
  static const RealLog log = [] {
    LoadOptions lo;
    lo.pitch_scale = 0.86;  // the comet author's tilt correction, as the flight model's CTD file has it
    lo.pitch_offset = -0.004;
    return load_real_log(kData + "slocum_comet_2016-06-23_nav.csv", lo);
  }();
  return log;
}

ReplayOptions comet_options() {
  ReplayOptions o;
  const std::string cfg = kSrc + "/tools/replay/slocum_replay.yaml";
  o.config = estimator::parse_estimator_config(YAML::LoadFile(cfg), cfg);
  return o;
}

TEST(CometReplay, EveryDiveEndsAtLeastTwiceCloserThanTheSlocumsOwnDeadReckoning) {
  SKIP_WITHOUT_REAL_LOGS();
  const RealLog& log = comet_log();
  EXPECT_NEAR(log.declination_rad, 0.068068, 1e-6);  // -m_gps_mag_var of comet
  const ReplayResult r = run_replay(log, comet_speed(), comet_options());
  EXPECT_TRUE(r.all_finite);
  EXPECT_EQ(r.skipped_updates, 0u);
  // comet's three dives that surface for a fix (the top inflections in between stay under 1 m for
  // a few seconds without a fix).
  ASSERT_EQ(r.surfacings.size(), 3u);
  for (std::size_t k = 0; k < r.surfacings.size(); ++k) {
    const Surfacing& s = r.surfacings[k];
    std::printf("surfacing %zu at %.1f: %.0f s under, %.0f m through the water; EKF %.1f m (sigma %.1f), Slocum DR %.1f m, "
                "constant-speed %.1f m, ratio %.2f\n",
                k + 1, s.fix_time_s, s.time_under_s, s.distance_through_water_m, s.ekf_error_m, s.ekf_sigma_m,
                s.dr_error_m, s.constant_speed_error_m, s.ratio());
    ASSERT_TRUE(std::isfinite(s.ekf_error_m) && std::isfinite(s.dr_error_m));
    EXPECT_GE(s.ratio(), 2.0) << "surfacing " << k + 1;  // the goal
    // The filter's own 3-sigma covers its error (a consistency requirement, not a tuning).
    EXPECT_LT(s.ekf_error_m, 3.0 * s.ekf_sigma_m) << "surfacing " << k + 1;
    // Once a dive has shown the current, better than dead reckoning at constant speed without it.
    if (k > 0) {
      EXPECT_LT(s.ekf_error_m, s.constant_speed_error_m) << "surfacing " << k + 1;
    }
  }
}

TEST(CometReplay, TheEstimateAtAFixHasNotSeenItNorAnythingAfter) {
  SKIP_WITHOUT_REAL_LOGS();
  const ReplayResult full = run_replay(comet_log(), comet_speed(), comet_options());
  ASSERT_FALSE(full.surfacings.empty());
  for (const Surfacing& s : full.surfacings) {
    ReplayOptions o = comet_options();
    o.stop_at_s = s.fix_time_s;  // no fix at or after it, no row after it
    const ReplayResult cut = run_replay(comet_log(), comet_speed(), o);
    // Bit-identical: the filter is deterministic and the compared estimate saw only the past.
    EXPECT_EQ(cut.final_ne.x(), s.ekf_ne.x()) << s.fix_time_s;
    EXPECT_EQ(cut.final_ne.y(), s.ekf_ne.y()) << s.fix_time_s;
  }
}

TEST(RealLogLoader, ReadsTheSeagliderAndSeaExplorerLogsThroughTheSameInterface) {
  SKIP_WITHOUT_REAL_LOGS();
  const RealLog sg = load_real_log(kData + "seaglider_sg542_2016_dives304-317.csv");
  EXPECT_EQ(sg.format, LogFormat::kSeaglider);
  EXPECT_NEAR(sg.declination_rad, -25.0 * M_PI / 180.0, 1e-9);  // the file's magnetic_variation
  // 3 fixes per dive, the first of each repeating the previous dive's last: 14 dives, 30 distinct.
  EXPECT_EQ(sg.fixes.size(), 30u);
  EXPECT_TRUE(sg.dead_reckoning.empty());  // lat/lon there is the basestation's post-processed track
  EXPECT_EQ(sg.actuator_names.size(), 3u);
  const RealLog se = load_real_log(kData + "seaexplorer_sea035_m10_2019-06.csv");
  EXPECT_EQ(se.format, LogFormat::kSeaExplorer);
  EXPECT_NEAR(se.declination_rad, 17.0 * M_PI / 180.0, 1e-9);
  EXPECT_TRUE(se.dead_reckoning.empty()) << "its position under water only repeats the last fix";
  EXPECT_FALSE(se.notes.empty());
  EXPECT_GT(se.fixes.size(), 100u);
  for (const RealLog* l : {&sg, &se}) {
    ASSERT_EQ(l->heading_rad.size(), l->rows());
    for (std::size_t i = 0; i < l->rows(); ++i)
      if (std::isfinite(l->heading_rad[i])) {
        ASSERT_LE(std::abs(l->heading_rad[i]), M_PI);
      }
  }
}

TEST(RealLogLoader, BadInputNamesTheFileLineAndColumnAndTheCliExitsTwo) {
  SKIP_WITHOUT_REAL_LOGS();
  const std::string bad = tmp("bad_nav.csv");
  {
    std::ifstream in(kData + "slocum_comet_2016-06-23_nav.csv");
    std::ofstream out(bad);
    std::string line;
    for (int i = 0; i < 20 && std::getline(in, line); ++i) {
      if (i == 5) {  // line 6: pitch_rad (column 4) not a number
        std::size_t c = 0;
        for (int k = 0; k < 3; ++k) c = line.find(',', c) + 1;
        line = line.substr(0, c) + "nose-up" + line.substr(line.find(',', c));
      }
      out << line << "\n";
    }
  }
  try {
    load_real_log(bad);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(bad + ":6"), std::string::npos) << m;
    EXPECT_NE(m.find("pitch_rad"), std::string::npos) << m;
  }
  std::string out;
  EXPECT_EQ(run("'" + kBin + "/tools/replay/glider-real-replay' '" + bad + "' --speed x --config '" + kSrc +
                    "/tools/replay/slocum_replay.yaml'",
                &out),
            2)
      << out;
  EXPECT_NE(out.find(":6"), std::string::npos) << out;
  // A pitch in degrees (out of range) names the column too.
  {
    std::ofstream f(bad);
    f << "time_s,depth_m,pressure_pa,pitch_rad,roll_rad,heading_rad,gps_lat_deg,gps_lon_deg,gps_status,dr_state,"
         "lat_dr_deg,lon_dr_deg\n";
    for (int i = 0; i < 12; ++i) f << 1000 + i << ",1,1e4," << (i == 7 ? "-25" : "-0.4") << ",0,1,,,,1,54,15\n";
  }
  try {
    load_real_log(bad);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":9: column 'pitch_rad'"), std::string::npos) << e.what();
  }
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace glider::tools::realnav
