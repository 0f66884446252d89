// HIL with an external plant, as a bench runs it: glider-plant and gliderd as two processes, the
// I2C transfers and CAN frames of gliderd's real drivers carried over LCM (udpm on loopback). The
// estimate gliderd makes from the emulated chips must follow the plant's truth, the moving-mass
// position its CAN status frames report must be the plant's, and without a plant the supervisor
// aborts for stale sensors instead of flying blind.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "glider_msgs/actuators_t.hpp"
#include "glider_msgs/estimate_t.hpp"
#include "glider_msgs/health_t.hpp"
#include "glider_msgs/vehicle_state_t.hpp"
#include "runtime_test_util.h"

namespace glider::firmware {
namespace {

const std::string kBin = std::string(GLIDER_BINARY_DIR) + "/firmware/";

pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
  const std::string path = kBin + exe;
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> argv{const_cast<char*>(path.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(path.c_str(), argv.data());
    std::_Exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Everything both sides publish, gathered on the test's own LCM.
struct Listener {
  std::mutex mu;
  std::vector<glider_msgs::vehicle_state_t> truth;
  std::vector<glider_msgs::estimate_t> estimate;
  std::vector<glider_msgs::actuators_t> actuators;
  std::vector<glider_msgs::health_t> health;
  void on_truth(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::vehicle_state_t* m) {
    std::lock_guard<std::mutex> l(mu);
    truth.push_back(*m);
  }
  void on_estimate(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::estimate_t* m) {
    std::lock_guard<std::mutex> l(mu);
    estimate.push_back(*m);
  }
  void on_actuators(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::actuators_t* m) {
    std::lock_guard<std::mutex> l(mu);
    actuators.push_back(*m);
  }
  void on_health(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::health_t* m) {
    std::lock_guard<std::mutex> l(mu);
    health.push_back(*m);
  }
};

// The truth sample nearest in time (both sides stamp with CLOCK_MONOTONIC).
const glider_msgs::vehicle_state_t* nearest(const std::vector<glider_msgs::vehicle_state_t>& v, std::int64_t t) {
  const glider_msgs::vehicle_state_t* best = nullptr;
  for (const auto& s : v)
    if (!best || std::llabs(s.utime - t) < std::llabs(best->utime - t)) best = &s;
  return best;
}

// The truth's depth and pitch at t, linear between the two 10 Hz samples around it (false outside
// them), so that both are compared at the estimate's own time, not up to 50 ms off.
bool truth_at(const std::vector<glider_msgs::vehicle_state_t>& v, std::int64_t t, double& z, double& theta) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i - 1].utime <= t && t <= v[i].utime && v[i].utime > v[i - 1].utime) {
      const double f = static_cast<double>(t - v[i - 1].utime) / static_cast<double>(v[i].utime - v[i - 1].utime);
      z = v[i - 1].position_ned[2] + f * (v[i].position_ned[2] - v[i - 1].position_ned[2]);
      theta = v[i - 1].euler[1] + f * (v[i].euler[1] - v[i - 1].euler[1]);
      return true;
    }
  }
  return false;
}

class ExternalPlant : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::temp_dir("extplant");
    url_ = testing::test_lcm_url(311);
    testing::write_key(dir_);
    config_ = dir_ + "/gliderd.yaml";
    // The test mission, but this test is about the buses, not the timing: on a loaded machine
    // the real-time loop may overrun ten ticks in a row, which the mission's limit would abort.
    std::string mission = slurp(std::string(GLIDER_SOURCE_DIR) + "/tests/firmware/data/test_mission.yaml");
    const std::string limit = "max_loop_overruns: 10";
    mission.replace(mission.find(limit), limit.size(), "max_loop_overruns: 100000");
    std::ofstream(dir_ + "/mission.yaml") << mission;
    // The sea of the plant is the vehicle's nominal density: the depth conversion uses the same.
    std::string text = testing::hil_config_text(dir_, url_, "tests/firmware/data/test_mission.yaml",
                                                "sensors: {water_density: 1030}\n");
    const std::string src_mission = std::string(GLIDER_SOURCE_DIR) + "/tests/firmware/data/test_mission.yaml";
    text.replace(text.find(src_mission), src_mission.size(), dir_ + "/mission.yaml");
    std::ofstream(config_) << text;
  }
  // Listens on the test's LCM for `seconds` while the processes run.
  void listen(Listener& l, double seconds) {
    lcm::LCM lcm(url_);
    ASSERT_TRUE(lcm.good());
    lcm.subscribe("GLIDER_TRUTH", &Listener::on_truth, &l);
    lcm.subscribe("GLIDER_ESTIMATE", &Listener::on_estimate, &l);
    lcm.subscribe("GLIDER_ACTUATORS", &Listener::on_actuators, &l);
    lcm.subscribe("GLIDER_HEALTH", &Listener::on_health, &l);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) lcm.handleTimeout(50);
  }
  std::string dir_, url_, config_;
};

