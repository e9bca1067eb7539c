#include "capi/device_config.h"

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "capi/errors.h"
#include "simd/cpu_isa.h"
#include "texture/image_rgba.h"

namespace coray {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// At most kShown characters of a config text for messages (a megabyte-long value
// gives a short message): longer text is cut and its length given.
constexpr std::size_t kShown = 64;
std::string shown(std::string_view text) {
  if (text.size() <= kShown) return std::string(text);
  return std::string(text.substr(0, kShown)) + "... (" + std::to_string(text.size()) + " characters)";
}

int64_t parse_int(std::string_view key, std::string_view value, int64_t lo, int64_t hi) {
  std::string text(value);
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "config %s=%s: expected an integer in [%lld, %lld]", shown(key).c_str(),
         shown(value).c_str(), static_cast<long long>(lo), static_cast<long long>(hi));
  return v;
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
      fail(CORAY_ERROR_INVALID_ARGUMENT, "config entry '%s' is not key=value", shown(item).c_str());
    std::string_view key = trim(item.substr(0, eq));
    std::string_view value = trim(item.substr(eq + 1));
    if (key == "isa") {
      const std::string name(value);
      if (value == "auto") result.isa = CORAY_ISA_FORCE32;
      else if (!isa_from_name(name.c_str(), &result.isa))
        fail(CORAY_ERROR_INVALID_ARGUMENT, "config isa=%s: unknown ISA (expected auto, scalar, sse4, avx2 or avx512)",
             shown(value).c_str());
    } else if (key == "threads") {
      result.threads = int(parse_int(key, value, 0, 4096));
    } else if (key == "verbose") {
      result.verbose = int(parse_int(key, value, 0, 2));
    } else if (key == "max_file_bytes") {
      result.limits.max_file_bytes = uint64_t(parse_int(key, value, 1, int64_t(1) << 40));
    } else if (key == "max_image_texels") {
      result.limits.max_image_texels = uint64_t(parse_int(key, value, 1, int64_t(kMaxImageTexels)));
    } else if (key == "max_mesh_triangles") {
      result.limits.max_mesh_triangles = uint64_t(parse_int(key, value, 1, int64_t(1) << 31));
    } else if (key == "max_polygon_vertices") {
      result.limits.max_polygon_vertices = uint64_t(parse_int(key, value, 3, int64_t(1) << 31));
    } else if (key == "max_json_depth") {
      result.limits.max_json_depth = uint32_t(parse_int(key, value, 1, 512));
    } else {
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "config key '%s' is unknown (expected isa, threads, verbose, max_file_bytes, max_image_texels, "
           "max_mesh_triangles, max_polygon_vertices, max_json_depth)",
           shown(key).c_str());
    }
  }
  return result;
}

}  // namespace coray
