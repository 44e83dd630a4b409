#include "apps/common.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <unistd.h>

#include "core/error.h"

namespace pg::apps {

std::vector<robot::Action> ReadActionCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open action file");
  std::vector<robot::Action> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path + ":" + std::to_string(n);
    robot::Action a{};
    int col = 0;
    size_t pos = 0;
    while (true) {
      size_t comma = line.find(',', pos);
      std::string field = line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      const size_t b = field.find_first_not_of(" \t"), e = field.find_last_not_of(" \t");
      field = b == std::string::npos ? "" : field.substr(b, e - b + 1);
      if (col >= robot::kActionDim)
        Fail(where, "expected " + std::to_string(robot::kActionDim) + " columns, got more");
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size())
        Fail(where, "column " + std::to_string(col + 1) + " (" + robot::kActionNames[col] + "): '" + Cite(field) + "' is not a number");
      if (!std::isfinite(v))
        Fail(where, "column " + std::to_string(col + 1) + " (" + robot::kActionNames[col] + "): '" + Cite(field) + "' is not finite");
      a[col++] = v;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (col != robot::kActionDim)
      Fail(where, "expected " + std::to_string(robot::kActionDim) + " columns, got " + std::to_string(col));
    out.push_back(a);
  }
  if (in.bad()) Fail(path, "read error");
  return out;
}

void WriteActionCsv(const std::string& path, const std::vector<robot::Action>& actions) {
  std::string text = "# ";
  for (int i = 0; i < robot::kActionDim; ++i) text += std::string(i ? "," : "") + robot::kActionNames[i];
  text += "\n";
  char buf[64];
  for (const auto& a : actions) {
    for (int i = 0; i < robot::kActionDim; ++i) {
      std::snprintf(buf, sizeof buf, "%s%.17g", i ? "," : "", a[i]);
      text += buf;
    }
    text += "\n";
  }
  WriteFileAtomic(path, text);
}

int Main(const char* app, int (*body)(int, char**), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", app, OneLine(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", app, OneLine(e.what()).c_str());
    return 2;
  }
}

}  // namespace pg::apps
