#pragma once
// The flight log: an LCM log (lcm::LogFile) of everything the runtime publishes and every input
// its core consumed, written by the telemetry thread (never by the tick). Flushed to the disk
// (fflush + fdatasync) every flush_interval, so a power cut loses about that much; rotated by size
// (<name>.lcmlog, <name>.1.lcmlog, ...), each file starting with the run's configuration. A write
// that fails (disk full, I/O error) is counted and the record dropped; the log retries on the next
// flush, and the loop never stops for it.
#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace glider::firmware {

struct FlightLogStats {
  std::int64_t bytes = 0;    // written since start
  std::int64_t records = 0;
  std::int64_t dropped = 0;  // records that could not be written
  std::int64_t files = 0;
  std::string last_error;
};

class FlightLog {
 public:
  // Creates the folder if needed. Throws std::runtime_error if the first file cannot be opened.
  FlightLog(std::string folder, std::string name, std::int64_t rotate_bytes, double flush_interval_s);
  ~FlightLog();
  FlightLog(const FlightLog&) = delete;
  FlightLog& operator=(const FlightLog&) = delete;

  // The record written first in every file (the run's configuration).
  void set_header(const std::string& channel, std::vector<std::uint8_t> data, std::int64_t utime);
  // mono_us: a monotonic time for the flush schedule; utime: the event's timestamp.
  void write(const std::string& channel, const void* data, int size, std::int64_t utime,
             std::int64_t mono_us);
  void flush();  // now
  void close();

  const FlightLogStats& stats() const { return stats_; }
  std::string current_path() const;

 private:
  bool open_next();
  bool write_event(const std::string& channel, const void* data, int size, std::int64_t utime);

  std::string folder_;
  std::string name_;
  std::int64_t rotate_bytes_;
  std::int64_t flush_interval_us_;
  std::unique_ptr<lcm::LogFile> file_;
  int index_ = -1;
  std::int64_t file_bytes_ = 0;
  std::int64_t last_flush_us_ = 0;
  bool failed_ = false;  // the last write failed: reopen before the next
  std::string header_channel_;
  std::vector<std::uint8_t> header_;
  std::int64_t header_utime_ = 0;
  FlightLogStats stats_;
};

}  // namespace glider::firmware
