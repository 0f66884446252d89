#include "model/yaml_strict.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace glider::model::strict {

std::string read_regular_file(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw FileError("cannot read '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw FileError("'" + path + "' is not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw FileError("'" + path + "' is " + std::to_string(st.st_size) + " bytes, more than the " +
                    std::to_string(max_bytes) + " an input file may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot read '" + path + "'");
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.gcount() != static_cast<std::streamsize>(text.size()) || in.bad())
    throw FileError("reading '" + path + "' stopped short");
  if (in.peek() != std::char_traits<char>::eof()) throw FileError("'" + path + "' grew while it was read");
  return text;
}

int line_of(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

namespace {

void check_unique(const YAML::Node& node, const std::string& path, int depth) {
  if (depth > 64) throw KeyError(path.empty() ? "<file>" : path, line_of(node), "nested too deeply");
  if (node.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        throw KeyError(path.empty() ? "<file>" : path, line_of(kv.first), "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      const std::string kp = path.empty() ? k : path + "." + k;
      const int line = line_of(kv.first);
      const auto [it, fresh] = seen.emplace(k, line);
      if (!fresh)
        throw KeyError(kp, line, "key given twice (first at line " + std::to_string(it->second) + ")");
      check_unique(kv.second, kp, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_unique(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
  }
}

}  // namespace

YAML::Node load(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw KeyError("<file>", e.mark.line >= 0 ? e.mark.line + 1 : 0, "malformed YAML: " + e.msg);
  }
  check_unique(root, "", 0);
  return root;
}

bool plain_number(const YAML::Node& node, double& value) {
  if (!node.IsScalar() || node.Tag() != "?") return false;
  double v = 0.0;
  if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v)) return false;
  value = v;
  return true;
}

std::string out_of_range(double value, double lo, double hi, const std::string& unit, bool lo_open) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "value %.9g %s is out of range %c%.9g, %.9g] %s", value, unit.c_str(),
                lo_open ? '(' : '[', lo, hi, unit.c_str());
  return buf;
}

}  // namespace glider::model::strict
