#include "drivers/can/candump_log.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace glider::drivers {

namespace {
constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool fail(std::string* error, const char* why) {
  if (error) *error = why;
  return false;
}

// "(sssssssssss.uuuuuu)" into buf (>= 32 bytes); returns the length.
int format_stamp(char* buf, std::int64_t t_us) {
  std::int64_t sec = t_us / 1000000;
  std::int64_t usec = t_us % 1000000;
  if (usec < 0) {
    usec += 1000000;
    sec -= 1;
  }
  return std::snprintf(buf, 32, "(%010lld.%06lld)", static_cast<long long>(sec),
                       static_cast<long long>(usec));
}

// "ID#DATA" into buf (>= 32 bytes); returns the length.
int format_frame(char* buf, const CanFrame& f) {
  int n = 0;
  if (f.error) {
    n = std::snprintf(buf, 16, "%08X", static_cast<unsigned>(kCanErrFlag | (f.id & kCanEffMask)));
  } else if (f.extended) {
    n = std::snprintf(buf, 16, "%08X", static_cast<unsigned>(f.id & kCanEffMask));
  } else {
    n = std::snprintf(buf, 16, "%03X", static_cast<unsigned>(f.id & kCanSffMask));
  }
  buf[n++] = '#';
  if (f.rtr) {
    buf[n++] = 'R';
    if (f.dlc > 0) buf[n++] = static_cast<char>('0' + (f.dlc > 8 ? 8 : f.dlc));
  } else {
    for (int i = 0; i < f.dlc && i < 8; ++i) {
      buf[n++] = kHex[f.data[static_cast<std::size_t>(i)] >> 4];
      buf[n++] = kHex[f.data[static_cast<std::size_t>(i)] & 0xF];
    }
  }
  buf[n] = '\0';
  return n;
}
}  // namespace

std::string format_candump_line(const CanFrame& frame, std::string_view interface,
                                std::int64_t epoch_offset_us) {
  char stamp[32];
  char body[32];
  const int ns = format_stamp(stamp, frame.timestamp_us + epoch_offset_us);
  const int nb = format_frame(body, frame);
  std::string line(stamp, static_cast<std::size_t>(ns));
  line += ' ';
  line.append(interface.data(), interface.size());
  line += ' ';
  line.append(body, static_cast<std::size_t>(nb));
  return line;
}

bool parse_candump_line(std::string_view line, CandumpRecord& out, std::string* error) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' '))
    line.remove_suffix(1);
  if (line.size() < 3 || line.front() != '(') return fail(error, "line does not start with '('");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return fail(error, "no ')' after the timestamp");
  const std::string_view stamp = line.substr(1, close - 1);
  const std::size_t dot = stamp.find('.');
  if (dot == std::string_view::npos || dot == 0 || stamp.size() - dot - 1 != 6)
    return fail(error, "timestamp is not seconds.microseconds (6 decimals)");
  // The time must fit the int64 microsecond timestamp; one that does not is refused (it
  // overflowed before: signed overflow, a made-up time).
  constexpr std::int64_t kMaxUs = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMaxSec = kMaxUs / 1000000;
  std::int64_t sec = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (stamp[i] < '0' || stamp[i] > '9') return fail(error, "timestamp has a non-digit");
    if (sec > (kMaxSec - (stamp[i] - '0')) / 10)
      return fail(error, "timestamp does not fit the 64-bit microsecond time");
    sec = sec * 10 + (stamp[i] - '0');
  }
  std::int64_t usec = 0;
  for (std::size_t i = dot + 1; i < stamp.size(); ++i) {
    if (stamp[i] < '0' || stamp[i] > '9') return fail(error, "timestamp has a non-digit");
    usec = usec * 10 + (stamp[i] - '0');
  }
  if (sec > (kMaxUs - usec) / 1000000) return fail(error, "timestamp does not fit the 64-bit microsecond time");
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return fail(error, "no space after the timestamp");
  rest.remove_prefix(1);
  const std::size_t sp = rest.find(' ');
  if (sp == std::string_view::npos || sp == 0) return fail(error, "no interface name");
  out.interface = std::string(rest.substr(0, sp));
  std::string_view frame = rest.substr(sp + 1);
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return fail(error, "no '#' between identifier and data");
  if (frame.size() > hash + 1 && frame[hash + 1] == '#')
    return fail(error, "CAN FD frame ('##'): only classic CAN is supported");
  const std::string_view id_text = frame.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8)
    return fail(error, "identifier is not 3 (11-bit) or 8 (29-bit) hex digits");
  std::uint32_t raw = 0;
  for (char c : id_text) {
    const int v = hex_value(c);
    if (v < 0) return fail(error, "identifier has a non-hex digit");
    raw = (raw << 4) | static_cast<std::uint32_t>(v);
  }
  CanFrame f;
  // candump writes a 29-bit identifier as 8 digits without the EFF flag, and a remote frame with
  // 'R', not the RTR flag: an 8-digit identifier with either flag bit set is not its output, and
  // dropping the bit would change the frame. Refused, never dropped.
  if (id_text.size() == 8 && (raw & (kCanEffFlag | kCanRtrFlag)))
    return fail(error, "identifier has the EFF or RTR flag bit (0x80000000 / 0x40000000) set");
  if (id_text.size() == 3) {
    if (raw > kCanSffMask) return fail(error, "11-bit identifier above 0x7FF");
    f.id = raw;
  } else if (raw & kCanErrFlag) {
    f.error = true;
    f.id = raw & kCanEffMask;
  } else {
    f.extended = true;
    f.id = raw & kCanEffMask;
  }
  std::string_view data = frame.substr(hash + 1);
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    if (f.error) return fail(error, "an error frame cannot be a remote frame");
    f.rtr = true;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      f.dlc = static_cast<std::uint8_t>(data[1] - '0');
    } else if (data.size() != 1) {
      return fail(error, "remote frame length is not one digit 0-8");
    }
  } else {
    std::size_t n = 0;
    for (std::size_t i = 0; i < data.size();) {
      if (data[i] == '.') {  // canplayer accepts '.' between bytes
        ++i;
        continue;
      }
      if (i + 1 >= data.size()) return fail(error, "odd number of hex digits in the data");
      const int hi = hex_value(data[i]);
      const int lo = hex_value(data[i + 1]);
      if (hi < 0 || lo < 0) return fail(error, "data has a non-hex digit");
      if (n >= kCanMaxDlc) return fail(error, "more than 8 data bytes");
      f.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
      i += 2;
    }
    f.dlc = static_cast<std::uint8_t>(n);
  }
  f.timestamp_us = sec * 1000000 + usec;
  out.frame = f;
  return true;
}

