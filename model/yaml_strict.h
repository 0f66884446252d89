#pragma once
// Strict reading of input files, shared by the parsers (vehicle, scenario, and the coming config
// and mission files): only a regular file of sane size is read, and a YAML document is refused if
// any mapping gives a key twice (yaml-cpp keeps both and its lookups return the first, so a second
// `hull.mass: -5` would never be seen). Errors carry the dotted key and the 1-based line.
#include <cstddef>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace glider::model::strict {

// Problem with a key of an input document (the caller adds the file name and its own prefix).
class KeyError : public std::runtime_error {
 public:
  KeyError(std::string key, int line, std::string problem)
      : std::runtime_error((line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + problem),
        key_(std::move(key)), line_(line) {}
  const std::string& key() const { return key_; }
  int line() const { return line_; }

 private:
  std::string key_;
  int line_;
};

// Problem with the file as a whole (cannot be opened, not a regular file, too large, short read).
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kMaxInputFileBytes = 16u << 20;  // 16 MiB: any of our inputs is far below

// The whole file. Refuses (before reading) anything but a regular file of at most max_bytes, and
// a read that stops short.
std::string read_regular_file(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

// 1-based line of a node (0 if unknown).
int line_of(const YAML::Node& node);

// Parses YAML text and refuses a key given twice in any mapping, or a key that is not a plain
// scalar. Throws KeyError (key "<file>" for malformed YAML).
YAML::Node load(const std::string& text);

// A number as the files write one: a plain (untagged, unquoted) scalar that converts whole to a
// finite double. A quoted '3' or a `!!str 3` is a string, not the number 3.
bool plain_number(const YAML::Node& node, double& value);

// "value 12.5 m is out of range [0, 10] m" ("(0, 10]" with lo_open).
std::string out_of_range(double value, double lo, double hi, const std::string& unit, bool lo_open = false);

}  // namespace glider::model::strict
