// Every scene file under scenes/ loads: as a SceneDescription (load_scene_file) and
// through the C API into a committed scene (coray_scene_load), with the optional
// system meshes they name present where this machine has them, and again with every
// optional mesh pointed at a file that does not exist (they must then load, note each
// skip and drop the skipped meshes' instances). The seed scenes (car, glass, room)
// keep the properties the seed's Tables 3 and 4 describe: triangles, lights, depth,
// image size, and the materials each is about.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coray/coray.h"
#include "io/scene_description.h"
#include "io/scene_json.h"
#include "test_util.h"

using namespace coray;
namespace fs = std::filesystem;

static const fs::path kScenes = fs::path(CORAY_SOURCE_DIR) / "scenes";

static std::vector<fs::path> scene_files() {
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::directory_iterator(kScenes))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

static std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Triangles over all instances (an instanced mesh counts once per instance).
static uint64_t instanced_triangles(const SceneDescription& s) {
  uint64_t n = 0;
  for (const InstanceData& i : s.instances) n += s.meshes[i.mesh].indices.size() / 3;
  return n;
}

static bool has_note(const SceneDescription& s, const std::string& part) {
  for (const std::string& note : s.notes)
    if (note.find(part) != std::string::npos) return true;
  return false;
}

// The scene's optional file meshes: (name, file) as written.
static std::vector<std::pair<std::string, std::string>> optional_meshes(const nlohmann::json& scene) {
  std::vector<std::pair<std::string, std::string>> out;
  if (scene.contains("meshes"))
    for (const nlohmann::json& m : scene["meshes"])
      if (m.value("optional", false)) out.emplace_back(m["name"].get<std::string>(), m["file"].get<std::string>());
  return out;
}

static SceneDescription load(const fs::path& path) {
  try {
    return load_scene_file(path.string());
  } catch (const SceneFileError& e) {
    fail_msg("%s does not load: %s", path.string().c_str(), e.what());
  }
  return {};
}

// The scene with every optional mesh's file replaced by one that does not exist.
static SceneDescription load_without_optional(const fs::path& path, size_t* skipped) {
  nlohmann::json scene = nlohmann::json::parse(read_text(path));
  *skipped = 0;
  if (scene.contains("meshes"))
    for (nlohmann::json& m : scene["meshes"])
      if (m.value("optional", false)) {
        m["file"] = "no/such/folder/" + m["name"].get<std::string>() + ".obj";
        ++*skipped;
      }
  try {
    return parse_scene_json(scene.dump(), path.filename().string(), path.parent_path().string());
  } catch (const SceneFileError& e) {
    fail_msg("%s without its optional meshes does not load: %s", path.string().c_str(), e.what());
  }
  return {};
}

static void basic_checks(const fs::path& path, const SceneDescription& s) {
  const char* name = path.c_str();
  if (!s.has_camera) fail_msg("%s: no camera", name);
  if (s.render.width != 1024 || s.render.height != 768)
    fail_msg("%s: %ux%u, expected 1024x768", name, s.render.width, s.render.height);
  if (s.lights.empty()) fail_msg("%s: no lights", name);
  if (s.instances.empty()) fail_msg("%s: nothing placed", name);
  for (const InstanceData& i : s.instances) assert_true(i.mesh < s.meshes.size());
}

static void every_scene_loads(void**) {
  const std::vector<fs::path> files = scene_files();
  assert_true(files.size() >= 4);  // demo, car, glass, room
  for (const fs::path& path : files) {
    const SceneDescription s = load(path);
    basic_checks(path, s);
    // An optional mesh is skipped exactly when its file is missing here.
    for (const auto& [mesh, file] : optional_meshes(nlohmann::json::parse(read_text(path)))) {
      const fs::path full = fs::path(file).is_absolute() ? fs::path(file) : path.parent_path() / file;
      const bool present = fs::exists(full);
      if (present == has_note(s, "optional mesh \"" + mesh + "\" skipped"))
        fail_msg("%s: optional mesh %s is %s but the notes say otherwise", path.c_str(), mesh.c_str(),
                 present ? "present" : "missing");
    }
    std::printf("%-12s %8llu triangles, %2zu lights, depth %d, %zu notes\n", path.filename().c_str(),
                (unsigned long long)instanced_triangles(s), s.lights.size(), s.render.max_depth, s.notes.size());
  }
}

static void every_scene_loads_without_its_optional_meshes(void**) {
  for (const fs::path& path : scene_files()) {
    size_t skipped = 0;
    const SceneDescription s = load_without_optional(path, &skipped);
    basic_checks(path, s);
    size_t noted = 0;
    for (const std::string& note : s.notes) noted += note.find("optional mesh") != std::string::npos;
    if (noted != skipped) fail_msg("%s: %zu optional meshes skipped, %zu noted", path.c_str(), skipped, noted);
    const SceneDescription full = load(path);
    assert_true(instanced_triangles(s) <= instanced_triangles(full));
  }
}

