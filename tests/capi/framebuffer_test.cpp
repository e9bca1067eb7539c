// CorayFramebuffer: sizes and planes, mapping, tone mapping into the caller's buffer,
// EXR and PNG files, older tone mapping descriptors, and every argument error.
#include <cstddef>
#include <vector>

#include "capi/capi_fixtures.h"
#include "capi/framebuffer.h"
#include "capi/handles.h"
#include "image/image_io.h"
#include "image/image_read.h"

struct Fixture {
  CorayDevice device = nullptr;
};

static int setup(void** state) {
  auto* f = new Fixture;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  *state = f;
  return 0;
}

static int teardown(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  coray_release(f->device);
  delete f;
  return 0;
}

// Fills the RGBA plane through map: pixel (x, y) = (x, y, value, 1) scaled by `scale`.
static void fill_rgba(CorayFramebuffer fb, float value, float scale = 0.0f) {
  uint32_t w, h;
  CHECK_OK(coray_framebuffer_get_size(fb, &w, &h, nullptr));
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));
  for (uint32_t y = 0; y < h; ++y) {
    float* row = reinterpret_cast<float*>(static_cast<uint8_t*>(data) + y * stride);
    for (uint32_t x = 0; x < w; ++x) {
      row[4 * x + 0] = value + scale * float(x);
      row[4 * x + 1] = value + scale * float(y);
      row[4 * x + 2] = value;
      row[4 * x + 3] = 1.0f;
    }
  }
}

static void create_size_and_planes(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  const uint32_t aovs = CORAY_PLANE_DEPTH | CORAY_PLANE_NORMAL | CORAY_PLANE_ALBEDO | CORAY_PLANE_PRIMITIVE_ID;
  CHECK_OK(coray_framebuffer_create(f->device, 70, 3, aovs, &fb));
  uint32_t w = 0, h = 0, got_aovs = 0;
  CHECK_OK(coray_framebuffer_get_size(fb, &w, &h, &got_aovs));
  assert_int_equal(w, 70);
  assert_int_equal(h, 3);
  assert_int_equal(got_aovs, aovs);
  CHECK_OK(coray_framebuffer_get_size(fb, nullptr, nullptr, nullptr));
  struct {
    CorayFramebufferPlane plane;
    size_t bytes_per_pixel;
  } planes[] = {{CORAY_PLANE_RGBA, 16}, {CORAY_PLANE_DEPTH, 4}, {CORAY_PLANE_NORMAL, 12},
                {CORAY_PLANE_ALBEDO, 12}, {CORAY_PLANE_PRIMITIVE_ID, 4}};
  for (auto& p : planes) {
    void* data = nullptr;
    size_t stride = 0;
    CHECK_OK(coray_framebuffer_map(fb, p.plane, &data, &stride));
    assert_non_null(data);
    assert_true(stride >= 70 * p.bytes_per_pixel);
    assert_int_equal(stride % 64, 0);
    assert_int_equal(reinterpret_cast<uintptr_t>(data) % 64, 0);
  }
  // Fresh planes are cleared: depth +inf, primitive id none.
  void* depth = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_DEPTH, &depth, &stride));
  assert_true(std::isinf(static_cast<float*>(depth)[5]));
  void* ids = nullptr;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_PRIMITIVE_ID, &ids, &stride));
  assert_int_equal(static_cast<uint32_t*>(ids)[69], CORAY_INVALID_ID);
  CHECK_OK(coray_release(fb));
}

