#include "services/base/error.h"

namespace seek {

void throw_internal_error(const char* condition, const char* file, int line) {
  throw InternalError(std::string("internal error: ") + condition + " failed at " + file + ":" +
                      std::to_string(line) + " (a bug in seek; please report it)");
}

}  // namespace seek
