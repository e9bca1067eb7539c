// OBJ meshes through tinyobjloader: positions, fan triangulation, errors naming the
// file, and a mutation fuzz (random byte edits of a valid file never crash and
// either load a consistent mesh or throw).
// GCC 12 warns falsely (-Wrestrict, its bug 105651) inside libstdc++'s string
// concatenation at -O3; the edits below are plain std::string operations.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "io/mesh_file.h"
#include "test_util.h"

namespace fs = std::filesystem;

static fs::path temp_file(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / "coray_mesh_file_test";
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

static const char* kQuadAndTriangle =
    "# a quad and a triangle\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 2 3 4\n"
    "f 1 2 5\n";

static void loads_positions_and_triangulates(void**) {
  coray::TriangleMeshData m = coray::load_obj_mesh(temp_file("ok.obj", kQuadAndTriangle).string());
  assert_int_equal(m.vertex_count(), 5);
  assert_int_equal(m.triangle_count(), 3);
  for (uint32_t i : m.indices) assert_true(i < 5);
  assert_float_equal(m.positions[3 * 4 + 2], 1.0f, 0.0f);
}

static void errors_name_the_file(void**) {
  const std::pair<const char*, const char*> bad[] = {
      {"missing_vertex.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n"},
      {"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
  };
  for (auto [name, text] : bad) {
    fs::path p = temp_file(name, text);
    try {
      coray::load_obj_mesh(p.string());
      fail_msg("%s loaded", name);
    } catch (const std::runtime_error& e) {
      assert_non_null(std::strstr(e.what(), p.string().c_str()));
    }
  }
  try {
    coray::load_obj_mesh("/nonexistent/dir/none.obj");
    fail_msg("a missing file loaded");
  } catch (const std::runtime_error& e) {
    assert_non_null(std::strstr(e.what(), "/nonexistent/dir/none.obj"));
  }
}

static void mutated_files_never_crash(void**) {
  std::mt19937 rng(4711);
  const std::string base = kQuadAndTriangle;
  const char alphabet[] = "vf0123456789 -./\n#e+x";
  int loaded = 0, rejected = 0;
#if defined(__SANITIZE_ADDRESS__)
  const int rounds = 600;
#else
  const int rounds = 2000;
#endif
  for (int round = 0; round < rounds; ++round) {
    std::string text = base;
    int edits = 1 + int(rng() % 6);
    for (int e = 0; e < edits; ++e) {
      size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: text = text.substr(0, at) + alphabet[rng() % (sizeof alphabet - 1)] + text.substr(at); break;
        default: text = text.substr(0, at) + text.substr(std::min(text.size(), at + 1 + rng() % 3)); break;
      }
      if (text.empty()) text = "v";
    }
    fs::path p = temp_file("fuzz.obj", text);
    try {
      coray::TriangleMeshData m = coray::load_obj_mesh(p.string());
      for (uint32_t i : m.indices) assert_true(i < m.vertex_count());
      assert_int_equal(m.indices.size() % 3, 0);
      loaded++;
    } catch (const std::runtime_error&) {
      rejected++;
    }
  }
  std::printf("mutation fuzz: %d files loaded consistently, %d rejected with a message\n", loaded, rejected);
  assert_int_equal(loaded + rejected, rounds);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(loads_positions_and_triangulates),
      cmocka_unit_test(errors_name_the_file),
      cmocka_unit_test(mutated_files_never_crash),
  };
  return cmocka_run_group_tests_name("MeshFile", tests, nullptr, nullptr);
}
