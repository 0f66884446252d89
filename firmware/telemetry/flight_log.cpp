#include "firmware/telemetry/flight_log.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace glider::firmware {
namespace {
void make_folders(const std::string& folder) {
  for (std::size_t i = 1; i <= folder.size(); ++i) {
    if (i == folder.size() || folder[i] == '/') {
      const std::string p = folder.substr(0, i);
      if (::mkdir(p.c_str(), 0755) != 0 && errno != EEXIST)
        throw std::runtime_error("flight log: cannot create " + p + ": " + std::strerror(errno));
    }
  }
}
}  // namespace

FlightLog::FlightLog(std::string folder, std::string name, std::int64_t rotate_bytes,
                     double flush_interval_s)
    : folder_(std::move(folder)),
      name_(std::move(name)),
      rotate_bytes_(rotate_bytes),
      flush_interval_us_(static_cast<std::int64_t>(flush_interval_s * 1e6)) {
  make_folders(folder_);
  if (!open_next()) throw std::runtime_error("flight log: cannot open " + current_path() + ": " + stats_.last_error);
}

FlightLog::~FlightLog() { close(); }

std::string FlightLog::current_path() const {
  return folder_ + "/" + name_ + (index_ <= 0 ? std::string() : "." + std::to_string(index_)) + ".lcmlog";
}

bool FlightLog::open_next() {
  if (file_) {
    flush();
    file_.reset();
  }
  ++index_;
  const std::string path = current_path();
  auto f = std::make_unique<lcm::LogFile>(path, "w");
  if (!f->good()) {
    stats_.last_error = std::strerror(errno);
    return false;
  }
  file_ = std::move(f);
  file_bytes_ = 0;
  ++stats_.files;
  failed_ = false;
  if (!header_.empty())
    write_event(header_channel_, header_.data(), static_cast<int>(header_.size()), header_utime_);
  return true;
}

void FlightLog::set_header(const std::string& channel, std::vector<std::uint8_t> data, std::int64_t utime) {
  header_channel_ = channel;
  header_ = std::move(data);
  header_utime_ = utime;
  if (file_ && file_bytes_ == 0)
    write_event(header_channel_, header_.data(), static_cast<int>(header_.size()), header_utime_);
}

bool FlightLog::write_event(const std::string& channel, const void* data, int size, std::int64_t utime) {
  lcm::LogEvent e;
  e.eventnum = 0;
  e.timestamp = utime;
  e.channel = channel;
  e.datalen = size;
  e.data = const_cast<void*>(data);
  if (file_->writeEvent(&e) != 0 || std::ferror(file_->getFilePtr())) {
    stats_.last_error = std::strerror(errno);
    std::clearerr(file_->getFilePtr());
    failed_ = true;
    return false;
  }
  // Event header: sync word, event number, timestamp, channel length, data length (28 bytes).
  const std::int64_t n = 28 + static_cast<std::int64_t>(channel.size()) + size;
  file_bytes_ += n;
  stats_.bytes += n;
  ++stats_.records;
  return true;
}

void FlightLog::write(const std::string& channel, const void* data, int size, std::int64_t utime,
                      std::int64_t mono_us) {
  if (!file_ || failed_) {
    // A disk that was full may have room again: try a fresh file at the flush schedule only.
    if (mono_us - last_flush_us_ < flush_interval_us_) {
      ++stats_.dropped;
      return;
    }
    last_flush_us_ = mono_us;
    if (!open_next()) {
      ++stats_.dropped;
      return;
    }
  }
  if (!write_event(channel, data, size, utime)) ++stats_.dropped;
  if (file_bytes_ >= rotate_bytes_) open_next();
  if (mono_us - last_flush_us_ >= flush_interval_us_) {
    last_flush_us_ = mono_us;
    flush();
  }
}

void FlightLog::flush() {
  if (!file_) return;
  std::FILE* fp = file_->getFilePtr();
  if (std::fflush(fp) != 0) {
    stats_.last_error = std::strerror(errno);
    std::clearerr(fp);
    failed_ = true;
    return;
  }
  ::fdatasync(::fileno(fp));
}

void FlightLog::close() {
  if (!file_) return;
  flush();
  file_.reset();
}

}  // namespace glider::firmware
