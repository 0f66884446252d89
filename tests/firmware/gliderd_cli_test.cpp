// gliderd as a process: a bad config is refused with exit status 2 before anything moves, a missing
// device fails with a clear message, SIGTERM ends the run cleanly, and after a SIGKILL the flight
// log reads to within about a second (log.flush_interval_s) of the kill.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

const std::string kGliderd = std::string(GLIDER_BINARY_DIR) + "/firmware/gliderd";

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& args) {
  Result r;
  FILE* p = ::popen((kGliderd + " " + args + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string write_config(const std::string& dir, const std::string& text) {
  const std::string p = dir + "/gliderd.yaml";
  std::ofstream(p) << text;
  return p;
}

std::int64_t monotonic_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Starts gliderd; returns its pid. `file_size_limit` > 0: RLIMIT_FSIZE (ulimit -f) in bytes.
pid_t spawn(const std::vector<std::string>& args, const std::string& log, rlim_t file_size_limit = 0) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (file_size_limit > 0) {
      const rlimit l{file_size_limit, file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &l);
    }
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> argv{const_cast<char*>(kGliderd.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(kGliderd.c_str(), argv.data());
    std::_Exit(127);
  }
  return pid;
}

// The newest tick time in the log and whether every event read cleanly to the end.
std::int64_t last_tick_utime(const std::string& path, int& events, std::int64_t* first = nullptr) {
  lcm::LogFile log(path, "r");
  std::int64_t last = -1;
  events = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++events;
    if (e->channel != "GLIDER_TICK_INPUTS") continue;
    last = std::max(last, e->timestamp);
    if (first && (*first < 0 || e->timestamp < *first)) *first = e->timestamp;
  }
  return last;
}

TEST(GliderdCli, BadConfigIsRefusedWithStatus2AndTheKey) {
  const std::string dir = testing::temp_dir("cli");
  const std::string cfg = write_config(dir, testing::hil_config_text(dir, testing::test_lcm_url(11)) +
                                                "sensors: {imu_rate_hz: 5000}\n");
  const Result r = run("--config " + cfg + " --hil --lockstep");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sensors.imu_rate_hz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gliderd.yaml:"), std::string::npos) << r.output;
  const Result u = run("--no-such-option");
  EXPECT_EQ(u.status, 2);
}

TEST(GliderdCli, CheckConfigAcceptsTheShippedBenchConfig) {
  const std::string dir = testing::temp_dir("cli");
  const std::string cfg = write_config(dir, testing::hil_config_text(dir, testing::test_lcm_url(12)));
  const Result r = run("--config " + cfg + " --check-config");
  EXPECT_EQ(r.status, 0) << r.output;
}

// HIL flies the vehicle file's nominal density (the UPPGlider's 1030): a config that tells the
// estimator other water is named at start (found with ROGUE on the UPPGlider's 1030: the floating
// attitude 5 deg off).
TEST(GliderdCli, HilWarnsWhenTheEstimatorsWaterIsNotTheSimulatedSea) {
  const std::string dir = testing::temp_dir("cli");
  const std::string cfg = write_config(dir, testing::hil_config_text(dir, testing::test_lcm_url(12),
                                                                      "tests/firmware/data/test_mission.yaml",
                                                                      "sensors: {water_density: 1000}\n"));
  const Result r = run("--config " + cfg + " --check-config");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: the estimator's water is 1000.0 kg/m^3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nominal 1030.0"), std::string::npos) << r.output;
  const std::string ok = write_config(testing::temp_dir("cli"), testing::hil_config_text(dir, testing::test_lcm_url(12)));
  EXPECT_EQ(run("--config " + ok + " --check-config").output.find("warning: the estimator's water"), std::string::npos);
}

TEST(GliderdCli, MissingDeviceFailsWithAClearMessage) {
  const std::string dir = testing::temp_dir("cli");
  // hw mode on a machine without the bridge: the Linux backend must say which device is missing.
  std::string text = testing::hil_config_text(dir, testing::test_lcm_url(13));
  text.replace(text.find("mode: hil"), 9, "mode: hw");
  write_config(dir, text + "sensors: {i2c_device: /dev/i2c-glider-test-missing}\n");
  const Result r = run("--config " + dir + "/gliderd.yaml");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("/dev/i2c-glider-test-missing"), std::string::npos) << r.output;
}

TEST(GliderdCli, SigtermEndsTheRunCleanly) {
  const std::string dir = testing::temp_dir("term");
  testing::write_key(dir);
  const std::string cfg = write_config(dir, testing::hil_config_text(dir, testing::test_lcm_url(14)));
  const pid_t pid = spawn({"--config", cfg, "--hil", "--realtime", "--duration", "60"}, dir + "/out.txt");
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "status " << st;
  int events = 0;
  EXPECT_GT(last_tick_utime(dir + "/run.lcmlog", events), 0);
  EXPECT_GT(events, 100);
}

TEST(GliderdCli, LogReadsToWithinAboutASecondOfASigkill) {
  const std::string dir = testing::temp_dir("kill");
  testing::write_key(dir);
  std::string text = testing::hil_config_text(dir, testing::test_lcm_url(15));
  text.replace(text.find("flush_interval_s: 0.2"), 21, "flush_interval_s: 1.0");
  const std::string cfg = write_config(dir, text);
  const pid_t pid = spawn({"--config", cfg, "--hil", "--realtime", "--duration", "60"}, dir + "/out.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(4500));
  const std::int64_t killed_at = monotonic_us();
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  int events = 0;
  const std::int64_t last = last_tick_utime(dir + "/run.lcmlog", events);
  ASSERT_GT(last, 0) << "nothing readable in the log";
  const double lost_s = static_cast<double>(killed_at - last) * 1e-6;
  std::printf("log readable up to %.3f s before the SIGKILL (%d events)\n", lost_s, events);
  EXPECT_LT(lost_s, 1.5);  // flush every 1.0 s, plus the telemetry thread's lag
  EXPECT_GE(lost_s, 0.0);
}

// A disk that fills (issue 13): the kernel refuses the log's writes past a file size (RLIMIT_FSIZE,
// EFBIG, as a full disk refuses them with ENOSPC). The process must not die of SIGXFSZ, the run
// flies on to its end, the log comes back in a fresh file when it can, and what it lost is counted.
TEST(GliderdCli, LogWritesRefusedByTheKernelAreCountedAndTheRunFliesOn) {
  const std::string dir = testing::temp_dir("fsize");
  testing::write_key(dir);
  const std::string cfg = write_config(dir, testing::hil_config_text(dir, testing::test_lcm_url(16)));
  const double run_s = 6.0;
  constexpr rlim_t kLimit = 60000;
  const pid_t pid = spawn({"--config", cfg, "--hil", "--realtime", "--duration", "6"}, dir + "/out.txt", kLimit);
  int st = 0;
  ::waitpid(pid, &st, 0);
  std::ifstream in(dir + "/out.txt");
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "status " << st << "\n" << out;
  const auto at = out.find(" records dropped");
  ASSERT_NE(at, std::string::npos) << out;
  const long dropped = std::stol(out.substr(out.rfind(' ', at - 1) + 1));
  EXPECT_GT(dropped, 0) << out;
  // Every file reads; together they reach the end of the run.
  std::int64_t first = -1, last = -1;
  int files = 0;
  for (int i = 0; i < 100; ++i) {
    const std::string p = dir + (i == 0 ? "/run.lcmlog" : "/run." + std::to_string(i) + ".lcmlog");
    if (::access(p.c_str(), R_OK) != 0) continue;
    ++files;
    int events = 0;
    last = std::max(last, last_tick_utime(p, events, &first));
    EXPECT_GT(events, 0) << p;
  }
  EXPECT_GE(files, 2) << "the log did not start a fresh file after the refusal";
  ASSERT_GT(first, 0);
  EXPECT_GT(static_cast<double>(last - first) * 1e-6, run_s - 1.5) << "the log did not come back";
}

}  // namespace
}  // namespace glider::firmware
