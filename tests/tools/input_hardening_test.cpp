// Issue 11, by class: input files refuse a key given twice, a value outside its physical range
// (message: key, line, value, range), a device or a huge file, and a run that would be
// meaningless; glider-sim refuses options out of range naming them, checks every output to its
// end (/dev/full), and refuses a steady state with no finite answer instead of printing null.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "model/vehicle_params.h"
#include "scenario.h"

namespace {

using glider::model::VehicleFileError;
using glider::sim::ScenarioError;

const std::string kRoot = GLIDER_SOURCE_DIR;
const std::string kSim = std::string(GLIDER_BINARY_DIR) + "/tools/sim/glider-sim";
const std::string kVehicle = kRoot + "/model/vehicles/uppglider.yaml";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int code = -1;
  std::string out;
};

// Runs a shell command line, capturing stdout and stderr (unless the line redirects them).
Result shell(const std::string& line) {
  Result r;
  FILE* p = popen(line.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
Result sim(const std::string& args) { return shell(kSim + " " + args + " 2>&1"); }

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/glider_hardening_XXXXXX";
    const char* d = mkdtemp(tmpl);
    path_ = d ? d : "";
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = path_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string vehicle_error(const std::string& text) {
  try {
    glider::model::parse_vehicle_yaml(text);
  } catch (const VehicleFileError& e) {
    return e.what();
  }
  return "accepted";
}

std::string replace_line(const std::string& text, const std::string& pattern, const std::string& with) {
  const std::regex re(pattern);
  EXPECT_TRUE(std::regex_search(text, re)) << pattern;
  return std::regex_replace(text, re, with, std::regex_constants::format_first_only);
}

const std::string kVehicleText = read(kVehicle);

// --- vehicle file ---------------------------------------------------------------------------

TEST(VehicleFileStrict, KeyGivenTwiceIsRefused) {
  // The second hull.mass (-5 kg) was never seen: yaml-cpp's lookup returns the first.
  const std::string t = replace_line(kVehicleText, "\\n  mass: \\{value: 8.5", "\n  mass: {value: 8.5, unit: kg}\n  mass: {value: -5.0");
  const std::string e = vehicle_error(t);
  EXPECT_NE(e.find("hull.mass"), std::string::npos) << e;
  EXPECT_NE(e.find("given twice"), std::string::npos) << e;
  EXPECT_NE(e.find("line "), std::string::npos) << e;
  // Top level too.
  EXPECT_NE(vehicle_error(kVehicleText + "name: other\n").find("given twice"), std::string::npos);
}

TEST(VehicleFileStrict, EveryValueHasARangeNamedWithKeyLineAndValue) {
  // No sign rule on K_D, but 1e9 kg/m/rad^2 is no glider: refused with the range in the message.
  const std::string t = replace_line(kVehicleText, "\\n  K_D: \\{value: [^,]*,", "\n  K_D: {value: 1.0e9,");
  const std::string e = vehicle_error(t);
  EXPECT_NE(e.find("hydro.K_D"), std::string::npos) << e;
  EXPECT_TRUE(std::regex_search(e, std::regex("line [0-9]+"))) << e;
  EXPECT_NE(e.find("1e+09"), std::string::npos) << e;
  EXPECT_NE(e.find("[-1000000, 1000000]"), std::string::npos) << e;
  // A hull of 9 km.
  const std::string l = vehicle_error(replace_line(kVehicleText, "\\n  length: \\{value: [^,]*,", "\n  length: {value: 9000.0,"));
  EXPECT_NE(l.find("hull.length"), std::string::npos) << l;
  EXPECT_NE(l.find("(0, 100]"), std::string::npos) << l;
  // A density in g/cm^3 written as kg/m^3.
  const std::string d = vehicle_error(replace_line(kVehicleText, "\\nnominal_density: \\{value: [^,]*,", "\nnominal_density: {value: 1.025,"));
  EXPECT_NE(d.find("nominal_density"), std::string::npos) << d;
  EXPECT_NE(d.find("out of range"), std::string::npos) << d;
}

TEST(VehicleFileStrict, OnlyRegularFilesOfSaneSize) {
  try {
    glider::model::load_vehicle_file("/dev/null");
    FAIL() << "read a device";
  } catch (const VehicleFileError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  TempDir dir;
  const std::string huge = dir.path() + "/huge.yaml";
  { std::ofstream(huge) << "name: x\n"; }
  std::filesystem::resize_file(huge, 64u << 20);  // sparse: costs nothing on disk
  try {
    glider::model::load_vehicle_file(huge);
    FAIL() << "read a 64 MiB file";
  } catch (const VehicleFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bytes, more than"), std::string::npos) << e.what();
  }
}

// --- scenario file --------------------------------------------------------------------------

const char* const kScenario = "duration: 10.0\nstep: 0.01\n";

std::string scenario_error(const std::string& text) {
  try {
    glider::sim::parse_scenario_yaml(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ScenarioStrict, KeyGivenTwiceIsRefused) {
  const std::string e = scenario_error(std::string(kScenario) + "duration: 20.0\n");
  EXPECT_NE(e.find("'duration'"), std::string::npos) << e;
  EXPECT_NE(e.find("given twice (first at line 1)"), std::string::npos) << e;
  EXPECT_NE(scenario_error(std::string(kScenario) + "environment: {density: 1025, density: 1000}\n").find("given twice"),
            std::string::npos);
}

TEST(ScenarioStrict, MeaninglessRunsAreRefused) {
  // The step count overflowed: "simulated 0.0 s" with exit 0.
  const std::string a = scenario_error("duration: 1.0e300\nstep: 0.01\n");
  EXPECT_NE(a.find("'duration'"), std::string::npos) << a;
  EXPECT_NE(a.find("out of range"), std::string::npos) << a;
  const std::string b = scenario_error("duration: 1.0e6\nstep: 1.0e-6\n");
  EXPECT_NE(b.find("'step'"), std::string::npos) << b;
  EXPECT_NE(b.find("steps, more than"), std::string::npos) << b;
  // An output interval whose sample count overflowed and so wrote every step.
  const std::string c = scenario_error(std::string(kScenario) + "output_interval: 1.0e300\n");
  EXPECT_NE(c.find("'output_interval'"), std::string::npos) << c;
  EXPECT_NE(c.find("line 3"), std::string::npos) << c;
  // A square wave faster than the step (the half-period count overflowed long long).
  const std::string d = scenario_error(std::string(kScenario) +
                                       "commands:\n  r_p1:\n    square: {period: 1.0e-300, high: 0.1, low: -0.1}\n");
  EXPECT_NE(d.find("commands.r_p1.square.period"), std::string::npos) << d;
}

TEST(ScenarioStrict, ValuesOutsideTheirPhysicalRangeAreRefused) {
  const std::string t = scenario_error(std::string(kScenario) + "environment:\n  temperature: 300.0\n");
  EXPECT_NE(t.find("environment.temperature"), std::string::npos) << t;
  EXPECT_NE(t.find("line 4"), std::string::npos) << t;
  EXPECT_NE(t.find("value 300 degC is out of range [-5, 40] degC"), std::string::npos) << t;
  const std::string z = scenario_error(std::string(kScenario) + "initial_state:\n  position: [0, 0, 20000]\n");
  EXPECT_NE(z.find("initial_state.position"), std::string::npos) << z;
  EXPECT_NE(z.find("element 2"), std::string::npos) << z;
  const std::string v = scenario_error(std::string(kScenario) + "commands:\n  m_b: {constant: 5000}\n");
  EXPECT_NE(v.find("commands.m_b.constant"), std::string::npos) << v;
}

TEST(ScenarioStrict, DeviceIsRefusedBeforeReading) {
  try {
    glider::sim::load_scenario_file("/dev/zero");  // reading it would never end
    FAIL() << "read a device";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

// --- glider-sim -----------------------------------------------------------------------------

TEST(GlideSimStrict, InitialActuatorOutsideTheVehicleIsRefused) {
  TempDir dir;
  const std::string sc = dir.file("s.yaml", std::string(kScenario) + "initial_state:\n  r_p1: 0.8\n");
  const Result r = sim("run --vehicle " + kVehicle + " --scenario " + sc + " --out " + dir.path() + "/o.csv");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("initial_state.r_p1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[-0.3, 0.3]"), std::string::npos) << r.out;
}

TEST(GlideSimStrict, FullDiskIsAnErrorNotWrote) {
  TempDir dir;
  const std::string sc = dir.file("s.yaml", kScenario);
  const Result csv = sim("run --vehicle " + kVehicle + " --scenario " + sc + " --out /dev/full");
  EXPECT_NE(csv.code, 0) << csv.out;
  EXPECT_EQ(csv.out.find("wrote"), std::string::npos) << csv.out;
  EXPECT_NE(csv.out.find("/dev/full"), std::string::npos) << csv.out;
  const Result lcm = sim("run --vehicle " + kVehicle + " --scenario " + sc + " --out " + dir.path() +
                         "/o.csv --lcm-log /dev/full");
  EXPECT_NE(lcm.code, 0) << lcm.out;
  EXPECT_EQ(lcm.out.find("wrote"), std::string::npos) << lcm.out;
  // Standard output: stderr to the pipe, stdout to the full device.
  const Result out = shell(kSim + " steady --vehicle " + kVehicle + " --glide-angle-deg -30 --speed 0.3 2>&1 >/dev/full");
  EXPECT_NE(out.code, 0) << out.out;
  EXPECT_NE(out.out.find("standard output"), std::string::npos) << out.out;
}

TEST(GlideSimStrict, OptionsOutOfRangeAreRefusedNamingTheOption) {
  const Result nan = sim("steady --vehicle " + kVehicle + " --glide-angle-deg -30 --speed nan");
  EXPECT_EQ(nan.code, 2);
  EXPECT_NE(nan.out.find("--speed"), std::string::npos) << nan.out;
  const Result depth = sim("spiral --vehicle " + kVehicle + " --rp1 0.01 --mb 0.1 --rudder-deg 10 --depth -5");
  EXPECT_EQ(depth.code, 2);
  EXPECT_NE(depth.out.find("--depth"), std::string::npos) << depth.out;
}

TEST(GlideSimStrict, NoFiniteSteadyStateIsRefusedNotNull) {
  // The old output: "m0": null, "m_b": null, ... with exit 0.
  const Result r = sim("steady --vehicle " + kVehicle + " --glide-angle-deg -30 --speed 1e300");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
}

}  // namespace
