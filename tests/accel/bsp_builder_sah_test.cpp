// Tests of the SAH kd-tree builder (accel/bsp_builder_sah.h): tree validity,
// conservativeness (closed cells: every triangle touching a cell is in its leaf),
// pathological inputs, O(N log N) work, boxes, determinism across thread counts and
// input orders.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#include "accel/bsp_build_parts.h"
#include "accel/bsp_builder_sah.h"
#include "math/box.h"
// CMocka last: its fail() macro must not meet the standard headers.
#include "test_util.h"

using namespace coray;

namespace {

// ---------------------------------------------------------------------------
// Geometry. Coordinates on the grid 2^-6 within |x| < 2^7, so that every point
// a + (i/16)(b - a) + (j/16)(c - a) is exact in float: the conservativeness check
// descends the tree with points that lie exactly on their triangle.

float snap(double x) { return float(std::round(x * 64.0) / 64.0); }

TriangleVertices tri(float ax, float ay, float az, float bx, float by, float bz, float cx, float cy, float cz) {
  return TriangleVertices{{ax, ay, az}, {bx, by, bz}, {cx, cy, cz}};
}

std::vector<TriangleVertices> random_soup(uint32_t n, uint32_t seed, double extent, double size) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-extent, extent), d(-size, size);
  std::vector<TriangleVertices> t(n);
  for (auto& x : t) {
    const double c[3] = {pos(rng), pos(rng), pos(rng)};
    for (int a = 0; a < 3; ++a) {
      x.v0[a] = snap(c[a] + d(rng));
      x.v1[a] = snap(c[a] + d(rng));
      x.v2[a] = snap(c[a] + d(rng));
    }
  }
  return t;
}

std::vector<TriangleVertices> sphere(uint32_t rings, uint32_t segments, double radius) {
  std::vector<TriangleVertices> t;
  auto point = [&](uint32_t r, uint32_t s, float* out) {
    const double th = M_PI * r / rings, ph = 2 * M_PI * s / segments;
    out[0] = snap(radius * std::sin(th) * std::cos(ph));
    out[1] = snap(radius * std::sin(th) * std::sin(ph));
    out[2] = snap(radius * std::cos(th));
  };
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      TriangleVertices a, b;
      point(r, s, a.v0); point(r + 1, s, a.v1); point(r + 1, s + 1, a.v2);
      point(r, s, b.v0); point(r + 1, s + 1, b.v1); point(r, s + 1, b.v2);
      t.push_back(a);
      t.push_back(b);
    }
  return t;
}

// ---------------------------------------------------------------------------
// Checks.

struct TreeCheck {
  uint64_t leaves = 0, empty = 0, inner = 0;
  uint32_t depth = 0;
};

void check_node(const BspTree& t, uint32_t index, uint32_t depth, uint32_t prim_count, std::vector<uint8_t>& seen,
                TreeCheck& c) {
  assert_true(index < t.nodes.size());
  assert_int_equal(seen[index], 0);  // every node reached once
  seen[index] = 1;
  assert_true(depth <= BspTree::kMaxDepth);
  const BspNode& n = t.nodes[index];
  if (n.is_leaf()) {
    ++c.leaves;
    c.depth = std::max(c.depth, depth);
    if (n.leaf_count() == 0) {
      ++c.empty;
      return;
    }
    assert_true(uint64_t(n.leaf_offset()) + n.leaf_count() <= t.prim_refs.size());
    for (uint32_t i = 0; i < n.leaf_count(); ++i) assert_true(t.prim_refs[n.leaf_offset() + i] < prim_count);
    return;
  }
  ++c.inner;
  assert_true(n.axis() < 3);
  assert_true(std::isfinite(n.split()));
  const uint32_t l = n.left_child();
  assert_true(l >= 2);
  assert_int_equal(l % 2, 0);  // a pair never straddles a 64-byte line
  assert_true(l + 1 < t.nodes.size());
  check_node(t, l, depth + 1, prim_count, seen, c);
  check_node(t, l + 1, depth + 1, prim_count, seen, c);
}

