// CorayDevice: the kernel table of its ISA (chosen once, at creation), worker threads, the error
// callback, and the counter that gives geometries their ids.
#pragma once
#include <atomic>
#include <memory>
#include <mutex>

#include <tbb/task_arena.h>

#include "render/isa_kernels.h"
#include "capi/device_config.h"
#include "capi/handles.h"

namespace coray {

class Device final : public Object {
 public:
  static constexpr ObjectType kType = ObjectType::kDevice;

  // kernels: the table of the device's ISA (isa_kernels(isa), non-null).
  Device(const DeviceConfig& config, const IsaKernels* kernels, int threads);

  CorayIsa isa() const { return kernels_->isa; }
  // The one kernel table every call on this device's objects runs.
  const IsaKernels& kernels() const { return *kernels_; }
  int threads() const { return threads_; }
  int verbose() const { return verbose_; }
  // The limits on what files may make the library read (config string, coray.h "Limits").
  const ReadLimits& read_limits() const { return read_limits_; }
  // Builds run inside this arena, so they use at most threads() workers.
  tbb::task_arena& arena() { return arena_; }

  uint32_t next_geometry_id() { return next_geometry_id_.fetch_add(1, std::memory_order_relaxed); }

  void set_error_callback(CorayErrorCallback callback, void* user_data);
  void report_error(CorayStatus status, const char* message);

 private:
  const IsaKernels* kernels_;
  int threads_;
  int verbose_;
  ReadLimits read_limits_;
  tbb::task_arena arena_;
  std::atomic<uint32_t> next_geometry_id_{0};
  std::mutex callback_mutex_;
  CorayErrorCallback callback_ = nullptr;
  void* callback_user_data_ = nullptr;
};

// Base for every object made from a device: keeps the device alive.
class DeviceChild : public Object {
 public:
  DeviceChild(ObjectType type, std::shared_ptr<Device> device)
      : Object(type), device_(std::move(device)) {}
  Device& device() const { return *device_; }

 private:
  std::shared_ptr<Device> device_;
};

}  // namespace coray
