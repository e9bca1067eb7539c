// MERL fit tables (CSV, the SGD and ABC forms), through a scene file's
// {"merl_fit": CSV, "name": ...} BRDF: the input is the CSV.
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  coray_fuzz::write_input("fits.csv", data, size);
  static const char kScene[] =
      R"({"materials": [{"name": "m", "type": "tabulated", "brdf": {"merl_fit": "fits.csv", "name": "blue-metallic-paint"}}],
          "meshes": [{"name": "b", "material": "m", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]})";
  static const std::string scene =
      coray_fuzz::write_input("merl_scene.json", reinterpret_cast<const uint8_t*>(kScene), sizeof kScene - 1);
  coray_fuzz::load_scene(scene);
  return 0;
}