static void create_and_map_errors(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  check_handle_errors(f->device, "device", "CorayDevice",
                      [&](void* h) { return coray_framebuffer_create(static_cast<CorayDevice>(h), 4, 4, 0, &fb); });
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_create(f->device, 0, 4, 0, &fb));
  CHECK_MESSAGE("width = 0 is outside 1..65536");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_create(f->device, 4, 65537, 0, &fb));
  CHECK_MESSAGE("height = 65537 is outside 1..65536");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_create(f->device, 4, 4, 0x30, &fb));
  CHECK_MESSAGE("aovs = 0x30 has unknown bits 0x30");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_create(f->device, 4, 4, 0, nullptr));
  CHECK_MESSAGE("out_framebuffer is NULL");
  assert_null(fb);
  CHECK_OK(coray_framebuffer_create(f->device, 4, 4, CORAY_PLANE_DEPTH, &fb));
  void* data = nullptr;
  size_t stride = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_map(fb, CORAY_PLANE_NORMAL, &data, &stride));
  CHECK_MESSAGE("plane = 2: the framebuffer has no normal plane");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_framebuffer_map(fb, static_cast<CorayFramebufferPlane>(3), &data, &stride));
  CHECK_MESSAGE("plane = 3 is not a CorayFramebufferPlane");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_map(fb, CORAY_PLANE_RGBA, nullptr, &stride));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, nullptr));
  assert_null(data);
  check_handle_errors(f->device, "framebuffer", "CorayFramebuffer", [&](void* h) {
    return coray_framebuffer_map(static_cast<CorayFramebuffer>(h), CORAY_PLANE_RGBA, &data, &stride);
  });
  check_handle_errors(f->device, "framebuffer", "CorayFramebuffer", [&](void* h) {
    return coray_framebuffer_get_size(static_cast<CorayFramebuffer>(h), nullptr, nullptr, nullptr);
  });
  CHECK_OK(coray_release(fb));
}

static void tonemap_desc_defaults_and_older_struct(void** state) {
  CorayTonemapDesc d{};
  std::memset(&d, 0xCD, sizeof d);
  coray_tonemap_desc_init(&d);
  assert_int_equal(d.struct_size, sizeof(CorayTonemapDesc));
  assert_int_equal(d.op, CORAY_TONEMAP_REINHARD);
  assert_float_equal(d.key, 0.18f, 0.0f);
  assert_float_equal(d.white, 0.0f, 0.0f);
  assert_float_equal(d.log_average, 0.0f, 0.0f);
  assert_float_equal(d.exposure_ev, 0.0f, 0.0f);
  assert_int_equal(d.encoding, CORAY_ENCODING_SRGB);
  assert_float_equal(d.gamma, 2.2f, 0.0f);
  assert_int_equal(d.dither, 0);
  coray_tonemap_desc_init(nullptr);

  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 4, 2, 0, &fb));
  fill_rgba(fb, 0.5f);
  // Only op and key given (struct ends before white): exposure, sRGB, no dither.
  const uint32_t old_size = offsetof(CorayTonemapDesc, white);
  std::vector<unsigned char> storage(old_size);  // exactly: a read past it is an ASan error
  CorayTonemapDesc old{};
  coray_tonemap_desc_init(&old);
  old.op = CORAY_TONEMAP_EXPOSURE;
  old.struct_size = old_size;
  std::memcpy(storage.data(), &old, old_size);
  uint8_t out[4 * 2 * 4];
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, reinterpret_cast<CorayTonemapDesc*>(storage.data()), out, 0));
  // 0.5 linear -> sRGB 0.7354 -> 188.
  assert_int_equal(out[0], 188);
  assert_int_equal(out[3], 255);
  CHECK_OK(coray_release(fb));
}

static void tonemap_into_the_callers_buffer(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 3, 2, 0, &fb));
  fill_rgba(fb, 0.25f);
  CorayTonemapDesc d{};
  coray_tonemap_desc_init(&d);
  d.op = CORAY_TONEMAP_CLAMP;
  d.encoding = CORAY_ENCODING_LINEAR;
  std::vector<uint8_t> out(2 * 20, 7);  // a row stride of 20 bytes: 8 bytes padding
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, &d, out.data(), 20));
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) {
      assert_int_equal(out[y * 20 + x * 4 + 0], 64);  // 0.25 * 255 rounded
      assert_int_equal(out[y * 20 + x * 4 + 3], 255);
    }
    for (int i = 12; i < 20; ++i) assert_int_equal(out[y * 20 + i], 7);  // padding untouched
  }
  d.exposure_ev = 1;
  d.op = CORAY_TONEMAP_EXPOSURE;
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, &d, out.data(), 0));
  assert_int_equal(out[0], 128);  // 0.5 * 255 rounded
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, nullptr, out.data(), 0));  // defaults: Reinhard, sRGB
  CHECK_OK(coray_release(fb));
}

