#pragma once
// Shared by the command-line tests of tests/tools: run a tool through the shell with stderr
// folded into the output, and read a CSV the tools wrote (a header row, then numbers).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace glider::testing {

struct CliResult {
  int status = -1;     // exit status; -1 if it did not exit (signal) or could not start
  std::string output;  // stdout and stderr
};

inline CliResult run_command(const std::string& cmd) {
  CliResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Column name -> values (our own files: LF line ends, numbers only below the header).
using CsvTable = std::map<std::string, std::vector<double>>;
inline CsvTable read_csv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  CsvTable t;
  while (std::getline(f, line)) {
    std::stringstream r(line);
    std::size_t i = 0;
    for (std::string c; std::getline(r, c, ',') && i < names.size(); ++i) t[names[i]].push_back(std::stod(c));
  }
  return t;
}

}  // namespace glider::testing
