#pragma once
// Helpers shared by the libFuzzer targets (docs/fuzzing.md). A target refuses bad input the way
// the parser documents it (a status, or its documented exception caught in the target); anything
// else -- a crash, a sanitizer report, a leak, or a broken promise checked with GLIDER_FUZZ_CHECK
// -- is a finding, and libFuzzer saves the input.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#define GLIDER_FUZZ_CHECK(cond)                                                               \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::fprintf(stderr, "fuzz check failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__);   \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

namespace glider::fuzz {

// For parsers that take a path: one memfd per process, rewritten for each input. path() is
// /proc/self/fd/N, which stat() sees as a regular file of the input's size.
class MemFile {
 public:
  MemFile() : fd_(::memfd_create("glider-fuzz", 0)) {
    if (fd_ < 0) std::abort();
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    if (::ftruncate(fd_, 0) != 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  int fd_;
  std::string path_;
};

// Reads the input front to back; past the end every read gives 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::size_t left() const { return empty() ? 0 : size_ - pos_; }
  std::uint8_t u8() { return empty() ? 0 : data_[pos_++]; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  // Copies up to n bytes into out (zero-filling the rest); returns how many came from the input.
  std::size_t take(std::uint8_t* out, std::size_t n) {
    std::size_t k = 0;
    for (; k < n && !empty(); ++k) out[k] = data_[pos_++];
    for (std::size_t i = k; i < n; ++i) out[i] = 0;
    return k;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace glider::fuzz