static void tonemap_errors(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 3, 2, 0, &fb));
  uint8_t out[3 * 2 * 4];
  CorayTonemapDesc d{};
  coray_tonemap_desc_init(&d);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_tonemap_rgba8(fb, &d, nullptr, 0));
  CHECK_MESSAGE("dst is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_tonemap_rgba8(fb, &d, out, 11));
  CHECK_MESSAGE("dst_row_stride_bytes = 11 is below 4 * width = 12");
  struct Case {
    void (*change)(CorayTonemapDesc&);
    const char* message;
  } cases[] = {
      {[](CorayTonemapDesc& t) { t.op = static_cast<CorayTonemapOperator>(3); }, "op = 3 is not a CorayTonemapOperator"},
      {[](CorayTonemapDesc& t) { t.encoding = static_cast<CorayOutputEncoding>(9); }, "encoding = 9"},
      {[](CorayTonemapDesc& t) { t.key = 0; }, "key = 0 must be finite and > 0"},
      {[](CorayTonemapDesc& t) { t.white = NAN; }, "white = nan"},
      {[](CorayTonemapDesc& t) { t.log_average = INFINITY; }, "log_average = inf"},
      {[](CorayTonemapDesc& t) { t.exposure_ev = NAN; }, "exposure_ev = nan"},
      {[](CorayTonemapDesc& t) { t.gamma = -2; }, "gamma = -2 must be finite and > 0"},
      {[](CorayTonemapDesc& t) { t.dither = 3; }, "dither = 3: must be 0 or 1"},
      {[](CorayTonemapDesc& t) { t.struct_size = 2; }, "desc->struct_size = 2 is too small"},
  };
  for (const Case& c : cases) {
    coray_tonemap_desc_init(&d);
    c.change(d);
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_tonemap_rgba8(fb, &d, out, 0));
    CHECK_MESSAGE(c.message);
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_write_png(fb, test_file("never.png").c_str(), &d));
    CHECK_MESSAGE(c.message);
  }
  check_handle_errors(f->device, "framebuffer", "CorayFramebuffer", [&](void* h) {
    return coray_framebuffer_tonemap_rgba8(static_cast<CorayFramebuffer>(h), nullptr, out, 0);
  });
  CHECK_OK(coray_release(fb));
}

