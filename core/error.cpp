#include "core/error.h"

namespace pg {

void Fail(const std::string& where, const std::string& what) { throw Error(where + ": " + what); }

}  // namespace pg
