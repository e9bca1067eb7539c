// The JSON scene format (src/io/scene_json.h): a scene using every feature loads to
// the expected SceneDescription, the bundled demo loads, every class of bad file is
// rejected with SceneFileError naming the file and the place (line:column or JSON
// pointer), and a mutation fuzz never gets anything but SceneFileError out of it.
// GCC 12 warns falsely (-Wrestrict, its bug 105651) inside libstdc++'s string
// concatenation at -O3; the edits below are plain std::string operations.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <sstream>
#include <string>

#include "io/scene_description.h"
#include "io/scene_json.h"
#include "test_util.h"

using namespace coray;
namespace fs = std::filesystem;

static const std::string kDataDir = CORAY_SOURCE_DIR "/tests/io/data";

static std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

static bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Parsing `text` (as "bad.json" in the data folder) throws SceneFileError of `kind`
// whose message contains every one of `parts`.
static void expect_error(const std::string& text, SceneFileError::Kind kind, std::initializer_list<const char*> parts) {
  try {
    parse_scene_json(text, "bad.json", kDataDir);
  } catch (const SceneFileError& e) {
    if (e.kind() != kind) fail_msg("wrong kind for \"%s\"", e.what());
    for (const char* part : parts)
      if (!contains(e.what(), part)) fail_msg("message \"%s\" lacks \"%s\"\n(input: %s)", e.what(), part, text.c_str());
    return;
  }
  fail_msg("accepted: %s", text.c_str());
}

static void expect_parse_error(const std::string& text, std::initializer_list<const char*> parts) {
  expect_error(text, SceneFileError::Kind::kParse, parts);
}

static void expect_near(float actual, float expected, float tolerance = 1e-5f) {
  if (!(std::fabs(actual - expected) <= tolerance)) fail_msg("%.9g != %.9g", double(actual), double(expected));
}

