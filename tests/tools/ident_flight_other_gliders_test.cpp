// glider-ident flight on the other gliders of ../shared/data/real-glider/ through the generic CSV
// reader: the Seaglider SG542 (pressure, pitch, VBD in cc, in-situ density) and the SeaExplorer
// SEA035 (depth only, ballast in cc, no CTD: a constant density). Stated requirements: the log is
// split in time at a surfacing (no half-yo is cut), the held-back dives and climbs are each scored
// and each beats the no-skill constant-rate model; bad input names the file and the column, exit 2.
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

const std::string kTool = std::string(GLIDER_BINARY_DIR) + "/tools/ident/glider-ident";
const std::string kData = std::string(GLIDER_SOURCE_DIR) + "/../shared/data/real-glider/";
const std::string kSg542 = kData + "seaglider_sg542_2016_dives304-317.csv";
const std::string kSea035 = kData + "seaexplorer_sea035_m10_2019-06.csv";
const std::string kSgCols = " --col-pitch pitch_rad --col-ballast vbd_cc --col-speed '' --mass 53.125";
const std::string kSeaCols =
    " --col-depth depth_m --col-pitch pitch_rad --col-ballast ballast_cc --col-density '' --col-speed '' "
    "--rho0 1025 --mass 59";

using Result = glider::testing::CliResult;

Result run(const std::string& args) { return glider::testing::run_command("'" + kTool + "' " + args); }

std::string tmp(const std::string& name) {
  return std::string(GLIDER_BINARY_DIR) + "/ident_other_" + std::to_string(::getpid()) + "_" + name;
}

using Table = glider::testing::CsvTable;
using glider::testing::read_csv;

double printed_rms(const std::string& out, const std::string& label) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(label, 0) == 0 && line.size() > 35 && line.find_first_of("0123456789", 35) != std::string::npos)
      return std::stod(line.substr(35));
  }
  return NAN;
}

// The fit part ends at a surfacing: the glider comes shallower than surface_m between the last fit
// sample and the first validation sample, so no half-yo holds samples of both parts.
void expect_split_at_surfacing(const Table& p, double surface_m) {
  const auto& fit = p.at("fit");
  const auto& val = p.at("validation");
  const auto& z = p.at("depth_m");
  std::size_t last_fit = 0, first_val = z.size();
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (fit[i] == 1.0) last_fit = i;
    if (val[i] == 1.0 && first_val == z.size()) first_val = i;
  }
  ASSERT_LT(last_fit, first_val) << "validation samples before the end of the fit part";
  double min_between = 1e9;
  for (std::size_t i = last_fit; i <= first_val; ++i) min_between = std::min(min_between, z[i]);
  EXPECT_LT(min_between, surface_m) << "the glider does not surface between the fit and validation parts";
  for (std::size_t i = first_val; i < z.size(); ++i) EXPECT_NE(fit[i], 1.0) << "fit sample after the split";
}

void expect_dives_and_climbs_beat_no_skill(const std::string& out) {
  const double no_skill = printed_rms(out, "w, validation, no-skill constant");
  const double dives = printed_rms(out, "w, validation, dives");
  const double climbs = printed_rms(out, "w, validation, climbs");
  ASSERT_TRUE(std::isfinite(no_skill) && std::isfinite(dives) && std::isfinite(climbs)) << out;
  EXPECT_LT(dives, no_skill) << out;
  EXPECT_LT(climbs, no_skill) << out;
}

TEST(IdentFlightOtherGliders, SeagliderIsSplitAtASurfacingAndDivesAndClimbsBeatNoSkill) {
  if (!std::ifstream(kSg542).good()) GTEST_SKIP() << "SG542 data not found at " << kSg542;
  const std::string pred = tmp("sg542.csv");
  const Result r = run("flight --csv " + kSg542 + kSgCols + " --fit-min-depth 20 --split-at surfacing --delay-search 0 --predictions " + pred);
  ASSERT_EQ(r.status, 0) << r.output;
  expect_split_at_surfacing(read_csv(pred), 3.0);
  expect_dives_and_climbs_beat_no_skill(r.output);
  std::remove(pred.c_str());
}