// The kd cells of the tree's non-empty leaves (live[i] set), by node index.
void leaf_cells(const BspTree& t, uint32_t index, const Box3& cell, std::vector<Box3>& cells, std::vector<uint8_t>& live) {
  const BspNode& n = t.nodes[index];
  if (n.is_leaf()) {
    if (n.leaf_count()) cells[index] = cell, live[index] = 1;
    return;
  }
  const uint32_t a = n.axis();
  Box3 left = cell, right = cell;
  left.hi[a] = std::min(left.hi[a], n.split());
  right.lo[a] = std::max(right.lo[a], n.split());
  leaf_cells(t, n.left_child(), left, cells, live);
  leaf_cells(t, n.left_child() + 1, right, cells, live);
}

// A box node (accel/bsp_box_node.h): its children's boxes lie in `outer` (the box its
// parent gives it), a leaf child's box is exactly that leaf's kd cell, unused slots
// are empty boxes (+inf, -inf).
void check_box_node(const BspTree& t, uint32_t index, const Box3& outer, const std::vector<Box3>& cells,
                    const std::vector<uint8_t>& live, std::vector<uint8_t>& seen, uint32_t depth) {
  assert_true(index < t.box_nodes.size());
  assert_true(depth <= BspTree::kMaxDepth);
  const BspBoxNode& b = t.box_nodes[index];
  for (int c = 0; c < 4; ++c) {
    Box3 box;
    for (int a = 0; a < 3; ++a) box.lo[a] = b.lo[a][c], box.hi[a] = b.hi[a][c];
    if (box.lo[0] > box.hi[0]) {
      for (int a = 0; a < 3; ++a) assert_true(box.lo[a] == INFINITY && box.hi[a] == -INFINITY);
      continue;
    }
    for (int a = 0; a < 3; ++a) assert_true(outer.lo[a] <= box.lo[a] && box.hi[a] <= outer.hi[a]);
    if (b.child[c] & BspBoxNode::kLeafBit) {
      const uint32_t leaf = b.child[c] & ~BspBoxNode::kLeafBit;
      assert_true(leaf < t.nodes.size() && live[leaf]);
      assert_false(seen[leaf]);  // every leaf once
      seen[leaf] = 1;
      assert_memory_equal(&box, &cells[leaf], sizeof box);
    } else if (b.child[c] & BspBoxNode::kBinaryBit) {
      // A small binary subtree: its non-empty leaves (at most a few) lie in the box.
      const uint32_t root = b.child[c] & ~BspBoxNode::kBinaryBit;
      assert_true(root < t.nodes.size() && !t.nodes[root].is_leaf());
      std::vector<uint32_t> todo = {root};
      uint32_t leaves = 0;
      while (!todo.empty()) {
        const uint32_t i = todo.back();
        todo.pop_back();
        if (!t.nodes[i].is_leaf()) {
          todo.push_back(t.nodes[i].left_child());
          todo.push_back(t.nodes[i].left_child() + 1);
        } else if (live[i]) {
          assert_false(seen[i]);
          seen[i] = 1;
          ++leaves;
          for (int a = 0; a < 3; ++a) assert_true(box.lo[a] <= cells[i].lo[a] && cells[i].hi[a] <= box.hi[a]);
        }
      }
      assert_true(leaves >= 2 && leaves <= 6);  // bsp_box_nodes.cpp kBinaryBelow
    } else {
      check_box_node(t, b.child[c], box, cells, live, seen, depth + 1);
    }
  }
}

// Every non-empty leaf of a triangle tree is a child of exactly one box node or lies
// in exactly one of their binary subtrees.
void check_box_nodes(const BspTree& t) {
  assert_false(t.box_nodes.empty());
  assert_int_equal(reinterpret_cast<uintptr_t>(t.box_nodes.data()) % 64, 0);
  std::vector<Box3> cells(t.nodes.size());
  std::vector<uint8_t> live(t.nodes.size(), 0), seen(t.nodes.size(), 0);
  leaf_cells(t, 0, t.bounds, cells, live);
  check_box_node(t, 0, t.bounds, cells, live, seen, 0);
  assert_true(seen == live);
}

