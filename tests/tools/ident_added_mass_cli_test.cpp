// glider-ident added-mass on the shipped REMUS 100 Myring hull: its comparison column is the hull
// file's own reference table (Prestero's), and a hull file with an unknown key exits 2 naming it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "tests/tools/cli_run.h"

namespace {

const std::string kSrc = GLIDER_SOURCE_DIR;
const std::string kTool = std::string(GLIDER_BINARY_DIR) + "/tools/ident/glider-ident";

using Result = glider::testing::CliResult;

Result run(const std::string& args) { return glider::testing::run_command("cd '" + kSrc + "' && '" + kTool + "' " + args); }

// The diff (percent) at the end of the table row of `term`.
double diff_percent(const std::string& out, const std::string& term) {
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(term + " ", 0) != 0) continue;
    const auto pct = line.rfind('%');
    const auto start = line.rfind(' ', pct);
    return std::stod(line.substr(start + 1, pct - start - 1));
  }
  return NAN;
}

TEST(IdentAddedMassCli, Remus100ComparesWithPresterosTable) {
  const Result r = run("added-mass --hull tools/ident/data/remus100_hull.yaml");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("hull: Myring profile"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reference table: Prestero 2001"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Table 3"), std::string::npos) << r.output;
  for (const char* term : {"X_udot", "Y_vdot", "Z_wdot", "M_qdot", "N_rdot"}) {
    const double d = diff_percent(r.output, term);
    EXPECT_LT(std::abs(d), 5.0) << term << "\n" << r.output;
  }
}

TEST(IdentAddedMassCli, UnknownHullKeyExitsTwoNamingIt) {
  const std::string path = std::string(GLIDER_BINARY_DIR) + "/ident_am_cli_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "hull: {shape: myring, nose_length: 0.2, mid_length: 0.6, tail_length: 0.5, n: 2, "
                         "tail_angle: 0.4, diameter: 0.2, nose_radius: 0.1}\n";
  const Result r = run("added-mass --hull " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("hull.nose_radius: unknown key"), std::string::npos) << r.output;
  std::remove(path.c_str());
}

}  // namespace
