// Minimal JSON text helpers for the hand-written metadata strings (configs use nlohmann::json).
#pragma once

#include <string>

namespace pg {

// A JSON string literal (quotes included) for `s`; control bytes are \u-escaped.
std::string JsonString(const std::string& s);

}  // namespace pg