TreeCheck check_tree(const BspTree& t, uint32_t prim_count) {
  assert_true(!t.nodes.empty());
  assert_int_equal(reinterpret_cast<uintptr_t>(t.nodes.data()) % 64, 0);
  std::vector<uint8_t> seen(t.nodes.size(), 0);
  TreeCheck c;
  check_node(t, 0, 0, prim_count, seen, c);
  // every node but the padding one is reachable
  const std::size_t reached = std::count(seen.begin(), seen.end(), uint8_t(1));
  assert_true(reached == t.nodes.size() || (reached + 1 == t.nodes.size() && !seen[1]));
  assert_int_equal(c.leaves, t.leaf_count);
  assert_int_equal(c.empty, t.empty_leaf_count);
  assert_int_equal(c.depth, t.depth);
  if (!t.box_nodes.empty()) check_box_nodes(t);  // triangle trees have them (box trees do not)
  return c;
}

bool leaf_has(const BspTree& t, const BspNode& leaf, uint32_t prim) {
  for (uint32_t i = 0; i < leaf.leaf_count(); ++i)
    if (t.prim_refs[leaf.leaf_offset() + i] == prim) return true;
  return false;
}

// Descends by point p (into both children when p lies exactly on the split plane);
// every leaf reached must reference prim. Returns the number of leaves reached.
uint32_t descend_expect(const BspTree& t, uint32_t index, const float p[3], uint32_t prim) {
  const BspNode& n = t.nodes[index];
  if (n.is_leaf()) {
    if (!leaf_has(t, n, prim)) {
      fprintf(stderr, "point (%a %a %a) of primitive %u reaches leaf %u without it\n", p[0], p[1], p[2], prim, index);
      fail();
    }
    return 1;
  }
  const float s = n.split(), x = p[n.axis()];
  uint32_t reached = 0;
  if (x <= s) reached += descend_expect(t, n.left_child(), p, prim);
  if (x >= s) reached += descend_expect(t, n.right_child(), p, prim);
  return reached;
}

bool point_in_bounds(const Box3& b, const float p[3]) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < b.lo[a] || p[a] > b.hi[a]) return false;
  return true;
}

// Points on triangle i: its vertices, points on its edges and inside, all exact
// when the vertices are on the 2^-6 grid (exact_points); only the vertices else.
void check_conservative(const BspTree& t, const std::vector<TriangleVertices>& tris, bool exact_points,
                        uint32_t stride = 1) {
  for (uint32_t i = 0; i < tris.size(); i += stride) {
    const TriangleVertices& x = tris[i];
    const float* v[3] = {x.v0, x.v1, x.v2};
    for (int k = 0; k < 3; ++k) {
      assert_true(point_in_bounds(t.bounds, v[k]));
      assert_true(descend_expect(t, 0, v[k], i) >= 1);
    }
    if (!exact_points) continue;
    for (int bi = 0; bi <= 16; bi += 2)
      for (int ci = 0; bi + ci <= 16; ci += (bi == 0 || bi + ci == 16) ? 1 : 3) {
        float p[3];
        for (int a = 0; a < 3; ++a)
          p[a] = x.v0[a] + (float(bi) / 16) * (x.v1[a] - x.v0[a]) + (float(ci) / 16) * (x.v2[a] - x.v0[a]);
        assert_true(descend_expect(t, 0, p, i) >= 1);
      }
  }
}

// ---------------------------------------------------------------------------

void bsp_empty_input_gives_empty_leaf(void** state) {
  BspBuildStats st;
  BspTree t = build_bsp_triangles(nullptr, 0, {}, &st);
  assert_int_equal(t.nodes.size(), 1);
  assert_true(t.nodes[0].is_leaf());
  assert_int_equal(t.nodes[0].leaf_count(), 0);
  assert_true(t.empty());
  check_tree(t, 0);
  check_box_nodes(t);  // one box node without children
  assert_int_equal(st.ref_count, 0);
}

