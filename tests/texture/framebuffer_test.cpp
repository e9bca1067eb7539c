// Framebuffer: sizes, alignment of every row of every plane, clear values, tiles.

#include <cmath>
#include <stdexcept>
#include <vector>

#include "texture/framebuffer.h"

// CMocka last: its macros (fail, ...) clash with standard headers.
#include "test_util.h"

using namespace coray;

static bool aligned64(const void* p) { return (reinterpret_cast<uintptr_t>(p) & 63u) == 0; }

static void framebuffer_rows_are_aligned(void**) {
  for (int w : {1, 3, 15, 16, 17, 100}) {
    Framebuffer fb(w, 5, kAovAll);
    assert_int_equal(fb.width(), w);
    assert_int_equal(fb.height(), 5);
    assert_true(fb.rgba_stride() >= std::size_t(4 * w));
    assert_true(fb.depth_stride() >= std::size_t(w));
    assert_true(fb.normal_stride() >= std::size_t(3 * w));
    for (int y = 0; y < 5; ++y) {
      assert_true(aligned64(fb.rgba_row(y)));
      assert_true(aligned64(fb.depth() + y * fb.depth_stride()));
      assert_true(aligned64(fb.normal() + y * fb.normal_stride()));
      assert_true(aligned64(fb.albedo() + y * fb.albedo_stride()));
      assert_true(aligned64(fb.primitive_id() + y * fb.primitive_id_stride()));
    }
  }
}

static void framebuffer_aovs_optional(void**) {
  Framebuffer fb(8, 8);
  assert_null(fb.depth());
  assert_null(fb.normal());
  assert_null(fb.albedo());
  assert_null(fb.primitive_id());
  assert_false(fb.has(kAovDepth));
  Framebuffer fb2(8, 8, kAovDepth | kAovPrimitiveId);
  assert_non_null(fb2.depth());
  assert_null(fb2.normal());
  assert_non_null(fb2.primitive_id());
  assert_true(fb2.has(kAovPrimitiveId));
}

static void framebuffer_clear_values(void**) {
  Framebuffer fb(7, 3, kAovAll);
  fb.pixel(2, 1)[0] = 5.0f;
  fb.depth()[0] = 1.0f;
  fb.primitive_id()[fb.primitive_id_stride() + 6] = 3;
  fb.clear();
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) {
      for (int c = 0; c < 4; ++c) assert_true(fb.pixel(x, y)[c] == 0.0f);
      assert_true(std::isinf(fb.depth()[y * fb.depth_stride() + x]));
      for (int c = 0; c < 3; ++c) {
        assert_true(fb.normal()[y * fb.normal_stride() + 3 * x + c] == 0.0f);
        assert_true(fb.albedo()[y * fb.albedo_stride() + 3 * x + c] == 0.0f);
      }
      assert_true(fb.primitive_id()[y * fb.primitive_id_stride() + x] == Framebuffer::kInvalidPrimitiveId);
    }
}

static void framebuffer_tiles_cover_image_once(void**) {
  Framebuffer fb(130, 65);
  assert_int_equal(fb.tile_count_x(), 3);
  assert_int_equal(fb.tile_count_y(), 2);
  assert_int_equal(fb.tile_count(), 6);
  std::vector<int> hits(130 * 65, 0);
  for (int i = 0; i < fb.tile_count(); ++i) {
    const TileRect r = fb.tile(i);
    assert_true(r.width() >= 1 && r.width() <= 64 && r.height() >= 1 && r.height() <= 64);
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) hits[y * 130 + x]++;
  }
  for (int h : hits) assert_int_equal(h, 1);
  const TileRect last = fb.tile(5);
  assert_int_equal(last.x0, 128);
  assert_int_equal(last.x1, 130);
  assert_int_equal(last.y0, 64);
  assert_int_equal(last.y1, 65);
  bool threw = false;
  try {
    fb.tile(6);
  } catch (const std::out_of_range&) {
    threw = true;
  }
  assert_true(threw);
}

static void framebuffer_rejects_empty_size(void**) {
  bool threw = false;
  try {
    Framebuffer fb(0, 4);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
}

static void framebuffer_moves(void**) {
  Framebuffer a(4, 4, kAovDepth);
  a.pixel(1, 1)[2] = 7.0f;
  Framebuffer b(std::move(a));
  assert_true(b.pixel(1, 1)[2] == 7.0f);
  assert_non_null(b.depth());
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(framebuffer_rows_are_aligned),     cmocka_unit_test(framebuffer_aovs_optional),
      cmocka_unit_test(framebuffer_clear_values),         cmocka_unit_test(framebuffer_tiles_cover_image_once),
      cmocka_unit_test(framebuffer_rejects_empty_size),   cmocka_unit_test(framebuffer_moves),
  };
  return cmocka_run_group_tests_name("Framebuffer", tests, nullptr, nullptr);
}
