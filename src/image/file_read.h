// Reading the files the library opens, bounded: ReadLimits (the device's limits on
// what a file may make the library read or allocate, set in the device config string,
// coray.h "Limits") and read_regular_file(), the one way every loader and the C API
// read a whole file.
//
// The limits in effect are the calling thread's: a C API call that reads files puts
// its device's limits in effect for its duration (ReadLimitsScope); elsewhere (the
// internal tests, the benches) the defaults hold. Files are read and decoded on the
// calling thread only, so the loaders need not pass the limits down every call.
//
// read_regular_file() opens with O_NONBLOCK, so that opening a FIFO never blocks,
// then checks on the same descriptor (fstat) that it is a regular file and that its
// size is within max_file_bytes, and only then reads it. So /dev/zero, a FIFO, a
// folder or a file larger than the limit is refused with a message naming the path
// and the reason (and the limit), before anything is allocated for it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace coray {

// Defaults and ranges are documented in coray.h ("Limits") and docs/reliability.md.
struct ReadLimits {
  uint64_t max_file_bytes = uint64_t(1) << 30;        // any one file the library reads
  uint64_t max_image_texels = uint64_t(1) << 27;      // width * height of an image file
  uint64_t max_mesh_triangles = uint64_t(1) << 27;    // triangles (and vertices) of one mesh
  uint64_t max_polygon_vertices = uint64_t(1) << 20;  // corners of one OBJ face
  uint32_t max_json_depth = 64;                        // nesting of JSON scene and glTF files
};

// The limits in effect on this thread (the defaults outside any ReadLimitsScope).
const ReadLimits& current_read_limits();

// Puts `limits` in effect on this thread until destroyed (scopes nest).
class ReadLimitsScope {
 public:
  explicit ReadLimitsScope(const ReadLimits& limits);
  ~ReadLimitsScope();
  ReadLimitsScope(const ReadLimitsScope&) = delete;
  ReadLimitsScope& operator=(const ReadLimitsScope&) = delete;

 private:
  const ReadLimits* previous_;
};

// A file that cannot be read: kIo (missing, not a regular file, unreadable) or
// kTooLarge (over ReadLimits::max_file_bytes). The message starts with the path.
class FileReadError : public std::runtime_error {
 public:
  enum class Kind { kIo, kTooLarge };
  FileReadError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// The whole file at `path`, or FileReadError "<path>: cannot open <what>: <reason>"
// ("not a regular file (a FIFO)", "no such file", "... bytes is over the limit
// max_file_bytes = ..."). `what` names the file's role ("texture file").
std::vector<uint8_t> read_regular_file(const std::string& path, const char* what);

// The same as a string (text formats).
std::string read_regular_file_text(const std::string& path, const char* what);

// Throws FileReadError unless `path` can be opened as a regular file within the size
// limit (the checks of read_regular_file, without reading).
void check_regular_file(const std::string& path, const char* what);

}  // namespace coray