void bsp_single_triangle(void** state) {
  std::vector<TriangleVertices> t = {tri(0, 0, 0, 1, 0, 0, 0, 1, 0)};
  BspTree tree = build_bsp_triangles(t.data(), 1, {});
  check_tree(tree, 1);
  check_conservative(tree, t, true);
  assert_float_equal(tree.bounds.hi[0], 1, 0);
  assert_float_equal(tree.bounds.lo[2], 0, 0);
}

constexpr BuildQuality kLevels[3] = {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh};

BspBuildSettings at_level(BuildQuality q) {
  BspBuildSettings s;
  s.quality = q;
  return s;
}

void bsp_random_soup_valid_and_conservative(void** state) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    std::vector<TriangleVertices> t = random_soup(3000, seed, 30, 3);
    BspBuildStats st;
    BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(kLevels[seed - 1]), &st);
    TreeCheck c = check_tree(tree, uint32_t(t.size()));
    assert_true(c.inner > 10);
    assert_int_equal(st.ref_count, tree.prim_refs.size());
    assert_true(st.ref_count <= 12 * t.size());
    check_conservative(tree, t, true);
  }
  // not on a grid, far from the origin: vertices only
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<TriangleVertices> t(2000);
  for (auto& x : t) {
    float c[3] = {1e4f + 100 * u(rng), -3e3f + 100 * u(rng), 100 * u(rng)};
    for (int a = 0; a < 3; ++a) { x.v0[a] = c[a] + u(rng); x.v1[a] = c[a] + u(rng); x.v2[a] = c[a] + u(rng); }
  }
  for (BuildQuality q : kLevels) {
    BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(q));
    check_tree(tree, uint32_t(t.size()));
    check_conservative(tree, t, false);
  }
}

// Long thin triangles crossing many cells, far from the origin (x near 2^17, where
// a float's unit in the last place is 2^-6): the medium level splits straddling
// triangles in float with a bound on the rounding (bsp_build_parts.cpp), and every
// point of each triangle must still reach a leaf that holds it. Vertices on the 2^-2
// grid, so the test points (sixteenths of the edges) are exact floats.
void bsp_far_long_triangles_conservative(void** state) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cell(-160, 160), len(40, 200), off(-4, 4);
  std::vector<TriangleVertices> t(3000);
  for (std::size_t i = 0; i < t.size(); ++i) {
    TriangleVertices& x = t[i];
    const float base[3] = {131072.0f + 0.25f * float(cell(rng)), 0.25f * float(cell(rng)), 0.25f * float(cell(rng))};
    const int axis = int(i % 3);
    for (int a = 0; a < 3; ++a) {
      x.v0[a] = base[a];
      x.v1[a] = base[a] + 0.25f * float(off(rng)) + (a == axis ? 0.25f * float(len(rng)) : 0.0f);
      x.v2[a] = base[a] + 0.25f * float(off(rng));
    }
  }
  for (BuildQuality q : kLevels) {
    BspBuildStats st;
    BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(q), &st);
    check_tree(tree, uint32_t(t.size()));
    assert_true(st.ref_count > t.size());  // straddling triangles were split
    check_conservative(tree, t, true);
  }
}

