// The texture kernel table of the translation unit's ISA, filled from the templates
// of texture_sample.h; texture_sample_<isa>.cpp only names the widths it uses.
#pragma once
#include "texture/texture_kernels.h"
#include "texture/texture_sample.h"

CORAY_ISA_BEGIN

template <int W>
void sample_trilinear_lookups(const MipView& tex, WrapMode wrap_u, WrapMode wrap_v, const TextureLookups& q) {
  sample_trilinear_stream<W>(tex, wrap_u, wrap_v, q.u, q.v, q.footprint, q.r, q.g, q.b, q.a, q.count);
}

// W4, W8, W16: the widths that serve requests for 4, 8 and 16 lanes on this ISA.
template <int Native, int W4, int W8, int W16>
TextureKernels make_texture_kernels(const char* isa_name) {
  return TextureKernels{isa_name,
                        Native,
                        {sample_trilinear_lookups<1>, sample_trilinear_lookups<W4>, sample_trilinear_lookups<W8>,
                         sample_trilinear_lookups<W16>},
                        {1, W4, W8, W16},
                        sample_trilinear_lookups<Native>};
}

CORAY_ISA_END
