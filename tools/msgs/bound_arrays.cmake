# Run after lcm-gen --cpp, two fixes to lcm-gen 1.3.1's decoders (found by tests/fuzz,
# lcm_command; docs/fuzzing.md), each refusing the message (-1, as any other decode error):
# - a variable-length array is resized to the length read from the message before the bytes are
#   checked, so a 200-byte corrupt message with a length of 2^31 - 1 allocates and zero-fills
#   16 GiB: every element takes at least one byte, so a length beyond the bytes left, or a
#   negative one, is refused before the resize;
# - a string's length (its NUL included, so >= 1) of 0 or less was taken: INT32_MIN - 1 is a
#   signed overflow, other values threw std::length_error out of decode();
# - a string is a C string on the wire (the encoder writes strlen() bytes and a NUL), but the
#   decoder took a NUL inside it (so the message did not re-encode to its bytes, and a path or a
#   name read from it ended early for open() but not for the log) and ignored the terminator.
# Usage: cmake -DDIR=<gen>/cpp/glider_msgs -P bound_arrays.cmake
file(GLOB headers ${DIR}/*.hpp)
foreach(h ${headers})
  file(READ ${h} text)
  string(REGEX REPLACE
    "if\\(this->([A-Za-z0-9_]+)\\) {\n( +)this->([A-Za-z0-9_]+)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
    "if(this->\\1) {\n\\2if(this->\\1 < 0 || this->\\1 > maxlen - pos) return -1;\n\\2this->\\3.resize(this->\\4);"
    patched "${text}")
  string(REGEX REPLACE
    "if\\(__([A-Za-z0-9_]+)_len__ > maxlen - pos\\) return -1;"
    "if(__\\1_len__ <= 0 || __\\1_len__ > maxlen - pos) return -1;"
    patched "${patched}")
  string(REGEX REPLACE
    "(\n +)(this->[A-Za-z0-9_]+\\.assign\\(\\(\\(const char\\*\\)buf\\) \\+ offset \\+ pos, __([A-Za-z0-9_]+)_len__ - 1\\);)"
    "\\1if(((const char*)buf)[offset + pos + __\\3_len__ - 1] != 0 || memchr(((const char*)buf) + offset + pos, 0, __\\3_len__ - 1)) return -1;\\1\\2"
    patched "${patched}")
  if(NOT patched STREQUAL text)
    file(WRITE ${h} "${patched}")
  endif()
endforeach()
