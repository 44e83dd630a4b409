// Shared pieces of the command-line apps: action files, progress reporting, run metadata.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/build_info.h"
#include "core/files.h"
#include "core/json.h"
#include "core/progress.h"
#include "robot/control.h"

namespace pg::apps {

// Reads an action CSV: one control step per line, kActionDim comma-separated numbers, lines
// starting with '#' (and blank lines) ignored. Throws pg::Error "FILE:LINE: what".
std::vector<robot::Action> ReadActionCsv(const std::string& path);

// Writes actions in the format ReadActionCsv reads (17 significant digits: exact round trip),
// atomically (temporary file, then rename).
void WriteActionCsv(const std::string& path, const std::vector<robot::Action>& actions);

using pg::WriteFileAtomic;  // core/files.h
using pg::JsonString;       // core/json.h
using pg::GitHash;          // core/build_info.h

// Runs `body` and turns pg::Error (and other exceptions) into one line on stderr + exit code 2.
int Main(const char* app, int (*body)(int, char**), int argc, char** argv);

using pg::Progress;  // core/progress.h

}  // namespace pg::apps
