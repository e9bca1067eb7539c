// The batch kernels of one ISA (batch_kernels.h; compiled once per ISA: simd/isa_unit.h):
// stream loops over the library's per-packet lookups, and the tables that name the
// widths each ISA serves. Everything here is in the ISA's inline namespace, so the
// loops of different ISAs never merge at link time.
#include "batch_kernels.h"
#include "light/goniometric_eval.h"
#include "material/brdf_table_eval.h"
#include "simd/isa_unit.h"
#include "texture/texture_sample.h"

CORAY_ISA_BEGIN

// ---------------------------------------------------------------------------
// Texture

template <int W>
void sample_trilinear_stream(const MipView& tex, WrapMode wrap_u, WrapMode wrap_v, const TextureLookups& q) {
  std::size_t i = 0;
  for (; i + W <= q.count; i += W) {
    const RGBA<W> c = sample_trilinear<W>(tex, wrap_u, wrap_v, vfloat<W>::loadu(q.u + i), vfloat<W>::loadu(q.v + i),
                                          vfloat<W>::loadu(q.footprint + i));
    storeu(q.r + i, c.r);
    storeu(q.g + i, c.g);
    storeu(q.b + i, c.b);
    storeu(q.a + i, c.a);
  }
  if (i < q.count) {
    const vmask<W> m = vint<W>::step() < vint<W>(int(q.count - i));
    const RGBA<W> c = sample_trilinear<W>(tex, wrap_u, wrap_v, vfloat<W>::loadu(m, q.u + i),
                                          vfloat<W>::loadu(m, q.v + i), vfloat<W>::loadu(m, q.footprint + i));
    storeu(m, q.r + i, c.r);
    storeu(m, q.g + i, c.g);
    storeu(m, q.b + i, c.b);
    storeu(m, q.a + i, c.a);
  }
}

// W4, W8, W16 (here and below): the widths that serve requests for 4, 8 and 16 lanes.
template <int Native, int W4, int W8, int W16>
TextureKernels make_texture_kernels(const char* isa_name) {
  return TextureKernels{isa_name,
                        {sample_trilinear_stream<1>, sample_trilinear_stream<W4>, sample_trilinear_stream<W8>,
                         sample_trilinear_stream<W16>},
                        {1, W4, W8, W16},
                        sample_trilinear_stream<Native>};
}

// ---------------------------------------------------------------------------
// Tabulated BRDFs

template <int W, int Kind>
CORAY_SIMD_INLINE Vec3P<W> brdf_eval_kind(const BrdfTableView& table, const Vec3P<W>& wi, const Vec3P<W>& wo) {
  if constexpr (Kind == int(BrdfTableKind::kAnisotropic))
    return brdf_table_eval_anisotropic<W>(table, wi, wo);
  else
    return brdf_table_eval_isotropic<W>(table, Kind == int(BrdfTableKind::kIsotropicFull), wi, wo);
}

template <int W, int Kind>
void brdf_eval_kind_stream(const BrdfTableView& table, const BrdfQueries& q) {
  using F = vfloat<W>;
  std::size_t i = 0;
  for (; i + W <= q.count; i += W) {
    const Vec3P<W> wi(F::loadu(q.wi_x + i), F::loadu(q.wi_y + i), F::loadu(q.wi_z + i));
    const Vec3P<W> wo(F::loadu(q.wo_x + i), F::loadu(q.wo_y + i), F::loadu(q.wo_z + i));
    const Vec3P<W> f = brdf_eval_kind<W, Kind>(table, wi, wo);
    storeu(q.r + i, f.x);
    storeu(q.g + i, f.y);
    storeu(q.b + i, f.z);
  }
  if (i < q.count) {
    const vmask<W> m = vint<W>::step() < vint<W>(int(q.count - i));
    const Vec3P<W> wi(F::loadu(m, q.wi_x + i), F::loadu(m, q.wi_y + i), F::loadu(m, q.wi_z + i));
    const Vec3P<W> wo(F::loadu(m, q.wo_x + i), F::loadu(m, q.wo_y + i), F::loadu(m, q.wo_z + i));
    const Vec3P<W> f = brdf_eval_kind<W, Kind>(table, wi, wo);
    storeu(m, q.r + i, f.x);
    storeu(m, q.g + i, f.y);
    storeu(m, q.b + i, f.z);
  }
}

// The kind is chosen once per stream.
template <int W>
void brdf_table_eval_stream(const BrdfTableView& table, const BrdfQueries& queries) {
  switch (table.kind) {
    case BrdfTableKind::kIsotropic:
      brdf_eval_kind_stream<W, int(BrdfTableKind::kIsotropic)>(table, queries);
      break;
    case BrdfTableKind::kIsotropicFull:
      brdf_eval_kind_stream<W, int(BrdfTableKind::kIsotropicFull)>(table, queries);
      break;
    case BrdfTableKind::kAnisotropic:
      brdf_eval_kind_stream<W, int(BrdfTableKind::kAnisotropic)>(table, queries);
      break;
  }
}

