// OBJ + MTL scenes (src/io/scene_obj.h): meshes per (shape, material) with
// de-indexed attributes and flipped v, the MTL-to-material mapping, and errors that
// name the file (kIo for missing .obj/.mtl/texture files).
// GCC 12 warns falsely (-Wrestrict, its bug 105651) inside libstdc++'s string
// concatenation at -O3.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <string>

#include <sys/stat.h>

#include "image/file_read.h"
#include "io/scene_description.h"
#include "io/scene_obj.h"
#include "test_util.h"

using namespace coray;
namespace fs = std::filesystem;

static const std::string kDataDir = CORAY_SOURCE_DIR "/tests/io/data";

static void expect_near(float actual, float expected, float tolerance = 1e-5f) {
  if (!(std::fabs(actual - expected) <= tolerance)) fail_msg("%.9g != %.9g", double(actual), double(expected));
}

static bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

static fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "coray_scene_obj_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

static void expect_error(const fs::path& path, SceneFileError::Kind kind, std::initializer_list<const char*> parts) {
  try {
    load_scene_obj(path.string());
  } catch (const SceneFileError& e) {
    if (e.kind() != kind) fail_msg("wrong kind for \"%s\"", e.what());
    for (const char* part : parts)
      if (!contains(e.what(), part)) fail_msg("message \"%s\" lacks \"%s\"", e.what(), part);
    return;
  }
  fail_msg("%s loaded", path.string().c_str());
}

// The vertex of `mesh` at `position` (exactly), or -1.
static int find_vertex(const MeshData& mesh, float x, float y, float z) {
  for (std::size_t v = 0; v < mesh.positions.size() / 3; ++v)
    if (mesh.positions[3 * v] == x && mesh.positions[3 * v + 1] == y && mesh.positions[3 * v + 2] == z) return int(v);
  return -1;
}

static void two_materials_give_two_deindexed_meshes(void**) {
  const SceneDescription s = load_scene_obj(kDataDir + "/two_materials.obj");
  assert_false(s.has_camera);
  assert_int_equal(s.lights.size(), 0);
  assert_int_equal(s.materials.size(), 2);
  assert_string_equal(s.material_names[0].c_str(), "red");
  assert_int_equal(s.meshes.size(), 2);
  assert_int_equal(s.instances.size(), 2);
  for (std::size_t i = 0; i < 2; ++i) {
    assert_int_equal(s.instances[i].mesh, i);
    assert_int_equal(s.instances[i].world_from_object[0], 1);  // identity
  }
  const MeshData& red = s.meshes[0];
  assert_string_equal(red.name.c_str(), "panel/red");
  assert_int_equal(red.material, 0);
  assert_int_equal(red.positions.size(), 4 * 3);
  assert_int_equal(red.normals.size(), 4 * 3);
  assert_int_equal(red.texcoords.size(), 4 * 2);
  assert_int_equal(red.indices.size(), 6);
  const int top_right = find_vertex(red, 1, 1, 0);
  assert_true(top_right >= 0);
  expect_near(red.texcoords[2 * top_right], 1.0f);
  expect_near(red.texcoords[2 * top_right + 1], 0.0f);  // OBJ v = 1 (top) is our v = 0
  expect_near(red.normals[3 * top_right + 2], 1.0f);

  const MeshData& tiles = s.meshes[1];
  assert_string_equal(tiles.name.c_str(), "panel/tiles");
  assert_int_equal(tiles.material, 1);
  assert_int_equal(tiles.positions.size(), 4 * 3);  // positions 2, 5, 6, 3 with their own normal and uvs
  assert_int_equal(tiles.indices.size(), 6);
  const int shared = find_vertex(tiles, 1, 1, 0);
  assert_true(shared >= 0);
  expect_near(tiles.texcoords[2 * shared], 0.5f);
  expect_near(tiles.texcoords[2 * shared + 1], 0.75f);
  expect_near(tiles.normals[3 * shared + 1], 0.6f);
  for (uint32_t i : tiles.indices) assert_true(i < 4);

  // Kd + Ks = 1.3 in red: both scaled by 1 / 1.3.
  const MaterialParams& r = s.materials[0];
  assert_int_equal(int(r.type), int(MaterialType::kPhong));
  expect_near(r.diffuse[0], 0.8f / 1.3f);
  expect_near(r.specular[0], 0.5f / 1.3f);
  expect_near(r.diffuse[0] + r.specular[0], 1.0f);
  expect_near(r.exponent, 50.0f);
  expect_near(r.opacity, 0.75f);
  // map_Kd: an sRGB texture, clamped by -clamp on.
  assert_int_equal(s.materials[1].diffuse_texture, 0);
  assert_int_equal(s.textures.size(), 1);
  assert_int_equal(int(s.textures[0].encoding), int(TextureEncoding::kSrgb));
  assert_int_equal(int(s.textures[0].wrap_u), int(WrapMode::kClamp));
  assert_int_equal(s.textures[0].image.width, 4);
  // The image row is 1 - (s v + o) in OBJ terms: with s = 1, o = 0 the offset is 0.
  expect_near(s.materials[1].uv_scale[1], 1.0f);
  expect_near(s.materials[1].uv_offset[1], 0.0f);
}

