// Error type for bad user input (files, arguments, data). Developer mistakes use assert().
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace pg {

// A one-line, user-facing error: "<file>[:<line>]: <what is wrong>". Apps print what() and exit 2.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Throws pg::Error("<where>: <what>").
[[noreturn]] void Fail(const std::string& where, const std::string& what);

// Offending input as it may appear in a message: control bytes, DEL and bytes >= 0x80 written as
// \xNN (\n, \r, \t as such), cut after `max` bytes of input with "... (N bytes)" appended. A 10 MB
// line or a terminal escape sequence from a file never reaches the terminal as it is.
std::string Cite(const std::string& text, size_t max = 60);

// A whole message made safe for one terminal line: control bytes escaped as in Cite, cut at
// `max` bytes. Apps pass every error through it before printing.
std::string OneLine(const std::string& message, size_t max = 2000);

}  // namespace pg
