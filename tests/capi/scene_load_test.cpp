// coray_scene_load: JSON and OBJ scenes become committed scenes, cameras (the file's
// or one framing the scene), render and tone mapping settings; errors are IO or PARSE
// with the file named, and no handle is left behind on any error.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <sys/stat.h>

#include "capi/capi_fixtures.h"
#include "capi/handles.h"
#include "capi/scene.h"
#include "image/image_io.h"

namespace {

struct Fixture {
  CorayDevice device = nullptr;
};

int setup(void** state) {
  auto* f = new Fixture;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  *state = f;
  return 0;
}

int teardown(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  coray_release(f->device);
  delete f;
  return 0;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = test_file(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A 20 x 20 quad at z = 0 facing +z, grey 0.5, an omni light of 100 cd and the camera
// at (0, 0, 5); a textured material on a second instance off to the side.
std::string plane_scene_json() {
  std::vector<uint8_t> texels(4 * 4 * 4, 255);
  coray::write_png(test_file("scene_load_texture.png"), texels.data(), 4, 4);
  return write_text("plane_scene.json", R"({
  "format": "coray-scene", "version": 1,
  "render": {"width": 65, "height": 65, "spp": 2, "max_depth": 3, "seed": 9, "ambient": [0.5, 0.5, 0.5],
             "tonemap": {"operator": "exposure", "exposure_ev": -2, "encoding": "linear"}},
  "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
  "textures": [{"name": "white", "file": "scene_load_texture.png", "wrap": "clamp"}],
  "materials": [{"name": "grey", "diffuse": [0.5, 0.5, 0.5]},
                {"name": "textured", "diffuse": [0.9, 0.9, 0.9], "diffuse_texture": "white"}],
  "meshes": [{"name": "plane", "material": "grey",
              "inline": {"positions": [-10, -10, 0, 10, -10, 0, 10, 10, 0, -10, 10, 0],
                         "indices": [0, 1, 2, 0, 2, 3]}}],
  "instances": [{"mesh": "plane"},
                {"mesh": "plane", "material": "textured", "transform": {"translate": [100, 0, 0]}}],
  "lights": [{"type": "omni", "position": [0, 0, 5], "intensity": 100}]
})");
}

void json_scene_loads_everything(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const uint64_t live = coray::handle_live_count();
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CorayRenderSettings settings{};
  settings.struct_size = sizeof settings;
  CorayTonemapDesc tonemap{};
  tonemap.struct_size = sizeof tonemap;
  CHECK_OK(coray_scene_load(f->device, plane_scene_json().c_str(), &scene, &camera, &settings, &tonemap));
  assert_int_equal(coray::handle_live_count(), live + 2);  // the scene and the camera, nothing else
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(scene, &info));
  assert_int_equal(info.committed, 1);
  assert_int_equal(info.instance_count, 2);
  assert_int_equal(info.triangle_count, 4);
  CorayCameraDesc cd{};
  cd.struct_size = sizeof cd;
  CHECK_OK(coray_camera_get(camera, &cd));
  assert_float_equal(cd.position[2], 5.0f, 0.0f);
  assert_float_equal(cd.vertical_fov_degrees, 40.0f, 0.0f);
  assert_int_equal(settings.width, 65);
  assert_int_equal(settings.height, 65);
  assert_int_equal(settings.samples_per_pixel, 2);
  assert_int_equal(settings.max_depth, 3);
  assert_int_equal(settings.seed, 9);
  assert_float_equal(settings.ambient[1], 0.5f, 0.0f);
  assert_int_equal(tonemap.op, CORAY_TONEMAP_EXPOSURE);
  assert_float_equal(tonemap.exposure_ev, -2.0f, 0.0f);
  assert_int_equal(tonemap.encoding, CORAY_ENCODING_LINEAR);
  {
    coray::Scene::Reader reader(static_cast<coray::Scene&>(*coray::handle_lookup(scene)));
    const coray::RenderScene& rs = reader.render_scene();
    assert_int_equal(rs.materials.size(), 3);  // default, grey, textured
    assert_int_equal(rs.textures.size(), 1);
    assert_int_equal(int(rs.textures[0]->wrap_u), int(coray::WrapMode::kClamp));
    assert_int_equal(rs.lights.size(), 1);
    assert_float_equal(rs.materials[rs.instance_material[0]].diffuse[0], 0.5f, 0.0f);
  }
  // Rendered without ambient, the plane's centre has L = rho / pi * I / r^2.
  settings.ambient[0] = settings.ambient[1] = settings.ambient[2] = 0;
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, settings.width, settings.height, 0, &fb));
  CHECK_OK(coray_render(scene, camera, fb, &settings, nullptr, nullptr, nullptr));
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));
  const float* centre = reinterpret_cast<const float*>(static_cast<uint8_t*>(data) + 32 * stride) + 32 * 4;
  const float expected = 0.5f / 3.14159265f * 100.0f / 25.0f;
  assert_float_equal(centre[1], expected, 0.01f * expected);
  CHECK_OK(coray_release(fb));
  CHECK_OK(coray_release(camera));
  CHECK_OK(coray_release(scene));
  assert_int_equal(coray::handle_live_count(), live);
}

