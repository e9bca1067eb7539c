// coray_scene_load on a binary glTF file (.glb).
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  coray_fuzz::load_scene(coray_fuzz::write_input("scene.glb", data, size));
  return 0;
}
