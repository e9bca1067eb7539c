// Image files as textures: coray_texture_create_from_file (PNG, JPEG, Radiance HDR,
// OpenEXR, recognised from the bytes), in both encodings.
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = coray_fuzz::write_input("texture.img", data, size);
  CorayTexture texture = nullptr;
  const CorayTextureEncoding encoding = size % 2 ? CORAY_TEXTURE_SRGB : CORAY_TEXTURE_LINEAR;
  const CorayStatus status = coray_texture_create_from_file(coray_fuzz::device(), path.c_str(), encoding, &texture);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) coray_release(texture);
  return 0;
}