// The medium level's split of a straddling triangle (child_boxes without the cell
// clip: float arithmetic widened by a bound on its error) holds each side's exact
// part: the vertices on that side and the edges' crossing points, computed in
// double. Triangles of every size and place, planes through them.
void bsp_split_bounds_hold_the_exact_parts(void** state) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1), unit(0, 1);
  const float scales[4] = {1.0f, 1e3f, 1e5f, 1e7f};
  BspBuildSettings settings;
  const TriangleVertices* tris = nullptr;
  TriangleVertices tri;
  uint32_t checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const float scale = scales[trial % 4], size = scale * std::pow(10.0f, -3.0f * unit(rng));
    const float c[3] = {scale * u(rng), scale * u(rng), scale * u(rng)};
    float* v[3] = {tri.v0, tri.v1, tri.v2};
    for (auto* x : v)
      for (int a = 0; a < 3; ++a) x[a] = c[a] + size * u(rng);
    Box3 box = empty_box();
    for (auto* x : v) box_grow(box, x);
    const uint32_t k = uint32_t(trial % 3);
    if (!(box.lo[k] < box.hi[k])) continue;
    const float p = box.lo[k] + unit(rng) * (box.hi[k] - box.lo[k]);
    if (!(p > box.lo[k] && p < box.hi[k])) continue;
    tris = &tri;
    const bsp_build::Context context{tris, settings, 40, true, false, false};
    const Box3 cell = {{-2 * scale, -2 * scale, -2 * scale}, {2 * scale, 2 * scale, 2 * scale}};
    Box3 cells[2] = {cell, cell};
    cells[0].hi[k] = p;
    cells[1].lo[k] = p;
    Box3 out[2];
    bsp_build::child_boxes(context, bsp_build::Ref{box, 0}, cell, cells, k, p, out);
    // The exact parts, in double.
    double lo[2][3], hi[2][3];
    for (int side = 0; side < 2; ++side)
      for (int a = 0; a < 3; ++a) lo[side][a] = INFINITY, hi[side][a] = -INFINITY;
    auto grow = [&](int side, const double x[3]) {
      for (int a = 0; a < 3; ++a) lo[side][a] = std::min(lo[side][a], x[a]), hi[side][a] = std::max(hi[side][a], x[a]);
    };
    for (auto* x : v) {
      const double d[3] = {x[0], x[1], x[2]};
      if (x[k] <= p) grow(0, d);
      if (x[k] >= p) grow(1, d);
    }
    for (int i = 0; i < 3; ++i) {
      const float* a = v[i];
      const float* b = v[(i + 1) % 3];
      if (!((a[k] < p && b[k] > p) || (a[k] > p && b[k] < p))) continue;
      const double s = (double(p) - a[k]) / (double(b[k]) - a[k]);
      double x[3];
      for (int ax = 0; ax < 3; ++ax) x[ax] = a[ax] + s * (double(b[ax]) - a[ax]);
      x[k] = p;
      grow(0, x);
      grow(1, x);
    }
    for (int side = 0; side < 2; ++side)
      for (int a = 0; a < 3; ++a) {
        if (!(double(out[side].lo[a]) <= lo[side][a] && double(out[side].hi[a]) >= hi[side][a])) {
          fprintf(stderr, "trial %d side %d axis %d: [%a, %a] misses [%a, %a]\n", trial, side, a, out[side].lo[a],
                  out[side].hi[a], lo[side][a], hi[side][a]);
          fail();
        }
      }
    ++checked;
  }
  assert_true(checked > 15000);
}

void bsp_sphere_valid_and_conservative(void** state) {
  std::vector<TriangleVertices> t = sphere(60, 120, 40);  // 14400 triangles, the poles degenerate
  BspBuildStats st;
  BspTree tree;
  for (BuildQuality q : kLevels) {
    tree = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(q), &st);
    check_tree(tree, uint32_t(t.size()));
    check_box_nodes(tree);
    check_conservative(tree, t, true, 3);
    assert_true(st.ref_count <= 12 * t.size());
  }
  // without clipping: still valid and conservative
  BspBuildSettings s;
  s.clip_triangles = false;
  tree = build_bsp_triangles(t.data(), uint32_t(t.size()), s, &st);
  check_tree(tree, uint32_t(t.size()));
  check_conservative(tree, t, true, 7);
}

void bsp_axis_aligned_box_faces(void** state) {
  // A closed cube of axis-aligned quads: triangles lie in the split planes.
  std::vector<TriangleVertices> t;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
          const int u = (a + 1) % 3, v = (a + 2) % 3;
          float p[4][3];
          for (int q = 0; q < 4; ++q) {
            p[q][a] = side ? 8.0f : 0.0f;
            p[q][u] = float(i + (q == 1 || q == 2));
            p[q][v] = float(j + (q >= 2));
          }
          TriangleVertices x, y;
          std::memcpy(x.v0, p[0], 12); std::memcpy(x.v1, p[1], 12); std::memcpy(x.v2, p[2], 12);
          std::memcpy(y.v0, p[0], 12); std::memcpy(y.v1, p[2], 12); std::memcpy(y.v2, p[3], 12);
          t.push_back(x);
          t.push_back(y);
        }
  BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), {});
  check_tree(tree, uint32_t(t.size()));
  check_conservative(tree, t, true);
}