TEST(IdentFlightOtherGliders, SeaExplorerWithoutCtdIsSplitAtASurfacingAndSaysTheDensityIsConstant) {
  if (!std::ifstream(kSea035).good()) GTEST_SKIP() << "SEA035 data not found at " << kSea035;
  const std::string pred = tmp("sea035.csv");
  const Result r = run("flight --csv " + kSea035 + kSeaCols + " --split-at surfacing --surface-depth 2 --fit-min-depth 10 --eval-min-depth 10 "
                       "--delay-search 0 --predictions " + pred);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("using rho0 = 1025"), std::string::npos) << r.output;
  expect_split_at_surfacing(read_csv(pred), 3.0);
  expect_dives_and_climbs_beat_no_skill(r.output);
  std::remove(pred.c_str());
}

// A copy of the first rows of SG542 with one column rewritten by `edit`.
std::string edited_sg542(const std::string& name, const std::string& column,
                         std::string (*edit)(const std::string&)) {
  std::ifstream in(kSg542);
  std::ofstream out(tmp(name));
  std::string line;
  const auto chomp = [](std::string& l) {  // the shipped file has CRLF line ends
    if (!l.empty() && l.back() == '\r') l.pop_back();
  };
  std::getline(in, line);
  chomp(line);
  out << line << "\n";
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  std::size_t col = 0;
  while (col < names.size() && names[col] != column) ++col;
  for (int k = 0; k < 1500 && std::getline(in, line); ++k) {
    chomp(line);
    std::stringstream r(line);
    std::string c, joined;
    for (std::size_t i = 0; std::getline(r, c, ','); ++i) {
      if (i) joined += ",";
      joined += (i == col) ? edit(c) : c;
    }
    if (!line.empty() && line.back() == ',') joined += ",";
    out << joined << "\n";
  }
  return tmp(name);
}

TEST(IdentFlightOtherGliders, BadSeagliderFilesNameTheFileAndTheColumn) {
  if (!std::ifstream(kSg542).good()) GTEST_SKIP() << "SG542 data not found at " << kSg542;
  // The density column present but empty: the complete-row count names it.
  const std::string no_rho = edited_sg542("no_rho.csv", "density_insitu_kgm3", [](const std::string&) {
    return std::string();
  });
  Result r = run("flight --csv " + no_rho + kSgCols + " --delay-search 0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(no_rho), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'density_insitu_kgm3' (density) has only 0 values"), std::string::npos) << r.output;
  // Pitch in degrees: the file, its line and its column.
  const std::string deg = edited_sg542("deg.csv", "pitch_rad", [](const std::string& v) {
    return v.empty() ? v : std::to_string(std::stod(v) * 57.29577951308232);
  });
  r = run("flight --csv " + deg + kSgCols + " --delay-search 0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(deg + ": line 2: column 'pitch_rad' (pitch, rad)"), std::string::npos) << r.output;
  // Afloat a SeaExplorer reads ~1.2 m: with the Slocum's 1 m surface there is no surfacing to split at.
  if (std::ifstream(kSea035).good()) {
    r = run("flight --csv " + kSea035 + kSeaCols + " --split-at surfacing --delay-search 0");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("no surfacing after"), std::string::npos) << r.output;
  }
  r = run("flight --csv " + kSg542 + kSgCols + " --split-at top");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--split-at"), std::string::npos) << r.output;
  // A misspelt buoyancy-engine column is named with the file.
  r = run("flight --csv " + kSg542 + " --col-pitch pitch_rad --col-ballast vbd --col-speed ''");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("column 'vbd' missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(kSg542), std::string::npos) << r.output;
  std::remove(no_rho.c_str());
  std::remove(deg.c_str());
}

}  // namespace
