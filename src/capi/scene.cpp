#include "capi/scene.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>
#include <unordered_map>

#include "accel/scene_build.h"
#include "capi/api_call.h"
#include "capi/desc_convert.h"
#include "math/affine.h"

namespace coray {

Scene::Scene(std::shared_ptr<Device> device) : DeviceChild(kType, std::move(device)) {}
Scene::~Scene() = default;

void Scene::set_flags(uint32_t flags) {
  const uint32_t known = CORAY_SCENE_ROBUST | CORAY_SCENE_DYNAMIC | CORAY_SCENE_FAST_TRIANGLES;
  if (flags & ~known)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "flags = 0x%x has unknown bits 0x%x", flags, flags & ~known);
  if ((flags & CORAY_SCENE_ROBUST) && (flags & CORAY_SCENE_FAST_TRIANGLES))
    fail(CORAY_ERROR_INVALID_ARGUMENT,
         "flags = 0x%x asks for both CORAY_SCENE_ROBUST (the watertight test) and CORAY_SCENE_FAST_TRIANGLES "
         "(the projection test)",
         flags);
  flags_ = flags;
}

// The lowest free id: free ids wait in a min-heap (stale entries, ids reused or
// trimmed off the end since, are dropped when met), so attach and detach are
// O(log N) and attaching N instances is O(N log N), not O(N^2).
template <class T>
uint32_t IdTable<T>::insert(std::shared_ptr<T> item, const char* what) {
  while (!free_.empty()) {
    const uint32_t id = free_.top();
    free_.pop();
    if (id < items_.size() && !items_[id]) {
      items_[id] = std::move(item);
      return id;
    }
  }
  if (items_.size() >= CORAY_INVALID_ID - 1) fail(CORAY_ERROR_OUT_OF_MEMORY, "scene has too many %s", what);
  items_.push_back(std::move(item));
  return uint32_t(items_.size() - 1);
}

template <class T>
void IdTable<T>::erase(uint32_t id, const char* argument) {
  if (id >= items_.size() || !items_[id])
    fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %u is not attached to this scene", argument, id);
  items_[id].reset();
  free_.push(id);
  while (!items_.empty() && !items_.back()) items_.pop_back();
  if (items_.empty()) free_ = {};
}

template <class T>
const std::shared_ptr<T>& IdTable<T>::at(uint32_t id, const char* argument) const {
  if (id >= items_.size() || !items_[id])
    fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %u is not attached to this scene", argument, id);
  return items_[id];
}

template class IdTable<Instance>;
template class IdTable<Light>;

namespace {

// The scenes the calling thread is rendering (nested renders from progress callbacks
// make it a stack).
thread_local std::vector<const Scene*> t_rendering;

// Waits until no reader runs; renders may read for seconds, so stop spinning soon.
void wait_for_readers(const std::atomic<int32_t>& access, int32_t committing_bit) {
  for (int spins = 0; (access.load(std::memory_order_acquire) & ~committing_bit) != 0; ++spins) {
    if (spins < 1000) std::this_thread::yield();
    else std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

// An instance's world-space vertices stay within CORAY_MAX_COORDINATE and the cofactor
// matrix that carries its normals to world space stays finite in float, so that no hit
// on it has a non-finite point or normal (a geometry's vertices are bounded at its own
// commit, in object space; its placement is checked here). Throws INVALID_ARGUMENT
// naming the instance.
void check_world_placement(std::size_t instance_id, uint32_t geometry_id, const float m[12], const MeshAccel& mesh) {
  if (mesh.tree.empty()) return;
  const Box3& b = mesh.tree.bounds;
  for (int corner = 0; corner < 8; ++corner) {
    const double p[3] = {corner & 1 ? b.hi[0] : b.lo[0], corner & 2 ? b.hi[1] : b.lo[1], corner & 4 ? b.hi[2] : b.lo[2]};
    for (int r = 0; r < 3; ++r) {
      const double w = double(m[4 * r]) * p[0] + double(m[4 * r + 1]) * p[1] + double(m[4 * r + 2]) * p[2] + m[4 * r + 3];
      if (!(std::fabs(w) <= double(CORAY_MAX_COORDINATE)))
        fail(CORAY_ERROR_INVALID_ARGUMENT,
             "instance %zu (geometry %u): its transform puts the mesh's bounds at %c = %g, beyond "
             "CORAY_MAX_COORDINATE = 2^60 (%g)",
             instance_id, geometry_id, "xyz"[r], w, double(CORAY_MAX_COORDINATE));
    }
  }
  float normal_matrix[9];
  cofactor_matrix(m, normal_matrix);
  for (float c : normal_matrix)
    if (!std::isfinite(c))
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "instance %zu (geometry %u): its transform scales areas beyond float (a normal matrix entry overflows), "
           "so hit normals would be infinite",
           instance_id, geometry_id);
}

}  // namespace

uint32_t Scene::attach(std::shared_ptr<Instance> instance) { return attachments_.insert(std::move(instance), "instances"); }

void Scene::detach(uint32_t instance_id) { attachments_.erase(instance_id, "instance_id"); }

uint32_t Scene::attach_light(std::shared_ptr<Light> light) {
  for (std::size_t i = 0; i < lights_.size(); ++i)
    if (lights_[i] == light)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "light is already attached to this scene (light id %zu)", i);
  return lights_.insert(std::move(light), "lights");
}