void missing_camera_frames_the_scene(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const std::string path = write_text("box_scene.json", R"({
  "meshes": [{"name": "box", "box": {"min": [1, 1, 1], "max": [3, 3, 3]}}]
})");
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CHECK_OK(coray_scene_load(f->device, path.c_str(), &scene, &camera, nullptr, nullptr));
  CorayCameraDesc cd{};
  cd.struct_size = sizeof cd;
  CHECK_OK(coray_camera_get(camera, &cd));
  // The bounding sphere (radius sqrt(3)) just fits the vertical 45 degrees (the
  // narrower field of view of the default 640 x 480).
  const float distance = std::sqrt(3.0f) / std::sin(22.5f * 3.14159265f / 180.0f);
  assert_float_equal(cd.look_at[0], 2.0f, 1e-5f);
  assert_float_equal(cd.look_at[2], 2.0f, 1e-5f);
  assert_float_equal(cd.position[0], 2.0f, 1e-5f);
  assert_float_equal(cd.position[2], 2.0f + distance, 1e-4f);
  assert_float_equal(cd.up[1], 1.0f, 0.0f);
  assert_float_equal(cd.vertical_fov_degrees, 45.0f, 0.0f);
  // Every corner of the box is inside the view: the centre ray of the image hits it,
  // and the corners' angles from the view axis are below the half fields of view.
  for (int i = 0; i < 8; ++i) {
    const float x = (i & 1 ? 3.0f : 1.0f) - cd.position[0], y = (i & 2 ? 3.0f : 1.0f) - cd.position[1];
    const float z = cd.position[2] - (i & 4 ? 3.0f : 1.0f);
    assert_true(std::fabs(y) / z < std::tan(22.5f * 3.14159265f / 180.0f));
    assert_true(std::fabs(x) / z < std::tan(22.5f * 3.14159265f / 180.0f) * 640.0f / 480.0f);
  }
  CHECK_OK(coray_release(camera));
  CHECK_OK(coray_release(scene));
}

void obj_scene_with_its_mtl(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  write_text("scene_load.mtl", "newmtl red\nKd 0.6 0.1 0.1\n");
  const std::string obj = write_text("scene_load.obj",
                                     "mtllib scene_load.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "usemtl red\nf 1 2 3 4\n");
  const uint64_t live = coray::handle_live_count();
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_load(f->device, obj.c_str(), &scene, nullptr, nullptr, nullptr));  // outputs optional
  assert_int_equal(coray::handle_live_count(), live + 1);
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(scene, &info));
  assert_int_equal(info.triangle_count, 2);  // the quad, fan-triangulated
  assert_float_equal(info.bounds_hi[0], 1.0f, 1e-5f);
  {
    coray::Scene::Reader reader(static_cast<coray::Scene&>(*coray::handle_lookup(scene)));
    const coray::RenderScene& rs = reader.render_scene();
    assert_float_equal(rs.materials[rs.instance_material[0]].diffuse[0], 0.6f, 1e-6f);
  }
  CHECK_OK(coray_release(scene));
  assert_int_equal(coray::handle_live_count(), live);
}

void older_output_structs_are_written_within_their_size(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const std::string path = plane_scene_json();
  const uint32_t settings_size = offsetof(CorayRenderSettings, width);
  const uint32_t tonemap_size = offsetof(CorayTonemapDesc, encoding);
  std::vector<unsigned char> settings(sizeof(CorayRenderSettings), 0xAB), tonemap(sizeof(CorayTonemapDesc), 0xAB);
  std::memcpy(settings.data(), &settings_size, 4);
  std::memcpy(tonemap.data(), &tonemap_size, 4);
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_load(f->device, path.c_str(), &scene, nullptr,
                            reinterpret_cast<CorayRenderSettings*>(settings.data()),
                            reinterpret_cast<CorayTonemapDesc*>(tonemap.data())));
  for (std::size_t i = settings_size; i < settings.size(); ++i) assert_int_equal(settings[i], 0xAB);
  for (std::size_t i = tonemap_size; i < tonemap.size(); ++i) assert_int_equal(tonemap[i], 0xAB);
  uint32_t spp;
  std::memcpy(&spp, settings.data() + offsetof(CorayRenderSettings, samples_per_pixel), 4);
  assert_int_equal(spp, 2);
  CHECK_OK(coray_release(scene));
}

