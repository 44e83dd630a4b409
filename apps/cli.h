// Command-line parsing errors as one line and exit code 2, like every other bad input.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "core/limits.h"

namespace pg::apps {

// Use in `catch (const CLI::ParseError& e) { return ParseExit(app, e, "pg-x"); }`: --help prints the help
// and exits 0; anything else prints "<app>: error: <what> (see --help)" and returns 2.
inline int ParseExit(const CLI::App& app, const CLI::ParseError& e, const char* name) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "%s: error: %s (see --help)\n", name, OneLine(what).c_str());
  return 2;
}

// Whether `text` is a decimal integer as a person writes it: digits, a '-' only when `allow_minus`,
// no '+', no leading zero ("010" would be octal 8 to CLI11, which converts integers with base 0),
// no "0x", no spaces or trailing text.
inline bool IsDecimalInteger(const std::string& text, bool allow_minus) {
  size_t i = 0;
  if (allow_minus && !text.empty() && text[0] == '-') i = 1;
  if (i >= text.size()) return false;
  if (text[i] == '0' && text.size() > i + 1) return false;
  for (; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') return false;
  return text != "-0";
}

// Every numeric option is checked with this: the text must be a finite number in [lo, hi] (and a
// decimal integer when `integer`: see IsDecimalInteger), else "--name: 'TEXT' is not ..." (CLI11
// prefixes the option name; the text is cut and escaped). CLI::Range alone lets "nan" through, and
// nothing bounds "1e-300".
inline CLI::Validator Num(double lo, double hi, bool integer = false) {
  char range[128];
  if (integer && hi >= 18446744073709551615.0)
    std::snprintf(range, sizeof range, "a decimal whole number in [%.0f, 18446744073709551615]", lo);
  else if (integer)
    std::snprintf(range, sizeof range, "a decimal whole number in [%.0f, %.0f]", lo, hi);
  else
    std::snprintf(range, sizeof range, "a finite number in [%.10g, %.10g]", lo, hi);
  const std::string want = range;
  return CLI::Validator(
      [lo, hi, integer, want](std::string& text) -> std::string {
        const std::string shown = Cite(text);
        if (integer) {
          if (!IsDecimalInteger(text, lo < 0))
            return "'" + shown + "' is not " + want + " (digits only" + std::string(lo < 0 ? ", an optional '-'" : "") +
                   ", no leading zeros)";
          // Exact for every int64 / uint64: the magnitude is compared as an integer where it matters.
          errno = 0;
          const bool neg = text[0] == '-';
          const unsigned long long mag = std::strtoull(text.c_str() + (neg ? 1 : 0), nullptr, 10);
          if (errno == ERANGE) return "'" + shown + "' is not " + want;
          const long double v = neg ? -static_cast<long double>(mag) : static_cast<long double>(mag);
          if (v < static_cast<long double>(lo) || v > static_cast<long double>(hi)) return "'" + shown + "' is not " + want;
          return "";
        }
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        // strtod also reads hex ("0x1p3") and skips leading spaces: neither is a number here.
        const bool odd = text.find_first_of("xX \t\n\r\v\f") != std::string::npos;
        if (text.empty() || odd || end != text.c_str() + text.size()) return "'" + shown + "' is not a number (expected " + want + ")";
        if (!std::isfinite(v) || v < lo || v > hi) return "'" + shown + "' is not " + want;
        return "";
      },
      want);
}
inline CLI::Validator Int(double lo, double hi) { return Num(lo, hi, true); }
// Seeds: any uint64 in decimal ("-1" is refused, not 2^64 - 1).
inline CLI::Validator Seed() { return Int(0, 18446744073709551615.0); }
// Worker threads: 1 .. pg::MaxThreads() (4 per hardware thread of this machine).
inline CLI::Validator Threads() { return Int(1, pg::MaxThreads()); }

}  // namespace pg::apps
