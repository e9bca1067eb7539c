#include "capi/device.h"

#include <cstdio>
#include <thread>

#include "capi/api_call.h"
#include "simd/cpu_isa.h"

namespace coray {

Device::Device(const DeviceConfig& config, const IsaKernels* kernels, int threads)
    : Object(kType), kernels_(kernels), threads_(threads), verbose_(config.verbose), read_limits_(config.limits),
      arena_(threads) {}

void Device::set_error_callback(CorayErrorCallback callback, void* user_data) {
  std::lock_guard<std::mutex> lock(callback_mutex_);
  callback_ = callback;
  callback_user_data_ = user_data;
}

void Device::report_error(CorayStatus status, const char* message) {
  CorayErrorCallback callback;
  void* user_data;
  {
    std::lock_guard<std::mutex> lock(callback_mutex_);
    callback = callback_;
    user_data = callback_user_data_;
  }
  // A call that fails inside the callback is not reported to the callback again (it
  // would recurse without end when the callback's own call always fails).
  static thread_local bool t_in_callback = false;
  if (callback && !t_in_callback) {
    t_in_callback = true;
    struct Reset {
      ~Reset() { t_in_callback = false; }
    } reset;
    callback(user_data, status, message);
  }
  if (verbose_ >= 1) std::fprintf(stderr, "coray: error: %s\n", message);
}

CorayStatus report_failure(CallContext& context, CorayStatus status, const std::string& message) noexcept {
  try {
    std::string text = std::string(context.function) + ": " + message;
    set_last_error(text);
    if (context.device) {
      context.device->report_error(status, text.c_str());
      // A failing coray call inside the callback set its own message: this call's
      // failure is the one its caller reads.
      set_last_error(text);
    }
  } catch (...) {
    // Out of memory while reporting: the status still gets through.
  }
  return status;
}

// The ISAs this CPU runs, as a list of names.
static std::string cpu_isa_list() {
  std::string s;
  for (CorayIsa isa : kAllIsas)
    if (cpu_runs(isa)) s += std::string(s.empty() ? "" : ", ") + isa_name(isa);
  return s;
}

}  // namespace coray

using namespace coray;

extern "C" CORAY_API CorayStatus coray_device_create(const char* config, CorayDevice* out_device) {
  return api_call("coray_device_create", [&](CallContext&) {
    require_pointer(out_device, "out_device");
    DeviceConfig parsed = parse_device_config(config);
    const CorayIsa isa = parsed.isa == CORAY_ISA_FORCE32 ? cpu_best_isa() : parsed.isa;
    const IsaKernels* kernels = isa_kernels(isa);
    if (!kernels)
      fail(CORAY_ERROR_UNSUPPORTED, "isa=%s: this CPU lacks %s (it has %s)", isa_name(isa),
           isa == CORAY_ISA_AVX512 ? "AVX-512 F/DQ/BW/VL/CD"
           : isa == CORAY_ISA_AVX2 ? "AVX2 with FMA, BMI1/2, LZCNT and F16C"
                                   : "SSE4.2 with POPCNT",
           cpu_isa_list().c_str());
    int threads = parsed.threads;
#ifdef CORAY_TSAN_BUILD
    // The ThreadSanitizer build (make tsan): oneTBB's own synchronisation is not
    // instrumented, so its worker threads would give false reports; the device's work
    // runs on the calling thread unless the config asks for more.
    if (threads <= 0) threads = 1;
#endif
    if (threads <= 0) threads = tbb::this_task_arena::max_concurrency();
    auto device = std::make_shared<Device>(parsed, kernels, threads);
    if (parsed.verbose >= 1)
      std::fprintf(stderr, "coray %s: isa=%s (%d lanes), threads=%d, cpu has %s\n", coray_version(),
                   isa_name(isa), kernels->native_width, threads, cpu_isa_list().c_str());
    *out_device = static_cast<CorayDevice>(handle_create(std::move(device)));
  });
}

extern "C" CORAY_API CorayStatus coray_device_set_error_callback(CorayDevice device,
                                                                 CorayErrorCallback callback,
                                                                 void* user_data) {
  return api_call("coray_device_set_error_callback", [&](CallContext& call) {
    call.get<Device>(device, "device").set_error_callback(callback, user_data);
  });
}

extern "C" CORAY_API CorayStatus coray_device_get_property(CorayDevice device,
                                                           CorayDeviceProperty property,
                                                           int64_t* out_value) {
  return api_call("coray_device_get_property", [&](CallContext& call) {
    Device& d = call.get<Device>(device, "device");
    require_pointer(out_value, "out_value");
    switch (property) {
      case CORAY_DEVICE_PROPERTY_VERSION_NUMBER: *out_value = coray_version_number(); break;
      case CORAY_DEVICE_PROPERTY_ISA: *out_value = d.isa(); break;
      case CORAY_DEVICE_PROPERTY_NATIVE_WIDTH: *out_value = d.kernels().native_width; break;
      case CORAY_DEVICE_PROPERTY_THREADS: *out_value = d.threads(); break;
      case CORAY_DEVICE_PROPERTY_CPU_ISAS: *out_value = cpu_isa_bits(); break;
      default: fail(CORAY_ERROR_INVALID_ARGUMENT, "property = %d is unknown", int(property));
    }
  });
}

extern "C" CORAY_API CorayStatus coray_retain(void* handle) {
  return api_call("coray_retain", [&](CallContext& call) {
    if (!handle) fail(CORAY_ERROR_INVALID_ARGUMENT, "handle is NULL");
    if (!handle_retain(handle))
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "handle = %p is not a live handle (already released, or never created by coray)", handle);
  });
}

extern "C" CORAY_API CorayStatus coray_release(void* handle) {
  return api_call("coray_release", [&](CallContext&) {
    if (!handle) return;
    std::shared_ptr<Object> dying;
    if (!handle_release(handle, &dying))
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "handle = %p is not a live handle (released twice, or never created by coray)", handle);
    // The caller's last reference to a device is gone: its callback's user_data may
    // be freed now, although the device lives on inside the objects made from it.
    if (dying && dying->type() == ObjectType::kDevice)
      static_cast<Device&>(*dying).set_error_callback(nullptr, nullptr);
  });
}
