// coray_scene_load on a JSON scene file (docs/scene_format.md).
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  coray_fuzz::load_scene(coray_fuzz::write_input("scene.json", data, size));
  return 0;
}