static void mtl_kinds_map_to_coray_materials(void**) {
  const SceneDescription s = load_scene_file(kDataDir + "/material_kinds.obj");
  assert_int_equal(s.materials.size(), 7);
  assert_int_equal(s.meshes.size(), 7);
  const auto material = [&](const char* name) -> const MaterialParams& {
    for (std::size_t i = 0; i < s.materials.size(); ++i)
      if (s.material_names[i] == name) return s.materials[i];
    fail_msg("no material %s", name);
  };
  const MaterialParams& chrome = material("chrome");
  assert_int_equal(int(chrome.type), int(MaterialType::kMirror));
  expect_near(chrome.specular[1], 0.7f);
  const MaterialParams& glass = material("glass");
  assert_int_equal(int(glass.type), int(MaterialType::kDielectric));
  expect_near(glass.ior, 1.45f);
  expect_near(glass.transmission[1], 0.95f);
  expect_near(glass.opacity, 1.0f);
  const MaterialParams& resin = material("clear_resin");  // Ni > 1 with d < 1
  assert_int_equal(int(resin.type), int(MaterialType::kDielectric));
  expect_near(resin.ior, 1.6f);
  expect_near(resin.transmission[0], 1.0f);
  const MaterialParams& lamp = material("lamp");
  expect_near(lamp.emission[2], 30.0f);
  const MaterialParams& cutout = material("cutout");
  assert_true(cutout.diffuse_texture >= 0);
  assert_true(cutout.texture_alpha_is_opacity);
  const TextureData& merged = s.textures[std::size_t(cutout.diffuse_texture)];
  expect_near(merged.image.texel(3, 0)[3], 153.0f / 255.0f);  // alpha from grey4.png's grey
  expect_near(merged.image.texel(0, 0)[0], 1.0f);             // colour from tile4.png
  assert_int_equal(int(merged.encoding), int(TextureEncoding::kSrgb));
  const MaterialParams& alpha_only = material("alpha_only");
  const TextureData& white = s.textures[std::size_t(alpha_only.diffuse_texture)];
  assert_true(alpha_only.texture_alpha_is_opacity);
  expect_near(white.image.texel(2, 1)[1], 1.0f);
  expect_near(white.image.texel(2, 1)[3], 102.0f / 255.0f);
  const MaterialParams& bright = material("too_bright");  // Kd + Ks = 1.5 in red: both / 1.5
  expect_near(bright.diffuse[0], 0.6f);
  expect_near(bright.specular[0], 0.4f);
  expect_near(bright.diffuse[2], 0.2f);
  expect_near(bright.exponent, 1.0e6f);
  // No texcoords in the file: none in the meshes.
  for (const MeshData& m : s.meshes) assert_true(m.texcoords.empty() && m.normals.empty());
}

static void geometry_only_merges_every_shape(void**) {
  const MeshData m = load_obj_geometry(kDataDir + "/two_materials.obj");
  assert_int_equal(m.material, -1);
  assert_int_equal(m.indices.size(), 12);
  assert_int_equal(m.positions.size(), 8 * 3);  // 4 + 4 distinct triples
}

