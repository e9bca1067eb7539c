// vmask<16> as a pair of 8-wide AVX2 halves, for AVX2 translation units without AVX-512
// (see vmask_pair_impl.h).
#pragma once

#include "vmask8_avx2.h"

#define CORAY_PW 16
#include "vmask_pair_impl.h"
#undef CORAY_PW
