// Command-line parsing errors as one line and exit code 2, like every other bad input.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "core/error.h"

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

// Every numeric option is checked with this: the text must be a finite number in [lo, hi] (and a
// whole number when `integer`), else "--name: 'TEXT' is not ..." (CLI11 prefixes the option name;
// the text is cut and escaped). CLI::Range alone lets "nan" through, and nothing bounds "1e-300".
inline CLI::Validator Num(double lo, double hi, bool integer = false) {
  char range[96];
  std::snprintf(range, sizeof range, "%s in [%.10g, %.10g]", integer ? "a whole number" : "a finite number", lo, hi);
  const std::string want = range;
  return CLI::Validator(
      [lo, hi, integer, want](std::string& text) -> std::string {
        const std::string shown = Cite(text);
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) return "'" + shown + "' is not a number (expected " + want + ")";
        if (!std::isfinite(v) || v < lo || v > hi || (integer && v != std::floor(v)))
          return "'" + shown + "' is not " + want;
        return "";
      },
      want);
}
inline CLI::Validator Int(double lo, double hi) { return Num(lo, hi, true); }

}  // namespace pg::apps
