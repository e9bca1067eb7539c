// ISA namespace: every inline function or template that is compiled with
// ISA-specific flags (-mavx2, -mavx512f, ...) lives in coray::CORAY_ISA_NS, an inline
// namespace whose name differs per translation-unit kind. Without it the linker
// could merge, say, an AVX2 copy of an inline function into code that runs on an
// SSE-only CPU. Plain data structs shared between ISAs (nodes, triangle records)
// stay in namespace coray and carry no out-of-line inline functions.
#pragma once

#ifndef CORAY_ISA_NS
#define CORAY_ISA_NS isa_generic
#endif

#define CORAY_ISA_BEGIN namespace coray { inline namespace CORAY_ISA_NS {
#define CORAY_ISA_END } }
