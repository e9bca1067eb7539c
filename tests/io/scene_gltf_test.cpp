// glTF 2.0 scenes (src/io/scene_gltf.h), from documents built here: an embedded
// base64 buffer, a node hierarchy with matrix and TRS transforms, KHR_lights_punctual
// spot and directional lights, a perspective camera, the material mapping, textures
// from files and data URIs, the same scene as binary .glb, and errors naming the
// glTF object (kIo for missing files).
// GCC 12 warns falsely (-Wrestrict, its bug 105651) inside libstdc++'s string
// concatenation at -O3.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include "io/scene_description.h"
#include "io/scene_gltf.h"
#include "test_util.h"

using namespace coray;
using nlohmann::json;
namespace fs = std::filesystem;

static const std::string kDataDir = CORAY_SOURCE_DIR "/tests/io/data";

static void expect_near(float actual, float expected, float tolerance = 1e-5f) {
  if (!(std::fabs(actual - expected) <= tolerance)) fail_msg("%.9g != %.9g", double(actual), double(expected));
}

static bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

static std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0);
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

static std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
static void append(std::vector<uint8_t>& out, std::initializer_list<T> values) {
  const std::size_t at = out.size();
  out.resize(at + values.size() * sizeof(T));
  std::memcpy(out.data() + at, values.begin(), values.size() * sizeof(T));
}

// The binary buffer: a unit quad's positions, normals, texcoords, then 6 uint16 indices.
static std::vector<uint8_t> quad_buffer() {
  std::vector<uint8_t> b;
  append<float>(b, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});  // 0: positions
  append<float>(b, {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});  // 48: normals
  append<float>(b, {0, 1, 1, 1, 1, 0, 0, 0});              // 96: texcoords
  append<uint16_t>(b, {0, 1, 2, 0, 2, 3});                 // 128: indices
  return b;                                                // 140 bytes
}

static const double kSqrtHalf = std::sqrt(0.5);

static json scene_document() {
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
                          "KHR_materials_emissive_strength"}},
      {"buffers", {{{"byteLength", 140}, {"uri", "data:application/octet-stream;base64," + base64(quad_buffer())}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 128}},
                       {{"buffer", 0}, {"byteOffset", 128}, {"byteLength", 12}}}},
      {"accessors",
       {{{"bufferView", 0}, {"byteOffset", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"},
         {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
        {{"bufferView", 0}, {"byteOffset", 48}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 0}, {"byteOffset", 96}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 1}, {"byteOffset", 0}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
      {"materials",
       {{{"name", "paint"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}}},
        {{"name", "chrome"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.9, 0.9, 1}}, {"metallicFactor", 1}, {"roughnessFactor", 0.05}}}},
        {{"name", "glass"},
         {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1}}}, {"KHR_materials_ior", {{"ior", 1.4}}}}}},
        {{"name", "glow"},
         {"emissiveFactor", {1, 0.5, 0.25}},
         {"alphaMode", "BLEND"},
         {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.5}}, {"metallicFactor", 0}}},
         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}}}}},
      {"meshes",
       {{{"name", "quad"},
         {"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}, {"material", 0}},
           {{"attributes", {{"POSITION", 0}}}, {"mode", 6}, {"material", 1}}}}}}},
      {"nodes",
       {{{"name", "root"}, {"translation", {1, 2, 3}}, {"children", {1, 2}}},
        {{"name", "child"}, {"rotation", {0, kSqrtHalf, 0, kSqrtHalf}}, {"scale", {2, 2, 2}}, {"mesh", 0}},
        {{"name", "spot"}, {"translation", {0, 5, 0}}, {"rotation", {-kSqrtHalf, 0, 0, kSqrtHalf}},
         {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
        {{"name", "camera"}, {"translation", {0, 1, 10}}, {"camera", 0}},
        {{"name", "matrix"}, {"matrix", {3, 0, 0, 0, 0, 3, 0, 0, 0, 0, 3, 0, 5, 0, 0, 1}}, {"mesh", 0}},
        {{"name", "sun"}, {"rotation", {-kSqrtHalf, 0, 0, kSqrtHalf}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}}}},
      {"cameras", {{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"aspectRatio", 1.5}}}}}},
      {"extensions",
       {{"KHR_lights_punctual",
         {{"lights",
           {{{"type", "spot"}, {"color", {1, 0.5, 0.25}}, {"intensity", 100},
             {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}},
            {{"type", "directional"}, {"intensity", 1000}}}}}}}},
      {"scenes", {{{"nodes", {0, 3, 4, 5}}}}},
      {"scene", 0},
  };
  return doc;
}

