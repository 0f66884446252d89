// glider-sim's water density when the scenario gives none: the vehicle's nominal density (the one
// its displaced mass is stated at, and the one `glider-sim spiral` and `steady` use), said so in
// the run summary.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "model/vehicle_params.h"
#include "runner.h"
#include "scenario.h"

namespace glider::sim {
namespace {

const std::string kRoot = GLIDER_SOURCE_DIR;

model::VehicleParams rogue() { return model::load_vehicle_file(kRoot + "/model/vehicles/rogue.yaml"); }

// ROGUE at its neutral fill (m_v = m_h + m_bar + m_b = 8.22 + 2 + 1 = 11.22 kg = its displaced
// mass at 1000 kg/m^3), at rest, mass centred, 20 m down.
const char* kNeutralAtRest =
    "duration: 60\nstep: 0.01\n"
    "initial_state: {position: [0, 0, 20]}\n"
    "commands: {r_p1: {constant: 0.0}, m_b: {constant: 1.0}}\n";

TEST(ScenarioDensity, DefaultsToTheVehiclesNominalDensity) {
  const model::VehicleParams p = rogue();
  ASSERT_EQ(p.nominal_density, 1000.0);
  const Scenario sc = parse_scenario_yaml(kNeutralAtRest);
  EXPECT_FALSE(sc.density_given);
  model::Plant plant = make_plant(p, sc);
  EXPECT_EQ(plant.environment().density(20.0), p.nominal_density);
  // A neutrally ballasted vehicle at rest stays where it is (in 1025 kg/m^3 it would be 0.28 kg
  // light and rise).
  const RunSummary sum = run_scenario(plant, sc, {});
  ASSERT_EQ(sum.status, model::StepStatus::kOk);
  EXPECT_NEAR(sum.final_position.z(), 20.0, 1e-6);
}

TEST(ScenarioDensity, AGivenDensityIsKept) {
  const Scenario sc = parse_scenario_yaml(std::string(kNeutralAtRest) + "environment: {density: 1025}\n");
  EXPECT_TRUE(sc.density_given);
  const model::Plant plant = make_plant(rogue(), sc);
  EXPECT_EQ(plant.environment().density(20.0), 1025.0);
  const Scenario prof =
      parse_scenario_yaml(std::string(kNeutralAtRest) + "environment: {density_profile: [[0, 1020], [100, 1027]]}\n");
  EXPECT_TRUE(prof.density_given);
  EXPECT_NEAR(make_plant(rogue(), prof).environment().density(100.0), 1027.0, 1e-12);
}

std::string run_cli(const std::string& args) {
  std::string out;
  FILE* p = popen((std::string(GLIDER_BINARY_DIR) + "/tools/sim/glider-sim " + args + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}

TEST(ScenarioDensity, TheRunSummarySaysWhichDensity) {
  const std::string dir = std::filesystem::temp_directory_path() / ("glider_density_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string vehicle = kRoot + "/model/vehicles/rogue.yaml";
  {
    std::ofstream(dir + "/none.yaml") << kNeutralAtRest;
    std::ofstream(dir + "/given.yaml") << kNeutralAtRest << "environment: {density: 1025}\n";
  }
  const std::string none = run_cli("run --vehicle " + vehicle + " --scenario " + dir + "/none.yaml --out " + dir + "/a.csv");
  EXPECT_NE(none.find("density        1000.0 kg/m^3 at the surface, the vehicle's nominal"), std::string::npos) << none;
  const std::string given =
      run_cli("run --vehicle " + vehicle + " --scenario " + dir + "/given.yaml --out " + dir + "/b.csv");
  EXPECT_NE(given.find("density        1025.0 kg/m^3 at the surface, from the scenario"), std::string::npos) << given;
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace
}  // namespace glider::sim
