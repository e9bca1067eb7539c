// coray_render of a window of a larger image (CorayRenderSettings.image_width,
// image_height, window_x, window_y): every pixel and AOV value is bit-identical to the
// same pixel of the whole image, in every AA mode, for windows on the 64-pixel tile
// grid and off it; bad windows are refused with the values named; an older, shorter
// settings struct renders the whole image.
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "capi_fixtures.h"

namespace {

constexpr uint32_t kWidth = 200, kHeight = 136;  // neither a multiple of 64
constexpr uint32_t kAovs = CORAY_PLANE_DEPTH | CORAY_PLANE_NORMAL | CORAY_PLANE_ALBEDO | CORAY_PLANE_PRIMITIVE_ID;

struct World {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
};

// Spheres, a box, a mirror and a textured-looking floor under an area light and a
// spot: edges, soft shadows and reflections for adaptive AA to refine.
int setup(void** state) {
  auto* w = new World;
  const std::string path = test_file("render_window_scene.json");
  std::ofstream(path) << R"({
    "camera": {"position": [0.4, 1.6, 4.2], "look_at": [0, 0.5, 0], "fov": 45},
    "materials": [{"name": "red", "diffuse": [0.7, 0.1, 0.1], "specular": 0.2, "exponent": 40},
                  {"name": "mirror", "type": "mirror"},
                  {"name": "floor", "diffuse": 0.6}],
    "meshes": [{"name": "ball", "material": "red", "sphere": {"center": [-0.6, 0.5, 0], "radius": 0.5, "segments": 24, "rings": 12}},
               {"name": "chrome", "material": "mirror", "sphere": {"center": [0.7, 0.4, 0.3], "radius": 0.4, "segments": 24, "rings": 12}},
               {"name": "crate", "box": {"min": [-0.2, 0, -1.2], "max": [0.5, 0.7, -0.6]}},
               {"name": "ground", "material": "floor", "quad": {"center": [0, 0, 0], "size": 8, "normal": [0, 1, 0]}}],
    "lights": [{"type": "rectangle", "position": [-1, 3, -1], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "intensity": 40, "samples": 4},
               {"type": "spot", "position": [2, 3, 2], "look_at": [0, 0, 0], "intensity": 60}]
  })";
  CHECK_OK(coray_device_create("threads=2", &w->device));
  CHECK_OK(coray_scene_load(w->device, path.c_str(), &w->scene, &w->camera, nullptr, nullptr));
  *state = w;
  return 0;
}

int teardown(void** state) {
  auto* w = static_cast<World*>(*state);
  coray_release(w->camera);
  coray_release(w->scene);
  coray_release(w->device);
  delete w;
  return 0;
}

// Every plane of a framebuffer, row by row without the padding.
struct Planes {
  uint32_t width = 0, height = 0;
  std::vector<float> rgba, depth, normal, albedo;
  std::vector<uint32_t> primitive_id;
};

template <class T>
void read_plane(CorayFramebuffer fb, CorayFramebufferPlane plane, int channels, uint32_t w, uint32_t h,
                std::vector<T>& out) {
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, plane, &data, &stride));
  out.resize(std::size_t(w) * h * std::size_t(channels));
  for (uint32_t y = 0; y < h; ++y)
    std::memcpy(&out[std::size_t(y) * w * std::size_t(channels)], static_cast<const char*>(data) + y * stride,
                sizeof(T) * w * std::size_t(channels));
}

Planes render(const World& w, const CorayRenderSettings& settings, uint32_t fb_width, uint32_t fb_height) {
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(w.device, fb_width, fb_height, kAovs, &fb));
  CHECK_OK(coray_render(w.scene, w.camera, fb, &settings, nullptr, nullptr, nullptr));
  Planes p;
  p.width = fb_width, p.height = fb_height;
  read_plane(fb, CORAY_PLANE_RGBA, 4, fb_width, fb_height, p.rgba);
  read_plane(fb, CORAY_PLANE_DEPTH, 1, fb_width, fb_height, p.depth);
  read_plane(fb, CORAY_PLANE_NORMAL, 3, fb_width, fb_height, p.normal);
  read_plane(fb, CORAY_PLANE_ALBEDO, 3, fb_width, fb_height, p.albedo);
  read_plane(fb, CORAY_PLANE_PRIMITIVE_ID, 1, fb_width, fb_height, p.primitive_id);
  CHECK_OK(coray_release(fb));
  return p;
}

// The window's planes equal the whole image's at (x0, y0), bit for bit.
template <class T>
void expect_same(const char* what, const std::vector<T>& whole, const std::vector<T>& window, int channels,
                 uint32_t x0, uint32_t y0, uint32_t w, uint32_t h) {
  for (uint32_t y = 0; y < h; ++y) {
    const T* a = &whole[((std::size_t(y0) + y) * kWidth + x0) * std::size_t(channels)];
    const T* b = &window[std::size_t(y) * w * std::size_t(channels)];
    if (std::memcmp(a, b, sizeof(T) * w * std::size_t(channels)) != 0)
      fail_msg("%s of the window (%u, %u) %ux%u differs from the whole image in row %u", what, x0, y0, w, h, y0 + y);
  }
}

CorayRenderSettings settings_for(CorayAaMode mode) {
  CorayRenderSettings s;
  s.struct_size = sizeof s;
  coray_render_settings_init(&s);
  s.aa_mode = mode;
  s.samples_per_pixel = mode == CORAY_AA_UNIFORM ? 4 : 1;
  s.ambient[0] = s.ambient[1] = s.ambient[2] = 0.05f;
  return s;
}

