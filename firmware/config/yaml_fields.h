#pragma once
// Strict reading of one YAML mapping for the runtime's config: every key known, none twice, every
// value in its physical range. Errors throw ConfigError "file:line: key: problem", naming the
// whole key path (loop.rate_hz), so that a bad config is refused before anything moves.
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace glider::firmware {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Parses a config-like YAML text strictly (model/yaml_strict.h: no key twice in any mapping, keys
// plain names). ConfigError "file:line: <what>: message" for malformed YAML (what: e.g. "malformed
// YAML"), "file:line: key: problem" for a bad key.
YAML::Node load_yaml_strict(const std::string& text, const std::string& file, const char* malformed = "malformed YAML");

class YamlFields {
 public:
  // node must be a mapping (or null: an empty section). prefix is the key path of the section.
  YamlFields(const YAML::Node& node, std::string file, std::string prefix);

  // Refuses keys not in `known` and keys given twice.
  void only(std::initializer_list<const char*> known) const;

  bool has(const char* key) const;
  YAML::Node section(const char* key) const;  // null node if absent
  std::string path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  // Each reads `key` into out when present (out keeps its default otherwise) and checks the range.
  void number(const char* key, double& out, double min, double max) const;
  void integer(const char* key, std::int64_t& out, std::int64_t min, std::int64_t max) const;
  void boolean(const char* key, bool& out) const;
  void text(const char* key, std::string& out) const;
  void choice(const char* key, std::string& out, std::initializer_list<const char*> allowed) const;

  [[noreturn]] void fail(const char* key, const std::string& problem) const;
  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& key_path,
                            const std::string& problem) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
};

}  // namespace glider::firmware