static SceneDescription parse(const json& doc, const std::string& name = "test.gltf") {
  const std::string text = doc.dump();
  return parse_scene_gltf(reinterpret_cast<const uint8_t*>(text.data()), text.size(), name, kDataDir);
}

static void expect_error(const json& doc, SceneFileError::Kind kind, std::initializer_list<const char*> parts) {
  try {
    parse(doc);
  } catch (const SceneFileError& e) {
    if (e.kind() != kind) fail_msg("wrong kind for \"%s\"", e.what());
    for (const char* part : parts)
      if (!contains(e.what(), part)) fail_msg("message \"%s\" lacks \"%s\"", e.what(), part);
    return;
  }
  fail_msg("accepted: %s", doc.dump().c_str());
}

static void check_scene(const SceneDescription& s) {
  // Meshes: one per primitive, the fan converted to a triangle list.
  assert_int_equal(s.meshes.size(), 2);
  assert_string_equal(s.meshes[0].name.c_str(), "quad/0");
  assert_int_equal(s.meshes[0].positions.size(), 12);
  assert_int_equal(s.meshes[0].normals.size(), 12);
  assert_int_equal(s.meshes[0].texcoords.size(), 8);
  expect_near(s.meshes[0].texcoords[1], 1.0f);  // glTF's v is already top-down
  assert_int_equal(s.meshes[0].indices.size(), 6);
  assert_int_equal(s.meshes[0].indices[5], 3);
  assert_int_equal(s.meshes[0].material, 0);
  const std::vector<uint32_t> fan = {0, 1, 2, 0, 2, 3};
  assert_true(s.meshes[1].indices == fan);
  assert_int_equal(s.meshes[1].material, 1);
  assert_true(s.meshes[1].normals.empty());

  // Instances: node "child" (T(1,2,3) R_y(90) S(2)) and node "matrix", each with both primitives.
  assert_int_equal(s.instances.size(), 4);
  const float child[12] = {0, 0, 2, 1, 0, 2, 0, 2, -2, 0, 0, 3};
  for (int i = 0; i < 2; ++i) {
    assert_int_equal(s.instances[i].mesh, i);
    for (int k = 0; k < 12; ++k) expect_near(s.instances[i].world_from_object[k], child[k]);
  }
  const float matrix[12] = {3, 0, 0, 5, 0, 3, 0, 0, 0, 0, 3, 0};
  for (int k = 0; k < 12; ++k) expect_near(s.instances[2].world_from_object[k], matrix[k]);
  assert_int_equal(s.instances[3].mesh, 1);

  // Lights: the spot under "root" points down its node's -Z; intensity is luminous.
  assert_int_equal(s.lights.size(), 2);
  const LightParams& spot = s.lights[0];
  assert_int_equal(int(spot.type), int(LightType::kSpot));
  expect_near(spot.position[0], 1.0f);
  expect_near(spot.position[1], 7.0f);
  expect_near(spot.position[2], 3.0f);
  expect_near(spot.direction[0], 0.0f);
  expect_near(spot.direction[1], -1.0f);
  expect_near(spot.direction[2], 0.0f);
  expect_near(spot.inner_angle, 0.2f);
  expect_near(spot.outer_angle, 0.6f);
  expect_near(spot.intensity, 100.0f * (0.2126f + 0.7152f * 0.5f + 0.0722f * 0.25f), 1e-3f);
  expect_near(spot.color[1], 0.5f);
  const LightParams& sun = s.lights[1];
  assert_int_equal(int(sun.type), int(LightType::kParallel));
  expect_near(sun.direction[1], -1.0f);
  expect_near(sun.intensity, 1000.0f, 1e-2f);

  // Camera: position and -Z of its node, yfov in degrees, the aspect ratio sets the height.
  assert_true(s.has_camera);
  expect_near(s.camera.position[2], 10.0f);
  expect_near(s.camera.look_at[2], 9.0f);
  expect_near(s.camera.look_at[1], 1.0f);
  expect_near(s.camera.up[1], 1.0f);
  expect_near(s.camera.vertical_fov_degrees, float(0.8 * 180 / M_PI), 1e-4f);
  assert_int_equal(s.render.height, 427);

  // Materials.
  assert_int_equal(s.materials.size(), 4);
  assert_string_equal(s.material_names[2].c_str(), "glass");
  const MaterialParams& paint = s.materials[0];
  assert_int_equal(int(paint.type), int(MaterialType::kPhong));
  expect_near(paint.diffuse[0], 0.48f);
  expect_near(paint.diffuse[2], 0.96f);
  expect_near(paint.specular[1], 0.04f);
  expect_near(paint.exponent, 7.5f, 1e-4f);
  assert_int_equal(int(s.materials[1].type), int(MaterialType::kMirror));
  expect_near(s.materials[1].specular[0], 0.9f);
  assert_int_equal(int(s.materials[2].type), int(MaterialType::kDielectric));
  expect_near(s.materials[2].ior, 1.4f);
  const MaterialParams& glow = s.materials[3];
  expect_near(glow.emission[0], 4.0f);
  expect_near(glow.emission[2], 1.0f);
  expect_near(glow.opacity, 0.5f);
}