static void loads_every_feature(void**) {
  const SceneDescription s = load_scene_json(kDataDir + "/all_features.json");
  // Camera and render settings.
  assert_true(s.has_camera);
  assert_int_equal(int(s.camera.type), int(CameraType::kThinLens));
  expect_near(s.camera.position[2], 5.0f);
  expect_near(s.camera.look_at[1], 1.0f);
  expect_near(s.camera.vertical_fov_degrees, 50.0f);
  expect_near(s.camera.aperture_radius, 0.02f);
  expect_near(s.camera.focus_distance, 4.5f);
  assert_int_equal(s.render.width, 320);
  assert_int_equal(s.render.height, 200);
  assert_int_equal(s.render.samples_per_pixel, 4);
  assert_int_equal(s.render.max_depth, 3);
  assert_int_equal(s.render.seed, 42);
  expect_near(s.render.background[2], 0.3f);
  expect_near(s.render.ambient[1], 0.5f);
  assert_int_equal(int(s.tonemap.op), int(TonemapOperator::kExposure));
  expect_near(s.tonemap.key, 0.2f);
  expect_near(s.tonemap.white, 3.0f);
  expect_near(s.tonemap.log_average, 1.5f);
  expect_near(s.tonemap.exposure_ev, -1.5f);
  assert_int_equal(int(s.tonemap.encoding), int(TonemapEncoding::kGamma));
  expect_near(s.tonemap.gamma, 2.4f);
  assert_true(s.tonemap.dither);

  // Textures, read at load time.
  assert_int_equal(s.textures.size(), 2);
  assert_string_equal(s.textures[0].name.c_str(), "tile4.png");
  assert_int_equal(int(s.textures[0].encoding), int(TextureEncoding::kLinear));
  assert_int_equal(int(s.textures[0].wrap_u), int(WrapMode::kClamp));
  assert_int_equal(int(s.textures[0].wrap_v), int(WrapMode::kRepeat));
  assert_int_equal(s.textures[0].image.width, 4);
  const float* texel = s.textures[0].image.texel(3, 2);
  expect_near(texel[0], 0.0f);
  expect_near(texel[1], 128.0f / 255.0f);
  expect_near(texel[3], 1.0f);
  assert_int_equal(int(s.textures[1].encoding), int(TextureEncoding::kSrgb));
  assert_int_equal(int(s.textures[1].wrap_u), int(WrapMode::kRepeat));

  // Materials.
  assert_int_equal(s.materials.size(), 5);
  assert_string_equal(s.material_names[1].c_str(), "shiny");
  expect_near(s.materials[0].diffuse[2], 0.125f);
  const MaterialParams& shiny = s.materials[1];
  expect_near(shiny.diffuse[1], 0.4f);
  expect_near(shiny.specular[2], 0.6f);
  expect_near(shiny.exponent, 100.0f);
  expect_near(shiny.opacity, 0.75f);
  expect_near(shiny.emission[2], 3.0f);
  assert_int_equal(shiny.diffuse_texture, 0);
  assert_true(shiny.texture_alpha_is_opacity);
  expect_near(shiny.uv_scale[1], 3.0f);
  expect_near(shiny.uv_offset[0], 0.5f);
  expect_near(shiny.uv_offset[1], 0.5f);
  assert_int_equal(int(s.materials[2].type), int(MaterialType::kMirror));
  expect_near(s.materials[2].specular[0], 0.9f);  // the mirror default
  assert_int_equal(int(s.materials[3].type), int(MaterialType::kDielectric));
  expect_near(s.materials[3].ior, 1.33f);
  expect_near(s.materials[3].transmission[2], 0.8f);
  assert_int_equal(s.materials[4].diffuse_texture, 1);  // an unnamed texture is named by its file

  // Meshes: the optional missing one is skipped with a note.
  assert_int_equal(s.meshes.size(), 6);
  const MeshData& quad = s.meshes[0];
  assert_string_equal(quad.name.c_str(), "obj_quad");
  assert_int_equal(quad.material, 0);
  assert_int_equal(quad.positions.size(), 12);
  assert_int_equal(quad.indices.size(), 6);
  assert_int_equal(quad.texcoords.size(), 8);
  for (std::size_t v = 0; v < 4; ++v) {  // OBJ v flipped: the vertex at y = 0 has v = 1
    expect_near(quad.texcoords[2 * v + 1], 1.0f - quad.positions[3 * v + 1]);
    expect_near(quad.normals[3 * v + 2], 1.0f);
  }
  const MeshData& tri = s.meshes[1];
  assert_int_equal(tri.material, 1);
  assert_int_equal(tri.indices.size(), 3);
  expect_near(tri.texcoords[5], 1.0f);
  const MeshData& ball = s.meshes[2];
  assert_int_equal(ball.positions.size(), 3 * 9 * 5);  // (segments + 1) (rings + 1) vertices
  assert_int_equal(ball.indices.size(), 3 * 8 * (2 * 4 - 2));  // two triangles per cell but one at each pole
  for (std::size_t v = 0; v < ball.positions.size() / 3; ++v) {
    const float dx = ball.positions[3 * v], dy = ball.positions[3 * v + 1] - 1.0f, dz = ball.positions[3 * v + 2];
    expect_near(std::sqrt(dx * dx + dy * dy + dz * dz), 0.5f);
  }
  assert_int_equal(s.meshes[3].indices.size(), 36);
  assert_int_equal(s.meshes[3].material, -1);
  const MeshData& floor = s.meshes[4];
  expect_near(floor.normals[1], 1.0f);
  expect_near(floor.positions[0], -2.0f);  // p0 = centre - width/2 u - height/2 w, u = +x, w = -z
  expect_near(floor.positions[2], 1.0f);
  expect_near(floor.texcoords[0], 0.0f);
  expect_near(floor.texcoords[1], 2.0f);
  expect_near(s.meshes[5].normals[2], 1.0f);

  // Instances: the listed ones first, then one per mesh that no instance names.
  assert_int_equal(s.instances.size(), 3 + 5);
  const float* m0 = s.instances[0].world_from_object;
  const float expected0[12] = {0, 0, 2, 5, 0, 2, 0, 0, -2, 0, 0, 0};
  for (int k = 0; k < 12; ++k) expect_near(m0[k], expected0[k]);
  assert_int_equal(s.instances[1].material, 2);
  expect_near(s.instances[1].world_from_object[3], -5.0f);
  const float expected2[12] = {0, -2, 0, 0, 1, 0, 0, 0, 0, 0, 3, 0};
  for (int k = 0; k < 12; ++k) expect_near(s.instances[2].world_from_object[k], expected2[k]);
  for (int i = 0; i < 3; ++i) assert_int_equal(s.instances[i].mesh, 3);
  assert_int_equal(s.instances[3].mesh, 0);
  assert_int_equal(s.instances[4].mesh, 1);
  expect_near(s.instances[4].world_from_object[11], 3.0f);  // the mesh's own transform
  assert_int_equal(s.instances[7].mesh, 5);

  // Lights, angles converted to radians.
  assert_int_equal(s.lights.size(), 4);
  assert_int_equal(int(s.lights[0].type), int(LightType::kOmni));
  expect_near(s.lights[0].intensity, 500.0f);
  expect_near(s.lights[0].color[1], 0.5f);
  assert_int_equal(int(s.lights[1].type), int(LightType::kSpot));
  expect_near(s.lights[1].direction[1], -4.0f);
  expect_near(s.lights[1].inner_angle, float(10 * M_PI / 180));
  expect_near(s.lights[1].outer_angle, float(20 * M_PI / 180));
  assert_int_equal(int(s.lights[2].type), int(LightType::kParallel));
  expect_near(s.lights[2].direction[2], -1.0f);
  assert_int_equal(int(s.lights[3].type), int(LightType::kDirected));
  expect_near(s.lights[3].exponent, 4.0f);

  // The skipped mesh and its instance are noted.
  assert_int_equal(s.notes.size(), 2);
  assert_true(contains(s.notes[0], "no_such_mesh.obj"));
  assert_true(contains(s.notes[1], "/instances/3"));
}

