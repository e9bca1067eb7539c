// Errors inside the C API layer. Internal code throws ApiFailure (status + message);
// api_call() in api_call.h is the only place that catches, turning any exception
// into a CorayStatus, the calling thread's last-error message and the device's
// error callback. No exception ever crosses the C boundary.
#pragma once
#include <cstdio>
#include <string>
#include <utility>

#include "coray/coray.h"

namespace coray {

struct ApiFailure {
  CorayStatus status;
  std::string message;
};

// Throws ApiFailure with a printf-formatted message.
[[noreturn]] void fail(CorayStatus status, const char* format, ...)
    __attribute__((format(printf, 2, 3)));

// Records a failure for this thread (coray_last_error) and returns its status.
void set_last_error(const std::string& message);

}  // namespace coray