void Scene::detach_light(uint32_t light_id) { lights_.erase(light_id, "light_id"); }

std::unique_ptr<RenderScene> Scene::snapshot_shading(std::vector<InstanceInput>& inputs,
                                                     const std::vector<std::shared_ptr<Instance>>& instances) const {
  auto render = std::make_unique<RenderScene>();
  render->materials.push_back(default_material());
  std::unordered_map<const Material*, uint32_t> material_index;
  std::unordered_map<const TextureResource*, int32_t> texture_index;
  render->instance_material.reserve(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    std::shared_ptr<Material> material = instances[i]->material();
    if (!material) material = instances[i]->geometry()->material();
    uint32_t index = 0;
    if (material) {
      auto found = material_index.find(material.get());
      if (found != material_index.end()) {
        index = found->second;
      } else {
        // Each material is copied once per commit, whatever the number of users.
        Material::Snapshot snap = material->snapshot();
        if (snap.texture) {
          std::shared_ptr<const TextureResource> resource = snap.texture->resource();
          auto [slot, added] = texture_index.emplace(resource.get(), int32_t(render->textures.size()));
          if (added) render->textures.push_back(std::move(resource));
          snap.params.diffuse_texture = slot->second;
        } else {
          snap.params.diffuse_texture = -1;
        }
        index = uint32_t(render->materials.size());
        render->materials.push_back(snap.params);
        material_index.emplace(material.get(), index);
      }
    }
    render->instance_material.push_back(index);
    inputs[i].transparent = inputs[i].transparent || material_is_transparent(render->materials[index]);
  }
  for (const auto& light : lights_)
    if (light) render->lights.push_back(light->get());
  render->environment = environment_;
  return render;
}

Scene::RenderingOnThisThread::RenderingOnThisThread(const Scene& scene) { t_rendering.push_back(&scene); }
Scene::RenderingOnThisThread::~RenderingOnThisThread() { t_rendering.pop_back(); }

