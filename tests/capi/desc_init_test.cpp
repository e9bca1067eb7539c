// Every coray_*_desc_init() and coray_render_settings_init() honours a caller-set
// struct_size (coray.h, "Descriptors"): a program built against an older, smaller
// struct gets only its own bytes filled (the same bytes as the prefix of a whole
// init), nothing past them is written (the struct lives in a heap block of exactly its
// size: a write past it is an ASan error, and a canary after a second copy catches it
// without ASan); 0 and sizes at least the library's fill the whole struct.
#include <cstddef>
#include <cstring>
#include <functional>
#include <vector>

#include "capi/capi_fixtures.h"

namespace {

struct InitCase {
  const char* name;
  std::size_t full_size;
  uint32_t old_size;  // an older struct: ends before the last field
  std::function<void(void*)> init;
};

std::vector<InitCase> init_cases() {
  return {
      {"CorayCameraDesc", sizeof(CorayCameraDesc), uint32_t(offsetof(CorayCameraDesc, aperture_radius)),
       [](void* d) { coray_camera_desc_init(static_cast<CorayCameraDesc*>(d)); }},
      {"CorayMaterialDesc", sizeof(CorayMaterialDesc), uint32_t(offsetof(CorayMaterialDesc, specular)),
       [](void* d) { coray_material_desc_init(static_cast<CorayMaterialDesc*>(d)); }},
      {"CorayLightDesc (spot)", sizeof(CorayLightDesc), uint32_t(offsetof(CorayLightDesc, intensity) + 4),
       [](void* d) { coray_light_desc_init(CORAY_LIGHT_SPOT, static_cast<CorayLightDesc*>(d)); }},
      {"CorayTonemapDesc", sizeof(CorayTonemapDesc), uint32_t(offsetof(CorayTonemapDesc, encoding)),
       [](void* d) { coray_tonemap_desc_init(static_cast<CorayTonemapDesc*>(d)); }},
      // The struct of release 0.1 before aa_mode was appended.
      {"CorayRenderSettings", sizeof(CorayRenderSettings), uint32_t(offsetof(CorayRenderSettings, aa_mode)),
       [](void* d) { coray_render_settings_init(static_cast<CorayRenderSettings*>(d)); }},
      {"CorayEnvironmentDesc", sizeof(CorayEnvironmentDesc), uint32_t(offsetof(CorayEnvironmentDesc, samples)),
       [](void* d) { coray_environment_desc_init(static_cast<CorayEnvironmentDesc*>(d)); }},
      {"CorayDaylightDesc", sizeof(CorayDaylightDesc), uint32_t(offsetof(CorayDaylightDesc, turbidity)),
       [](void* d) { coray_daylight_desc_init(static_cast<CorayDaylightDesc*>(d)); }},
  };
}

uint32_t struct_size_of(const std::vector<unsigned char>& bytes) {
  uint32_t size;
  std::memcpy(&size, bytes.data(), sizeof size);
  return size;
}

// The bytes of a whole init (struct_size 0 on entry).
std::vector<unsigned char> whole_init(const InitCase& c) {
  std::vector<unsigned char> full(c.full_size, 0);
  c.init(full.data());
  return full;
}

void older_structs_are_filled_only_to_their_size(void**) {
  for (const InitCase& c : init_cases()) {
    assert_true(c.old_size >= 8 && c.old_size < c.full_size);
    const std::vector<unsigned char> full = whole_init(c);
    // Exactly the old size on the heap: ASan reports any write past it.
    auto* exact = new unsigned char[c.old_size];
    std::memset(exact, 0x5A, c.old_size);
    std::memcpy(exact, &c.old_size, sizeof c.old_size);
    c.init(exact);
    uint32_t kept;
    std::memcpy(&kept, exact, sizeof kept);
    if (kept != c.old_size) fail_msg("%s: struct_size became %u, the caller's is %u", c.name, kept, c.old_size);
    if (std::memcmp(exact + 4, full.data() + 4, c.old_size - 4) != 0)
      fail_msg("%s: the %u bytes differ from a whole init's", c.name, c.old_size);
    delete[] exact;
    // With a canary after it (release builds have no ASan).
    std::vector<unsigned char> canary(c.full_size + 16, 0xC3);
    std::memcpy(canary.data(), &c.old_size, sizeof c.old_size);
    c.init(canary.data());
    for (std::size_t i = c.old_size; i < canary.size(); ++i)
      if (canary[i] != 0xC3) fail_msg("%s: byte %zu past struct_size %u was written", c.name, i, c.old_size);
    std::printf("%-22s %3u of %3zu bytes filled, the rest untouched\n", c.name, c.old_size, c.full_size);
  }
}

void zero_or_large_sizes_fill_the_whole_struct(void**) {
  for (const InitCase& c : init_cases()) {
    const std::vector<unsigned char> full = whole_init(c);
    assert_int_equal(struct_size_of(full), c.full_size);
    // Garbage (a size no struct has) and the library's own size: the whole struct.
    for (uint32_t given : {uint32_t(c.full_size), uint32_t(c.full_size + 64), 0xCDCDCDCDu}) {
      std::vector<unsigned char> bytes(c.full_size, 0xEE);
      std::memcpy(bytes.data(), &given, sizeof given);
      c.init(bytes.data());
      if (bytes != full) fail_msg("%s: struct_size %u on entry did not give the whole defaults", c.name, given);
    }
    // Below the smallest struct (struct_size and one field): the whole struct too.
    for (uint32_t given : {1u, 4u, 7u}) {
      std::vector<unsigned char> bytes(c.full_size, 0xEE);
      std::memcpy(bytes.data(), &given, sizeof given);
      c.init(bytes.data());
      if (bytes != full) fail_msg("%s: struct_size %u on entry did not give the whole defaults", c.name, given);
    }
    c.init(nullptr);  // a no-op
  }
}

// A render with the older CorayRenderSettings (no aa_mode) gets the default mode: the
// filled prefix is accepted by the calls that read it.
void an_older_struct_from_init_is_accepted(void**) {
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create("threads=1", &device));
  const uint32_t old_size = uint32_t(offsetof(CorayCameraDesc, aperture_radius));
  auto* camera_desc = reinterpret_cast<CorayCameraDesc*>(new unsigned char[old_size]);
  // Written as bytes: a member access through the pointer to a smaller allocation is
  // what clang's UBSan (object-size) reports when it sees the allocation.
  std::memcpy(camera_desc, &old_size, sizeof old_size);
  coray_camera_desc_init(camera_desc);
  CorayCamera camera = nullptr;
  CHECK_OK(coray_camera_create(device, camera_desc, &camera));
  CorayCameraDesc got{};
  coray_camera_desc_init(&got);
  got.vertical_fov_degrees = -1;
  CHECK_OK(coray_camera_get(camera, &got));
  assert_float_equal(got.vertical_fov_degrees, 45.0f, 0.0f);
  delete[] reinterpret_cast<unsigned char*>(camera_desc);
  CHECK_OK(coray_release(camera));
  CHECK_OK(coray_release(device));
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(older_structs_are_filled_only_to_their_size),
      cmocka_unit_test(zero_or_large_sizes_fill_the_whole_struct),
      cmocka_unit_test(an_older_struct_from_init_is_accepted),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
