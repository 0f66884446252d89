#pragma once
// CLI11 validator shared by the command-line tools: a finite number inside its range. CLI11's own
// Range lets NaN through (every comparison with NaN is false) and says nothing of infinity; this
// one refuses both, naming the option (CLI11 prefixes the option name), and the tools exit 2.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace glider::tools {

inline CLI::Validator finite_in(double lo, double hi, const std::string& unit = "", bool lo_open = false) {
  char desc[120];
  std::snprintf(desc, sizeof desc, "FINITE in %c%g, %g]%s%s", lo_open ? '(' : '[', lo, hi, unit.empty() ? "" : " ",
                unit.c_str());
  const std::string range = desc + 10;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* b = text.c_str();
        char* end = nullptr;
        const double x = std::strtod(b, &end);
        if (end == b || *end != '\0') return "'" + text + "' is not a number";
        if (!std::isfinite(x)) return "'" + text + "' is not a finite number";
        if (!((lo_open ? x > lo : x >= lo) && x <= hi)) return "value " + text + " is out of range " + range;
        return std::string();
      },
      desc);
}

}  // namespace glider::tools
