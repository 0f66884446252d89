// Issue 11 for the candump reader: a line of any length is taken whole (a fixed buffer split a
// long line and parsed its tail as a second frame), a timestamp that does not fit the int64
// microsecond time is refused (it overflowed), the EFF/RTR flag bits of an identifier are refused
// rather than dropped, only regular files are read, and the writer reports a full disk.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "drivers/can/candump_log.h"

namespace glider::drivers {
namespace {

std::string temp_log(const std::string& name, const std::string& text) {
  const std::string path = std::string(GLIDER_BINARY_DIR) + "/candump_strict_" + name + ".log";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string read_error(const std::string& path) {
  try {
    const auto records = read_candump_log(path);
    return "accepted " + std::to_string(records.size()) + " records";
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

TEST(CandumpStrict, LongLineIsTakenWholeNotSplit) {
  // One line: a frame, spaces up to the old 255-character buffer, then what looks like a frame.
  std::string line = "(1436509052.249713) can0 123#DEADBEEF";
  line.resize(255, ' ');
  line += "(1436509052.249714) can0 456#00\n";
  const std::string e = read_error(temp_log("split", line + "(1436509052.3) can0 123#00\n"));
  EXPECT_NE(e.find("line 1:"), std::string::npos) << e;
  // Far longer than any frame line: refused naming the line, not stored.
  const std::string huge = "(1436509052.249713) can0 123#" + std::string(100000, '0') + "\n";
  const std::string h = read_error(temp_log("huge", "(1436509052.249712) can0 123#00\n" + huge));
  EXPECT_NE(h.find("line 2: longer than 4096"), std::string::npos) << h;
}

TEST(CandumpStrict, TimestampThatDoesNotFitIsRefused) {
  CandumpRecord r;
  std::string why;
  EXPECT_FALSE(parse_candump_line("(99999999999999999999.000000) can0 123#00", r, &why));
  EXPECT_NE(why.find("does not fit"), std::string::npos) << why;
  EXPECT_FALSE(parse_candump_line("(9223372036855.000000) can0 123#00", r, &why));
  EXPECT_FALSE(parse_candump_line("(9223372036854.775808) can0 123#00", r, &why));
  // The largest that fits.
  ASSERT_TRUE(parse_candump_line("(9223372036854.775807) can0 123#00", r, &why)) << why;
  EXPECT_EQ(r.frame.timestamp_us, INT64_MAX);
}

TEST(CandumpStrict, IdentifierFlagBitsAreRefusedNotDropped) {
  CandumpRecord r;
  std::string why;
  EXPECT_FALSE(parse_candump_line("(1.000000) can0 80000123#00", r, &why));  // EFF flag
  EXPECT_NE(why.find("flag"), std::string::npos) << why;
  EXPECT_FALSE(parse_candump_line("(1.000000) can0 40000123#00", r, &why));  // RTR flag: data frame?
  // The error flag is kept: an error frame.
  ASSERT_TRUE(parse_candump_line("(1.000000) can0 20000004#0000080000000000", r, &why)) << why;
  EXPECT_TRUE(r.frame.error);
  EXPECT_EQ(r.frame.id, 4u);
}

TEST(CandumpStrict, OnlyRegularFilesAreRead) {
  const std::string e = read_error("/dev/null");
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
}

TEST(CandumpStrict, WriterReportsAFullDisk) {
  CandumpLogWriter w("/dev/full", "can0");
  for (int i = 0; i < 10; ++i) w.write(CanFrame::standard(0x123, {1, 2, 3}));  // buffered
  EXPECT_FALSE(w.flush());
  EXPECT_FALSE(w.close());
}

}  // namespace
}  // namespace glider::drivers
