// Command-line parsing errors as one line and exit code 2, like every other bad input.
#pragma once

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

namespace pg::apps {

// Use in `catch (const CLI::ParseError& e) { return ParseExit(app, e, "pg-x"); }`: --help prints the help
// and exits 0; anything else prints "<app>: error: <what> (see --help)" and returns 2.
inline int ParseExit(const CLI::App& app, const CLI::ParseError& e, const char* name) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "%s: error: %s (see --help)\n", name, what.c_str());
  return 2;
}

}  // namespace pg::apps
