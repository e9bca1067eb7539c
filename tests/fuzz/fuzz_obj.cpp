// coray_scene_load on an OBJ file and its MTL: the input is the OBJ text, then (after
// a line "#MTL") the text of "m.mtl", which the OBJ may name with "mtllib m.mtl".
#include <cstring>
#include <string_view>

#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n#MTL\n");
  const std::size_t obj_size = split == std::string_view::npos ? size : split + 1;
  const std::size_t mtl_at = split == std::string_view::npos ? size : split + 6;
  coray_fuzz::write_input("m.mtl", data + mtl_at, size - mtl_at);
  coray_fuzz::load_scene(coray_fuzz::write_input("scene.obj", data, obj_size));
  return 0;
}
