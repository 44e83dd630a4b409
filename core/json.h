// Minimal JSON text helpers for the hand-written metadata strings (configs use nlohmann::json).
#pragma once

#include <string>

namespace pg {

// A JSON string literal (quotes included) for `s`; control bytes are \u-escaped.
std::string JsonString(const std::string& s);

// `v` with 17 significant digits: text that reads back as exactly the same double.
std::string ExactNumber(double v);

}  // namespace pg
