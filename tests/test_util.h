// Shared helpers for the CMocka suites: CMocka's required includes in the right
// order, and a check that skips a whole executable when the CPU lacks its ISA.
#pragma once
// C++ headers first: cmocka defines a fail() macro that <ios> would collide with.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "simd/cpu_isa.h"
#include "test_data_path.h"

#include <setjmp.h>
#include <unistd.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}
#include <cstdio>
#include <cstdlib>

// CTest treats exit code 77 as "not run" (SKIP_RETURN_CODE): an ISA suite on a CPU
// without that ISA is reported as not run, never as passed.
#define CORAY_TEST_EXIT_NOT_RUN 77

// A folder of this test process's own under the system's temp folder ("<prefix>_<pid>"),
// made on the first call; later calls return it whatever prefix they give.
inline const std::filesystem::path& test_temp_dir(const char* prefix) {
  static const std::filesystem::path dir = [prefix] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / (std::string(prefix) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// The library's one CPU-feature rule (simd/cpu_isa.h), by ISA name.
inline bool coray_test_cpu_has(const char* isa) {
  CorayIsa value;
  return coray::isa_from_name(isa, &value) && coray::cpu_runs(value);
}

