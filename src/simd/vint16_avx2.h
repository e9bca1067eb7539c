// vint<16> as a pair of 8-wide AVX2 halves, for AVX2 translation units without AVX-512
// (see vint_pair_impl.h).
#pragma once

#include "vint8_avx2.h"
#include "vmask16_avx2.h"

#define CORAY_PW 16
#include "vint_pair_impl.h"
#undef CORAY_PW