// The call fails with `status`, its message contains `part`, no handle is created and
// the outputs are untouched.
void check_load_fails(CorayDevice device, const char* path, CorayStatus status, const char* part) {
  const uint64_t live = coray::handle_live_count();
  CorayScene scene = reinterpret_cast<CorayScene>(uintptr_t(0x1234));
  CorayCamera camera = reinterpret_cast<CorayCamera>(uintptr_t(0x5678));
  CorayRenderSettings settings{};
  coray_render_settings_init(&settings);
  settings.seed = 4242;
  CHECK_STATUS(status, coray_scene_load(device, path, &scene, &camera, &settings, nullptr));
  CHECK_MESSAGE(part);
  assert_int_equal(coray::handle_live_count(), live);
  assert_ptr_equal(scene, reinterpret_cast<CorayScene>(uintptr_t(0x1234)));
  assert_ptr_equal(camera, reinterpret_cast<CorayCamera>(uintptr_t(0x5678)));
  assert_int_equal(settings.seed, 4242);
}


// A FIFO at `name` in the test folder (replacing what was there).
std::string make_fifo(const std::string& name) {
  const std::string path = test_file(name);
  std::remove(path.c_str());
  assert_int_equal(mkfifo(path.c_str(), 0600), 0);
  return path;
}

// Issue 17: textures, BRDF tables (also a scene's "brdf"), IES files and OBJ mtllib
// were not checked to be regular files: a FIFO blocked forever and /dev/zero was read
// until memory ran out. Every file the library opens is refused unless regular, with
// the path named, and nothing is left behind.
void special_files_are_refused_without_blocking(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const std::string fifo_scene = make_fifo("fifo_scene.json");
  check_load_fails(f->device, fifo_scene.c_str(), CORAY_ERROR_IO, "fifo_scene.json: cannot open scene file: not a regular file (a FIFO)");
  make_fifo("fifo_texture.png");
  const std::string texture_scene = write_text("fifo_texture_scene.json", R"({
  "textures": [{"name": "t", "file": "fifo_texture.png"}],
  "materials": [{"name": "m", "diffuse_texture": "t"}],
  "meshes": [{"name": "b", "material": "m", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]
})");
  check_load_fails(f->device, texture_scene.c_str(), CORAY_ERROR_IO, "fifo_texture.png: cannot open texture file: not a regular file (a FIFO)");
  make_fifo("fifo.brdf");
  const std::string brdf_scene = write_text("fifo_brdf_scene.json", R"({
  "materials": [{"name": "m", "type": "tabulated", "brdf": "fifo.brdf"}],
  "meshes": [{"name": "b", "material": "m", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]
})");
  check_load_fails(f->device, brdf_scene.c_str(), CORAY_ERROR_IO, "fifo.brdf: cannot open BRDF file: not a regular file (a FIFO)");
  // A BRDF path that is a folder said "not a coray BRDF table".
  const std::string folder = test_file("brdf_folder.brdf");
  std::filesystem::create_directories(folder);
  CorayMaterial material = nullptr;
  CHECK_STATUS(CORAY_ERROR_IO, coray_material_create_from_brdf(f->device, folder.c_str(), nullptr, &material));
  CHECK_MESSAGE("brdf_folder.brdf: cannot open BRDF file: not a regular file (a folder)");
  const std::string fifo_brdf = test_file("fifo.brdf");
  CHECK_STATUS(CORAY_ERROR_IO, coray_material_create_from_brdf(f->device, fifo_brdf.c_str(), nullptr, &material));
  CHECK_MESSAGE("not a regular file (a FIFO)");
  assert_null(material);
  const std::string fifo_ies = make_fifo("fifo.ies");
  CorayLight light = nullptr;
  CHECK_STATUS(CORAY_ERROR_IO, coray_light_create_from_ies(f->device, fifo_ies.c_str(), nullptr, &light));
  CHECK_MESSAGE("fifo.ies: cannot open IES file: not a regular file (a FIFO)");
  assert_null(light);
  CorayTexture texture = nullptr;
  const std::string fifo_png = test_file("fifo_texture.png");
  CHECK_STATUS(CORAY_ERROR_IO, coray_texture_create_from_file(f->device, fifo_png.c_str(), CORAY_TEXTURE_SRGB, &texture));
  CHECK_MESSAGE("fifo_texture.png: cannot open image file: not a regular file (a FIFO)");
  assert_null(texture);
  for (const char* name : {"fifo_scene.json", "fifo_texture.png", "fifo.brdf", "fifo.ies"}) std::remove(test_file(name).c_str());
}