void Scene::commit() {
  for (const Scene* rendering : t_rendering)
    if (rendering == this)
      fail(CORAY_ERROR_INVALID_OPERATION,
           "this thread is rendering the scene (a progress callback cannot commit it: the commit would wait for "
           "the render)");
  // One commit of a scene at a time (coray.h, "Threading"): a second thread that
  // starts one while another runs is refused at once rather than racing it.
  if (commit_running_.exchange(true, std::memory_order_acquire))
    fail(CORAY_ERROR_INVALID_OPERATION, "another thread is committing this scene; commits must be serialized");
  struct CommitRunning {
    std::atomic<bool>& flag;
    ~CommitRunning() { flag.store(false, std::memory_order_release); }
  } commit_running{commit_running_};
  auto start = std::chrono::steady_clock::now();
  std::vector<InstanceInput> inputs;
  std::vector<std::shared_ptr<Instance>> instances;  // parallel to inputs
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
    check_world_placement(i, geometry.id(), input.world_from_object, *input.mesh);
    input.instance_id = uint32_t(i);
    input.geometry_id = geometry.id();
    input.transparent = (geometry.flags() & CORAY_GEOMETRY_TRANSPARENT) != 0;
    triangles += input.mesh->triangle_count;
    inputs.push_back(std::move(input));
    instances.push_back(instance);
  }
  std::unique_ptr<RenderScene> render = snapshot_shading(inputs, instances);
  BspBuildSettings top;
  top.quality = (flags_ & CORAY_SCENE_DYNAMIC) ? BuildQuality::kLow : build_quality();  // coray.h, CORAY_SCENE_DYNAMIC
  std::unique_ptr<SceneAccel> built;
  device().arena().execute(
      [&] { built = build_scene_accel(inputs.data(), inputs.size(), (flags_ & CORAY_SCENE_FAST_TRIANGLES) == 0, top); });
  render->accel = built.get();  // SceneAccel::instances[i] is inputs[i]
  finalize_render_scene(*render);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Swap in: refuse new readers, wait for the running ones, swap, reopen. Readers
  // arriving meanwhile are refused.
  // (commit_running_ makes this thread the only one that sets kCommitting.)
  access_.fetch_or(kCommitting, std::memory_order_acquire);
  wait_for_readers(access_, kCommitting);
  std::unique_ptr<const SceneAccel> previous = std::move(committed_);
  std::unique_ptr<const RenderScene> previous_render = std::move(render_);
  committed_ = std::move(built);
  render_ = std::move(render);
  committed_flags_ = flags_;
  committed_top_quality_ = top.quality;
  committed_triangles_ = triangles;
  top_build_seconds_ = seconds;
  ++commit_count_;
  access_.fetch_and(~kCommitting, std::memory_order_release);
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
    info.top_build_quality = build_quality_to_c(committed_top_quality_);
  }
  std::size_t n = out.struct_size < sizeof info ? out.struct_size : sizeof info;
  std::memcpy(&out, &info, n);
}

Scene::Reader::Reader(Scene& scene) : scene_(scene), accel_(nullptr), render_(nullptr) {
  int32_t previous = scene.access_.fetch_add(1, std::memory_order_acquire);
  if (previous & kCommitting) {
    scene.access_.fetch_sub(1, std::memory_order_release);
    fail(CORAY_ERROR_INVALID_OPERATION, "the scene is being committed by another thread");
  }
  accel_ = scene.committed_.get();
  render_ = scene.render_.get();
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

extern "C" CORAY_API CorayStatus coray_scene_set_build_quality(CorayScene scene, CorayBuildQuality quality) {
  return api_call("coray_scene_set_build_quality", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    s.set_build_quality(build_quality_from_c(quality, "quality"));
  });
}

extern "C" CORAY_API CorayStatus coray_scene_get_build_quality(CorayScene scene, CorayBuildQuality* out_quality) {
  return api_call("coray_scene_get_build_quality", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    require_pointer(out_quality, "out_quality");
    *out_quality = build_quality_to_c(s.build_quality());
  });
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

extern "C" CORAY_API CorayStatus coray_scene_get_instance(CorayScene scene, uint32_t instance_id,
                                                          CorayInstance* out_instance) {
  return api_call("coray_scene_get_instance", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    require_pointer(out_instance, "out_instance");
    *out_instance = static_cast<CorayInstance>(handle_create(s.instance(instance_id)));
  });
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

extern "C" CORAY_API CorayStatus coray_scene_attach_light(CorayScene scene, CorayLight light,
                                                          uint32_t* out_light_id) {
  return api_call("coray_scene_attach_light", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    Light& l = call.get<Light>(light, "light");
    if (&l.device() != &s.device())
      fail(CORAY_ERROR_INVALID_ARGUMENT, "light belongs to another device than the scene");
    uint32_t id = s.attach_light(call.get_shared<Light>(light, "light"));
    if (out_light_id) *out_light_id = id;
  });
}

extern "C" CORAY_API CorayStatus coray_scene_detach_light(CorayScene scene, uint32_t light_id) {
  return api_call("coray_scene_detach_light",
                  [&](CallContext& call) { call.get<Scene>(scene, "scene").detach_light(light_id); });
}

extern "C" CORAY_API CorayStatus coray_scene_get_light(CorayScene scene, uint32_t light_id, CorayLight* out_light) {
  return api_call("coray_scene_get_light", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    require_pointer(out_light, "out_light");
    *out_light = static_cast<CorayLight>(handle_create(s.light(light_id)));
  });
}
