// vint<8> as a pair of 4-wide SSE4 halves, for SSE4 translation units without AVX2
// (see vint_pair_impl.h).
#pragma once

#include "vint4_sse4.h"
#include "vmask8_sse4.h"

#define CORAY_PW 8
#include "vint_pair_impl.h"
#undef CORAY_PW