static void exr_and_png_files(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 5, 4, CORAY_PLANE_DEPTH | CORAY_PLANE_ALBEDO, &fb));
  fill_rgba(fb, 2.0f, 0.5f);  // cd/m^2 above 1: the EXR keeps them
  const std::string exr = test_file("framebuffer_test.exr");
  CHECK_OK(coray_framebuffer_write_exr(fb, exr.c_str(), CORAY_EXR_FLOAT));
  coray::ExrRgbaImage back = coray::read_exr_rgba(exr);
  assert_int_equal(back.width, 5);
  assert_int_equal(back.height, 4);
  assert_float_equal(back.rgba[(3 * 5 + 4) * 4 + 0], 2.0f + 0.5f * 4, 0.0f);  // x = 4, y = 3, R
  assert_float_equal(back.rgba[(3 * 5 + 4) * 4 + 1], 2.0f + 0.5f * 3, 0.0f);
  std::vector<std::string> channels = coray::read_exr_channel_names(exr);
  assert_int_equal(channels.size(), 4);  // no AOVs without CORAY_EXR_AOVS
  CHECK_OK(coray_framebuffer_write_exr(fb, exr.c_str(), CORAY_EXR_HALF | CORAY_EXR_AOVS));
  channels = coray::read_exr_channel_names(exr);
  assert_int_equal(channels.size(), 4 + 1 + 3);  // RGBA, depth.Z, albedo.RGB
  back = coray::read_exr_rgba(exr);
  assert_float_equal(back.rgba[0], 2.0f, 1e-3f);  // half

  const std::string png = test_file("framebuffer_test.png");
  CorayTonemapDesc d{};
  coray_tonemap_desc_init(&d);
  d.op = CORAY_TONEMAP_EXPOSURE;
  d.exposure_ev = -3;
  CHECK_OK(coray_framebuffer_write_png(fb, png.c_str(), &d));
  std::vector<uint8_t> expected(5 * 4 * 4);
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, &d, expected.data(), 0));
  coray::ImageRGBA image = coray::read_image(png);
  assert_int_equal(image.width, 5);
  assert_int_equal(image.height, 4);
  for (std::size_t i = 0; i < expected.size(); ++i)
    assert_float_equal(image.rgba[i] * 255.0f, float(expected[i]), 1e-3f);
  CHECK_OK(coray_framebuffer_write_png(fb, png.c_str(), nullptr));  // default tone mapping
  CHECK_OK(coray_release(fb));
}

static void file_errors(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 2, 2, 0, &fb));
  const std::string bad = test_file("no_such_folder/out");
  CHECK_STATUS(CORAY_ERROR_IO, coray_framebuffer_write_exr(fb, (bad + ".exr").c_str(), 0));
  CHECK_MESSAGE(bad.c_str());
  CHECK_STATUS(CORAY_ERROR_IO, coray_framebuffer_write_png(fb, (bad + ".png").c_str(), nullptr));
  CHECK_MESSAGE(bad.c_str());
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_write_exr(fb, nullptr, 0));
  CHECK_MESSAGE("path is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_write_png(fb, nullptr, nullptr));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_framebuffer_write_exr(fb, test_file("x.exr").c_str(), 4));
  CHECK_MESSAGE("flags = 0x4 has unknown bits 0x4");
  check_handle_errors(f->device, "framebuffer", "CorayFramebuffer", [&](void* h) {
    return coray_framebuffer_write_exr(static_cast<CorayFramebuffer>(h), test_file("x.exr").c_str(), 0);
  });
  check_handle_errors(f->device, "framebuffer", "CorayFramebuffer", [&](void* h) {
    return coray_framebuffer_write_png(static_cast<CorayFramebuffer>(h), test_file("x.png").c_str(), nullptr);
  });
  CHECK_OK(coray_release(fb));
}

static void readers_are_refused_while_a_render_holds_it(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 2, 2, 0, &fb));
  auto& object = static_cast<coray::FramebufferObject&>(*coray::handle_lookup(fb));
  uint8_t out[16];
  {
    coray::FramebufferObject::Writer render(object);  // what coray_render holds
    CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_framebuffer_tonemap_rgba8(fb, nullptr, out, 0));
    CHECK_MESSAGE("being rendered into by another thread");
    CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_framebuffer_write_exr(fb, test_file("busy.exr").c_str(), 0));
    void* data;
    size_t stride;
    CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));  // pointers only
  }
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, nullptr, out, 0));
  CHECK_OK(coray_release(fb));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(create_size_and_planes, setup, teardown),
      cmocka_unit_test_setup_teardown(create_and_map_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(tonemap_desc_defaults_and_older_struct, setup, teardown),
      cmocka_unit_test_setup_teardown(tonemap_into_the_callers_buffer, setup, teardown),
      cmocka_unit_test_setup_teardown(tonemap_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(exr_and_png_files, setup, teardown),
      cmocka_unit_test_setup_teardown(file_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(readers_are_refused_while_a_render_holds_it, setup, teardown),
  };
  return cmocka_run_group_tests_name("CorayFramebuffer", tests, nullptr, nullptr);
}