static void embedded_scene_gives_expected_description(void**) { check_scene(parse(scene_document())); }

static void binary_glb_gives_the_same_scene(void**) {
  json doc = scene_document();
  doc["buffers"][0].erase("uri");  // the GLB's BIN chunk
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  std::vector<uint8_t> bin = quad_buffer();
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> glb;
  append<uint32_t>(glb, {0x46546C67u, 2u, uint32_t(12 + 8 + text.size() + 8 + bin.size())});
  append<uint32_t>(glb, {uint32_t(text.size()), 0x4E4F534Au});
  glb.insert(glb.end(), text.begin(), text.end());
  append<uint32_t>(glb, {uint32_t(bin.size()), 0x004E4942u});
  glb.insert(glb.end(), bin.begin(), bin.end());
  const fs::path dir = fs::temp_directory_path() / "coray_scene_gltf_test";
  fs::create_directories(dir);
  std::ofstream(dir / "scene.glb", std::ios::binary).write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
  check_scene(load_scene_file((dir / "scene.glb").string()));
  // Truncated anywhere: an error, never a crash.
  for (std::size_t cut : {std::size_t(0), std::size_t(3), std::size_t(12), std::size_t(30), glb.size() / 2, glb.size() - 4}) {
    try {
      parse_scene_gltf(glb.data(), cut, "cut.glb", kDataDir);
      fail_msg("a GLB cut at %zu bytes loaded", cut);
    } catch (const SceneFileError& e) {
      assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
      assert_true(contains(e.what(), "cut.glb: "));
    }
  }
}

static void textures_from_files_and_data_uris(void**) {
  json doc = scene_document();
  doc["images"] = {{{"uri", "tile4.png"}}, {{"uri", "data:image/png;base64," + base64(file_bytes(kDataDir + "/tile4.png"))}}};
  doc["samplers"] = {{{"wrapS", 33071}, {"wrapT", 33648}}};
  doc["textures"] = {{{"source", 0}, {"sampler", 0}}, {{"source", 1}}};
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  doc["materials"][3]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 1}};
  const SceneDescription s = parse(doc);
  assert_int_equal(s.textures.size(), 2);
  assert_int_equal(s.materials[0].diffuse_texture, 0);
  assert_int_equal(s.materials[3].diffuse_texture, 1);
  assert_true(s.materials[3].texture_alpha_is_opacity);  // BLEND with a texture
  assert_int_equal(int(s.textures[0].wrap_u), int(WrapMode::kClamp));
  assert_int_equal(int(s.textures[0].wrap_v), int(WrapMode::kRepeat));  // mirrored repeat, noted
  assert_int_equal(int(s.textures[0].encoding), int(TextureEncoding::kSrgb));
  for (const TextureData& t : s.textures) {
    assert_int_equal(t.image.width, 4);
    expect_near(t.image.texel(3, 2)[1], 128.0f / 255.0f);
  }
  bool noted = false;
  for (const std::string& note : s.notes) noted = noted || contains(note, "MIRRORED_REPEAT");
  assert_true(noted);

  doc["images"][0]["uri"] = "absent%20file.png";
  expect_error(doc, SceneFileError::Kind::kIo, {"test.gltf: /images/0: ", "absent file.png: cannot open texture file"});
}

