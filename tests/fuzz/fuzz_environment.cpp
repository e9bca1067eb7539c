// Image files as an HDR environment: coray_texture_create_from_file, then
// coray_scene_set_environment (the importance-sampling tables) and a scene commit;
// and the same file named by a JSON scene's "environment".
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = coray_fuzz::write_input("environment.img", data, size);
  CorayTexture texture = nullptr;
  CorayStatus status = coray_texture_create_from_file(coray_fuzz::device(), path.c_str(), CORAY_TEXTURE_LINEAR, &texture);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) {
    CorayScene scene = nullptr;
    coray_fuzz::check_status(coray_scene_create(coray_fuzz::device(), &scene));
    coray_fuzz::check_status(coray_scene_set_environment(scene, texture, nullptr));
    coray_fuzz::check_status(coray_scene_commit(scene));
    coray_release(scene);
    coray_release(texture);
  }
  static const char kScene[] =
      R"({"environment": {"file": "environment.img"},
          "meshes": [{"name": "b", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]})";
  static const std::string scene_path =
      coray_fuzz::write_input("environment_scene.json", reinterpret_cast<const uint8_t*>(kScene), sizeof kScene - 1);
  coray_fuzz::load_scene(scene_path);
  return 0;
}
