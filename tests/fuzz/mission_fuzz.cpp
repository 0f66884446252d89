// The mission parser (controller/mission.h) on arbitrary bytes read as a file
// (load_mission_file on a memfd), checked against the shipped UPPGlider. Refusal is MissionError,
// as documented; any other exception, a crash or a leak is a finding. A mission taken has at least
// one leg, each inside the vehicle's depth rating with finite feed-forward setpoints.
#include <cmath>
#include <string>

#include "controller/mission.h"
#include "model/vehicle_params.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  static glider::fuzz::MemFile file;
  static const glider::model::VehicleParams vehicle =
      glider::model::load_vehicle_file(GLIDER_SOURCE_DIR "/model/vehicles/uppglider.yaml");
  using glider::controller::Mission;
  Mission m;
  try {
    m = glider::controller::load_mission_file(file.write(data, size), vehicle);
  } catch (const glider::controller::MissionError&) {
    return 0;
  }
  GLIDER_FUZZ_CHECK(!m.legs.empty());
  const double rating = glider::controller::vehicle_depth_rating(vehicle);
  for (const auto& leg : m.legs) {
    GLIDER_FUZZ_CHECK(leg.dive_depth > leg.climb_depth && leg.dive_depth <= rating);
    for (const auto* s : {&leg.dive, &leg.climb}) {
      GLIDER_FUZZ_CHECK(std::isfinite(s->theta) && std::isfinite(s->r_p1) && std::isfinite(s->m_b));
      GLIDER_FUZZ_CHECK(std::isfinite(s->turn_rate_per_rudder));
    }
  }
  GLIDER_FUZZ_CHECK(m.abort.max_depth > 0.0 && m.abort.max_depth <= rating);
  return 0;
}