static void errors_name_the_gltf_object(void**) {
  json doc = scene_document();
  doc["meshes"][0]["primitives"][0]["mode"] = 1;
  expect_error(doc, SceneFileError::Kind::kParse, {"test.gltf: /meshes/0/primitives/0: mode 1 (lines) is not supported"});

  doc = scene_document();
  doc["buffers"][0]["uri"] = "missing.bin";
  expect_error(doc, SceneFileError::Kind::kIo, {"missing.bin", "cannot open buffer file"});

  // An index >= the vertex count: patch the buffer's last index to 7.
  std::vector<uint8_t> buffer = quad_buffer();
  buffer[138] = 7;
  doc = scene_document();
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(buffer);
  expect_error(doc, SceneFileError::Kind::kParse, {"/meshes/0/primitives/0/indices: index 5 = 7 >= vertex count 4"});

  doc = scene_document();
  doc["accessors"][3]["count"] = 9;
  expect_error(doc, SceneFileError::Kind::kParse, {"/meshes/0/primitives/0/indices (accessor 3): 9 elements do not fit buffer view 1"});

  doc = scene_document();
  doc["accessors"][1]["type"] = "VEC2";
  expect_error(doc, SceneFileError::Kind::kParse, {"/meshes/0/primitives/0/attributes/NORMAL: expected 3 components"});

  doc = scene_document();
  doc["meshes"][0]["primitives"][0]["attributes"].erase("POSITION");
  expect_error(doc, SceneFileError::Kind::kParse, {"/meshes/0/primitives/0: the primitive has no POSITION attribute"});

  doc = scene_document();
  doc["nodes"][1]["children"] = {0};  // a cycle: root -> child -> root
  expect_error(doc, SceneFileError::Kind::kParse, {"/nodes/0: the node is reached twice"});

  doc = scene_document();
  doc["extensions"]["KHR_lights_punctual"]["lights"][0]["spot"]["outerConeAngle"] = 2.0;
  expect_error(doc, SceneFileError::Kind::kParse, {"/extensions/KHR_lights_punctual/lights/0: outer_angle = 2 rad"});

  doc = scene_document();
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {2, 0, 0, 1};
  expect_error(doc, SceneFileError::Kind::kParse, {"/materials/0: diffuse[0] = 1.92 is outside [0, 1]"});

  const std::string garbage = "{ not json";
  try {
    parse_scene_gltf(reinterpret_cast<const uint8_t*>(garbage.data()), garbage.size(), "garbage.gltf", kDataDir);
    fail_msg("garbage loaded");
  } catch (const SceneFileError& e) {
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
    assert_true(contains(e.what(), "garbage.gltf: "));
  }
  const fs::path dir = fs::temp_directory_path() / "coray_scene_gltf_test";
  fs::create_directories(dir);
  std::ofstream(dir / "empty.gltf").close();
  for (const std::string& path : {(dir / "empty.gltf").string(), std::string("/nonexistent/none.gltf")}) {
    try {
      load_scene_gltf(path);
      fail_msg("%s loaded", path.c_str());
    } catch (const SceneFileError& e) {
      assert_true(contains(e.what(), path));
      assert_int_equal(int(e.kind()), int(path[1] == 'n' ? SceneFileError::Kind::kIo : SceneFileError::Kind::kParse));
    }
  }
}

