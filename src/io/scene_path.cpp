#include "io/scene_path.h"

#include <filesystem>

#include "image/file_read.h"
#include "io/scene_description.h"

namespace coray {

namespace fs = std::filesystem;

std::string folder_of(const std::string& file_path) { return fs::path(file_path).parent_path().string(); }

std::string resolve_scene_path(const std::string& folder, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute() || folder.empty()) return p.lexically_normal().string();
  return (fs::path(folder) / p).lexically_normal().string();
}

void require_readable_file(const std::string& path, const char* what) {
  try {
    check_regular_file(path, what);
  } catch (const FileReadError& e) {
    throw SceneFileError(SceneFileError::Kind::kIo, e.what());
  }
}

std::vector<uint8_t> read_file_bytes(const std::string& path, const char* what) {
  try {
    return read_regular_file(path, what);
  } catch (const FileReadError& e) {
    throw SceneFileError(SceneFileError::Kind::kIo, e.what());
  }
}

std::string read_file_text(const std::string& path, const char* what) {
  try {
    return read_regular_file_text(path, what);
  } catch (const FileReadError& e) {
    throw SceneFileError(SceneFileError::Kind::kIo, e.what());
  }
}

}  // namespace coray
