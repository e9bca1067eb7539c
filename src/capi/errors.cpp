#include "capi/errors.h"

#include <cstdarg>
#include <vector>

namespace coray {

namespace {
thread_local std::string t_last_error;
}

void fail(CorayStatus status, const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string message(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(message.data(), message.size() + 1, format, args);
  va_end(args);
  throw ApiFailure{status, std::move(message)};
}

void set_last_error(const std::string& message) { t_last_error = message; }

}  // namespace coray

extern "C" CORAY_API const char* coray_last_error(void) { return coray::t_last_error.c_str(); }

extern "C" CORAY_API const char* coray_status_name(CorayStatus status) {
  switch (status) {
    case CORAY_OK: return "CORAY_OK";
    case CORAY_ERROR_INVALID_ARGUMENT: return "CORAY_ERROR_INVALID_ARGUMENT";
    case CORAY_ERROR_INVALID_OPERATION: return "CORAY_ERROR_INVALID_OPERATION";
    case CORAY_ERROR_OUT_OF_MEMORY: return "CORAY_ERROR_OUT_OF_MEMORY";
    case CORAY_ERROR_UNSUPPORTED: return "CORAY_ERROR_UNSUPPORTED";
    case CORAY_ERROR_IO: return "CORAY_ERROR_IO";
    case CORAY_ERROR_PARSE: return "CORAY_ERROR_PARSE";
    case CORAY_ERROR_CANCELLED: return "CORAY_ERROR_CANCELLED";
    case CORAY_ERROR_INTERNAL: return "CORAY_ERROR_INTERNAL";
    default: return "CORAY_STATUS_UNKNOWN";
  }
}
