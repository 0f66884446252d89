# Run after lcm-gen --cpp: lcm-gen 1.3.1's decoders resize a variable-length array to the length
# read from the message before checking that the bytes are there, so a 200-byte corrupt message
# with a length of 2^31 - 1 allocates and zero-fills 16 GiB (found by tests/fuzz, lcm_command;
# docs/fuzzing.md). Every element takes at least one byte, so a length beyond the bytes left, or a
# negative one, is refused (-1, as any other decode error) before the resize.
# Usage: cmake -DDIR=<gen>/cpp/glider_msgs -P bound_arrays.cmake
file(GLOB headers ${DIR}/*.hpp)
foreach(h ${headers})
  file(READ ${h} text)
  string(REGEX REPLACE
    "if\\(this->([A-Za-z0-9_]+)\\) {\n( +)this->([A-Za-z0-9_]+)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
    "if(this->\\1) {\n\\2if(this->\\1 < 0 || this->\\1 > maxlen - pos) return -1;\n\\2this->\\3.resize(this->\\4);"
    patched "${text}")
  if(NOT patched STREQUAL text)
    file(WRITE ${h} "${patched}")
  endif()
endforeach()
