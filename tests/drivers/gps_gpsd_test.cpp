// The gpsd backend against a real gpsd: gpsfake (Debian gpsd-clients) replays an NMEA file the
// test writes through gpsd; GpsdSource must report its fixes. Skipped, with the reason, where
// gpsd, gpsfake or libgps are not installed. Also: a clear error when no gpsd is running.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "drivers/gps/gpsd_source.h"
#include "drivers/steady_clock.h"

namespace glider::drivers {
namespace {

bool on_path(const std::string& exe, const std::string& path) {
  for (std::size_t a = 0, b; a <= path.size(); a = b + 1) {
    b = path.find(':', a);
    if (b == std::string::npos) b = path.size();
    if (access((path.substr(a, b - a) + "/" + exe).c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string nmea_checksum(const std::string& body) {
  unsigned char c = 0;
  for (char ch : body) c ^= static_cast<unsigned char>(ch);
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02X", c);
  return "$" + body + "*" + buf + "\r\n";
}

TEST(GpsdSource, RefusesClearlyWhenNoGpsdListens) {
  if (!GpsdSource::available()) GTEST_SKIP() << "built without libgps (Debian libgps-dev)";
  SteadyClock clock;
  GpsdConfig c;
  c.port = "1";  // nothing listens there
  try {
    GpsdSource s(clock, c);
    FAIL() << "connected to nothing";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gpsd"), std::string::npos) << e.what();
  }
}

TEST(GpsdSource, ReadsFixesFromGpsfake) {
  if (!GpsdSource::available()) GTEST_SKIP() << "built without libgps (Debian libgps-dev)";
  const std::string path = std::string(std::getenv("PATH") ? std::getenv("PATH") : "") + ":/usr/sbin:/sbin";
  if (!on_path("gpsfake", path) || !on_path("gpsd", path)) GTEST_SKIP() << "gpsd / gpsfake not installed (Debian gpsd, gpsd-clients)";

  // 59 deg 20.0000' N, 18 deg 03.0000' E, 1.0 knot at 090 deg, every second.
  const std::string file = std::string(GLIDER_BINARY_DIR) + "/gps_gpsd_test.nmea";
  {
    std::ofstream f(file);
    for (int s = 0; s < 40; ++s) {
      char t[24];
      std::snprintf(t, sizeof t, "1200%02d.00", s);
      f << nmea_checksum(std::string("GPRMC,") + t + ",A,5920.0000,N,01803.0000,E,1.0,90.0,181226,,,A");
      f << nmea_checksum(std::string("GPGGA,") + t + ",5920.0000,N,01803.0000,E,1,08,0.9,0.0,M,0.0,M,,");
    }
  }
  const std::string port = std::to_string(29470 + (getpid() % 500));
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setenv("PATH", path.c_str(), 1);
    setpgid(0, 0);
    execlp("gpsfake", "gpsfake", "-q", "-c", "0.2", "-P", port.c_str(), file.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  SteadyClock clock;
  GpsdConfig c;
  c.port = port;
  std::unique_ptr<GpsdSource> src;
  for (int i = 0; i < 100 && !src; ++i) {
    try {
      src = std::make_unique<GpsdSource>(clock, c);
    } catch (const std::runtime_error&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  int valid = 0;
  GpsFix last;
  if (src) {
    for (int i = 0; i < 150 && valid < 3; ++i) {
      GpsFix f;
      if (src->poll(f) && f.valid) {
        ++valid;
        last = f;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  kill(-pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!src) GTEST_SKIP() << "gpsfake did not bring up gpsd on port " << port << " (sandboxed pty?)";
  ASSERT_GE(valid, 3);
  EXPECT_NEAR(last.lat_deg, 59.0 + 20.0 / 60.0, 1e-6);
  EXPECT_NEAR(last.lon_deg, 18.0 + 3.0 / 60.0, 1e-6);
  if (last.velocity_valid) {
    EXPECT_NEAR(last.velocity_east, 0.514444, 1e-3);  // 1 knot
    EXPECT_NEAR(last.velocity_north, 0.0, 1e-3);
  }
}

}  // namespace
}  // namespace glider::drivers
