// IES LM-63 photometric files: coray_light_create_from_ies_data, and the same bytes as a
// file through coray_light_create_from_ies (TILT=<file> is read beside it).
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  CorayLight light = nullptr;
  CorayStatus status = coray_light_create_from_ies_data(coray_fuzz::device(), data, size, "fuzz.ies", nullptr, &light);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) coray_release(light);
  light = nullptr;
  const std::string path = coray_fuzz::write_input("light.ies", data, size);
  status = coray_light_create_from_ies(coray_fuzz::device(), path.c_str(), nullptr, &light);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) coray_release(light);
  return 0;
}