// Random byte edits of the glTF text and of the GLB: a valid description or
// SceneFileError, never another exception or a crash (run under ASan in the
// sanitize preset).
static void mutated_files_never_crash(void**) {
  json doc = scene_document();
  doc["images"] = {{{"uri", "data:image/png;base64," + base64(file_bytes(kDataDir + "/tile4.png"))}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  const std::string base = doc.dump(1);
  std::mt19937 rng(4242);
  const char alphabet[] = "{}[]\",:0123456789.-+eE \n";
#if defined(__SANITIZE_ADDRESS__)
  const int rounds = 300;
#else
  const int rounds = 1500;
#endif
  int loaded = 0, rejected = 0;
  for (int round = 0; round < rounds; ++round) {
    std::string text = base;
    for (int e = 1 + int(rng() % 4); e > 0 && !text.empty(); --e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: text[at] = char(rng()); break;
        case 2: text.erase(at, 1 + rng() % 8); break;
        default: text.resize(at); break;
      }
    }
    try {
      const SceneDescription s = parse_scene_gltf(reinterpret_cast<const uint8_t*>(text.data()), text.size(), "fuzz.gltf", kDataDir);
      for (const InstanceData& i : s.instances) assert_true(i.mesh < s.meshes.size());
      loaded++;
    } catch (const SceneFileError&) {
      rejected++;
    } catch (const std::exception& e) {
      fail_msg("round %d: %s escaped as a non-SceneFileError exception", round, e.what());
    }
  }
  std::printf("mutation fuzz: %d glTF files loaded, %d rejected with SceneFileError\n", loaded, rejected);
  assert_int_equal(loaded + rejected, rounds);
}


static void write_file(const fs::path& p, const std::vector<uint8_t>& bytes) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

static std::string load_error(const fs::path& p, SceneFileError::Kind* kind = nullptr) {
  try {
    load_scene_gltf(p.string());
  } catch (const SceneFileError& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

// Issue 17: extras nested 16,937 deep overflowed the stack in tinygltf's recursive JSON
// parse; the nesting is bounded (max_json_depth) before tinygltf sees the text, in
// .gltf and in a .glb's JSON chunk.
static void deep_nesting_is_refused_before_parsing(void**) {
  const int depth = 20000;
  json doc = scene_document();
  std::string text = doc.dump();
  text.pop_back();  // the closing brace
  text += ",\"extras\":" + std::string(depth, '[') + std::string(depth, ']') + "}";
  try {
    parse_scene_gltf(reinterpret_cast<const uint8_t*>(text.data()), text.size(), "deep.gltf", kDataDir);
    fail_msg("a glTF nested %d deep loaded", depth);
  } catch (const SceneFileError& e) {
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
    if (!contains(e.what(), "deep.gltf:1:") || !contains(e.what(), "nesting deeper than 64 levels (the limit max_json_depth"))
      fail_msg("message: %s", e.what());
  }
  // Brackets inside strings do not count.
  doc["extras"] = {{"text", std::string(depth, '[')}};
  check_scene(parse(doc));
  // The same in a GLB's JSON chunk.
  std::vector<uint8_t> glb;
  while (text.size() % 4) text += ' ';
  append<uint32_t>(glb, {0x46546C67u, 2u, uint32_t(12 + 8 + text.size())});
  append<uint32_t>(glb, {uint32_t(text.size()), 0x4E4F534Au});
  glb.insert(glb.end(), text.begin(), text.end());
  try {
    parse_scene_gltf(glb.data(), glb.size(), "deep.glb", kDataDir);
    fail_msg("a GLB nested %d deep loaded", depth);
  } catch (const SceneFileError& e) {
    if (!contains(e.what(), "deep.glb: JSON chunk:1:") || !contains(e.what(), "nesting deeper than 64 levels"))
      fail_msg("message: %s", e.what());
  }
}

// Issue 17: a buffer missing beside the glTF file was looked up in the current folder
// and loaded from there; the message named ./buf.bin.
static void buffers_are_found_beside_the_gltf_only(void**) {
  const fs::path root = fs::temp_directory_path() / "coray_scene_gltf_buffers";
  fs::remove_all(root);
  fs::create_directories(root / "scene");
  write_file(root / "buf.bin", quad_buffer());  // in the current folder, not beside the glTF
  json doc = scene_document();
  doc["buffers"][0]["uri"] = "buf.bin";
  const std::string text = doc.dump();
  write_file(root / "scene" / "a.gltf", std::vector<uint8_t>(text.begin(), text.end()));
  const fs::path previous = fs::current_path();
  fs::current_path(root);
  SceneFileError::Kind kind = SceneFileError::Kind::kParse;
  const std::string e = load_error("scene/a.gltf", &kind);
  const std::string e_absolute = load_error(root / "scene" / "a.gltf");
  // Beside the glTF it loads, whether the glTF is named with a folder or without.
  write_file(root / "scene" / "buf.bin", quad_buffer());
  const std::string e_beside = load_error("scene/a.gltf");
  fs::current_path(root / "scene");
  const std::string e_here = load_error("a.gltf");
  fs::current_path(previous);
  assert_int_equal(int(kind), int(SceneFileError::Kind::kIo));
  if (e.find("scene/buf.bin: cannot open buffer file (named by scene/a.gltf): no such file") != 0) fail_msg("message: %s", e.c_str());
  if (e_absolute.find((root / "scene" / "buf.bin").string() + ": cannot open buffer file") != 0)
    fail_msg("message: %s", e_absolute.c_str());
  if (!e_beside.empty() || !e_here.empty()) fail_msg("beside: %s; here: %s", e_beside.c_str(), e_here.c_str());
  // A buffer that is a FIFO is refused without blocking.
  fs::remove(root / "scene" / "buf.bin");
  assert_int_equal(mkfifo((root / "scene" / "buf.bin").c_str(), 0600), 0);
  const std::string e_fifo = load_error(root / "scene" / "a.gltf", &kind);
  assert_int_equal(int(kind), int(SceneFileError::Kind::kIo));
  if (!contains(e_fifo, "buf.bin: cannot open buffer file: not a regular file (a FIFO)")) fail_msg("message: %s", e_fifo.c_str());
  fs::remove_all(root);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(embedded_scene_gives_expected_description),
      cmocka_unit_test(binary_glb_gives_the_same_scene),
      cmocka_unit_test(textures_from_files_and_data_uris),
      cmocka_unit_test(errors_name_the_gltf_object),
      cmocka_unit_test(mutated_files_never_crash),
      cmocka_unit_test(deep_nesting_is_refused_before_parsing),
      cmocka_unit_test(buffers_are_found_beside_the_gltf_only),
  };
  return cmocka_run_group_tests_name("SceneGltf", tests, nullptr, nullptr);
}
