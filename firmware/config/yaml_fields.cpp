#include "firmware/config/yaml_fields.h"

#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "model/yaml_strict.h"

namespace glider::firmware {
namespace {
std::string where(const std::string& file, const YAML::Node& n) {
  std::ostringstream s;
  s << file;
  if (n.IsDefined() && n.Mark().line >= 0) s << ":" << n.Mark().line + 1;
  return s.str();
}
}  // namespace

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string prefix)
    : node_(node), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    fail_at(node_, prefix_.empty() ? "<top>" : prefix_, "must be a mapping of keys to values");
}

YAML::Node load_yaml_strict(const std::string& text, const std::string& file, const char* malformed) {
  try {
    return model::strict::load(text);
  } catch (const model::strict::KeyError& e) {
    // what() is "line N: problem"; the file and the key go in front of the problem.
    std::string problem = e.what();
    const std::size_t colon = problem.find(": ");
    if (e.line() > 0 && colon != std::string::npos) problem = problem.substr(colon + 2);
    const std::string where = file + ":" + std::to_string(e.line() > 0 ? e.line() : 1) + ": ";
    if (e.key() == "<file>") {
      const std::string tag = "malformed YAML: ";
      if (problem.rfind(tag, 0) == 0) problem = problem.substr(tag.size());
      throw ConfigError(where + malformed + ": " + problem);
    }
    throw ConfigError(where + e.key() + ": " + problem);
  }
}

void YamlFields::only(std::initializer_list<const char*> known) const {
  if (!node_.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    // A YAML complex key ("? [a, b]" or "? {a: 1}") has no name: as<std::string>() would throw
    // yaml-cpp's bare conversion error past the file and line.
    if (!kv.first.IsScalar())
      fail_at(kv.first, prefix_.empty() ? "<top>" : prefix_, "a key must be a plain name, not a list or a mapping");
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* n : known) ok = ok || k == n;
    if (!ok) {
      std::string list;
      for (const char* n : known) list += std::string(list.empty() ? "" : ", ") + n;
      fail_at(kv.first, path(k.c_str()), "unknown key (known: " + list + ")");
    }
    if (!seen.insert(k).second) fail_at(kv.first, path(k.c_str()), "given twice");
  }
}

bool YamlFields::has(const char* key) const { return node_.IsMap() && node_[key].IsDefined(); }

YAML::Node YamlFields::section(const char* key) const {
  if (!has(key)) return YAML::Node();
  return node_[key];
}

void YamlFields::fail(const char* key, const std::string& problem) const {
  fail_at(has(key) ? node_[key] : node_, path(key), problem);
}

void YamlFields::fail_at(const YAML::Node& at, const std::string& key_path,
                         const std::string& problem) const {
  throw ConfigError(where(file_, at) + ": " + key_path + ": " + problem);
}

void YamlFields::number(const char* key, double& out, double min, double max) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  double v = 0.0;
  // A number as the files write one: untagged and unquoted ('3' and !!str 3 are text), finite.
  if (!model::strict::plain_number(n, v)) fail(key, "not a number");
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream s;
    s << "value " << n.Scalar() << " outside [" << min << ", " << max << "]";
    fail(key, s.str());
  }
  out = v;
}

void YamlFields::integer(const char* key, std::int64_t& out, std::int64_t min, std::int64_t max) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  std::int64_t v = 0;
  try {
    if (!n.IsScalar() || n.Tag() != "?") throw YAML::Exception(n.Mark(), "");
    v = n.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "not an integer");
  }
  if (v < min || v > max) {
    std::ostringstream s;
    s << "value " << v << " outside [" << min << ", " << max << "]";
    fail(key, s.str());
  }
  out = v;
}

void YamlFields::boolean(const char* key, bool& out) const {
  if (!has(key)) return;
  try {
    if (!node_[key].IsScalar() || node_[key].Tag() != "?") throw YAML::Exception(node_[key].Mark(), "");
    out = node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "not true or false");
  }
}

void YamlFields::text(const char* key, std::string& out) const {
  if (!has(key)) return;
  if (!node_[key].IsScalar()) fail(key, "not a text value");
  out = node_[key].Scalar();
  if (out.empty()) fail(key, "empty");
}

void YamlFields::choice(const char* key, std::string& out, std::initializer_list<const char*> allowed) const {
  if (!has(key)) return;
  std::string v;
  text(key, v);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) {
      out = v;
      return;
    }
    list += std::string(list.empty() ? "" : ", ") + a;
  }
  fail(key, "'" + v + "' is not one of " + list);
}

}  // namespace glider::firmware
