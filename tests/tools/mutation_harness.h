#pragma once
// The randomized mutation harness of the parser tests (issue 11), shared by the tests that mutate
// input files: seeded value, duplicate-line, unknown-key and byte mutations of a file's text; each
// must be refused with a message naming the file, or parsed to exactly the values written. A
// target gives its text, where its numbers are, and a parse that returns a fingerprint of every
// value read (tests/tools/parser_mutation_test.cpp has the kinds in full).
// Test code: one include per test binary (its helpers are in an unnamed namespace).
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>


namespace {

const std::string kRoot = GLIDER_SOURCE_DIR;
const std::string kBin = GLIDER_BINARY_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}
std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The number a token denotes (quotes stripped), if it is one: all of it read by strtod, finite.
bool number_of(std::string token, double& v) {
  if (token.size() >= 2 && (token.front() == '\'' || token.front() == '"') && token.back() == token.front())
    token = token.substr(1, token.size() - 2);
  while (!token.empty() && token.front() == ' ') token.erase(0, 1);
  while (!token.empty() && token.back() == ' ') token.pop_back();
  if (token.empty()) return false;
  char* end = nullptr;
  v = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(v);
}

std::string canonical(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const std::vector<std::string> kPool = {
    "0", "-0", "1", "-1", "1e308", "1e309", "-1e309", "1e-320", ".nan", ".NaN", "nan", ".inf", "-.inf", "inf",
    "abc", "", "~", "null", "0x1A", "0x", "1_0", "5kg", "1e", "+3", "3.", ".5", "'3'", "\"2.5\"", "[1]", "{}",
    "true", "1e5", "-1e5", "12345678901234567890", "0.0000001", "--1", "1..2", "#", "&a", "*a", "!!str 3"};

// In a CSV a row starting with '#' is a comment by the format: the pool has no '#' there.
bool g_csv = false;

std::string random_token(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, 2);
  if (pick(rng) == 0) {
    std::uniform_real_distribution<double> e(-6.0, 6.0), s(0.0, 1.0);
    const double v = std::pow(10.0, e(rng)) * (s(rng) < 0.3 ? -1.0 : 1.0);
    return canonical(v);
  }
  std::uniform_int_distribution<std::size_t> k(0, kPool.size() - 1);
  std::string t = kPool[k(rng)];
  while (g_csv && t == "#") t = kPool[k(rng)];
  return t;
}

// Byte-level damage: flip, insert or delete a byte, or cut the text short.
std::string damage_bytes(std::string t, std::mt19937_64& rng) {
  if (t.empty()) return t;
  std::uniform_int_distribution<std::size_t> at(0, t.size() - 1);
  std::uniform_int_distribution<int> kind(0, 3), byte(0, 255);
  const std::size_t i = at(rng);
  switch (kind(rng)) {
    case 0: t[i] = static_cast<char>(byte(rng)); break;
    case 1: t.insert(t.begin() + static_cast<std::ptrdiff_t>(i), static_cast<char>(byte(rng))); break;
    case 2: t.erase(i, 1); break;
    default: t.resize(i); break;
  }
  return t;
}

struct Tally {
  int accepted = 0, refused = 0, failures = 0;
  double max_parse_ms = 0.0;
  std::vector<std::string> refused_files;  // for the CLI sample
};

// One verdict: refused (message) or accepted (fingerprint of the values read).
struct Verdict {
  bool ok = false;
  std::string text;  // fingerprint or message
};

using Parse = std::function<Verdict(const std::string& path)>;

Verdict timed(const Parse& parse, const std::string& path, Tally& tally) {
  const auto t0 = std::chrono::steady_clock::now();
  Verdict v = parse(path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  tally.max_parse_ms = std::max(tally.max_parse_ms, ms);
  return v;
}


void put(std::vector<std::pair<std::string, double>>& f, const char* k, double v) { f.emplace_back(k, v); }

std::string print(const std::vector<std::pair<std::string, double>>& f) {
  std::string s;
  for (const auto& [k, v] : f) s += k + "=" + canonical(v) + ";";
  return s;
}

// --- the mutation loop ----------------------------------------------------------------------

// A number field inside a line: where it is, so a value mutation can replace it.
struct NumberAt {
  std::size_t line, pos, len;
};
std::vector<NumberAt> numbers_in(const std::vector<std::string>& lines, const std::regex& re) {
  std::vector<NumberAt> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (!l.empty() && l[l.find_first_not_of(' ') == std::string::npos ? 0 : l.find_first_not_of(' ')] == '#') continue;
    for (auto it = std::sregex_iterator(l.begin(), l.end(), re); it != std::sregex_iterator(); ++it) {
      const auto& m = *it;
      out.push_back({i, static_cast<std::size_t>(m.position(1)), static_cast<std::size_t>(m.length(1))});
    }
  }
  return out;
}

struct Target {
  std::string name, original;  // file kind, its text
  std::regex number;           // group 1: a number the value mutation replaces
  std::string unknown_line;    // a line with an unknown key (indentation copied)
  Parse parse;
  // Extra exactness check for an accepted value mutation (empty: none). Gets the original and
  // mutated verdicts and the number written.
  std::function<std::string(const std::string&, const std::string&, double)> exact;
  // CSV: whether an accepted duplicated data row gave what it must (base, mutated verdicts);
  // empty: it must give the base.
  std::function<bool(const std::string&, const std::string&)> after_dup_row;
  // Tokens that mean "missing" (a flight log's empty field or nan): the row is dropped and
  // counted; checked by this (base, mutated verdicts). Empty: no such token.
  std::function<bool(const std::string&, const std::string&)> after_missing;
};

