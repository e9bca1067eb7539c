// The device config string of coray_device_create.
#include <string>

#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string config(reinterpret_cast<const char*>(data), size);
  // Leave the thread count to the harness: a fuzzed "threads=4096" is legal but slow.
  for (std::size_t at = config.find("threads"); at != std::string::npos; at = config.find("threads", at + 1))
    config[at] = 'T';
  CorayDevice device = nullptr;
  const CorayStatus status = coray_device_create(config.c_str(), &device);
  coray_fuzz::check_status(status);
  if (status == CORAY_OK) coray_release(device);
  return 0;
}