void test_windows_match_the_whole_image(void** state) {
  const World& w = *static_cast<World*>(*state);
  struct Window {
    uint32_t x, y, width, height;
  };
  // On the grid; on the grid reaching the image's edges; off the grid (cutting tiles);
  // one pixel; the whole image as a window.
  const Window windows[] = {{64, 64, 128, 64}, {128, 64, 72, 72}, {37, 21, 101, 77},
                            {199, 135, 1, 1},  {0, 0, kWidth, kHeight}};
  for (CorayAaMode mode : {CORAY_AA_UNIFORM, CORAY_AA_OFF, CORAY_AA_ADAPTIVE, CORAY_AA_ADAPTIVE_HIGH}) {
    const CorayRenderSettings whole_settings = settings_for(mode);
    const Planes whole = render(w, whole_settings, kWidth, kHeight);
    for (const Window& win : windows) {
      CorayRenderSettings s = settings_for(mode);
      s.image_width = kWidth, s.image_height = kHeight;
      s.window_x = win.x, s.window_y = win.y;
      const Planes part = render(w, s, win.width, win.height);
      expect_same("rgba", whole.rgba, part.rgba, 4, win.x, win.y, win.width, win.height);
      expect_same("depth", whole.depth, part.depth, 1, win.x, win.y, win.width, win.height);
      expect_same("normal", whole.normal, part.normal, 3, win.x, win.y, win.width, win.height);
      expect_same("albedo", whole.albedo, part.albedo, 3, win.x, win.y, win.width, win.height);
      expect_same("primitive_id", whole.primitive_id, part.primitive_id, 1, win.x, win.y, win.width, win.height);
    }
  }
}

// A frame cut into tiles and put back together is the frame (uniform AA, 2x2 windows
// of 128 x 64 and what is left).
void test_tiles_assemble_the_frame(void** state) {
  const World& w = *static_cast<World*>(*state);
  const CorayRenderSettings whole_settings = settings_for(CORAY_AA_ADAPTIVE);
  const Planes whole = render(w, whole_settings, kWidth, kHeight);
  std::vector<float> assembled(whole.rgba.size(), -1.0f);
  for (uint32_t y0 = 0; y0 < kHeight; y0 += 64)
    for (uint32_t x0 = 0; x0 < kWidth; x0 += 128) {
      const uint32_t tw = std::min(128u, kWidth - x0), th = std::min(64u, kHeight - y0);
      CorayRenderSettings s = whole_settings;
      s.image_width = kWidth, s.image_height = kHeight, s.window_x = x0, s.window_y = y0;
      const Planes tile = render(w, s, tw, th);
      for (uint32_t y = 0; y < th; ++y)
        std::memcpy(&assembled[((y0 + y) * kWidth + x0) * 4], &tile.rgba[std::size_t(y) * tw * 4],
                    sizeof(float) * 4 * tw);
    }
  assert_memory_equal(assembled.data(), whole.rgba.data(), sizeof(float) * whole.rgba.size());
}

void test_bad_windows_are_refused(void** state) {
  const World& w = *static_cast<World*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(w.device, 128, 64, 0, &fb));
  CorayRenderSettings s = settings_for(CORAY_AA_UNIFORM);
  s.image_width = 200, s.image_height = 136, s.window_x = 100, s.window_y = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(w.scene, w.camera, fb, &s, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("window_x + framebuffer width = 100 + 128 > image_width = 200");
  s.window_x = 0, s.window_y = 100;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(w.scene, w.camera, fb, &s, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("window_y + framebuffer height = 100 + 64 > image_height = 136");
  s.window_y = 200;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(w.scene, w.camera, fb, &s, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("window_y = 200 is outside [0, 135]");
  s = settings_for(CORAY_AA_UNIFORM);
  s.window_x = 64;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(w.scene, w.camera, fb, &s, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("need an image size");
  s = settings_for(CORAY_AA_UNIFORM);
  s.image_width = 200;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(w.scene, w.camera, fb, &s, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("image_height = 0 is outside [1, 65536]");
  s.image_width = 70000, s.image_height = 136;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(w.scene, w.camera, fb, &s, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("image_width = 70000 is outside [1, 65536]");
  CHECK_OK(coray_release(fb));
}

// Defaults are "no window"; a settings struct from before the window fields renders
// the whole framebuffer as the image.
void test_defaults_and_older_structs(void** state) {
  const World& w = *static_cast<World*>(*state);
  CorayRenderSettings s;
  std::memset(&s, 0xab, sizeof s);
  s.struct_size = sizeof s;
  coray_render_settings_init(&s);
  assert_int_equal(s.image_width, 0);
  assert_int_equal(s.image_height, 0);
  assert_int_equal(s.window_x, 0);
  assert_int_equal(s.window_y, 0);
  const Planes whole = render(w, s, 48, 40);
  CorayRenderSettings older = s;
  older.struct_size = offsetof(CorayRenderSettings, image_width);
  older.image_width = 9999, older.window_x = 7;  // beyond struct_size: not read
  const Planes again = render(w, older, 48, 40);
  assert_memory_equal(whole.rgba.data(), again.rgba.data(), sizeof(float) * whole.rgba.size());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_windows_match_the_whole_image, setup, teardown),
      cmocka_unit_test_setup_teardown(test_tiles_assemble_the_frame, setup, teardown),
      cmocka_unit_test_setup_teardown(test_bad_windows_are_refused, setup, teardown),
      cmocka_unit_test_setup_teardown(test_defaults_and_older_structs, setup, teardown),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
