#include "core/error.h"

namespace futureloc {

void ThrowCheckFailure(const char* expression, const char* file, int line, const std::string& message) {
  std::string what =
      std::string("internal error: check failed: ") + expression + " at " + file + ":" + std::to_string(line);
  if (!message.empty()) what += ": " + message;
  throw InternalError(what);
}

}  // namespace futureloc
