// vfloat<8> as a pair of 4-wide SSE4 halves, for SSE4 translation units without AVX2
// (see vfloat_pair_impl.h).
#pragma once

#include "vfloat4_sse4.h"
#include "vint8_sse4.h"

#define CORAY_PW 8
#include "vfloat_pair_impl.h"
#undef CORAY_PW
