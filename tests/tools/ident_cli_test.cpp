// glider-ident added-mass / coefficients as a user runs them: the shipped inputs work, the
// fragments they write load through the vehicle-file parser, and bad input exits 2 with a message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/tools/cli_run.h"
#include "model/vehicle_params.h"

namespace {

const std::string kSrc = GLIDER_SOURCE_DIR;
const std::string kTool = std::string(GLIDER_BINARY_DIR) + "/tools/ident/glider-ident";

using Result = glider::testing::CliResult;

Result run(const std::string& args) { return glider::testing::run_command("cd '" + kSrc + "' && '" + kTool + "' " + args); }

std::string tmp(const std::string& name) { return std::string(GLIDER_BINARY_DIR) + "/ident_cli_test_" + name; }

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The shipped vehicle file with the fragment's section keys replaced by the fragment's.
glider::model::VehicleParams merged(const std::string& fragment, const std::string& section) {
  YAML::Node vehicle = YAML::LoadFile(kSrc + "/model/vehicles/uppglider.yaml");
  const YAML::Node frag = YAML::LoadFile(fragment);
  for (const auto& kv : frag[section]) vehicle[section][kv.first.as<std::string>()] = kv.second;
  YAML::Emitter e;
  e << vehicle;
  return glider::model::parse_vehicle_yaml(e.c_str());
}

}  // namespace

TEST(IdentCli, ToolIsBuilt) {
  std::ifstream f(kTool);
  ASSERT_TRUE(f.good()) << kTool << " is missing: build the glider-ident target";
}

TEST(IdentCli, AddedMassTableAndFragmentLoad) {
  const auto r = run("added-mass --hull tools/ident/data/uppglider_hull.yaml --out " + tmp("am.yaml"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("X_udot"), std::string::npos);
  EXPECT_NE(r.output.find("-0.7738890384"), std::string::npos) << r.output;  // Table 3 column
  const auto vp = merged(tmp("am.yaml"), "added_mass");
  EXPECT_NEAR(vp.added_mass.X_udot, -0.773889038, 1e-9);
  EXPECT_EQ(vp.added_mass.reference_in_file, glider::model::AddedMassReference::kCentreOfBuoyancy);
  EXPECT_LT(vp.added_mass.M_qdot, 0.0);
}

TEST(IdentCli, NoseReferencedFragmentSaysSoAndWarns) {
  const auto r =
      run("added-mass --hull tools/ident/data/uppglider_hull.yaml --reference nose --out " + tmp("am_nose.yaml"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string text = slurp(tmp("am_nose.yaml"));
  EXPECT_NE(text.find("reference: nose"), std::string::npos);
  EXPECT_NE(text.find("WARNING"), std::string::npos);
}

TEST(IdentCli, CoefficientsOnTheShippedSampleAndFragmentLoads) {
  const auto r = run("coefficients --runs tools/ident/data/uppglider_cfd_synthetic.csv --out " + tmp("hydro.yaml"));
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* k : {"K_D0", "K_beta", "K_MR", "K_MY", "K_r", "K_N_delta", "R^2"}) {
    EXPECT_NE(r.output.find(k), std::string::npos) << k;
  }
  const auto vp = merged(tmp("hydro.yaml"), "hydro");
  // Synthesised from Table 4 with 1 % noise: within 1 % of the published values.
  EXPECT_NEAR(vp.hydro.K_alpha, 95.3556, 0.01 * 95.3556);
  EXPECT_NEAR(vp.hydro.K_q, -117.804, 0.01 * 117.804);
}

TEST(IdentCli, BadInputExitsTwoWithAMessage) {
  auto r = run("coefficients --runs /nonexistent/runs.csv");
  EXPECT_EQ(r.status, 2);
  // The strict reader names the file and the reason (was "cannot open runs file").
  EXPECT_NE(r.output.find("cannot read '/nonexistent/runs.csv'"), std::string::npos) << r.output;

  const std::string bad = tmp("bad.csv");
  std::ofstream(bad) << "# frame: body\nalpha,beta,V,Fx,Fy,Fz,Mx,My,Mz\n0,0,0.5,1,0,2,0,0,0\n0,zz,0.5,1,0,2,0,0,0\n";
  r = run("coefficients --runs " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(":4: column 'beta': 'zz' is not a number"), std::string::npos) << r.output;

  std::ofstream(bad) << "# frame: sideways\nalpha,beta,V,Fx,Fy,Fz,Mx,My,Mz\n";
  r = run("coefficients --runs " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown frame 'sideways'"), std::string::npos) << r.output;

  std::ofstream(bad) << "alpha,beta,V,D,SF,L,T1,T2\n0,0,0.5,1,0,2,0,0\n";
  r = run("coefficients --runs " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no complete set of load columns"), std::string::npos) << r.output;

  r = run("added-mass --hull /nonexistent/hull.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot open hull file"), std::string::npos) << r.output;
}

TEST(IdentCli, UnidentifiableRunsAreRefusedByName) {
  // Only the beta = 0 rows of the sample: no sideslip.
  const std::string src = slurp(kSrc + "/tools/ident/data/uppglider_cfd_synthetic.csv");
  std::istringstream in(src);
  std::ofstream out(tmp("nobeta.csv"));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("alpha", 0) == 0) {
      out << line << "\n";
      continue;
    }
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    if (line.substr(c1 + 1, c2 - c1 - 1) == "0") out << line << "\n";
  }
  out.close();
  auto r = run("coefficients --runs " + tmp("nobeta.csv"));
  EXPECT_EQ(r.status, 2);
  for (const char* k : {"K_beta:", "K_MR:", "K_MY:"}) EXPECT_NE(r.output.find(k), std::string::npos) << r.output;
  r = run("coefficients --runs " + tmp("nobeta.csv") + " --fix K_beta=-42.34 --fix K_MR=-16.74 --fix K_MY=20.79");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fixed"), std::string::npos);
}