bool is_missing_token(const std::string& t) { return t.empty() || t == "nan" || t == "NaN"; }

Tally mutate(const Target& tg, int n, std::uint64_t seed) {
  Tally tally;
  std::mt19937_64 rng(seed);
  const std::string dir = kBin + "/mutation_" + tg.name;
  std::system(("mkdir -p '" + dir + "'").c_str());
  const std::string base_path = dir + "/original";
  write(base_path, tg.original);
  const Verdict base = tg.parse(base_path);
  EXPECT_TRUE(base.ok) << tg.name << ": the original is refused: " << base.text;
  const std::vector<std::string> lines = lines_of(tg.original);
  const std::vector<NumberAt> numbers = numbers_in(lines, tg.number);
  EXPECT_GT(numbers.size(), 3u) << tg.name;
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<std::size_t> pick_line(0, lines.size() - 1), pick_number(0, numbers.size() - 1);
  const auto fail = [&](const std::string& what) {
    ++tally.failures;
    if (tally.failures <= 10) ADD_FAILURE() << tg.name << ": " << what;
  };
  for (int k = 0; k < n; ++k) {
    const std::string path = dir + "/m" + std::to_string(k % 50);  // a few files, rewritten
    const int kd = kind(rng);
    std::string text, token, canon_text;
    enum { kValue, kDup, kUnknown, kBytes } what;
    if (kd < 5) {
      what = kValue;
      const NumberAt at = numbers[pick_number(rng)];
      token = random_token(rng);
      std::vector<std::string> l = lines;
      std::string canon = l[at.line];
      l[at.line].replace(at.pos, at.len, token);
      double v = 0.0;
      if (number_of(token, v)) {
        canon.replace(at.pos, at.len, canonical(v));
        std::vector<std::string> c = lines;
        c[at.line] = canon;
        canon_text = join(c);
      }
      text = join(l);
    } else if (kd < 7) {
      what = kDup;
      std::vector<std::string> l = lines;
      const std::size_t i = pick_line(rng);
      l.insert(l.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
      text = join(l);
    } else if (kd < 8) {
      what = kUnknown;
      std::vector<std::string> l = lines;
      const std::size_t i = pick_line(rng);
      const std::size_t indent = lines[i].find_first_not_of(' ') == std::string::npos ? 0 : lines[i].find_first_not_of(' ');
      l.insert(l.begin() + static_cast<std::ptrdiff_t>(i), std::string(indent, ' ') + tg.unknown_line);
      text = join(l);
    } else {
      what = kBytes;
      text = damage_bytes(tg.original, rng);
    }
    write(path, text);
    const Verdict v = timed(tg.parse, path, tally);
    if (!v.ok) {
      ++tally.refused;
      if (v.text.find(path) == std::string::npos) fail("refusal does not name the file: " + v.text);
      if (tally.refused_files.size() < 15 && k % 7 == 0) {
        const std::string keep = dir + "/refused" + std::to_string(tally.refused_files.size());
        write(keep, text);
        tally.refused_files.push_back(keep);
      }
      continue;
    }
    ++tally.accepted;
    switch (what) {
      case kValue: {
        double num = 0.0;
        if (tg.after_missing && is_missing_token(token)) {
          if (!tg.after_missing(base.text, v.text)) fail("a missing value '" + token + "' was not dropped and counted");
          break;
        }
        if (!number_of(token, num)) {
          fail("took '" + token + "', which is not a number");
          break;
        }
        write(path, canon_text);
        const Verdict c = tg.parse(path);
        if (!c.ok || c.text != v.text) fail("'" + token + "' read differently from " + canonical(num));
        if (tg.exact) {
          const std::string why = tg.exact(base.text, v.text, num);
          if (!why.empty()) fail("'" + token + "': " + why);
        }
        break;
      }
      case kDup:
        if (v.text != base.text && !(tg.after_dup_row && tg.after_dup_row(base.text, v.text)))
          fail("a duplicated line was taken and changed the values");
        break;
      case kUnknown:
        fail("an unknown key was taken");
        break;
      case kBytes: {
        const Verdict again = tg.parse(path);
        if (again.ok != v.ok || again.text != v.text) fail("two parses of the same bytes differ");
        break;
      }
    }
  }
  std::printf("%s: %d mutations, %d refused, %d taken, %d failures, slowest parse %.1f ms\n", tg.name.c_str(), n,
              tally.refused, tally.accepted, tally.failures, tally.max_parse_ms);
  EXPECT_LT(tally.max_parse_ms, 2000.0) << tg.name << ": a parse that slow is a hang";
  return tally;
}

int run_tool(const std::string& cmd, std::string& out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  out.clear();
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

void check_cli(const Tally& tally, const std::string& cmd_before, const std::string& cmd_after) {
  int checked = 0;
  for (const auto& f : tally.refused_files) {
    std::string out;
    const int code = run_tool("timeout 20 " + cmd_before + " '" + f + "' " + cmd_after, out);
    EXPECT_EQ(code, 2) << f << ": " << out;
    EXPECT_NE(out.find(f), std::string::npos) << "the message does not name the file: " << out;
    ++checked;
  }
  std::printf("  %d refused files through the binary: exit 2, file named\n", checked);
}

}  // namespace
