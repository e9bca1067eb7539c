// The project's shared data folder (real IES files, BRDF data, sky renders, meshes),
// for the test suites and the benchmarks: $CORAY_SHARED_DATA, else the first
// shared/data found in a folder above the repository (../shared/data is the project's
// layout; a clone nested deeper finds the same one). `sub` is a folder inside it.
// Empty when none exists (a suite then fails: a case skipped for want of its data is
// a defect, not a pass). Needs CORAY_SOURCE_DIR defined by the build.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

inline std::string coray_shared_data_path(const char* sub) {
  std::vector<std::filesystem::path> roots;
  if (const char* env = std::getenv("CORAY_SHARED_DATA")) roots.emplace_back(env);
#ifdef CORAY_SOURCE_DIR
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::absolute(CORAY_SOURCE_DIR, ec);
  for (int up = 0; up < 8 && dir.has_parent_path() && dir != dir.parent_path(); ++up) {
    dir = dir.parent_path();
    roots.push_back(dir / "shared" / "data");
  }
#endif
  for (const std::filesystem::path& root : roots) {
    const std::filesystem::path dir = root / sub;
    std::error_code ec;
    if (std::filesystem::is_directory(dir, ec)) return dir.lexically_normal().string();
  }
  return "";
}
