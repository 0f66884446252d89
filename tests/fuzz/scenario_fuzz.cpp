// The glider-sim scenario parser (tools/sim/scenario.h) on arbitrary bytes read as a file
// (load_scenario_file on a memfd). Refusal is ScenarioError, as documented; any other exception,
// a crash or a leak is a finding. A scenario taken gives finite actuator commands over its whole
// duration (the command schedules are evaluated at a spread of times, past the end too: a
// double -> integer overflow in the square-wave schedule once hid there).
#include <cmath>
#include <string>

#include "scenario.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  static glider::fuzz::MemFile file;
  glider::sim::Scenario sc;
  try {
    sc = glider::sim::load_scenario_file(file.write(data, size));
  } catch (const glider::sim::ScenarioError&) {
    return 0;
  }
  GLIDER_FUZZ_CHECK(std::isfinite(sc.duration) && sc.duration > 0.0);
  GLIDER_FUZZ_CHECK(std::isfinite(sc.step) && sc.step > 0.0);
  for (int i = 0; i <= 16; ++i) {
    const double t = sc.duration * i / 8.0;  // 0 .. 2x the duration
    const glider::model::ActuatorCommands c = sc.commands(t);
    GLIDER_FUZZ_CHECK(std::isfinite(c.r_p1) && std::isfinite(c.m_b) && std::isfinite(c.delta_r));
  }
  return 0;
}