static void demo_scene_loads(void**) {
  const SceneDescription s = load_scene_json(CORAY_SOURCE_DIR "/scenes/demo.json");
  assert_true(s.has_camera);
  assert_int_equal(s.render.width, 1024);
  assert_int_equal(s.render.height, 768);
  assert_int_equal(s.render.samples_per_pixel, 1);
  assert_int_equal(s.render.max_depth, 5);
  assert_int_equal(s.lights.size(), 3);
  assert_int_equal(s.textures.size(), 1);
  assert_int_equal(s.textures[0].image.width, 256);
  bool has_mirror = false, has_glass = false;
  for (const MaterialParams& m : s.materials) {
    has_mirror = has_mirror || m.type == MaterialType::kMirror;
    has_glass = has_glass || m.type == MaterialType::kDielectric;
  }
  assert_true(has_mirror && has_glass);
  bool has_bunny = false;
  for (const MeshData& m : s.meshes) has_bunny = has_bunny || m.name == "bunny";
  assert_int_equal(has_bunny, fs::exists("/usr/share/glmark2/models/bunny.obj"));
  std::printf("demo: %zu meshes, %zu instances, bunny %s\n", s.meshes.size(), s.instances.size(),
              has_bunny ? "loaded" : "absent (optional, skipped)");
}

static void syntax_errors_give_line_and_column(void**) {
  expect_parse_error("{\n  \"render\": {\n    \"width\": 10,,\n", {"bad.json:3:17: ", "syntax error"});
  expect_parse_error("", {"bad.json:1:1: ", "unexpected end of input"});
  expect_parse_error("{\"render\": {\"width\": 10}", {"bad.json:1:25: "});
  expect_parse_error("[1, 2]\n", {"bad.json: expected a coray scene (an object), got an array"});
  expect_parse_error("{\"render\": {\"width\": 1e999}}", {"bad.json:1:22: ", "number overflow"});
  expect_parse_error("{\"a\": \"\xff\"}", {"bad.json:1:"});
  // Deep nesting is refused before it can cost anything.
  expect_parse_error("{\"_deep\": " + std::string(100, '[') + std::string(100, ']') + "}", {"nesting deeper than 64 levels"});
}

static void unknown_and_duplicate_keys_fail(void**) {
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"difuse\": 0.5}]}",
                     {"bad.json: /materials/0/difuse: unknown key \"difuse\" in a material", "did you mean \"diffuse\""});
  expect_parse_error("{\"camrea\": {}}", {"bad.json: /camrea: unknown key", "did you mean \"camera\""});
  expect_parse_error("{\"render\": {\"tonemap\": {\"operater\": \"clamp\"}}}", {"/render/tonemap/operater: unknown key"});
  expect_parse_error("{\"render\": {\"width\": 10, \"width\": 20}}", {"bad.json: /render/width: duplicate key \"width\""});
  expect_parse_error("{\"meshes\": [{}, {\"name\": \"a\", \"box\": {\"min\": [0,0,0], \"min\": [1,1,1]}}]}",
                     {"/meshes/1/box/min: duplicate key"});
  // '_' keys are comments.
  const SceneDescription s = parse_scene_json("{\"_note\": 1, \"render\": {\"_why\": [1, 2], \"width\": 8}}", "ok.json", "");
  assert_int_equal(s.render.width, 8);
}

