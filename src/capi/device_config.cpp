#include "capi/device_config.h"

#include <cerrno>
#include <cstdlib>
#include <string_view>

#include "capi/errors.h"
#include "simd/cpu_isa.h"

namespace coray {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

int parse_int(std::string_view key, std::string_view value, int lo, int hi) {
  std::string text(value);
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "config %.*s=%s: expected an integer in [%d, %d]",
         int(key.size()), key.data(), text.c_str(), lo, hi);
  return int(v);
}

}  // namespace

DeviceConfig parse_device_config(const char* config) {
  DeviceConfig result;
  if (!config) return result;
  std::string_view rest(config);
  while (!rest.empty()) {
    size_t comma = rest.find(',');
    std::string_view item = trim(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    if (item.empty()) continue;
    size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "config entry '%.*s' is not key=value", int(item.size()),
           item.data());
    std::string_view key = trim(item.substr(0, eq));
    std::string_view value = trim(item.substr(eq + 1));
    if (key == "isa") {
      const std::string name(value);
      if (value == "auto") result.isa = CORAY_ISA_FORCE32;
      else if (!isa_from_name(name.c_str(), &result.isa))
        fail(CORAY_ERROR_INVALID_ARGUMENT,
             "config isa=%.*s: unknown ISA (expected auto, scalar, sse4, avx2 or avx512)",
             int(value.size()), value.data());
    } else if (key == "threads") {
      result.threads = parse_int(key, value, 0, 4096);
    } else if (key == "verbose") {
      result.verbose = parse_int(key, value, 0, 2);
    } else {
      fail(CORAY_ERROR_INVALID_ARGUMENT, "config key '%.*s' is unknown (expected isa, threads, verbose)",
           int(key.size()), key.data());
    }
  }
  return result;
}

}  // namespace coray
