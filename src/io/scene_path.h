// File paths inside scene files: resolving them against the scene's folder, and the
// one place that decides "this file cannot be read" (SceneFileError kIo) before a
// parser sees any bytes, so that every loader reports missing files the same way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace coray {

// The folder of a file path ("" for a bare name, meaning the current folder).
std::string folder_of(const std::string& file_path);

// `path` as written in a scene file, resolved against `folder`: absolute paths are
// kept, relative ones are joined ("scenes" + "textures/a.png" -> "scenes/textures/a.png").
std::string resolve_scene_path(const std::string& folder, const std::string& path);

// Throws SceneFileError kIo "<path>: cannot open <what>: <reason>" unless `path` is
// an existing regular file that can be opened for reading, within the max_file_bytes
// limit in effect (image/file_read.h: a FIFO or a device is refused without blocking).
void require_readable_file(const std::string& path, const char* what);

// The whole file (read_regular_file, image/file_read.h): the checks of
// require_readable_file, then the bytes; every failure is kIo naming the path.
std::vector<uint8_t> read_file_bytes(const std::string& path, const char* what);
std::string read_file_text(const std::string& path, const char* what);

}  // namespace coray