static void wrong_types_fail(void**) {
  expect_parse_error("{\"render\": {\"width\": \"640\"}}", {"/render/width: expected an integer, got a string"});
  expect_parse_error("{\"render\": {\"width\": 640.5}}", {"/render/width: expected an integer, got 640.5"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"diffuse\": [1, 0]}]}",
                     {"/materials/0/diffuse: expected an array of 3 numbers, got an array of 2"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"diffuse\": \"red\"}]}", {"/materials/0/diffuse: expected an array of 3"});
  expect_parse_error("{\"materials\": {\"name\": \"a\"}}", {"/materials: expected an array, got an object"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"type\": \"metal\"}]}",
                     {"/materials/0/type: expected one of \"phong\", \"mirror\", \"dielectric\", \"tabulated\", got \"metal\""});
  expect_parse_error("{\"materials\": [{\"name\": 3}]}", {"/materials/0/name: expected a string, got a number"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"texture_alpha_is_opacity\": 1}]}", {"expected true or false"});
  expect_parse_error("{\"lights\": [{\"type\": \"omni\", \"position\": [0, 0, 0]}]}", {"/lights/0: missing required key \"intensity\""});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, \"x\"], \"indices\": []}}]}",
                     {"/meshes/0/inline/positions/2: expected a number, got a string"});
}

static void out_of_range_values_name_the_pointer(void**) {
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"diffuse\": [0.5, 1.5, 0]}]}",
                     {"bad.json: /materials/0/diffuse/1: diffuse[1] = 1.5 is outside [0, 1]"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"diffuse\": 0.8, \"specular\": 0.5}]}",
                     {"/materials/0/diffuse: diffuse[0] + specular[0] = 1.3 > 1: the material would create energy"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"type\": \"dielectric\", \"ior\": 5}]}",
                     {"/materials/0/ior: ior = 5 is outside [1, 4]"});
  expect_parse_error("{\"render\": {\"spp\": 0}}", {"/render/spp: samples_per_pixel = 0 is outside [1, 65536]"});
  expect_parse_error("{\"render\": {\"width\": 100000}}", {"/render/width: width = 100000"});
  expect_parse_error("{\"render\": {\"max_depth\": -1}}", {"/render/max_depth: max_depth = -1"});
  expect_parse_error("{\"render\": {\"background\": [0, -1, 0]}}", {"/render/background/1: background[1] = -1"});
  expect_parse_error("{\"render\": {\"tonemap\": {\"key\": -1}}}", {"/render/tonemap/key: tonemap.key = -1"});
  expect_parse_error("{\"render\": {\"seed\": -1}}", {"/render/seed: -1 is outside [0, 4294967295]"});
  expect_parse_error("{\"camera\": {\"position\": [0, 0, 1], \"look_at\": [0, 0, 0], \"fov\": 0}}",
                     {"/camera/fov: vertical_fov_degrees = 0 is outside (0, 180)"});
  expect_parse_error("{\"camera\": {\"position\": [0, 0, 1], \"look_at\": [0, 0, 1]}}", {"/camera/look_at: look_at = (0, 0, 1) equals position"});
  expect_parse_error("{\"lights\": [{\"type\": \"spot\", \"position\": [0, 0, 0], \"direction\": [0, -1, 0], \"intensity\": 10,"
                     " \"inner_angle_deg\": 40, \"outer_angle_deg\": 30}]}",
                     {"/lights/0/inner_angle_deg: inner_angle = ", "(40 deg) is outside [0, outer_angle"});
  expect_parse_error("{\"lights\": [{\"type\": \"spot\", \"position\": [0, 0, 0], \"direction\": [0, -1, 0], \"intensity\": 10,"
                     " \"outer_angle_deg\": 100}]}",
                     {"/lights/0/outer_angle_deg: outer_angle = "});
  expect_parse_error("{\"lights\": [{\"type\": \"omni\", \"position\": [0, 0, 0], \"intensity\": -5}]}",
                     {"/lights/0/intensity: intensity = -5 must be finite and >= 0"});
  expect_parse_error("{\"lights\": [{\"type\": \"omni\", \"position\": [0, 0, 0], \"intensity\": 5, \"color\": 0}]}",
                     {"/lights/0/color: color = (0, 0, 0) has luminance 0"});
  expect_parse_error("{\"meshes\": [{\"name\": \"s\", \"sphere\": {\"radius\": 0}}]}", {"/meshes/0/sphere/radius: radius = 0 must be > 0"});
  expect_parse_error("{\"meshes\": [{\"name\": \"s\", \"sphere\": {\"radius\": 1, \"segments\": 2}}]}",
                     {"/meshes/0/sphere/segments: 2 is outside [3, 4096]"});
  expect_parse_error("{\"meshes\": [{\"name\": \"b\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 0, 1]}}]}",
                     {"/meshes/0/box/max: max[1] = 0 must be greater than min[1] = 0"});
  expect_parse_error("{\"meshes\": [{\"name\": \"q\", \"quad\": {\"center\": [0, 0, 0], \"size\": 1, \"normal\": [0, 0, 0]}}]}",
                     {"/meshes/0/quad: normal must be non-zero"});
  expect_parse_error("{\"meshes\": [{\"name\": \"b\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]},"
                     " \"transform\": {\"scale\": [1, 0, 1]}}]}",
                     {"/meshes/0/transform: the transform is singular"});
  expect_parse_error("{\"meshes\": [{\"name\": \"b\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]},"
                     " \"transform\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}]}",
                     {"/meshes/0/transform/3: the last row must be [0, 0, 0, 1]"});
  expect_parse_error("{\"version\": 2}", {"/version: version 2 is newer than this loader"});
  expect_parse_error("{\"format\": \"gltf\"}", {"/format: expected \"coray-scene\""});
}

static void huge_numbers_cannot_become_inf_or_nan(void**) {
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"diffuse\": 1e39}]}", {"/materials/0/diffuse: 1e+39 does not fit a float"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1, 3.5e38, 0, 0, 1, 0],"
                     " \"indices\": [0, 1, 2]}}]}",
                     {"/meshes/0/inline/positions/4: 3.5e+38 does not fit a float"});
  expect_parse_error("{\"lights\": [{\"type\": \"omni\", \"position\": [0, 0, 0], \"intensity\": -1e300}]}", {"/lights/0/intensity:"});
  expect_parse_error("{\"camera\": {\"position\": [0, 0, 1e999], \"look_at\": [0, 0, 0]}}", {"bad.json:1:", "number overflow"});
}

static void type_specific_keys_are_checked(void**) {
  expect_parse_error("{\"lights\": [{\"type\": \"omni\", \"position\": [0, 0, 0], \"direction\": [0, 0, 1], \"intensity\": 1}]}",
                     {"/lights/0/direction: direction does not apply to omni lights"});
  expect_parse_error("{\"lights\": [{\"type\": \"parallel\", \"position\": [0, 0, 0], \"direction\": [0, 0, 1], \"intensity\": 1}]}",
                     {"/lights/0/position: position does not apply to parallel lights"});
  expect_parse_error("{\"lights\": [{\"type\": \"spot\", \"position\": [0, 0, 0], \"intensity\": 1}]}",
                     {"/lights/0: a spot light needs exactly one of direction and look_at"});
  expect_parse_error("{\"lights\": [{\"type\": \"spot\", \"position\": [0, 0, 0], \"look_at\": [0, 0, 0], \"intensity\": 1}]}",
                     {"/lights/0/look_at: look_at equals position"});
  expect_parse_error("{\"lights\": [{\"type\": \"omni\", \"position\": [0, 0, 0], \"intensity\": 1, \"exponent\": 2}]}",
                     {"/lights/0/exponent: exponent does not apply to omni lights"});
  expect_parse_error("{\"materials\": [{\"name\": \"m\", \"type\": \"mirror\", \"diffuse\": 0.5}]}",
                     {"/materials/0/diffuse: diffuse applies to phong materials only"});
  expect_parse_error("{\"materials\": [{\"name\": \"m\", \"ior\": 1.4}]}", {"/materials/0/ior: ior applies to dielectric"});
  expect_parse_error("{\"camera\": {\"position\": [0, 0, 1], \"look_at\": [0, 0, 0], \"aperture_radius\": 0.1}}",
                     {"/camera/aperture_radius: aperture_radius applies to thin_lens cameras only"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\"}]}", {"/meshes/0: a mesh needs exactly one of file, inline, sphere, box or quad"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]}, \"sphere\": {\"radius\": 1}}]}",
                     {"(it has sphere, box)"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"optional\": true, \"sphere\": {\"radius\": 1}}]}",
                     {"/meshes/0/optional: optional applies to file meshes only"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"file\": \"a.ply\"}]}", {"/meshes/0/file: mesh files must be Wavefront .obj"});
  expect_parse_error("{\"meshes\": [{\"name\": \"b\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]},"
                     " \"transform\": {\"translate\": [1, 0, 0]}}], \"instances\": [{\"mesh\": \"b\"}]}",
                     {"/meshes/0/transform: this mesh is placed by instances"});
}

// A parallel light's disk: angular_radius_deg, limb_darkening and samples; the
// daylight sun's (default: the sun's mean apparent radius); the errors name the key.
static void parallel_light_disk(void**) {
  const SceneDescription s = parse_scene_json(
      "{\"lights\": [{\"type\": \"parallel\", \"direction\": [0, -1, 0], \"intensity\": 1000,"
      " \"angular_radius_deg\": 0.2666, \"limb_darkening\": 0.6, \"samples\": 64},"
      " {\"type\": \"parallel\", \"direction\": [0, -1, 0], \"intensity\": 1000}]}",
      "sun.json", kDataDir);
  assert_int_equal(s.lights.size(), 2);
  expect_near(s.lights[0].angular_radius, float(0.2666 * 3.14159265358979323846 / 180.0), 1e-9f);
  expect_near(s.lights[0].limb_darkening, 0.6f);
  assert_int_equal(s.lights[0].samples, 64);
  assert_true(s.lights[1].angular_radius == 0.0f && s.lights[1].limb_darkening == 0.0f);
  expect_parse_error("{\"lights\": [{\"type\": \"parallel\", \"direction\": [0, -1, 0], \"intensity\": 1,"
                     " \"angular_radius_deg\": 95}]}",
                     {"/lights/0/angular_radius_deg: angular_radius = ", "(95 deg) is outside [0, pi/2)"});
  expect_parse_error("{\"lights\": [{\"type\": \"parallel\", \"direction\": [0, -1, 0], \"intensity\": 1,"
                     " \"angular_radius_deg\": -1}]}",
                     {"/lights/0/angular_radius_deg: angular_radius = ", "is outside [0, pi/2)"});
  expect_parse_error("{\"lights\": [{\"type\": \"parallel\", \"direction\": [0, -1, 0], \"intensity\": 1,"
                     " \"angular_radius_deg\": 0.3, \"limb_darkening\": 1.5}]}",
                     {"/lights/0/limb_darkening: limb_darkening = 1.5 is outside [0, 1]"});
  expect_parse_error("{\"lights\": [{\"type\": \"spot\", \"position\": [0, 0, 0], \"direction\": [0, 0, 1],"
                     " \"intensity\": 1, \"angular_radius_deg\": 1}]}",
                     {"/lights/0/angular_radius_deg: angular_radius_deg does not apply to spot lights"});
  const std::string day = "{\"daylight\": {\"date\": \"2003-10-17\", \"time\": \"12:30\", \"timezone\": -7,"
                          " \"latitude\": 39.7, \"longitude\": -105.2, \"sky\": false";
  const SceneDescription d = parse_scene_json(day + "}}", "day.json", kDataDir);
  assert_int_equal(d.lights.size(), 1);
  expect_near(d.lights[0].angular_radius, 0.0046505f, 1e-7f);
  const SceneDescription d2 = parse_scene_json(
      day + ", \"sun_angular_radius_deg\": 0, \"sun_limb_darkening\": 0.6, \"sun_samples\": 8}}", "day.json", kDataDir);
  assert_true(d2.lights[0].angular_radius == 0.0f);
  expect_near(d2.lights[0].limb_darkening, 0.6f);
  assert_int_equal(d2.lights[0].samples, 8);
  expect_parse_error(day + ", \"sun_angular_radius_deg\": 90}}",
                     {"/daylight/sun_angular_radius_deg: sun_angular_radius_degrees = 90 is outside [0, 90)"});
  expect_parse_error(day + ", \"sun_samples\": 0}}", {"/daylight/sun_samples:"});
}

static void dangling_and_duplicate_names_fail(void**) {
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"material\": \"nope\", \"sphere\": {\"radius\": 1}}]}",
                     {"/meshes/0/material: no material named \"nope\" (the scene has none)"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\"}], \"meshes\": [{\"name\": \"m\", \"material\": \"b\", \"sphere\": {\"radius\": 1}}]}",
                     {"no material named \"b\" (known: \"a\")"});
  expect_parse_error("{\"instances\": [{\"mesh\": \"ghost\"}]}", {"/instances/0/mesh: no mesh named \"ghost\""});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"diffuse_texture\": \"t\"}]}",
                     {"/materials/0/diffuse_texture: no texture named \"t\""});
  expect_parse_error("{\"materials\": [{\"name\": \"a\"}, {\"name\": \"a\"}]}", {"/materials/1/name: duplicate material name \"a\""});
  expect_parse_error("{\"materials\": [{\"name\": \"\"}]}", {"/materials/0/name: a material name must not be empty"});
  expect_parse_error("{\"materials\": [{\"name\": \"a\", \"texture_alpha_is_opacity\": true}]}", {"needs a diffuse_texture"});
}

static void bad_indices_fail(void**) {
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1, 0, 0, 0, 1, 0], \"indices\": [0, 1, 3]}}]}",
                     {"bad.json: /meshes/0/inline/indices/2: 3 >= vertex count 3"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1, 0, 0, 0, 1, 0], \"indices\": [0, -1, 2]}}]}",
                     {"/meshes/0/inline/indices/1: -1 is outside"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1, 0, 0, 0, 1, 0], \"indices\": [0, 1]}}]}",
                     {"/meshes/0/inline/indices: has 2 entries, not a multiple of 3"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1], \"indices\": [0, 0, 0]}}]}",
                     {"/meshes/0/inline/positions: has 4 numbers, not a multiple of 3"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1, 0, 0, 0, 1, 0], \"normals\": [0, 0, 1],"
                     " \"indices\": [0, 1, 2]}}]}",
                     {"/meshes/0/inline/normals: has 1 normals for 3 vertices"});
  expect_parse_error("{\"meshes\": [{\"name\": \"m\", \"inline\": {\"positions\": [0, 0, 0, 1, 0, 0, 0, 1, 0], \"indices\": []}}]}",
                     {"/meshes/0/inline/indices: no triangles"});
}

static void missing_files_are_io_errors(void**) {
  expect_error("{\"meshes\": [{\"name\": \"m\", \"file\": \"nowhere/none.obj\"}]}", SceneFileError::Kind::kIo,
               {"bad.json: /meshes/0/file: ", "tests/io/data/nowhere/none.obj: cannot open OBJ file"});
  expect_error("{\"textures\": [{\"file\": \"none.png\"}]}", SceneFileError::Kind::kIo,
               {"/textures/0/file: ", "tests/io/data/none.png: cannot open texture file"});
  // A texture that is not an image is a parse error of that file.
  expect_error("{\"textures\": [{\"file\": \"quad_uv.obj\"}]}", SceneFileError::Kind::kParse, {"/textures/0/file: ", "quad_uv.obj"});
  try {
    load_scene_json(kDataDir + "/no_scene_here.json");
    fail_msg("a missing scene file loaded");
  } catch (const SceneFileError& e) {
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kIo));
    assert_true(contains(e.what(), "no_scene_here.json"));
  }
}