TEST_F(ExternalPlant, GliderdFliesOnThePlantsBusesOverLcm) {
  const pid_t plant = spawn("glider-plant", {"--config", config_, "--duration", "40"}, dir_ + "/plant.out");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const pid_t gliderd =
      spawn("gliderd", {"--config", config_, "--external-plant", "--duration", "30"}, dir_ + "/gliderd.out");
  Listener l;
  listen(l, 32.0);
  EXPECT_EQ(wait_exit(gliderd), 0) << slurp(dir_ + "/gliderd.out");
  ::kill(plant, SIGTERM);
  EXPECT_EQ(wait_exit(plant), 0) << slurp(dir_ + "/plant.out");
  const std::string plant_out = slurp(dir_ + "/plant.out");
  EXPECT_NE(plant_out.find("refused 0), CAN"), std::string::npos) << plant_out;

  std::lock_guard<std::mutex> lock(l.mu);
  ASSERT_GT(l.truth.size(), 100u) << "the plant published no truth";
  ASSERT_GT(l.estimate.size(), 100u) << "gliderd published no estimate";
  // The vehicle dived: the mission runs on the plant, through the drivers.
  double max_depth = 0.0;
  for (const auto& s : l.truth) max_depth = std::max(max_depth, s.position_ned[2]);
  EXPECT_GT(max_depth, 2.0);
  // After the filter has settled (10 s), depth and pitch follow the truth.
  const std::int64_t t0 = l.estimate.front().utime + 10000000;
  int compared = 0;
  double worst_depth = 0.0, worst_pitch = 0.0;
  for (const auto& e : l.estimate) {
    if (e.utime < t0) continue;
    const auto* s = nearest(l.truth, e.utime);
    ASSERT_NE(s, nullptr);
    if (std::llabs(s->utime - e.utime) > 60000) continue;  // 10 Hz truth: within 60 ms
    double z = 0.0, theta = 0.0;
    if (!truth_at(l.truth, e.utime, z, theta)) continue;
    ++compared;
    worst_depth = std::max(worst_depth, std::abs(e.position_ned[2] - z));
    worst_pitch = std::max(worst_pitch, std::abs(e.euler[1] - theta));
    EXPECT_NEAR(e.position_ned[2], z, 0.03) << "depth at t " << e.utime;
    EXPECT_NEAR(e.euler[1], theta, 1.0 * M_PI / 180.0) << "pitch at t " << e.utime;
  }
  EXPECT_GT(compared, 50);
  std::printf("max depth %.2f m; %d estimates compared: worst depth error %.3f m, pitch %.2f deg\n", max_depth,
              compared, worst_depth, worst_pitch * 180.0 / M_PI);
  // The moving mass the CAN status frames report is where the plant has it.
  int matched = 0;
  for (const auto& a : l.actuators) {
    const auto* s = nearest(l.truth, a.utime);
    if (!s || std::llabs(s->utime - a.utime) > 30000) continue;
    ++matched;
    EXPECT_NEAR(a.moving_mass, s->r_p[0], 0.003);
  }
  EXPECT_GT(matched, 20);
  std::printf("%d actuator reports matched to the plant's moving mass\n", matched);
  // No abort in the run.
  ASSERT_FALSE(l.health.empty());
  int aborted = 0;
  for (const auto& h : l.health) aborted += h.abort_reason != 0;
  EXPECT_EQ(aborted, 0) << "abort reason " << l.health.back().abort_reason << "\n" << slurp(dir_ + "/gliderd.out");
}

TEST_F(ExternalPlant, WithoutAPlantTheSupervisorAbortsForStaleSensors) {
  const pid_t gliderd =
      spawn("gliderd", {"--config", config_, "--external-plant", "--duration", "8"}, dir_ + "/gliderd.out");
  Listener l;
  listen(l, 9.0);
  EXPECT_EQ(wait_exit(gliderd), 0) << slurp(dir_ + "/gliderd.out");
  std::lock_guard<std::mutex> lock(l.mu);
  EXPECT_TRUE(l.truth.empty());
  ASSERT_FALSE(l.health.empty());
  EXPECT_NE(l.health.back().abort_reason, 0) << "gliderd flew without sensors";
}

TEST_F(ExternalPlant, LockstepIsRefused) {
  const pid_t gliderd = spawn("gliderd", {"--config", config_, "--external-plant", "--lockstep"}, dir_ + "/out");
  EXPECT_EQ(wait_exit(gliderd), 2);
  EXPECT_NE(slurp(dir_ + "/out").find("real time"), std::string::npos) << slurp(dir_ + "/out");
}

}  // namespace
}  // namespace glider::firmware
