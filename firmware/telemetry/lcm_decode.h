#pragma once
// Decoding of an LCM message from bytes that came from outside (the network, a log file).
#include <exception>

namespace glider::firmware {

// True when `data` decodes as Msg and fills exactly `size` bytes; false, never a throw, otherwise.
// lcm-gen 1.3.1's decoders threw std::length_error on a string length of 0 or less (refused
// before the decode now, tools/msgs/bound_arrays.cmake); any exception left (std::bad_alloc) must
// still refuse the message, not end the thread that reads it.
template <typename Msg>
bool decode_exactly(Msg& m, const void* data, int size) noexcept {
  if (data == nullptr || size <= 0) return false;
  try {
    return m.decode(data, 0, size) == size;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace glider::firmware