static void errors_name_the_file(void**) {
  expect_error(temp_file("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), SceneFileError::Kind::kParse,
               {"bad_index.obj: ", "vertex 9 of 3"});
  expect_error(temp_file("bad_normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4\n"),
               SceneFileError::Kind::kParse, {"bad_normal.obj: ", "normal 4 of 1"});
  expect_error(temp_file("empty.obj", ""), SceneFileError::Kind::kParse, {"empty.obj: no triangles"});
  expect_error(temp_file("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), SceneFileError::Kind::kParse, {"no triangles"});
  expect_error(temp_file("zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), SceneFileError::Kind::kParse,
               {"zero_index.obj:4: "});
  expect_error(temp_file("huge.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"), SceneFileError::Kind::kParse,
               {"huge.obj:2: v: '1e39' is not a finite float"});
  expect_error(fs::path("/nonexistent/dir/none.obj"), SceneFileError::Kind::kIo, {"/nonexistent/dir/none.obj: cannot open OBJ file"});
  expect_error(temp_file("no_mtl.obj", "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), SceneFileError::Kind::kIo,
               {"missing.mtl: cannot open material library", "no_mtl.obj"});
  temp_file("no_texture.mtl", "newmtl m\nKd 1 1 1\nmap_Kd absent.png\n");
  expect_error(temp_file("no_texture.obj", "mtllib no_texture.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n"),
               SceneFileError::Kind::kIo, {"absent.png: cannot open texture file"});
  temp_file("bad_kd.mtl", "newmtl m\nKd 1 1 1\nd -3\n");
  // Values out of range are clamped into the valid ones (OBJ files in the wild).
  const SceneDescription clamped =
      load_scene_obj(temp_file("bad_kd.obj", "mtllib bad_kd.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n").string());
  expect_near(clamped.materials[0].opacity, 0.0f);
  // An unknown usemtl is a note, the faces get the default material.
  const SceneDescription unknown =
      load_scene_obj(temp_file("unknown_mtl.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl nowhere\nf 1 2 3\n").string());
  assert_int_equal(unknown.meshes[0].material, -1);
}

// Random byte edits of an OBJ (with its MTL and texture beside it): a valid
// description or SceneFileError, never another exception or a crash.
static void mutated_files_never_crash(void**) {
  const fs::path dir = fs::temp_directory_path() / "coray_scene_obj_test";
  fs::create_directories(dir);
  for (const char* name : {"two_materials.mtl", "tile4.png"})
    fs::copy_file(kDataDir + "/" + name, dir / name, fs::copy_options::overwrite_existing);
  std::ifstream in(kDataDir + "/two_materials.obj", std::ios::binary);
  const std::string base((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937 rng(1312);
  const char alphabet[] = "vfnt0123456789 -./\n#e+x";
#if defined(__SANITIZE_ADDRESS__)
  const int rounds = 300;
#else
  const int rounds = 1500;
#endif
  int loaded = 0, rejected = 0;
  for (int round = 0; round < rounds; ++round) {
    std::string text = base;
    for (int e = 1 + int(rng() % 5); e > 0 && !text.empty(); --e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: text.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        default: text.erase(at, 1 + rng() % 4); break;
      }
    }
    std::ofstream(dir / "fuzz.obj", std::ios::binary) << text;
    try {
      const SceneDescription s = load_scene_obj((dir / "fuzz.obj").string());
      for (const MeshData& m : s.meshes)
        for (uint32_t i : m.indices) assert_true(i < m.positions.size() / 3);
      loaded++;
    } catch (const SceneFileError&) {
      rejected++;
    } catch (const std::exception& e) {
      fail_msg("round %d: %s escaped as a non-SceneFileError exception", round, e.what());
    }
  }
  std::printf("mutation fuzz: %d OBJ files loaded, %d rejected with SceneFileError\n", loaded, rejected);
  assert_int_equal(loaded + rejected, rounds);
}


// Issue 17: numbers tinyobjloader read as 0 or wrapped are refused, naming the line.
static void bad_numbers_name_the_line(void**) {
  expect_error(temp_file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), SceneFileError::Kind::kParse,
               {"nan.obj:2: v: 'nan' is not a finite float"});
  expect_error(temp_file("1x5.obj", "v 0 0 0\nv 1x5 0 0\nv 0 1 0\nf 1 2 3\n"), SceneFileError::Kind::kParse,
               {"1x5.obj:2: v: '1x5' is not a number"});
  expect_error(temp_file("short_v.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), SceneFileError::Kind::kParse,
               {"short_v.obj:1: v: 2 numbers, expected at least 3"});
  expect_error(temp_file("vn_inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 inf\nf 1//1 2//1 3//1\n"),
               SceneFileError::Kind::kParse, {"vn_inf.obj:4: vn: 'inf' is not a finite float"});
  expect_error(temp_file("big_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n"), SceneFileError::Kind::kParse,
               {"big_index.obj:4: f: index 99999999999 is out of range"});
  expect_error(temp_file("bad_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n"), SceneFileError::Kind::kParse,
               {"bad_corner.obj:4: f: '3x' is not a vertex reference"});
  // Comments and numbers in other statements are not checked.
  const SceneDescription ok = load_scene_obj(
      temp_file("comment.obj", "# v nan\nv 0 0 0 # 1x5\nv 1 0 0\nv 0 1 0\ns off\nf 1 2 3\n").string());
  assert_int_equal(ok.meshes.size(), 1);
}

// Issue 17: a face of 200,000 corners took minutes in tinyobjloader's triangulation;
// it is fan-triangulated in O(n) now (n - 2 triangles, all sharing corner 0), and an
// error after it still names the file's line.
static void large_polygon_is_fanned_in_linear_time(void**) {
  const int n = 200000;
  std::string text;
  text.reserve(std::size_t(n) * 40);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  text += "\n";
  const SceneDescription s = load_scene_obj(temp_file("polygon.obj", text).string());
  assert_int_equal(s.meshes.size(), 1);
  const MeshData& mesh = s.meshes[0];
  assert_int_equal(mesh.indices.size(), 3 * std::size_t(n - 2));
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    if (mesh.indices[t] != mesh.indices[0]) fail_msg("triangle %zu does not share the fan's corner", t / 3);
    if (t > 0 && mesh.indices[t + 1] != mesh.indices[t - 1]) fail_msg("triangle %zu does not follow the fan", t / 3);
  }
  expect_error(temp_file("polygon_then_bad.obj", text + "f 1 2 0\n"), SceneFileError::Kind::kParse,
               {"polygon_then_bad.obj:200002: f: index 0"});
  // The polygon limit of the device config refuses it, naming the limit.
  ReadLimits limits;
  limits.max_polygon_vertices = 1000;
  const ReadLimitsScope scope(limits);
  expect_error(temp_file("polygon.obj", text), SceneFileError::Kind::kParse,
               {"polygon.obj:200001: f: a face of 200000 corners, over the limit max_polygon_vertices = 1000"});
}

// Issue 17: an mtllib that is a FIFO was opened blocking (forever without a writer).
static void special_material_library_is_refused(void**) {
  const fs::path dir = fs::temp_directory_path() / "coray_scene_obj_test";
  fs::create_directories(dir);
  const fs::path fifo = dir / "fifo.mtl";
  fs::remove(fifo);
  assert_int_equal(mkfifo(fifo.c_str(), 0600), 0);
  expect_error(temp_file("fifo_mtl.obj", "mtllib fifo.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
               SceneFileError::Kind::kIo,
               {"fifo.mtl: cannot open material library: not a regular file (a FIFO)", "(named by "});
  fs::remove(fifo);
  fs::create_directories(dir / "folder.mtl");
  expect_error(temp_file("dir_mtl.obj", "mtllib folder.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
               SceneFileError::Kind::kIo, {"folder.mtl: cannot open material library: not a regular file (a folder)"});
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(two_materials_give_two_deindexed_meshes),
      cmocka_unit_test(mtl_kinds_map_to_coray_materials),
      cmocka_unit_test(geometry_only_merges_every_shape),
      cmocka_unit_test(errors_name_the_file),
      cmocka_unit_test(mutated_files_never_crash),
      cmocka_unit_test(bad_numbers_name_the_line),
      cmocka_unit_test(large_polygon_is_fanned_in_linear_time),
      cmocka_unit_test(special_material_library_is_refused),
  };
  return cmocka_run_group_tests_name("SceneObj", tests, nullptr, nullptr);
}