// The device config's limits reach every file a load reads; the messages name them.
void config_limits_bound_what_a_load_reads(void**) {
  const std::string good = plane_scene_json();
  CorayDevice small = nullptr;
  CHECK_OK(coray_device_create("max_file_bytes=100", &small));
  check_load_fails(small, good.c_str(), CORAY_ERROR_IO, "bytes is over the limit max_file_bytes = 100 (device config)");
  CHECK_OK(coray_release(small));
  CHECK_OK(coray_device_create("max_image_texels=15", &small));  // its texture is 4 x 4
  check_load_fails(small, good.c_str(), CORAY_ERROR_PARSE, "image too large (4 x 4 texels, over the limit max_image_texels = 15");
  CorayTexture texture = nullptr;
  const std::string png = test_file("scene_load_texture.png");
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_texture_create_from_file(small, png.c_str(), CORAY_TEXTURE_SRGB, &texture));
  CHECK_MESSAGE("over the limit max_image_texels = 15");
  CHECK_OK(coray_release(small));
  CHECK_OK(coray_device_create("max_json_depth=3", &small));
  check_load_fails(small, good.c_str(), CORAY_ERROR_PARSE, "nesting deeper than 3 levels (the limit max_json_depth");
  CHECK_OK(coray_release(small));
  CHECK_OK(coray_device_create("max_mesh_triangles=1", &small));
  check_load_fails(small, good.c_str(), CORAY_ERROR_PARSE, "over the limit max_mesh_triangles = 1 (device config)");
  CHECK_OK(coray_release(small));
  CHECK_OK(coray_device_create("max_polygon_vertices=4", &small));
  const std::string pentagon = write_text("pentagon.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nf 1 2 3 4 5\n");
  check_load_fails(small, pentagon.c_str(), CORAY_ERROR_PARSE, "pentagon.obj:6: f: a face of 5 corners, over the limit max_polygon_vertices = 4");
  CHECK_OK(coray_release(small));
  // With the defaults both load; the pentagon is a fan of 3 triangles.
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_load(device, pentagon.c_str(), &scene, nullptr, nullptr, nullptr));
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(scene, &info));
  assert_int_equal(info.triangle_count, 3);
  CHECK_OK(coray_release(scene));
  CHECK_OK(coray_release(device));
}

// Issue 17: with no camera in the file and a scene too far out for a framing camera,
// the message was "camera: position[2] = inf is not finite". Vertices that far out are
// now refused at the geometry commit (CORAY_MAX_COORDINATE = 2^60), before any camera
// is framed, and the message names the file, the mesh and the coordinate; every scene
// within the bound can be framed in float.
void missing_camera_message_names_the_cause(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const std::string far = write_text("far.obj", "v 1e38 1e38 1e38\nv 3e38 1e38 1e38\nv 1e38 3e38 1e38\nf 1 2 3\n");
  check_load_fails(f->device, far.c_str(), CORAY_ERROR_PARSE,
                   "far.obj: mesh 0 ('shape0'): vertex buffer entry 0 has x = 1e+38, beyond CORAY_MAX_COORDINATE");
  // The farthest scene the bound allows loads, and its framing camera is finite.
  const std::string edge = write_text("edge.obj", "v 1e18 1e18 1e18\nv 1.1e18 1e18 1e18\nv 1e18 1.1e18 1e18\nf 1 2 3\n");
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CHECK_OK(coray_scene_load(f->device, edge.c_str(), &scene, &camera, nullptr, nullptr));
  CorayCameraDesc got{};
  coray_camera_desc_init(&got);
  CHECK_OK(coray_camera_get(camera, &got));
  for (float p : got.position) assert_true(std::isfinite(p));
  CHECK_OK(coray_release(camera));
  CHECK_OK(coray_release(scene));
}

