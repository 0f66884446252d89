// glider-ident flight --params: a fitted model (the --out file) applied to a log, predict only.
// Round trip on comet: fitted on the first half, the file applied to the same log reproduces the
// fit's per-sample predictions (to the CSV's 1e-6) and its validation w RMS; the scoring masks
// follow the depth window and the DVL quality rule; bad files exit 2 naming the key.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/cli_run.h"

namespace {

const std::string kSrc = GLIDER_SOURCE_DIR;
const std::string kTool = std::string(GLIDER_BINARY_DIR) + "/tools/ident/glider-ident";
const std::string kComet = kSrc + "/../shared/data/real-glider/slocum_comet_2016-06-23_ctd_flight.csv";

using Result = glider::testing::CliResult;

Result run(const std::string& args) { return glider::testing::run_command("'" + kTool + "' " + args); }

std::string tmp(const std::string& name) {
  return std::string(GLIDER_BINARY_DIR) + "/ident_params_" + std::to_string(::getpid()) + "_" + name;
}

using Table = glider::testing::CsvTable;
using glider::testing::read_csv;

// The RMS (cm/s) printed on the row starting with `label`.
double printed_rms(const std::string& out, const std::string& label) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(label, 0) == 0 && line.size() > 35) return std::stod(line.substr(35));
  }
  return NAN;
}

class FlightParams : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::ifstream(kComet).good()) GTEST_SKIP() << "comet data not found at " << kComet;
    const Result fit = run("flight --ctd " + kComet + " --model steady --fit C_D0,V_g --huber 0 --delay-search 0 --out " +
                           tmp("fm.yaml") + " --predictions " + tmp("fit.csv"));
    ASSERT_EQ(fit.status, 0) << fit.output;
    fit_output_ = fit.output;
  }
  void TearDown() override {
    for (const char* f : {"fm.yaml", "fit.csv", "app.csv", "win.csv", "bad.yaml"}) std::remove(tmp(f).c_str());
  }
  std::string fit_output_;
};

TEST_F(FlightParams, AppliedToTheSameLogReproducesTheFit) {
  const Result app = run("flight --ctd " + kComet + " --params " + tmp("fm.yaml") + " --predictions " + tmp("app.csv"));
  ASSERT_EQ(app.status, 0) << app.output;
  EXPECT_NE(app.output.find("predict only, nothing fitted"), std::string::npos) << app.output;
  const Table a = read_csv(tmp("fit.csv")), b = read_csv(tmp("app.csv"));
  ASSERT_EQ(a.at("time_s").size(), b.at("time_s").size());
  for (const char* c : {"time_s", "w_meas_mps", "w_model_mps", "U_model_mps", "alpha_rad"}) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.at(c).size(); ++i) {
      if (std::isfinite(a.at(c)[i]) && std::isfinite(b.at(c)[i])) worst = std::max(worst, std::abs(a.at(c)[i] - b.at(c)[i]));
    }
    EXPECT_LE(worst, 2.5e-6) << c;
  }
  // The fit's validation w RMS, recomputed from the applied predictions on the fit's validation rows.
  double s2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.at("validation").size(); ++i) {
    if (a.at("validation")[i] != 1.0) continue;
    const double e = b.at("w_model_mps")[i] - b.at("w_meas_mps")[i];
    s2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 1000u);
  EXPECT_NEAR(100.0 * std::sqrt(s2 / n), printed_rms(fit_output_, "w, validation part"), 0.006);
  // Nothing in the applied run is a fit sample.
  for (double f : b.at("fit")) ASSERT_EQ(f, 0.0);
}

TEST_F(FlightParams, ScoresOnlyTheDepthWindowAndTheDvlSamplesThatPass) {
  const Result app = run("flight --ctd " + kComet + " --params " + tmp("fm.yaml") +
                         " --eval-min-depth 10 --eval-max-depth 25 --dvl-min-speed 0.05 --dvl-max-speed 0.8 "
                         "--dvl-median-window 20 --dvl-max-median-dev 0.05 --predictions " + tmp("win.csv"));
  ASSERT_EQ(app.status, 0) << app.output;
  const Table t = read_csv(tmp("win.csv"));
  std::size_t nw = 0, nu = 0;
  for (std::size_t i = 0; i < t.at("time_s").size(); ++i) {
    if (t.at("validation")[i] == 1.0) {
      ++nw;
      EXPECT_GE(t.at("depth_m")[i], 10.0);
      EXPECT_LE(t.at("depth_m")[i], 25.0);
    }
    if (t.at("dvl_scored")[i] == 1.0) {
      ++nu;
      EXPECT_EQ(t.at("validation")[i], 1.0);
      EXPECT_GE(t.at("U_meas_mps")[i], 0.05);
      EXPECT_LE(t.at("U_meas_mps")[i], 0.8);
    }
  }
  EXPECT_GT(nw, 500u);
  EXPECT_GT(nu, 200u);
  // The printed n is the number of scored samples.
  std::istringstream in(app.output);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("w, scored  ", 0) == 0) {
      EXPECT_EQ(std::stoul(line.substr(line.rfind(' ') + 1)), nw) << line;
    }
    if (line.rfind("U vs DVL, scored  ", 0) == 0) {
      EXPECT_EQ(std::stoul(line.substr(line.rfind(' ') + 1)), nu) << line;
    }
  }
}

TEST_F(FlightParams, BadParamsFilesAndFitOptionsAreRefused) {
  std::ifstream in(tmp("fm.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string good = ss.str();
  std::ofstream(tmp("bad.yaml")) << good << "  drag_factor: 2\n";
  Result r = run("flight --ctd " + kComet + " --params " + tmp("bad.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("flight_model.drag_factor: unknown key"), std::string::npos) << r.output;
  std::string edited = good;
  const auto at = edited.find("  aspect_ratio: 7.000");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, 21, "  aspect_ratio: 9.000");
  std::ofstream(tmp("bad.yaml")) << edited;
  r = run("flight --ctd " + kComet + " --params " + tmp("bad.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("do not follow from aspect_ratio"), std::string::npos) << r.output;
  r = run("flight --ctd " + kComet + " --params " + tmp("fm.yaml") + " --fit C_D0");
  EXPECT_EQ(r.status, 2);
  r = run("flight --ctd " + kComet + " --params /nonexistent/fm.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;
}

}  // namespace
