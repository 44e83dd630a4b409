// Error type for bad user input (files, arguments, data). Developer mistakes use assert().
#pragma once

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

}  // namespace pg