CandumpLogWriter::CandumpLogWriter(const std::string& path, std::string interface,
                                   std::int64_t epoch_offset_us)
    : interface_(std::move(interface)), epoch_offset_us_(epoch_offset_us) {
  if (interface_.empty() || interface_.find(' ') != std::string::npos)
    throw std::runtime_error("candump log: interface name '" + interface_ +
                             "' must be non-empty and without spaces");
  file_ = std::fopen(path.c_str(), "w");
  if (!file_)
    throw std::runtime_error("candump log: cannot open '" + path + "' for writing: " +
                             std::strerror(errno));
}

CandumpLogWriter::~CandumpLogWriter() {
  if (file_) std::fclose(file_);
}

bool CandumpLogWriter::write(const CanFrame& frame) {
  if (!file_) return false;
  char stamp[32];
  char body[32];
  format_stamp(stamp, frame.timestamp_us + epoch_offset_us_);
  format_frame(body, frame);
  return std::fprintf(file_, "%s %s %s\n", stamp, interface_.c_str(), body) > 0;
}

std::vector<CandumpRecord> read_candump_log(const std::string& path) {
  // A regular file only: a device (or a FIFO) would never end.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error("candump log: cannot open '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("candump log: '" + path + "' is not a regular file");
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) throw std::runtime_error("candump log: cannot open '" + path + "': " + std::strerror(errno));
  std::vector<CandumpRecord> out;
  // Whole lines of any length: a fixed buffer split a long line and parsed its tail as a frame.
  // A frame line is < 80 characters; one longer than kMaxLine is refused without being stored.
  constexpr std::size_t kMaxLine = 4096;
  std::string line;
  int number = 0;
  bool eof = false;
  while (!eof) {
    line.clear();
    bool too_long = false;
    int c = 0;
    while ((c = std::fgetc(f)) != EOF && c != '\n') {
      if (line.size() < kMaxLine) line.push_back(static_cast<char>(c));
      else too_long = true;
    }
    eof = c == EOF;
    if (eof && line.empty()) break;
    ++number;
    const auto bad = [&](const std::string& why) {
      std::fclose(f);
      throw std::runtime_error("candump log '" + path + "' line " + std::to_string(number) + ": " + why);
    };
    if (too_long) bad("longer than " + std::to_string(kMaxLine) + " characters");
    if (line.find('\0') != std::string::npos) bad("contains a NUL byte");
    const std::string_view text(line);
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) continue;
    CandumpRecord r;
    std::string why;
    if (!parse_candump_line(text, r, &why)) bad(why);
    out.push_back(std::move(r));
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) throw std::runtime_error("candump log '" + path + "': read error");
  return out;
}

bool CandumpLogWriter::flush() { return file_ != nullptr && std::fflush(file_) == 0 && std::ferror(file_) == 0; }

bool CandumpLogWriter::close() {
  if (!file_) return false;
  const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  return ok && closed;
}

}  // namespace glider::drivers
