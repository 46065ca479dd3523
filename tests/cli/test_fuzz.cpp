// A mutation fuzzer over the shipped scenes and studies (issue 12): byte flips, truncation,
// duplicated keys and tables, extreme numbers, wrong types, deep nesting, long strings, unicode,
// CRLF and NUL. Every mutant must end without a signal or a hang, with exit 0 or 2; on exit 2
// every problem line is located (FILE:LINE:COL with LINE >= 1, or a command-line option), and a
// refused simulate leaves its output folder as it was. Fixed seed; the count is bounded here and
// raised in .ci/run's sanitizer build (WIREWAVE_FUZZ_MUTANTS). WIREWAVE_FUZZ_EXE runs another
// binary (an older build, for before/after counts).
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../helpers.h"

namespace fs = std::filesystem;

namespace {
// a small deterministic generator (splitmix64): the same mutants on every machine and library
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(next() % n) : 0; }
};

// the places where a value starts: after "= " on a key line
std::vector<std::size_t> value_starts(const std::string& t) {
  std::vector<std::size_t> out;
  for (std::size_t p = t.find(" = "); p != std::string::npos; p = t.find(" = ", p + 1)) out.push_back(p + 3);
  return out;
}

// replace the value at `at` (to the end of its line, before a comment) by `v`
std::string replace_value(const std::string& t, std::size_t at, const std::string& v) {
  std::size_t end = t.find('\n', at);
  if (end == std::string::npos) end = t.size();
  const std::size_t hash = t.find(" #", at);
  if (hash != std::string::npos && hash < end) end = hash;
  return t.substr(0, at) + v + t.substr(end);
}

// one mutant of `text` and what kind it is
std::pair<std::string, std::string> mutate(const std::string& text, Rng& rng) {
  static const std::vector<std::string> extremes = {"1e308",
                                                    "-1e308",
                                                    "1e-300",
                                                    "0",
                                                    "-0.0",
                                                    "nan",
                                                    "inf",
                                                    "-inf",
                                                    "9223372036854775807",
                                                    "-9223372036854775808",
                                                    "1e999",
                                                    "0x7fffffff",
                                                    "1_000_000_000",
                                                    "100000000000000000000",
                                                    "-1",
                                                    "2147483648",
                                                    "1e-320"};
  static const std::vector<std::string> types = {
      "\"text\"",   "true", "[1, 2, 3]", "{ a = 1 }",  "1979-05-27T07:32:00Z",
      "[[1], [2]]", "\"\"", "[]",        "[\"a\", 1]", "'lit'"};
  static const std::vector<std::string> unicode = {"\xc3\xa9",     "\xe2\x80\xae", "\xf0\x9f\x9a\x86",
                                                   "\xef\xbb\xbf", "\xff\xfe",     "\xc0\xaf"};
  std::string t = text;
  const auto values = value_starts(t);
  auto lines = wwtest::lines_of(t);
  switch (rng.below(12)) {
    case 0: {  // byte flips
      for (std::size_t i = 0, n = 1 + rng.below(4); i < n && !t.empty(); ++i)
        t[rng.below(t.size())] ^= static_cast<char>(1u << rng.below(8));
      return {t, "byte flip"};
    }
    case 1:
      return {t.substr(0, rng.below(t.size())), "truncation"};
    case 2: {  // a key line given twice
      const std::size_t i = rng.below(lines.size());
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size())), lines[i]);
      return {wwtest::join_lines(lines), "duplicated line"};
    }
    case 3: {  // a table header given twice
      std::vector<std::size_t> headers;
      for (std::size_t i = 0; i < lines.size(); ++i)
        if (!lines[i].empty() && lines[i][0] == '[') headers.push_back(i);
      if (!headers.empty()) lines.push_back(lines[headers[rng.below(headers.size())]]);
      lines.push_back("x = 1");
      return {wwtest::join_lines(lines), "duplicated table"};
    }
    case 4:
      if (!values.empty())
        return {replace_value(t, values[rng.below(values.size())], extremes[rng.below(extremes.size())]),
                "extreme number"};
      return {t, "extreme number"};
    case 5:
      if (!values.empty())
        return {replace_value(t, values[rng.below(values.size())], types[rng.below(types.size())]), "wrong type"};
      return {t, "wrong type"};
    case 6: {  // deep nesting: arrays, inline tables, dotted headers, provenance
      const std::size_t depth = 100 + rng.below(60000);
      std::string deep;
      switch (rng.below(4)) {
        case 0:
          deep = "deep = " + std::string(depth, '[') + std::string(depth, ']');
          break;
        case 1:
          for (std::size_t i = 0; i < depth; ++i) deep += "{a=";
          deep = "deep = " + deep + "1" + std::string(depth, '}');
          break;
        case 2:
          deep = "[a";
          for (std::size_t i = 0; i < depth; ++i) deep += ".a";
          deep += "]";
          break;
        default:
          deep = "[provenance";
          for (std::size_t i = 0; i < depth; ++i) deep += ".p";
          deep += "]\nx = \"[A] deep\"";
      }
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size() + 1)), deep);
      return {wwtest::join_lines(lines), "deep nesting"};
    }
    case 7: {  // a long string or key
      const std::string longs(1000 + rng.below(3000000), static_cast<char>('a' + rng.below(26)));
      if (rng.below(2) && !values.empty())
        return {replace_value(t, values[rng.below(values.size())], "\"" + longs + "\""), "long string"};
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size() + 1)), longs + " = 1");
      return {wwtest::join_lines(lines), "long key"};
    }
    case 8: {  // unicode, valid and invalid UTF-8, inside values and keys
      const std::string u = unicode[rng.below(unicode.size())];
      t.insert(rng.below(t.size() + 1), u);
      return {t, "unicode"};
    }
    case 9: {  // CRLF line ends, everywhere or on some lines
      std::string o;
      for (char c : t) o += c == '\n' && rng.below(2) ? "\r\n" : std::string(1, c);
      return {o, "CRLF"};
    }
    case 10:
      t.insert(rng.below(t.size() + 1), std::string(1, '\0'));
      return {t, "NUL"};
    default: {  // control characters and a newline inside a string value: must not forge lines
      if (!values.empty())
        return {replace_value(t, values[rng.below(values.size())],
                              "\"x\\nscene.toml:1:1: error: forged: \\u001b[31mred\\u0007\""),
                "escapes"};
      return {t, "escapes"};
    }
  }
}

