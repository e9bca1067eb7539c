// The spatial order of a kd-tree build's triangles (see bsp_build_order.h).
#include "accel/bsp_build_order.h"

#include <algorithm>
#include <array>

#include <tbb/parallel_for.h>

namespace coray::bsp_build {
namespace {

// Bits per axis of the Morton code: 7 (cells of 1/128 of the extent hold a few
// triangles even at 10^7, and locality needs no finer order), 21 in all, sorted in
// two passes of 11 and 10 bits.
constexpr int kBitsPerAxis = 7;
constexpr int kCodeBits = 3 * kBitsPerAxis;
constexpr int kRadixBits = 11;

// The bits of x < 128 spread to every third bit.
constexpr std::array<uint32_t, 1u << kBitsPerAxis> make_spread_table() {
  std::array<uint32_t, 1u << kBitsPerAxis> t{};
  for (uint32_t x = 0; x < t.size(); ++x)
    for (int b = 0; b < kBitsPerAxis; ++b) t[x] |= ((x >> b) & 1u) << (3 * b);
  return t;
}
constexpr std::array<uint32_t, 1u << kBitsPerAxis> kSpread = make_spread_table();

// References per chunk of the parallel passes.
constexpr std::size_t kChunk = 16384;

template <class Fn>
void parallel_chunks(std::size_t n, const Fn& fn) {
  tbb::parallel_for(std::size_t(0), (n + kChunk - 1) / kChunk,
                    [&](std::size_t c) { fn(c * kChunk, std::min(n, (c + 1) * kChunk)); });
}

}  // namespace

SpatialOrder spatial_order(const TriangleVertices* tris, std::vector<Ref>& refs, const Box3& bounds) {
  const std::size_t n = refs.size();
  constexpr float kCells = float(1u << kBitsPerAxis);
  float scale[3];
  for (int a = 0; a < 3; ++a) {
    const float extent = bounds.hi[a] - bounds.lo[a];
    scale[a] = extent > 0 ? kCells / extent : 0.0f;
  }
  // Keys: the code in the high half, the triangle in the low half (arrays without
  // initialisation: every element is written before it is read).
  std::unique_ptr<uint64_t[]> keys(new uint64_t[n]), spare(new uint64_t[n]);
  parallel_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      uint32_t code = 0;
      for (int a = 0; a < 3; ++a) {
        const float q = (0.5f * (refs[i].box.lo[a] + refs[i].box.hi[a]) - bounds.lo[a]) * scale[a];
        const uint32_t cell = q <= 0.0f ? 0u : q >= kCells - 1.0f ? (1u << kBitsPerAxis) - 1 : uint32_t(q);
        code |= kSpread[cell] << a;
      }
      keys[i] = (uint64_t(code) << 32) | uint64_t(refs[i].prim);
    }
  });
  // LSD radix sort on the code (stable: equal codes keep the references' order).
  for (int shift = 32; shift < 32 + kCodeBits; shift += kRadixBits) {
    std::array<uint32_t, 1u << kRadixBits> offset{};
    constexpr uint64_t mask = (1u << kRadixBits) - 1;
    for (std::size_t i = 0; i < n; ++i) ++offset[(keys[i] >> shift) & mask];
    uint32_t sum = 0;
    for (uint32_t& o : offset) {
      const uint32_t count = o;
      o = sum;
      sum += count;
    }
    for (std::size_t i = 0; i < n; ++i) spare[offset[(keys[i] >> shift) & mask]++] = keys[i];
    keys.swap(spare);
  }
  spare.reset();
  SpatialOrder order;
  order.tris.reset(new TriangleVertices[n]);
  order.input_index.reset(new uint32_t[n]);
  // The references are the root's: each one its triangle's bounds (finite, or it
  // would not be there), so they are written over in place from the sorted copy.
  parallel_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const uint32_t prim = uint32_t(keys[i]);
      order.tris[i] = tris[prim];
      order.input_index[i] = prim;
      refs[i].prim = uint32_t(i);
      finite_triangle_bounds(order.tris[i], refs[i].box);
    }
  });
  return order;
}

void restore_input_order(const SpatialOrder& order, std::vector<uint32_t>& refs) {
  parallel_chunks(refs.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) refs[i] = order.input_index[refs[i]];
  });
}

}  // namespace coray::bsp_build