// Issue 17: "spp": 4294967295 said "is outside [-2147483648, 2147483647]".
void render_settings_name_their_documented_range(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const std::string spp = write_text("spp_range.json", R"({"render": {"spp": 4294967295},
  "meshes": [{"name": "b", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]})");
  check_load_fails(f->device, spp.c_str(), CORAY_ERROR_PARSE, "/render/spp: samples_per_pixel = 4294967295 is outside [1, 65536]");
}

// Issue 17: a JSON scene of 80k instances took 5.4 s (nlohmann's callback parser is
// quadratic in an array of objects, and attach was O(N) per instance); 100k load now.
void many_instances_load(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  std::string text = R"({"meshes": [{"name": "b", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}], "instances": [)";
  const int n = 100000;
  for (int i = 0; i < n; ++i)
    text += std::string(i ? "," : "") + "{\"mesh\": \"b\", \"transform\": {\"translate\": [" + std::to_string(2 * i) + ", 0, 0]}}";
  text += "]}";
  const std::string path = write_text("many_instances.json", text);
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_load(f->device, path.c_str(), &scene, nullptr, nullptr, nullptr));
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(scene, &info));
  assert_int_equal(info.instance_count, n);
  CHECK_OK(coray_release(scene));
}

void errors_are_io_or_parse_and_leave_nothing(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const std::string missing = test_file("no_such_scene.json");
  check_load_fails(f->device, missing.c_str(), CORAY_ERROR_IO, missing.c_str());
  const std::string syntax = write_text("syntax_error.json", "{\n  \"meshes\": [\n");
  check_load_fails(f->device, syntax.c_str(), CORAY_ERROR_PARSE, syntax.c_str());
  const std::string dangling = write_text("dangling.json", R"({
  "meshes": [{"name": "m", "material": "nowhere", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]
})");
  check_load_fails(f->device, dangling.c_str(), CORAY_ERROR_PARSE, "nowhere");
  // A texture file missing after the scene parsed: the meshes and materials made so
  // far must not leak.
  const std::string no_texture = write_text("no_texture.json", R"({
  "textures": [{"name": "t", "file": "missing_texture.png"}],
  "materials": [{"name": "m", "diffuse_texture": "t"}],
  "meshes": [{"name": "b", "material": "m", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]
})");
  check_load_fails(f->device, no_texture.c_str(), CORAY_ERROR_IO, "missing_texture.png");
  const std::string extension = write_text("scene.xyz", "whatever");
  check_load_fails(f->device, extension.c_str(), CORAY_ERROR_PARSE, "unknown scene file extension");
  check_load_fails(f->device, nullptr, CORAY_ERROR_INVALID_ARGUMENT, "path is NULL");
  CorayScene scene = nullptr;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_scene_load(f->device, missing.c_str(), nullptr, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("out_scene is NULL");
  check_handle_errors(f->device, "device", "CorayDevice", [&](void* h) {
    return coray_scene_load(static_cast<CorayDevice>(h), missing.c_str(), &scene, nullptr, nullptr, nullptr);
  });
  // Output structs too small: refused before anything is read.
  const std::string good = plane_scene_json();
  CorayRenderSettings settings{};
  settings.struct_size = 4;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_load(f->device, good.c_str(), &scene, nullptr, &settings, nullptr));
  CHECK_MESSAGE("settings->struct_size = 4 is too small");
  CorayTonemapDesc tonemap{};
  tonemap.struct_size = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_load(f->device, good.c_str(), &scene, nullptr, nullptr, &tonemap));
  CHECK_MESSAGE("tonemap->struct_size = 0 is too small");
  assert_null(scene);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(json_scene_loads_everything, setup, teardown),
      cmocka_unit_test_setup_teardown(missing_camera_frames_the_scene, setup, teardown),
      cmocka_unit_test_setup_teardown(obj_scene_with_its_mtl, setup, teardown),
      cmocka_unit_test_setup_teardown(older_output_structs_are_written_within_their_size, setup, teardown),
      cmocka_unit_test_setup_teardown(errors_are_io_or_parse_and_leave_nothing, setup, teardown),
      cmocka_unit_test_setup_teardown(special_files_are_refused_without_blocking, setup, teardown),
      cmocka_unit_test(config_limits_bound_what_a_load_reads),
      cmocka_unit_test_setup_teardown(missing_camera_message_names_the_cause, setup, teardown),
      cmocka_unit_test_setup_teardown(render_settings_name_their_documented_range, setup, teardown),
      cmocka_unit_test_setup_teardown(many_instances_load, setup, teardown),
  };
  return cmocka_run_group_tests_name("coray_scene_load", tests, nullptr, nullptr);
}
