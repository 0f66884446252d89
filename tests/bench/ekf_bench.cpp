// One 50 Hz cycle of the navigation filter (predict with the glider model + IMU update: specific
// force and magnetic heading + depth update), on a recorded scripted sawtooth (message-level
// datasheet-noise sensors, tests/estimator/flight_harness.h). Goal (issue 9): median <= 20 us,
// p99 <= 50 us. Reported per cycle: median_us, p99_us, and the state size.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "estimator/ekf.h"
#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {
namespace {

std::vector<EstimatorInput> record_flight(const model::VehicleParams& p, double seconds) {
  SawtoothFlight f(p, FlightConfig{});
  ScriptedSensors s(1);
  std::vector<EstimatorInput> out;
  EstimatorInput in;
  while (f.time() < seconds && s.tick(f, in)) {
    if (!in.pressure_new) {  // a depth update every cycle
      in.pressure_new = true;
      in.pressure.utime = in.imu.utime;
      in.pressure.pressure = f.plant().truth().pressure;
    }
    out.push_back(in);
  }
  return out;
}

void BM_EkfCycle50Hz(benchmark::State& state, const char* vehicle) {
  const model::VehicleParams p = model::load_vehicle_file(vehicle_path(vehicle));
  const std::vector<EstimatorInput> inputs = record_flight(p, 400.0);
  const std::size_t warmup = 3000;  // 60 s: initialised, gliding
  Ekf ekf(p, EstimatorConfig{});
  std::size_t k = 0;
  auto restart = [&] {
    ekf.reset();
    for (k = 0; k < warmup; ++k) ekf.step(inputs[k]);
  };
  restart();
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : state) {
    if (k == inputs.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    ekf.step(inputs[k++]);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(ekf.estimate().position_ned.data());
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["median_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[static_cast<std::size_t>(0.99 * static_cast<double>(us.size() - 1))];
    state.counters["max_us"] = us.back();
  }
  state.counters["states"] = Ekf::kStates;
}
BENCHMARK_CAPTURE(BM_EkfCycle50Hz, uppglider, "uppglider")->MinTime(2.0);
BENCHMARK_CAPTURE(BM_EkfCycle50Hz, rogue, "rogue")->MinTime(2.0);

}  // namespace
}  // namespace glider::estimator::testing

BENCHMARK_MAIN();
