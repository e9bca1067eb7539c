// vmask<8> as a pair of 4-wide SSE4 halves, for SSE4 translation units without AVX2
// (see vmask_pair_impl.h).
#pragma once

#include "vmask4_sse4.h"

#define CORAY_PW 8
#include "vmask_pair_impl.h"
#undef CORAY_PW