// ---------------------------------------------------------------------------
// Pathological inputs: finish, valid, bounded. Bounds stated: refs <= 6 N (the
// builder's duplication budget), nodes <= 32 N + 64, depth <= kMaxDepth - 2.


void check_bounded(const std::vector<TriangleVertices>& t, const char* what, BspBuildStats* out = nullptr) {
  BspBuildStats st;
  BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), {}, &st);
  check_tree(tree, uint32_t(t.size()));
  const uint64_t n = t.size();
  printf("  %-28s N %6llu: nodes %7llu refs %7llu (%.2f N) leaves %7llu depth %2u\n", what, (unsigned long long)n,
         (unsigned long long)st.node_count, (unsigned long long)st.ref_count, double(st.ref_count) / double(n),
         (unsigned long long)st.leaf_count, st.depth);
  assert_true(st.ref_count <= 6 * n);
  assert_true(st.node_count <= 32 * n + 64);
  assert_true(st.depth <= BspTree::kMaxDepth - 2);
  check_conservative(tree, t, true, std::max<uint32_t>(1, uint32_t(n / 500)));
  if (out) *out = st;
}

void bsp_pathological_coincident(void** state) {
  std::vector<TriangleVertices> t(5000, tri(0, 0, 0, 1, 0.5f, 0, 0.25f, 1, 0.75f));
  BspBuildStats st;
  check_bounded(t, "all coincident", &st);
  assert_true(st.ref_count <= 3 * t.size());  // a few leaves at most
}

void bsp_pathological_flat(void** state) {
  std::vector<TriangleVertices> t = random_soup(20000, 11, 30, 2);
  for (auto& x : t) x.v0[2] = x.v1[2] = x.v2[2] = 0.0f;  // all in z = 0
  check_bounded(t, "flat scene");
}

void bsp_pathological_huge_and_tiny(void** state) {
  std::vector<TriangleVertices> t = random_soup(20000, 12, 30, 0.25);
  for (int i = 0; i < 8; ++i) {
    const float z = snap(-20 + 5 * i);
    t.push_back(tri(-60, -60, z, 60, -60, z + 8, 0, 60, z - 4));
  }
  check_bounded(t, "huge among tiny");
}

void bsp_pathological_shared_vertex(void** state) {
  std::vector<TriangleVertices> t;
  const uint32_t n = 10000;
  for (uint32_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, b = 2 * M_PI * (i + 1) / n, h = std::sin(7 * a);
    t.push_back(tri(0, 0, 0, snap(50 * std::cos(a)), snap(50 * std::sin(a)), snap(10 * h), snap(50 * std::cos(b)),
                    snap(50 * std::sin(b)), snap(10 * h)));
  }
  check_bounded(t, "shared vertex (fan)");
}

void bsp_pathological_non_finite_skipped(void** state) {
  std::vector<TriangleVertices> t = random_soup(100, 13, 10, 1);
  t[5].v1[2] = NAN;
  t[17].v0[0] = INFINITY;
  BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), {});
  check_tree(tree, uint32_t(t.size()));
  for (uint32_t r : tree.prim_refs) assert_true(r != 5 && r != 17);
}

// ---------------------------------------------------------------------------
// O(N log N): the work counted in events (swept, classified, generated) divided
// by N log2 N stays about constant from N = 10^4 to 1.6 * 10^5 (16x). For
// N log^2 N growth it would grow by log2(1.6e5)/log2(1e4) = 1.30 and for N^2 by 16.

