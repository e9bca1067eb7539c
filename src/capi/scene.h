// CorayScene: attached instances, flags, and the committed SceneAccel that queries
// read. Commit builds the new state aside, then refuses new queries, waits for the
// running ones to finish and swaps the new state in; queries that arrive during the
// swap are refused (reported), so a query never races a commit.
#pragma once
#include <atomic>
#include <memory>
#include <vector>

#include "capi/instance.h"

namespace coray {

class Scene final : public DeviceChild {
 public:
  static constexpr ObjectType kType = ObjectType::kScene;
  explicit Scene(std::shared_ptr<Device> device);
  ~Scene() override;

  void set_flags(uint32_t flags);
  uint32_t attach(std::shared_ptr<Instance> instance);
  void detach(uint32_t instance_id);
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

   private:
    Scene& scene_;
    const SceneAccel* accel_;
  };

 private:
  static constexpr int32_t kCommitting = 1 << 30;

  uint32_t flags_ = 0;
  std::vector<std::shared_ptr<Instance>> attachments_;  // index = instance id; null = free
  std::atomic<int32_t> access_{0};  // number of running queries, plus kCommitting
  std::unique_ptr<const SceneAccel> committed_;
  uint32_t committed_flags_ = 0;
  uint64_t commit_count_ = 0;
  double top_build_seconds_ = 0.0;
  uint64_t committed_triangles_ = 0;
};

}  // namespace coray
