// Per-triangle data precomputed at geometry commit for the two triangle tests.
//   ProjectionTriangle: Wald's projection test (fast default), 48 bytes.
//   TriangleVertices:   the three vertices, for the watertight test of Woop, Benthin
//                       and Wald (scene flag `robust`) and for Ng.
// Both arrays are indexed by the *compact* triangle index (degenerate triangles are
// skipped at commit); MeshAccel::primitive_ids maps it back to the caller's index.
#pragma once
#include <cstdint>

namespace coray {

struct alignas(16) ProjectionTriangle {
  // Plane: with k the dominant axis of N and (u, v) = ((k+1)%3, (k+2)%3),
  //   N / N_k = (n_u, n_v) on the u, v axes and n_d = dot(N, A) / N_k.
  float n_u, n_v, n_d;
  uint32_t k;
  // Edge AC, for beta:  beta  = b_nu * H_u + b_nv * H_v + b_d
  float b_nu, b_nv, b_d;
  uint32_t pad0;
  // Edge AB, for gamma: gamma = c_nu * H_u + c_nv * H_v + c_d
  float c_nu, c_nv, c_d;
  uint32_t pad1;
};
static_assert(sizeof(ProjectionTriangle) == 48, "ProjectionTriangle must be 48 bytes");

struct TriangleVertices {
  float v0[3], v1[3], v2[3];
};
static_assert(sizeof(TriangleVertices) == 36, "TriangleVertices must be 36 bytes");

}  // namespace coray
