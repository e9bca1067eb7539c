// CorayFramebuffer: a coray::Framebuffer and the lock that keeps a render and the
// readers of the planes (tone mapping, file writers) apart. A render holds it
// exclusively and the readers shared; whoever cannot get it is refused with
// CORAY_ERROR_INVALID_OPERATION instead of racing (map only hands out pointers and
// takes no lock: the caller is told not to read during a render).
#pragma once
#include <atomic>
#include <memory>
#include <shared_mutex>

#include "capi/device.h"
#include "image/tonemap.h"
#include "texture/framebuffer.h"

namespace coray {

class FramebufferObject final : public DeviceChild {
 public:
  static constexpr ObjectType kType = ObjectType::kFramebuffer;
  FramebufferObject(std::shared_ptr<Device> device, int width, int height, uint32_t aovs)
      : DeviceChild(kType, std::move(device)), framebuffer_(width, height, aovs) {}

  Framebuffer& framebuffer() { return framebuffer_; }

  // Tone mapping's reduced luminance copy, made by the last render while its tiles
  // were in cache (image/tonemap.h, LuminanceBlocks). begin_render() hands it to the
  // render (holding the Writer), end_render(true) declares it complete; tone mapping
  // (holding a Reader) reuses it through reusable_blocks(). Once the RGBA plane has
  // been mapped, the caller may change the pixels through the pointer at any time
  // after, so the copy is never trusted again for this framebuffer.
  LuminanceBlocks* begin_render() {
    blocks_complete_ = false;
    return &blocks_;
  }
  void end_render(bool complete) { blocks_complete_ = complete; }
  void rgba_mapped() { rgba_mapped_ = true; }
  const LuminanceBlocks* reusable_blocks() const {
    return blocks_complete_.load() && !rgba_mapped_.load() ? &blocks_ : nullptr;
  }

  // RAII access; the constructors throw ApiFailure(INVALID_OPERATION) when a render
  // (for Writer: a render or a reader) holds the framebuffer.
  class Writer {
   public:
    explicit Writer(FramebufferObject& object);
    ~Writer() { lock_.unlock(); }

   private:
    std::shared_mutex& lock_;
  };
  class Reader {
   public:
    explicit Reader(FramebufferObject& object);
    ~Reader() { lock_.unlock_shared(); }

   private:
    std::shared_mutex& lock_;
  };

 private:
  Framebuffer framebuffer_;
  std::shared_mutex lock_;
  LuminanceBlocks blocks_;
  std::atomic<bool> blocks_complete_{false};
  std::atomic<bool> rgba_mapped_{false};
};

}  // namespace coray