void bsp_work_is_n_log_n(void** state) {
  double normalized[3];
  const uint32_t sizes[3] = {10000, 40000, 160000};
  for (int i = 0; i < 3; ++i) {
    const uint32_t n = sizes[i];
    // constant density: the scene grows with N, triangles keep their size
    const double extent = 20.0 * std::cbrt(n / 10000.0);
    std::vector<TriangleVertices> t = random_soup(n, 100 + i, extent, 0.8);
    BspBuildSettings s;
    BspBuildStats st;
    build_bsp_triangles(t.data(), n, s, &st);
    normalized[i] = double(st.event_work) / (double(n) * std::log2(double(n)));
    printf("  N %6u: work %10llu  work / (N log2 N) = %.2f  refs %.2f N  depth %u\n", n,
           (unsigned long long)st.event_work, normalized[i], double(st.ref_count) / n, st.depth);
  }
  const double growth = normalized[2] / normalized[0];
  printf("  growth of work / (N log2 N) over 16x N: %.3f (N log^2 N would give 1.30)\n", growth);
  assert_true(growth < 1.15);
  assert_true(growth > 0.6);
  assert_true(normalized[1] / normalized[0] < 1.12);
}

// ---------------------------------------------------------------------------

void bsp_boxes_valid_and_conservative(void** state) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> pos(-50, 50), size(0, 4);
  std::vector<Box3> boxes(3000);
  for (auto& b : boxes)
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = snap(pos(rng));
      b.hi[a] = b.lo[a] + snap(size(rng));
    }
  boxes[10] = Box3{{1, 1, 1}, {0, 0, 0}};  // empty: left out
  boxes[11] = Box3{{1, 1, 1}, {1, 1, 1}};  // a point: kept
  for (BuildQuality quality : {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh}) {
    BspBuildSettings s;
    s.quality = quality;
    BspBuildStats st;
    BspTree t = build_bsp_boxes(boxes.data(), uint32_t(boxes.size()), s, &st);
    check_tree(t, uint32_t(boxes.size()));
    for (uint32_t r : t.prim_refs) assert_true(r != 10);
    // every corner and the centre of each box reach only leaves holding it
    for (uint32_t i = 0; i < boxes.size(); ++i) {
      if (i == 10) continue;
      const Box3& b = boxes[i];
      for (int corner = 0; corner < 9; ++corner) {
        float p[3];
        for (int a = 0; a < 3; ++a)
          p[a] = corner == 8 ? 0.5f * (b.lo[a] + b.hi[a]) : ((corner >> a) & 1 ? b.hi[a] : b.lo[a]);
        assert_true(descend_expect(t, 0, p, i) >= 1);
      }
    }
  }
}

uint32_t largest_leaf(const BspTree& t) {
  uint32_t most = 0;
  for (const BspNode& node : t.nodes)
    if (node.is_leaf()) most = std::max(most, node.leaf_count());
  return most;
}

void bsp_settings_are_honoured(void** state) {
  std::vector<TriangleVertices> t = random_soup(5000, 31, 20, 1);
  BspBuildSettings s;
  s.max_depth = 5;
  BspBuildStats st;
  BspTree tree = build_bsp_triangles(t.data(), uint32_t(t.size()), s, &st);
  check_tree(tree, uint32_t(t.size()));
  assert_true(tree.depth <= 5);
  s.max_depth = 1000;  // clamped to kMaxDepth - 2
  tree = build_bsp_triangles(t.data(), uint32_t(t.size()), s, &st);
  assert_true(tree.depth <= BspTree::kMaxDepth - 2);
  // a very expensive traversal step: the SAH wants one leaf, the fallback split
  // (kFallbackLeafRefs) still cuts leaves of more than 64 separable triangles
  s = BspBuildSettings{};
  s.traversal_cost = 1e9f;
  for (BuildQuality quality : {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh}) {
    s.quality = quality;
    tree = build_bsp_triangles(t.data(), uint32_t(t.size()), s, &st);
    check_tree(tree, uint32_t(t.size()));
    assert_true(tree.nodes.size() > 1);
    assert_true(largest_leaf(tree) <= 64);
    check_conservative(tree, t, true, 5);
  }
  // ... and so does a smaller max_leaf_size
  s.max_leaf_size = 8;
  tree = build_bsp_triangles(t.data(), uint32_t(t.size()), s, &st);
  check_tree(tree, uint32_t(t.size()));
  assert_true(largest_leaf(tree) <= 16);
  check_conservative(tree, t, true, 5);
}

