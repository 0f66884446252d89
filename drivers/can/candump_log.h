#pragma once
// CAN logs in can-utils' candump log format (candump -l, canplayer -I, log2asc -I):
//   (1436509052.249713) can0 123#DEADBEEF
// One frame a line: timestamp in seconds with 6 decimals in parentheses, the interface name, the
// identifier (3 hex digits for 11-bit, 8 for 29-bit, 8 with the error flag 0x20000000 for error
// frames), '#', then the data bytes in hex, or 'R' (and the dlc digit) for a remote frame.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/can/can_frame.h"

namespace glider::drivers {

// The log line for a frame, without newline. epoch_offset_us is added to frame.timestamp_us
// (Clock time) to make the wall-clock time in the log.
std::string format_candump_line(const CanFrame& frame, std::string_view interface,
                                std::int64_t epoch_offset_us = 0);

struct CandumpRecord {
  CanFrame frame;  // timestamp_us holds the log's time [us since the epoch]
  std::string interface;
};

// Parses one line. Returns false (and a reason in *error if given) for anything that is not a
// classic CAN frame in candump log format; CAN FD lines ("##") are refused, and so are a timestamp
// that does not fit the int64 microsecond time and an 8-digit identifier carrying the EFF or RTR
// flag bit (candump writes neither; the error flag 0x20000000 is kept as an error frame).
bool parse_candump_line(std::string_view line, CandumpRecord& out, std::string* error = nullptr);

// Appends frames to a log file. Opening happens at configuration time and throws
// std::runtime_error naming the path; write() never throws and returns false on an I/O error.
class CandumpLogWriter {
 public:
  CandumpLogWriter(const std::string& path, std::string interface, std::int64_t epoch_offset_us = 0);
  ~CandumpLogWriter();
  CandumpLogWriter(const CandumpLogWriter&) = delete;
  CandumpLogWriter& operator=(const CandumpLogWriter&) = delete;
  bool write(const CanFrame& frame);
  // Both return false if any write so far failed (a full disk shows at the flush, not the write).
  bool flush();
  bool close();  // flush and close; write() after it returns false

 private:
  std::FILE* file_ = nullptr;
  std::string interface_;
  std::int64_t epoch_offset_us_;
};

// Reads a whole log (configuration or analysis time), a regular file only, lines of any length
// (longer than 4096 characters refused). Throws std::runtime_error naming the file and the line
// number of the first bad line. Blank lines are skipped.
std::vector<CandumpRecord> read_candump_log(const std::string& path);

}  // namespace glider::drivers