static void every_scene_loads_through_the_c_api(void**) {
  CorayDevice device = nullptr;
  assert_int_equal(coray_device_create("verbose=0", &device), CORAY_OK);
  for (const fs::path& path : scene_files()) {
    CorayScene scene = nullptr;
    CorayCamera camera = nullptr;
    CorayRenderSettings settings{};
    coray_render_settings_init(&settings);
    if (coray_scene_load(device, path.c_str(), &scene, &camera, &settings, nullptr) != CORAY_OK)
      fail_msg("coray_scene_load(%s): %s", path.c_str(), coray_last_error());
    CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
    assert_int_equal(coray_scene_get_info(scene, &info), CORAY_OK);
    assert_true(info.triangle_count == instanced_triangles(load(path)));
    assert_int_equal(settings.width, 1024);
    assert_int_equal(settings.height, 768);
    coray_release(camera);
    coray_release(scene);
  }
  coray_release(device);
}

static int material_index(const SceneDescription& s, const char* name) {
  for (size_t i = 0; i < s.material_names.size(); ++i)
    if (s.material_names[i] == name) return int(i);
  return -1;
}

// Materials of the kind `kind` that some instance uses (its own or its mesh's).
static int used_materials(const SceneDescription& s, MaterialType kind, bool transparent_only = false) {
  std::vector<bool> used(s.materials.size(), false);
  for (const InstanceData& i : s.instances) {
    const int m = i.material >= 0 ? i.material : s.meshes[i.mesh].material;
    if (m >= 0) used[size_t(m)] = true;
  }
  int n = 0;
  for (size_t i = 0; i < s.materials.size(); ++i)
    if (used[i] && s.materials[i].type == kind && (!transparent_only || s.materials[i].opacity < 1.0f)) ++n;
  return n;
}

static void seed_scenes_keep_their_figures(void**) {
  struct Expect {
    const char* file;
    uint64_t min_triangles, max_triangles;  // with or without the optional meshes
    size_t lights;
    int depth;
  };
  const Expect expect[] = {{"car.json", 140000, 400000, 3, 3},
                           {"glass.json", 40000, 55000, 2, 2},
                           {"room.json", 9000, 16000, 9, 2}};
  for (const Expect& e : expect) {
    const fs::path path = kScenes / e.file;
    size_t skipped = 0;
    for (const SceneDescription& s : {load(path), load_without_optional(path, &skipped)}) {
      const uint64_t tris = instanced_triangles(s);
      if (tris < e.min_triangles || tris > e.max_triangles)
        fail_msg("%s: %llu triangles, expected %llu..%llu", e.file, (unsigned long long)tris,
                 (unsigned long long)e.min_triangles, (unsigned long long)e.max_triangles);
      assert_int_equal(s.lights.size(), e.lights);
      assert_int_equal(s.render.max_depth, e.depth);
    }
  }
  // Car: the paint is a measured tabulated BRDF, refracting glass, a transparent cover.
  const SceneDescription car = load(kScenes / "car.json");
  const int paint = material_index(car, "car_paint");
  assert_true(paint >= 0);
  assert_true(car.materials[std::size_t(paint)].type == MaterialType::kTabulated &&
              car.materials[std::size_t(paint)].brdf != nullptr);
  assert_true(used_materials(car, MaterialType::kTabulated) >= 1);
  assert_true(used_materials(car, MaterialType::kDielectric) >= 2);
  assert_true(used_materials(car, MaterialType::kPhong, /*transparent_only=*/true) >= 1);
  // Glass: refracting glassware and many textured surfaces.
  const SceneDescription glass = load(kScenes / "glass.json");
  assert_true(used_materials(glass, MaterialType::kDielectric) >= 2);
  assert_true(glass.textures.size() >= 8);
  int textured = 0;
  for (const MaterialParams& m : glass.materials) textured += m.diffuse_texture >= 0;
  assert_true(textured >= 10);
  // Room: every light type a room has (spots, directed wall lights, an omni, an area light).
  const SceneDescription room = load(kScenes / "room.json");
  int spots = 0, area = 0;
  for (const LightParams& l : room.lights) {
    spots += l.type == LightType::kSpot;
    area += l.type == LightType::kRectangle || l.type == LightType::kDisk;
  }
  assert_true(spots >= 4);
  assert_true(area >= 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_scene_loads),
      cmocka_unit_test(every_scene_loads_without_its_optional_meshes),
      cmocka_unit_test(every_scene_loads_through_the_c_api),
      cmocka_unit_test(seed_scenes_keep_their_figures),
  };
  return cmocka_run_group_tests_name("BundledScenes", tests, nullptr, nullptr);
}
