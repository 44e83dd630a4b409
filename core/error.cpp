#include "core/error.h"

#include <cstdio>

namespace pg {

void Fail(const std::string& where, const std::string& what) { throw Error(where + ": " + what); }

namespace {

void Escape(unsigned char c, bool escape_high, std::string* out) {
  if (c == '\n') *out += "\\n";
  else if (c == '\r') *out += "\\r";
  else if (c == '\t') *out += "\\t";
  else if (c < 0x20 || c == 0x7f || (escape_high && c >= 0x80)) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    *out += buf;
  } else {
    *out += static_cast<char>(c);
  }
}

}  // namespace

std::string Cite(const std::string& text, size_t max) {
  std::string out;
  const size_t n = text.size() < max ? text.size() : max;
  for (size_t i = 0; i < n; ++i) Escape(static_cast<unsigned char>(text[i]), true, &out);
  if (text.size() > max) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string OneLine(const std::string& message, size_t max) {
  std::string out;
  const size_t n = message.size() < max ? message.size() : max;
  // UTF-8 in paths and names stays readable here; only control bytes are escaped.
  for (size_t i = 0; i < n; ++i) Escape(static_cast<unsigned char>(message[i]), false, &out);
  if (message.size() > max) out += "... (message cut at " + std::to_string(max) + " bytes)";
  return out;
}

}  // namespace pg