static void load_scene_file_dispatches_on_extension(void**) {
  const fs::path dir = fs::temp_directory_path() / "coray_scene_json_test";
  fs::create_directories(dir);
  std::ofstream(dir / "UPPER.JSON") << "{\"render\": {\"width\": 12}}";
  assert_int_equal(load_scene_file((dir / "UPPER.JSON").string()).render.width, 12);
  std::ofstream(dir / "scene.txt") << "{}";
  try {
    load_scene_file((dir / "scene.txt").string());
    fail_msg("a .txt loaded");
  } catch (const SceneFileError& e) {
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
    assert_true(contains(e.what(), "unknown scene file extension \".txt\""));
  }
  std::ofstream(dir / "empty.json").close();  // zero bytes
  try {
    load_scene_file((dir / "empty.json").string());
    fail_msg("an empty file loaded");
  } catch (const SceneFileError& e) {
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
    assert_true(contains(e.what(), "empty.json:1:1: "));
  }
}

// "build_quality": the top level's (also the default of meshes without their own),
// each mesh's own; medium when absent; other values named with the choices.
static void build_quality_top_level_and_per_mesh(void**) {
  const std::string meshes =
      "\"meshes\": [{\"name\": \"a\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]}, \"build_quality\": \"low\"},"
      " {\"name\": \"b\", \"box\": {\"min\": [2, 0, 0], \"max\": [3, 1, 1]}}]";
  SceneDescription s = parse_scene_json("{" + meshes + "}", "q.json", kDataDir);
  assert_int_equal(int(s.build_quality), int(BuildQuality::kMedium));
  assert_int_equal(int(s.meshes[0].build_quality), int(BuildQuality::kLow));
  assert_int_equal(int(s.meshes[1].build_quality), int(BuildQuality::kMedium));
  s = parse_scene_json("{\"build_quality\": \"high\", " + meshes + "}", "q.json", kDataDir);
  assert_int_equal(int(s.build_quality), int(BuildQuality::kHigh));
  assert_int_equal(int(s.meshes[0].build_quality), int(BuildQuality::kLow));
  assert_int_equal(int(s.meshes[1].build_quality), int(BuildQuality::kHigh));
  expect_parse_error("{\"build_quality\": \"ultra\"}",
                     {"bad.json: /build_quality: expected one of \"low\", \"medium\", \"high\", got \"ultra\""});
  expect_parse_error("{\"build_quality\": 2}", {"bad.json: /build_quality: "});
  expect_parse_error("{\"meshes\": [{\"name\": \"a\", \"box\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]}, "
                     "\"build_quality\": \"Medium\"}]}",
                     {"/meshes/0/build_quality: expected one of \"low\", \"medium\", \"high\", got \"Medium\""});
}

