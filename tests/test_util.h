// Shared helpers for the CMocka suites: CMocka's required includes in the right
// order, and a check that skips a whole executable when the CPU lacks its ISA.
#pragma once
// C++ headers first: cmocka defines a fail() macro that <ios> would collide with.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_data_path.h"

#include <setjmp.h>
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

inline bool coray_test_cpu_has(const char* isa) {
  __builtin_cpu_init();
  if (isa[0] == 's' && isa[1] == 'c') return true;  // scalar
  if (isa[0] == 's') return __builtin_cpu_supports("sse4.2");
  if (isa[0] == 'a' && isa[3] == '2') return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
}

