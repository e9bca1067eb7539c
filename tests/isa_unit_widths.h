// The packet widths a per-ISA test unit (<name>_test_<isa>.cpp) has, as simd/simd.h
// provides them: 1 always; 4 and 8 from SSE4 on (SSE4's 8 is two 4-lane halves); 16
// on AVX2 (two 8-lane halves) and AVX-512. for_each_unit_width(check) calls
// check.template operator()<W>() for each, so a suite checks every width against
// scalar with one line:  for_each_unit_width([]<int W>() { check_width<W>(); });
#pragma once

template <class Check>
void for_each_unit_width(Check&& check) {
  check.template operator()<1>();
#if !defined(CORAY_ISA_scalar)
  check.template operator()<4>();
  check.template operator()<8>();
#endif
#if defined(CORAY_ISA_avx2) || defined(CORAY_ISA_avx512)
  check.template operator()<16>();
#endif
}
