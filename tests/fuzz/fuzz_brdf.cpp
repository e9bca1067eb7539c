// BRDF tables: coray's binary and text formats and Mitsuba's .pbsdf (recognised from
// the bytes) through coray_material_create_from_brdf_data and, as a file,
// coray_material_create_from_brdf.
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  CorayMaterial material = nullptr;
  CorayStatus status = coray_material_create_from_brdf_data(coray_fuzz::device(), data, size, "fuzz.brdf", nullptr,
                                                            &material);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) coray_release(material);
  material = nullptr;
  const std::string path = coray_fuzz::write_input("table.brdf", data, size);
  status = coray_material_create_from_brdf(coray_fuzz::device(), path.c_str(), nullptr, &material);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) coray_release(material);
  return 0;
}
