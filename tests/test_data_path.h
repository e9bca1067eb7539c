// The repository's test data (tests/data: real IES files, BRDF fits and tables, sky
// renders; sources and licences in tests/data/SOURCES.md), for the test suites and
// the benchmarks. `sub` is a folder inside it. Fails loudly when the folder is missing
// (a case skipped for want of its data is a defect, not a pass): nothing outside the
// repository is read. Needs CORAY_SOURCE_DIR defined by the build.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

inline std::string coray_test_data_path(const char* sub) {
  const std::filesystem::path dir = std::filesystem::path(CORAY_SOURCE_DIR) / "tests" / "data" / sub;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr, "test data folder %s is missing from the repository\n", dir.string().c_str());
    std::abort();
  }
  return dir.lexically_normal().string();
}
