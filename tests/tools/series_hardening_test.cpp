// Issue 11 for the identification inputs: the CFD runs table refuses an unknown column and a value
// outside its physical range (an angle column of degrees named in radians); a flight log refuses
// a time going back or jumping far (line and action in the message), a column in the wrong unit,
// a column given twice, and counts what it drops; glider-ident checks options and its outputs.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "model/identification/flight_log.h"
#include "model/identification/runs_table.h"

namespace {

namespace mi = glider::model::identification;

const std::string kSrc = GLIDER_SOURCE_DIR;
const std::string kTool = std::string(GLIDER_BINARY_DIR) + "/tools/ident/glider-ident";

struct Result {
  int status = -1;
  std::string output;
};
Result shell(const std::string& line) {
  Result r;
  FILE* p = popen(("cd '" + kSrc + "' && " + line).c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string runs_error(const std::string& csv) {
  std::istringstream in(csv);
  try {
    mi::parse_runs_csv(in, "runs.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

const char* const kHeader = "# frame: body\nalpha,beta,V,Fx,Fy,Fz,Mx,My,Mz\n";

TEST(RunsTableStrict, UnknownColumnIsRefused) {
  // A misspelt optional column was "ignored", so the rudder angle was taken as 0.
  const std::string e = runs_error("# frame: body\nalpha,beta,V,delta_r_dge,Fx,Fy,Fz,Mx,My,Mz\n0,0,0.5,10,1,0,0,0,0,0\n");
  EXPECT_NE(e.find("runs.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown column 'delta_r_dge'"), std::string::npos) << e;
}

TEST(RunsTableStrict, ValuesOutsideTheirRangeAreRefusedWithLineAndColumn) {
  // alpha in degrees under the radian column name.
  const std::string a = runs_error(std::string(kHeader) + "0.1,0,0.5,1,0,0,0,0,0\n10,0,0.5,1,0,0,0,0,0\n");
  EXPECT_NE(a.find("runs.csv:4"), std::string::npos) << a;
  EXPECT_NE(a.find("column 'alpha'"), std::string::npos) << a;
  EXPECT_NE(a.find("value 10 rad is out of range"), std::string::npos) << a;
  EXPECT_NE(a.find("alpha_deg"), std::string::npos) << a;
  const std::string f = runs_error(std::string(kHeader) + "0,0,0.5,1e12,0,0,0,0,0\n");
  EXPECT_NE(f.find("column 'Fx'"), std::string::npos) << f;
  EXPECT_NE(f.find("[-1000000, 1000000] N"), std::string::npos) << f;
}

// A synthetic log: 200 samples at 1 Hz, one 100 m dive and climb.
struct Log {
  std::vector<double> t, p, pitch, ballast, rho;
};
Log make_log() {
  Log l;
  for (int i = 0; i < 200; ++i) {
    l.t.push_back(1000.0 + i);
    const double depth = 100.0 * std::sin(3.14159265 * i / 199.0);
    l.p.push_back(depth * 1025.0 * 9.81);
    l.pitch.push_back(i < 100 ? -0.4 : 0.4);
    l.ballast.push_back(i < 100 ? -2e-4 : 2e-4);
    l.rho.push_back(1025.0);
  }
  return l;
}
std::string log_csv(const Log& l) {
  std::ostringstream s;
  s.precision(12);
  s << "time_s,pressure_pa,pitch_rad,ballast_m3,density\n";
  for (std::size_t i = 0; i < l.t.size(); ++i)
    s << l.t[i] << "," << l.p[i] << "," << l.pitch[i] << "," << l.ballast[i] << "," << l.rho[i] << "\n";
  return s.str();
}
mi::FlightSeries series_of(const std::string& csv) {
  std::istringstream in(csv);
  const mi::CsvTable t = mi::parse_csv(in, "log.csv");
  mi::FlightSeries s;
  s.time_s = t.at("time_s", "log");
  s.pressure_pa = t.at("pressure_pa", "log");
  s.pitch_rad = t.at("pitch_rad", "log");
  s.ballast_m3 = t.at("ballast_m3", "log");
  s.density_kgm3 = t.at("density", "log");
  s.line = t.lines;
  return s;
}
std::string clean_error(const Log& l) {
  try {
    mi::clean_series(series_of(log_csv(l)));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FlightLogStrict, TimeGoingBackIsRefusedWithItsLine) {
  Log l = make_log();
  l.t[120] = 1010.0;  // was silently dropped, and the log quietly shortened
  const std::string e = clean_error(l);
  EXPECT_NE(e.find("line 122"), std::string::npos) << e;  // header is line 1, sample i on line i + 2
  EXPECT_NE(e.find("goes back"), std::string::npos) << e;
  EXPECT_NE(e.find("refused"), std::string::npos) << e;
}

TEST(FlightLogStrict, TimeFarFromItsNeighbourIsRefused) {
  Log l = make_log();
  for (std::size_t i = 150; i < l.t.size(); ++i) l.t[i] += 1.0e9;  // epoch seconds mixed in
  const std::string e = clean_error(l);
  EXPECT_NE(e.find("line 152"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 86400 s"), std::string::npos) << e;
}

TEST(FlightLogStrict, ColumnInTheWrongUnitIsRefusedNamingIt) {
  Log deg = make_log();
  for (double& p : deg.pitch) p *= 57.29578;  // degrees where radians are expected
  const std::string e = clean_error(deg);
  EXPECT_NE(e.find("column pitch (rad)"), std::string::npos) << e;
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  Log cc = make_log();
  for (double& b : cc.ballast) b *= 1e6;  // cc not converted
  EXPECT_NE(clean_error(cc).find("column ballast (m^3)"), std::string::npos) << clean_error(cc);
}

TEST(FlightLogStrict, RepeatedTimesAreDroppedAndCounted) {
  Log l = make_log();
  l.t[50] = l.t[49];
  l.p[60] = NAN;
  const mi::FlightSeries s = mi::clean_series(series_of(log_csv(l)));
  EXPECT_EQ(s.size(), 198u);
  EXPECT_EQ(s.dropped_repeated_time, 1u);
  EXPECT_EQ(s.dropped_incomplete, 1u);
}

TEST(FlightLogStrict, ColumnGivenTwiceIsRefused) {
  std::istringstream in("time_s,pitch_rad,pitch_rad\n1,0.1,0.2\n");
  try {
    mi::parse_csv(in, "log.csv");
    FAIL() << "accepted a column given twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("column 'pitch_rad' given twice"), std::string::npos) << e.what();
  }
}

TEST(IdentCliStrict, OptionOutOfRangeIsRefusedNamingIt) {
  const Result r = shell("'" + kTool + "' coefficients --runs tools/ident/data/uppglider_cfd_synthetic.csv --max-condition nan 2>&1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--max-condition"), std::string::npos) << r.output;
}

TEST(IdentCliStrict, FullDiskIsAnError) {
  const Result out = shell("'" + kTool + "' coefficients --runs tools/ident/data/uppglider_cfd_synthetic.csv --out /dev/full 2>&1");
  EXPECT_NE(out.status, 0) << out.output;
  EXPECT_NE(out.output.find("/dev/full"), std::string::npos) << out.output;
  const Result std_out = shell("'" + kTool + "' coefficients --runs tools/ident/data/uppglider_cfd_synthetic.csv 2>&1 >/dev/full");
  EXPECT_NE(std_out.status, 0) << std_out.output;
  EXPECT_NE(std_out.output.find("standard output"), std::string::npos) << std_out.output;
}

TEST(IdentCliStrict, DeviceIsRefusedBeforeReading) {
  const Result r = shell("timeout 20 '" + kTool + "' coefficients --runs /dev/zero 2>&1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a regular file"), std::string::npos) << r.output;
}

}  // namespace