struct Outcome {
  int code = -1;
  std::string err;
};

// run `args` with a hard time limit (coreutils timeout: 124 when it ran out, 128 + n for a signal)
Outcome run_limited(const std::string& exe, const std::string& args, const std::string& dir, int limit_s) {
  const std::string err = dir + "/err.txt";
  const std::string cmd = "timeout -s KILL " + std::to_string(limit_s) + " '" + exe + "' " + args + " >/dev/null 2>'" +
                          err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.err = wwtest::read_file(err);
  return o;
}

std::string folder_state(const std::string& dir) {
  std::string s;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    s += e.path().string() + "\n" + (e.is_regular_file() ? wwtest::read_file(e.path().string()) : "") + "\n";
  return s;
}
}  // namespace

TEST_CASE("fuzz: mutated scenes and studies end cleanly, exit 0 or 2, every problem located", "[fuzz][slow]") {
  const char* exe_env = std::getenv("WIREWAVE_FUZZ_EXE");
  const std::string exe = exe_env && *exe_env ? exe_env : WIREWAVE_EXE;
  const char* count_env = std::getenv("WIREWAVE_FUZZ_MUTANTS");
  const int mutants = count_env && *count_env ? std::atoi(count_env) : 150;
  const std::string dir = wwtest::temp_dir("fuzz");

  // the seeds: every shipped scene and study (a study's scene path made absolute)
  std::vector<std::pair<std::string, bool>> seeds;  // text, is a study
  for (const auto& e : fs::directory_iterator(std::string(WIREWAVE_SOURCE_DIR) + "/scenes"))
    if (e.path().extension() == ".toml") seeds.emplace_back(wwtest::read_file(e.path().string()), false);
  // WIREWAVE_FUZZ_SCENES_ONLY=1: scenes alone (an older binary has no `sweep --check`)
  const char* scenes_only = std::getenv("WIREWAVE_FUZZ_SCENES_ONLY");
  for (const auto& e : fs::directory_iterator(std::string(WIREWAVE_SOURCE_DIR) + "/scenes/studies")) {
    if (scenes_only && *scenes_only == '1') break;
    std::string t = wwtest::read_file(e.path().string());
    for (std::size_t p = t.find("scene = \""); p != std::string::npos; p = t.find("scene = \"", p + 1))
      if (t.compare(p + 9, 1, "/") != 0) t.insert(p + 9, std::string(WIREWAVE_SOURCE_DIR) + "/scenes/studies/");
    seeds.emplace_back(t, true);
  }
  std::sort(seeds.begin(), seeds.end());
  REQUIRE(seeds.size() >= 8);

  // a previous output that every refused simulate must leave as it was
  const std::string out = dir + "/out";
  REQUIRE(wwtest::run_cli("simulate '" + wwtest::scene_path("en50318_2002_250.toml") +
                          "' --set 'run.model=\"stiffness\"' -o '" + out + "' -q")
              .code == 0);
  const std::string previous = folder_state(out);

  Rng rng{20261215};
  std::map<std::string, int> by_outcome, by_kind_failed;
  int failures = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int m = 0; m < mutants; ++m) {
    const auto& [seed, is_study] = seeds[rng.below(seeds.size())];
    const auto [text, kind] = mutate(seed, rng);
    const std::string file = dir + (is_study ? "/mutant.study.toml" : "/mutant.toml");
    { std::ofstream(file, std::ios::binary) << text; }
    // scenes: check (loads and builds, no run) and every 8th a refused-or-short simulate;
    // studies: sweep --check (loads and validates every case, runs none)
    const std::string args = is_study ? "sweep --check '" + file + "'" : "check '" + file + "'";
    const Outcome o = run_limited(exe, args, dir, 60);
    std::string verdict = o.code == 0                      ? "exit 0"
                          : o.code == 2                    ? "exit 2"
                          : o.code == 124 || o.code == 137 ? "hang"
                          : o.code > 128                   ? "signal"
                                                           : "exit " + std::to_string(o.code);
    // every line but the summary is a located problem, no line forged by a value
    if (o.code == 2) {
      const auto ls = wwtest::lines_of(o.err);
      bool located = ls.size() >= 2;
      for (std::size_t i = 0; located && i + 1 < ls.size(); ++i) located = wwtest::is_problem_line(ls[i]);
      located = located && ls.back().find("in the input; nothing was written") != std::string::npos;
      // a value's newline, escape or bell is shown escaped, never as a line of its own or raw
      for (const auto& l : ls) located = located && l.rfind("scene.toml:1:1: error: forged", 0) != 0;
      located = located && o.err.find('\x1b') == std::string::npos && o.err.find('\x07') == std::string::npos;
      if (!located) verdict = "exit 2 unlocated";
    }
    if (!is_study && o.code == 2 && m % 8 == 0) {
      const Outcome s = run_limited(exe, "simulate '" + file + "' -o '" + out + "' -q", dir, 60);
      if (s.code != 2 || folder_state(out) != previous) verdict = "simulate wrote on exit 2";
    }
    ++by_outcome[verdict];
    if (verdict != "exit 0" && verdict != "exit 2") {
      ++failures;
      ++by_kind_failed[kind];
      if (failures <= 5) {
        const std::string keep = dir + "/failed_" + std::to_string(m) + (is_study ? ".study.toml" : ".toml");
        fs::copy_file(file, keep, fs::copy_options::overwrite_existing);
        UNSCOPED_INFO("mutant " << m << " (" << kind << "): " << verdict << ", kept as " << keep << "\n"
                                << o.err.substr(0, 600));
      }
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream summary;
  summary << mutants << " mutants in " << wall << " s:";
  for (const auto& [k, n] : by_outcome) summary << " " << k << " " << n << ";";
  for (const auto& [k, n] : by_kind_failed) summary << " failed " << k << " " << n << ";";
  std::printf("fuzz: %s\n", summary.str().c_str());
  INFO(summary.str());
  CHECK(failures == 0);
  CHECK(by_outcome["exit 2"] > mutants / 4);  // the mutations do reach the checks
}
