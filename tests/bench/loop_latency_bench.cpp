// The runtime's real-time loop at 50 Hz in HIL (the whole stack: emulated I2C sensors on their own
// thread, CAN nodes, EKF, controller, telemetry, flight log): wake-up lateness against the absolute
// deadline and tick compute time, with and without SCHED_FIFO. Prints the figures; no pass/fail.
//   loop_latency_bench [seconds=600] [fifo_priority=50] [mission=tools/missions/survey_100m.yaml]
// SCHED_FIFO needs root or CAP_SYS_NICE; the run says when it was refused.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "firmware/app/runtime.h"

int main(int argc, char** argv) {
  using namespace glider::firmware;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 600.0;
  const int prio = argc > 2 ? std::atoi(argv[2]) : 50;
  const std::string src = GLIDER_SOURCE_DIR;
  const std::string mission = argc > 3 ? argv[3] : src + "/tools/missions/survey_100m.yaml";
  char dir[] = "/tmp/glider-latency-XXXXXX";
  if (!::mkdtemp(dir)) return 1;
  const std::string text = "vehicle: " + src + "/model/vehicles/uppglider.yaml\nmission: " + mission +
                           "\nmode: hil\nloop: {rate_hz: 50, realtime_priority: " + std::to_string(prio) +
                           ", io_realtime_priority: " + std::to_string(prio > 0 ? prio - 5 : 0) +
                           "}\ntelemetry: {lcm_url: \"udpm://239.255.76.67:" +
                           std::to_string(23000 + getpid() % 10000) + "?ttl=0\"}\nlog: {folder: " + dir +
                           ", name: run}\nsecurity: {key_file: " + std::string(dir) + "/none.key}\n";
  RuntimeConfig config = parse_runtime_config(text, std::string(dir) + "/bench.yaml");
  RuntimeOptions opt;
  opt.duration_s = seconds;
  opt.quiet = true;
  Runtime rt(config, opt);
  rt.run();
  const auto& l = rt.lateness();
  const auto& c = rt.compute();
  const auto& k = rt.core_compute();
  std::printf("loop_latency_bench: %.0f s at 50 Hz, %s, %lld ticks, %lld overruns\n", seconds,
              rt.realtime_scheduling() ? "SCHED_FIFO" : "normal priority (SCHED_OTHER)",
              static_cast<long long>(l.count()), static_cast<long long>(rt.overruns()));
  std::printf("  wake-up lateness  p50 %6.0f us  p99 %6.0f us  p99.9 %6.0f us  max %6.0f us\n",
              l.quantile(0.5) * 1e6, l.quantile(0.99) * 1e6, l.quantile(0.999) * 1e6, l.max() * 1e6);
  std::printf("  tick compute      p50 %6.0f us  p99 %6.0f us  p99.9 %6.0f us  max %6.0f us  (with the plant)\n",
              c.quantile(0.5) * 1e6, c.quantile(0.99) * 1e6, c.quantile(0.999) * 1e6, c.max() * 1e6);
  std::printf("  core step         p50 %6.0f us  p99 %6.0f us  p99.9 %6.0f us  max %6.0f us\n",
              k.quantile(0.5) * 1e6, k.quantile(0.99) * 1e6, k.quantile(0.999) * 1e6, k.max() * 1e6);
  return 0;
}