// Large enough that the binned levels count and partition in parallel chunks (nodes
// of 32768 references and more) and subtrees build in parallel.
void bsp_same_tree_for_any_thread_count(void** state) {
  std::vector<TriangleVertices> t = sphere(160, 320, 40);
  for (BuildQuality q : kLevels) {
    BspTree one, two;
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
      one = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(q));
    }
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
      two = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(q));
    }
    assert_int_equal(one.nodes.size(), two.nodes.size());
    assert_int_equal(one.prim_refs.size(), two.prim_refs.size());
    assert_memory_equal(one.nodes.data(), two.nodes.data(), one.nodes.size() * sizeof(BspNode));
    assert_memory_equal(one.prim_refs.data(), two.prim_refs.data(), one.prim_refs.size() * sizeof(uint32_t));
    assert_int_equal(one.depth, two.depth);
  }
}

// Builds that clip run over the triangles in spatial order (bsp_build_order.h) and
// map the leaves back: whatever the input's order, the same nodes, and each leaf the
// same triangles (listed in the spatial order, where ties keep the input's order).
void bsp_same_tree_for_any_input_order(void** state) {
  const std::vector<TriangleVertices> t = sphere(60, 120, 40);  // 14400 triangles: reordered
  std::vector<uint32_t> perm(t.size());
  for (uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
  std::vector<TriangleVertices> shuffled(t.size());
  for (uint32_t i = 0; i < perm.size(); ++i) shuffled[i] = t[perm[i]];  // shuffled[i] is t[perm[i]]
  for (BuildQuality q : kLevels) {
    const BspTree a = build_bsp_triangles(t.data(), uint32_t(t.size()), at_level(q));
    const BspTree b = build_bsp_triangles(shuffled.data(), uint32_t(shuffled.size()), at_level(q));
    check_tree(b, uint32_t(t.size()));
    check_conservative(b, shuffled, true, 3);
    assert_int_equal(a.nodes.size(), b.nodes.size());
    assert_memory_equal(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(BspNode));
    assert_int_equal(a.prim_refs.size(), b.prim_refs.size());
    std::vector<uint32_t> mapped(b.prim_refs.size());
    for (std::size_t i = 0; i < mapped.size(); ++i) mapped[i] = perm[b.prim_refs[i]];
    for (const BspNode& n : a.nodes) {
      if (!n.is_leaf() || n.leaf_count() == 0) continue;
      const auto first = std::ptrdiff_t(n.leaf_offset()), last = first + std::ptrdiff_t(n.leaf_count());
      std::vector<uint32_t> x(a.prim_refs.begin() + first, a.prim_refs.begin() + last);
      std::vector<uint32_t> y(mapped.begin() + first, mapped.begin() + last);
      std::sort(x.begin(), x.end());
      std::sort(y.begin(), y.end());
      assert_true(x == y);
    }
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bsp_empty_input_gives_empty_leaf),
      cmocka_unit_test(bsp_single_triangle),
      cmocka_unit_test(bsp_random_soup_valid_and_conservative),
      cmocka_unit_test(bsp_far_long_triangles_conservative),
      cmocka_unit_test(bsp_split_bounds_hold_the_exact_parts),
      cmocka_unit_test(bsp_sphere_valid_and_conservative),
      cmocka_unit_test(bsp_axis_aligned_box_faces),
      cmocka_unit_test(bsp_pathological_coincident),
      cmocka_unit_test(bsp_pathological_flat),
      cmocka_unit_test(bsp_pathological_huge_and_tiny),
      cmocka_unit_test(bsp_pathological_shared_vertex),
      cmocka_unit_test(bsp_pathological_non_finite_skipped),
      cmocka_unit_test(bsp_work_is_n_log_n),
      cmocka_unit_test(bsp_boxes_valid_and_conservative),
      cmocka_unit_test(bsp_settings_are_honoured),
      cmocka_unit_test(bsp_same_tree_for_any_thread_count),
      cmocka_unit_test(bsp_same_tree_for_any_input_order),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