template <int W>
void brdf_table_eval_coord_stream(const BrdfTableView& table, const BrdfCoordQueries& q) {
  using F = vfloat<W>;
  auto eval = [&](const vmask<W>& m, std::size_t i, bool masked) {
    F x[4];
    for (int k = 0; k < 4; ++k)
      x[k] = k < table.axis_count ? (masked ? F::loadu(m, q.coord[k] + i) : F::loadu(q.coord[k] + i)) : F(0.0f);
    Vec3P<W> f;
    if (table.axis_count == 4) {
      const BrdfCell<W> cell[4] = {brdf_locate<W>(table, 0, x[0]), brdf_locate<W>(table, 1, x[1]),
                                   brdf_locate<W>(table, 2, x[2]), brdf_locate<W>(table, 3, x[3])};
      f = brdf_interpolate<W, 4>(table, cell);
    } else {
      const BrdfCell<W> cell[3] = {brdf_locate<W>(table, 0, x[0]), brdf_locate<W>(table, 1, x[1]),
                                   brdf_locate<W>(table, 2, x[2])};
      f = brdf_interpolate<W, 3>(table, cell);
    }
    if (masked) {
      storeu(m, q.r + i, f.x);
      storeu(m, q.g + i, f.y);
      storeu(m, q.b + i, f.z);
    } else {
      storeu(q.r + i, f.x);
      storeu(q.g + i, f.y);
      storeu(q.b + i, f.z);
    }
  };
  std::size_t i = 0;
  for (; i + W <= q.count; i += W) eval(vmask<W>(true), i, false);
  if (i < q.count) eval(vint<W>::step() < vint<W>(int(q.count - i)), i, true);
}

template <int W4, int W8, int W16>
BrdfKernels make_brdf_kernels(const char* isa_name) {
  return BrdfKernels{isa_name,
                     {brdf_table_eval_stream<1>, brdf_table_eval_stream<W4>, brdf_table_eval_stream<W8>,
                      brdf_table_eval_stream<W16>},
                     {brdf_table_eval_coord_stream<1>, brdf_table_eval_coord_stream<W4>,
                      brdf_table_eval_coord_stream<W8>, brdf_table_eval_coord_stream<W16>},
                     {1, W4, W8, W16}};
}

// ---------------------------------------------------------------------------
// Goniometric webs

template <int W>
void goniometric_intensity_stream(const GoniometricView& d, const LuminaireFrame& frame, const GoniometricQueries& q) {
  using V = vfloat<W>;
  std::size_t i = 0;
  for (; i + W <= q.count; i += W) {
    const Vec3P<W> w(V::loadu(q.x + i), V::loadu(q.y + i), V::loadu(q.z + i));
    storeu(q.candela + i, goniometric_intensity_world<W>(d, frame, w));
  }
  if (i < q.count) {
    const vmask<W> m = vint<W>::step() < vint<W>(int(q.count - i));
    const Vec3P<W> w(V::loadu(m, q.x + i), V::loadu(m, q.y + i), V::loadu(m, q.z + i));
    storeu(m, q.candela + i, goniometric_intensity_world<W>(d, frame, w));
  }
}

template <int W>
void goniometric_intensity_deg_stream(const GoniometricView& d, const GoniometricAngleQueries& q) {
  using V = vfloat<W>;
  std::size_t i = 0;
  for (; i + W <= q.count; i += W)
    storeu(q.candela + i, goniometric_intensity_deg<W>(d, V::loadu(q.theta_deg + i), V::loadu(q.phi_deg + i)));
  if (i < q.count) {
    const vmask<W> m = vint<W>::step() < vint<W>(int(q.count - i));
    storeu(m, q.candela + i,
           goniometric_intensity_deg<W>(d, V::loadu(m, q.theta_deg + i), V::loadu(m, q.phi_deg + i)));
  }
}

template <int W>
void goniometric_locate_stream(const GoniometricCellQueries& q) {
  using V = vfloat<W>;
  std::size_t i = 0;
  for (; i + W <= q.count; i += W) {
    const GoniometricCell<W> c = goniometric_locate<W>(q.angles, q.first_step, V::loadu(q.x + i));
    storeu(q.index + i, c.index);
    storeu(q.t + i, c.t);
  }
  if (i < q.count) {
    const vmask<W> m = vint<W>::step() < vint<W>(int(q.count - i));
    // Inactive lanes search for a[0] (always valid).
    const V xs = select(m, V::loadu(m, q.x + i), V(q.angles[0]));
    const GoniometricCell<W> c = goniometric_locate<W>(q.angles, q.first_step, xs);
    storeu(m, q.index + i, c.index);
    storeu(m, q.t + i, c.t);
  }
}

template <int Native, int W4, int W8, int W16>
GoniometricKernels make_goniometric_kernels(const char* isa_name) {
  return GoniometricKernels{
      isa_name,
      {goniometric_intensity_stream<1>, goniometric_intensity_stream<W4>, goniometric_intensity_stream<W8>,
       goniometric_intensity_stream<W16>},
      {goniometric_intensity_deg_stream<1>, goniometric_intensity_deg_stream<W4>, goniometric_intensity_deg_stream<W8>,
       goniometric_intensity_deg_stream<W16>},
      {goniometric_locate_stream<1>, goniometric_locate_stream<W4>, goniometric_locate_stream<W8>,
       goniometric_locate_stream<W16>},
      {1, W4, W8, W16},
      goniometric_intensity_stream<Native>};
}

CORAY_ISA_END

namespace coray {

const BatchKernels* CORAY_ISA_ENTRY(batch_kernels)() {
  using namespace CORAY_ISA_NS;
  static const BatchKernels table{
      make_texture_kernels<kUnitWidth, kUnitLanes4, kUnitLanes8, kUnitLanes16>(kUnitIsaName),
      make_brdf_kernels<kUnitLanes4, kUnitLanes8, kUnitLanes16>(kUnitIsaName),
      make_goniometric_kernels<kUnitWidth, kUnitLanes4, kUnitLanes8, kUnitLanes16>(kUnitIsaName)};
  return &table;
}

}  // namespace coray
