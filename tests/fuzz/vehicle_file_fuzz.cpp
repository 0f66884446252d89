// The vehicle-file parser (model/vehicle_file.cpp) on arbitrary bytes read as a file
// (load_vehicle_file on a memfd). Refusal is VehicleFileError, as model/vehicle_params.h
// documents; any other exception, a crash or a leak is a finding. A vehicle taken has finite,
// positive masses (the parser's own range checks).
#include <cmath>
#include <string>

#include "model/vehicle_params.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  static glider::fuzz::MemFile file;
  glider::model::VehicleParams p;
  try {
    p = glider::model::load_vehicle_file(file.write(data, size));
  } catch (const glider::model::VehicleFileError&) {
    return 0;
  }
  GLIDER_FUZZ_CHECK(std::isfinite(p.m_h) && p.m_h > 0.0);
  GLIDER_FUZZ_CHECK(std::isfinite(p.nominal_density) && p.nominal_density > 0.0);
  return 0;
}
