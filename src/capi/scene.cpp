#include "capi/scene.h"

#include <chrono>
#include <cstring>
#include <thread>

#include "accel/scene_build.h"
#include "capi/api_call.h"

namespace coray {

Scene::Scene(std::shared_ptr<Device> device) : DeviceChild(kType, std::move(device)) {}
Scene::~Scene() = default;

void Scene::set_flags(uint32_t flags) {
  const uint32_t known = CORAY_SCENE_ROBUST | CORAY_SCENE_DYNAMIC;
  if (flags & ~known)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "flags = 0x%x has unknown bits 0x%x", flags, flags & ~known);
  flags_ = flags;
}

uint32_t Scene::attach(std::shared_ptr<Instance> instance) {
  for (std::size_t i = 0; i < attachments_.size(); ++i) {
    if (!attachments_[i]) {
      attachments_[i] = std::move(instance);
      return uint32_t(i);
    }
  }
  if (attachments_.size() >= CORAY_INVALID_ID - 1)
    fail(CORAY_ERROR_OUT_OF_MEMORY, "scene has too many instances");
  attachments_.push_back(std::move(instance));
  return uint32_t(attachments_.size() - 1);
}

void Scene::detach(uint32_t instance_id) {
  if (instance_id >= attachments_.size() || !attachments_[instance_id])
    fail(CORAY_ERROR_INVALID_ARGUMENT, "instance_id = %u is not attached to this scene", instance_id);
  attachments_[instance_id].reset();
  while (!attachments_.empty() && !attachments_.back()) attachments_.pop_back();
}

void Scene::commit() {
  auto start = std::chrono::steady_clock::now();
  std::vector<InstanceInput> inputs;
  inputs.reserve(attachments_.size());
  uint64_t triangles = 0;
  for (std::size_t i = 0; i < attachments_.size(); ++i) {
    const auto& instance = attachments_[i];
    if (!instance) continue;
    const Geometry& geometry = *instance->geometry();
    InstanceInput input{};
    instance->get_transform(input.world_from_object);
    input.mesh = geometry.committed();
    if (!input.mesh)
      fail(CORAY_ERROR_INVALID_OPERATION,
           "instance %zu uses geometry %u, which has not been committed", i, geometry.id());
    input.instance_id = uint32_t(i);
    input.geometry_id = geometry.id();
    input.transparent = (geometry.flags() & CORAY_GEOMETRY_TRANSPARENT) != 0;
    triangles += input.mesh->triangle_count;
    inputs.push_back(std::move(input));
  }
  std::unique_ptr<SceneAccel> built;
  device().arena().execute([&] {
    built = build_scene_accel(inputs.data(), inputs.size(), (flags_ & CORAY_SCENE_ROBUST) != 0,
                              (flags_ & CORAY_SCENE_DYNAMIC) != 0);
  });
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Swap in: refuse new queries, wait for the running ones (they are short and never
  // wait on anything), swap, reopen. Queries arriving meanwhile are refused.
  int32_t before = access_.fetch_or(kCommitting, std::memory_order_acquire);
  if (before & kCommitting)
    fail(CORAY_ERROR_INVALID_OPERATION, "another thread is committing this scene; commits must be serialized");
  while ((access_.load(std::memory_order_acquire) & ~kCommitting) != 0) std::this_thread::yield();
  std::unique_ptr<const SceneAccel> previous = std::move(committed_);
  committed_ = std::move(built);
  access_.fetch_and(~kCommitting, std::memory_order_release);
  committed_flags_ = flags_;
  committed_triangles_ = triangles;
  top_build_seconds_ = seconds;
  ++commit_count_;
}

void Scene::fill_info(CoraySceneInfo& out) const {
  CoraySceneInfo info{};
  info.struct_size = out.struct_size;
  info.commit_count = commit_count_;
  info.flags = flags_;
  if (committed_) {
    info.committed = 1;
    info.instance_count = uint32_t(committed_->instances.size());
    info.triangle_count = committed_triangles_;
    for (int a = 0; a < 3; ++a) {
      info.bounds_lo[a] = committed_->bounds.lo[a];
      info.bounds_hi[a] = committed_->bounds.hi[a];
    }
    info.top_node_count = uint32_t(committed_->top.nodes.size());
    info.top_depth = committed_->top.depth;
    info.top_build_seconds = top_build_seconds_;
    info.flags = committed_flags_;
  }
  std::size_t n = out.struct_size < sizeof info ? out.struct_size : sizeof info;
  std::memcpy(&out, &info, n);
}

Scene::Reader::Reader(Scene& scene) : scene_(scene), accel_(nullptr) {
  int32_t previous = scene.access_.fetch_add(1, std::memory_order_acquire);
  if (previous & kCommitting) {
    scene.access_.fetch_sub(1, std::memory_order_release);
    fail(CORAY_ERROR_INVALID_OPERATION, "the scene is being committed by another thread");
  }
  accel_ = scene.committed_.get();
  if (!accel_) {
    scene.access_.fetch_sub(1, std::memory_order_release);
    fail(CORAY_ERROR_INVALID_OPERATION, "the scene has not been committed (call coray_scene_commit first)");
  }
}

Scene::Reader::~Reader() { scene_.access_.fetch_sub(1, std::memory_order_release); }

}  // namespace coray

using namespace coray;

extern "C" CORAY_API CorayStatus coray_scene_create(CorayDevice device, CorayScene* out_scene) {
  return api_call("coray_scene_create", [&](CallContext& call) {
    call.get<Device>(device, "device");
    require_pointer(out_scene, "out_scene");
    auto scene = std::make_shared<Scene>(call.get_shared<Device>(device, "device"));
    *out_scene = static_cast<CorayScene>(handle_create(std::move(scene)));
  });
}

extern "C" CORAY_API CorayStatus coray_scene_set_flags(CorayScene scene, uint32_t flags) {
  return api_call("coray_scene_set_flags",
                  [&](CallContext& call) { call.get<Scene>(scene, "scene").set_flags(flags); });
}

extern "C" CORAY_API CorayStatus coray_scene_attach_instance(CorayScene scene, CorayInstance instance,
                                                             uint32_t* out_instance_id) {
  return api_call("coray_scene_attach_instance", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    Instance& i = call.get<Instance>(instance, "instance");
    require_pointer(out_instance_id, "out_instance_id");
    if (&i.device() != &s.device())
      fail(CORAY_ERROR_INVALID_ARGUMENT, "instance belongs to another device than the scene");
    *out_instance_id = s.attach(call.get_shared<Instance>(instance, "instance"));
  });
}

extern "C" CORAY_API CorayStatus coray_scene_detach_instance(CorayScene scene, uint32_t instance_id) {
  return api_call("coray_scene_detach_instance",
                  [&](CallContext& call) { call.get<Scene>(scene, "scene").detach(instance_id); });
}

extern "C" CORAY_API CorayStatus coray_scene_commit(CorayScene scene) {
  return api_call("coray_scene_commit", [&](CallContext& call) { call.get<Scene>(scene, "scene").commit(); });
}

extern "C" CORAY_API CorayStatus coray_scene_get_info(CorayScene scene, CoraySceneInfo* info) {
  return api_call("coray_scene_get_info", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    require_pointer(info, "info");
    if (info->struct_size < 8)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "info->struct_size = %u is too small (set it to sizeof(CoraySceneInfo))",
           info->struct_size);
    s.fill_info(*info);
  });
}
