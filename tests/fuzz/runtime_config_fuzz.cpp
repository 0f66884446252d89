// The runtime's configuration parser (firmware/config/runtime_config.h) on arbitrary bytes, read
// from a file as gliderd reads /etc/gliderd/gliderd.yaml (load_runtime_config on a memfd). Refusal is ConfigError (its documented error); any other
// exception, a crash or a leak is a finding. An accepted config must parse again from its own
// text to the same result (the text is what the flight log keeps for replay).
#include <string>

#include "firmware/config/runtime_config.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  static glider::fuzz::MemFile file;
  const std::string text(reinterpret_cast<const char*>(data), size);
  using glider::firmware::ConfigError;
  using glider::firmware::RuntimeConfig;
  RuntimeConfig c;
  try {
    c = glider::firmware::load_runtime_config(file.write(data, size));
  } catch (const ConfigError&) {
    return 0;
  }
  GLIDER_FUZZ_CHECK(c.text == text);
  GLIDER_FUZZ_CHECK(!c.vehicle_file.empty() && !c.mission_file.empty());
  GLIDER_FUZZ_CHECK(c.loop.rate_hz > 0.0);
  const RuntimeConfig again = glider::firmware::parse_runtime_config(c.text, c.file);
  GLIDER_FUZZ_CHECK(again.vehicle_file == c.vehicle_file && again.mission_file == c.mission_file);
  return 0;
}
