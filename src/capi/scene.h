// CorayScene: attached instances and lights, flags, the top level's build quality,
// and the committed state that queries and renders read: the SceneAccel and, next to
// it, the RenderScene (the materials, textures and lights snapshot at that commit).
// Commit builds the new state aside, then refuses new readers, waits for the running
// ones (queries, and renders, which read for their whole duration) to finish and
// swaps both parts in at once; readers that arrive during the swap are refused
// (reported), so nothing ever races a commit.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <queue>
#include <vector>

#include "accel/scene_build.h"
#include "capi/instance.h"
#include "capi/light.h"
#include "render/render_scene.h"

namespace coray {

// Attachments by id: index = id, null = free; a new item takes the lowest free id.
template <class T>
class IdTable {
 public:
  uint32_t insert(std::shared_ptr<T> item, const char* what);  // throws OUT_OF_MEMORY when full
  void erase(uint32_t id, const char* argument);                 // throws INVALID_ARGUMENT naming it
  const std::shared_ptr<T>& at(uint32_t id, const char* argument) const;  // likewise, for an id not in use
  std::size_t size() const { return items_.size(); }
  const std::shared_ptr<T>& operator[](std::size_t id) const { return items_[id]; }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  std::vector<std::shared_ptr<T>> items_;
  std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<uint32_t>> free_;
};

class Scene final : public DeviceChild {
 public:
  static constexpr ObjectType kType = ObjectType::kScene;
  explicit Scene(std::shared_ptr<Device> device);
  ~Scene() override;

  void set_flags(uint32_t flags);
  void set_build_quality(BuildQuality quality) { build_quality_.store(quality); }
  BuildQuality build_quality() const { return build_quality_.load(); }
  uint32_t attach(std::shared_ptr<Instance> instance);
  void detach(uint32_t instance_id);
  uint32_t attach_light(std::shared_ptr<Light> light);  // throws if already attached
  void detach_light(uint32_t light_id);
  // The attached instance or light with this id; throw INVALID_ARGUMENT naming an id
  // not in use.
  std::shared_ptr<Instance> instance(uint32_t instance_id) const { return attachments_.at(instance_id, "instance_id"); }
  std::shared_ptr<Light> light(uint32_t light_id) const { return lights_.at(light_id, "light_id"); }
  // The environment the next commit uses (null: none). Built (validated, its sampling
  // tables computed) by the caller, so a commit only copies the pointer.
  void set_environment(std::shared_ptr<const EnvironmentLight> environment) { environment_ = std::move(environment); }
  void commit();  // throws ApiFailure; keeps the previous state on failure
  void fill_info(CoraySceneInfo& info) const;

  // RAII read access for queries: throws ApiFailure(INVALID_OPERATION) before the
  // first commit or while a commit swaps its state in.
  class Reader {
   public:
    explicit Reader(Scene& scene);
    ~Reader();
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    const SceneAccel& accel() const { return *accel_; }
    const RenderScene& render_scene() const { return *render_; }

   private:
    Scene& scene_;
    const SceneAccel* accel_;
    const RenderScene* render_;
  };

  // Marks the scene as being rendered by the calling thread (coray_render holds it
  // with its Reader): a commit of the scene from that thread, i.e. from the progress
  // callback, would wait for its own render to end, so commit() refuses it.
  class RenderingOnThisThread {
   public:
    explicit RenderingOnThisThread(const Scene& scene);
    ~RenderingOnThisThread();
    RenderingOnThisThread(const RenderingOnThisThread&) = delete;
    RenderingOnThisThread& operator=(const RenderingOnThisThread&) = delete;
  };

 private:
  static constexpr int32_t kCommitting = 1 << 30;

  uint32_t flags_ = 0;
  std::atomic<BuildQuality> build_quality_{BuildQuality::kMedium};  // of the next commit's top level
  // The RenderScene of the given inputs (accel still null), and each instance's
  // transparency (its geometry's flag, or its effective material's opacity).
  std::unique_ptr<RenderScene> snapshot_shading(std::vector<InstanceInput>& inputs,
                                                const std::vector<std::shared_ptr<Instance>>& instances) const;

  IdTable<Instance> attachments_;  // by instance id
  IdTable<Light> lights_;          // by light id
  std::shared_ptr<const EnvironmentLight> environment_;
  std::atomic<bool> commit_running_{false};  // a commit() is running (building or swapping)
  std::atomic<int32_t> access_{0};  // number of running readers, plus kCommitting
  // Swapped together while kCommitting is set; render_->accel points at committed_.
  std::unique_ptr<const SceneAccel> committed_;
  std::unique_ptr<const RenderScene> render_;
  uint32_t committed_flags_ = 0;
  BuildQuality committed_top_quality_ = BuildQuality::kLow;  // of committed_'s top-level tree
  uint64_t commit_count_ = 0;
  double top_build_seconds_ = 0.0;
  uint64_t committed_triangles_ = 0;
};

}  // namespace coray
