// The candump log reader (drivers/can/candump_log.h) on arbitrary bytes read as a log file
// (read_candump_log on a memfd), and parse_candump_line on the input's first line. Refusal is
// std::runtime_error from the reader and false from the line parser, as documented; any other
// exception, a crash or a leak is a finding. Every frame read is a valid classic CAN frame, and
// formatting it and parsing the line back gives the same frame and time (the writer and reader
// are each other's inverse, which is what canplayer relies on).
#include <stdexcept>
#include <string>
#include <string_view>

#include "drivers/can/candump_log.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

using namespace glider::drivers;

void check_record(const CandumpRecord& r) {
  GLIDER_FUZZ_CHECK(is_valid(r.frame));
  GLIDER_FUZZ_CHECK(!r.interface.empty());
  const std::string line = format_candump_line(r.frame, r.interface);
  CandumpRecord back;
  std::string why;
  GLIDER_FUZZ_CHECK(parse_candump_line(line, back, &why));
  GLIDER_FUZZ_CHECK(same_content(back.frame, r.frame) && back.frame.error == r.frame.error);
  GLIDER_FUZZ_CHECK(back.frame.timestamp_us == r.frame.timestamp_us && back.interface == r.interface);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  static glider::fuzz::MemFile file;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  CandumpRecord one;
  std::string why;
  if (parse_candump_line(text.substr(0, text.find('\n')), one, &why)) check_record(one);
  try {
    for (const CandumpRecord& r : read_candump_log(file.write(data, size))) check_record(r);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
