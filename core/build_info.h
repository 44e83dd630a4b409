// What the binary was built from. The hash is taken at build time (every build re-reads git), not
// when CMake was configured.
#pragma once

#include <string>

namespace pg {

// The short git commit of the checkout the binary was built from, "-dirty" appended when tracked
// files differed from it; "unknown" outside a checkout.
std::string GitHash();

}  // namespace pg
