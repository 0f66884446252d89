// glider-ident flight refuses what it cannot honour, naming the option, with exit status 2: a
// column named on the command line that the log does not have (it fell back silently to the log
// without it), and option values outside their physical range (a mass <= 0, a NaN, an unbounded
// delay search), which showed up later, if at all, as a singular fit.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/tools/cli_run.h"

namespace {

const std::string kTool = std::string(GLIDER_BINARY_DIR) + "/tools/ident/glider-ident";

using Result = glider::testing::CliResult;

Result run(const std::string& args) { return glider::testing::run_command(kTool + " flight " + args); }

// A small sawtooth log in the generic CSV layout (the comet ctd_flight column names).
std::string write_log() {
  char dir[] = "/tmp/glider-flightopt-XXXXXX";
  if (!::mkdtemp(dir)) std::abort();
  const std::string path = std::string(dir) + "/log.csv";
  std::ofstream f(path);
  f << "time_s,pressure_pa,pitch_corrected_rad,ballast_interp_cc,density_insitu_kgm3,speed_through_water_dvl_mps\n";
  for (int i = 0; i < 400; ++i) {
    const double t = i * 2.0;
    const double phase = std::fmod(t, 400.0) < 200.0 ? 1.0 : -1.0;
    const double depth = 5.0 + 20.0 * std::abs(std::fmod(t, 400.0) - 200.0) / 200.0;
    f << t << "," << 1025.0 * 9.81 * depth << "," << -0.4 * phase << "," << -200.0 * phase << ",1025.0,0.3\n";
  }
  return path;
}

TEST(IdentFlightOptions, ANamedColumnTheLogDoesNotHaveIsRefused) {
  const std::string log = write_log();
  for (const char* opt : {"--col-speed", "--col-density", "--col-temperature", "--col-conductivity"}) {
    const Result r = run("--csv " + log + " " + opt + " no_such_column");
    EXPECT_EQ(r.status, 2) << opt << ": " << r.output;
    EXPECT_NE(r.output.find(opt), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no_such_column"), std::string::npos) << r.output;
  }
}

TEST(IdentFlightOptions, OutOfRangeValuesAreRefusedNamingTheOption) {
  const std::string log = write_log();
  for (const char* bad : {"--mass 0", "--mass -5", "--mass nan", "--huber -1", "--huber inf", "--delay-search 1e9",
                          "--rho0 5", "--k1 2", "--area 0", "--aspect-ratio -3"}) {
    const Result r = run("--csv " + log + " " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(r.output.find(option), std::string::npos) << bad << ": " << r.output;
  }
}

}  // namespace