// Random byte edits of a valid scene: the loader returns a valid description or
// throws SceneFileError, never anything else, never crashes (run under ASan in the
// sanitize preset).
static void mutated_scenes_never_crash(void**) {
  const std::string base = read_text(kDataDir + "/all_features.json");
  assert_true(base.size() > 100);
  std::mt19937 rng(20261213);
  const char alphabet[] = "{}[]\",:0123456789.-+eE \n\\tfnlu_/";
#if defined(__SANITIZE_ADDRESS__)
  const int rounds = 500;
#else
  const int rounds = 3000;
#endif
  int loaded = 0, rejected = 0;
  for (int round = 0; round < rounds; ++round) {
    std::string text = base;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: text.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        case 2: text.erase(at, 1 + rng() % 8); break;
        default: text.resize(at); break;  // truncation
      }
    }
    try {
      const SceneDescription s = parse_scene_json(text, "fuzz.json", kDataDir);
      for (const InstanceData& i : s.instances) assert_true(i.mesh < s.meshes.size());
      loaded++;
    } catch (const SceneFileError&) {
      rejected++;
    } catch (const std::exception& e) {
      fail_msg("round %d: %s escaped as a non-SceneFileError exception\n%s", round, e.what(), text.c_str());
    }
  }
  std::printf("mutation fuzz: %d scenes loaded, %d rejected with SceneFileError\n", loaded, rejected);
  assert_int_equal(loaded + rejected, rounds);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(loads_every_feature),
      cmocka_unit_test(demo_scene_loads),
      cmocka_unit_test(syntax_errors_give_line_and_column),
      cmocka_unit_test(unknown_and_duplicate_keys_fail),
      cmocka_unit_test(wrong_types_fail),
      cmocka_unit_test(out_of_range_values_name_the_pointer),
      cmocka_unit_test(huge_numbers_cannot_become_inf_or_nan),
      cmocka_unit_test(type_specific_keys_are_checked),
      cmocka_unit_test(parallel_light_disk),
      cmocka_unit_test(dangling_and_duplicate_names_fail),
      cmocka_unit_test(bad_indices_fail),
      cmocka_unit_test(missing_files_are_io_errors),
      cmocka_unit_test(load_scene_file_dispatches_on_extension),
      cmocka_unit_test(build_quality_top_level_and_per_mesh),
      cmocka_unit_test(mutated_scenes_never_crash),
  };
  return cmocka_run_group_tests_name("SceneJson", tests, nullptr, nullptr);
}
