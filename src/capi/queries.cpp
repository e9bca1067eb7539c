// The query entry points: validate the arguments, take read access to the scene's
// committed state, and call the device's kernels.
#include <cstdint>

#include "capi/api_call.h"
#include "capi/scene.h"

using namespace coray;

namespace {

template <std::size_t Alignment, class T>
void require_aligned(const T* pointer, const char* argument) {
  require_pointer(pointer, argument);
  if (reinterpret_cast<uintptr_t>(pointer) % Alignment != 0)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %p is not aligned to %zu bytes", argument,
         static_cast<const void*>(pointer), Alignment);
}

template <class Body>
CorayStatus query(const char* function, CorayScene scene, Body&& body) noexcept {
  return api_call(function, [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    body(s);
  });
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_intersect1(CorayScene scene, const CorayRay* ray, CorayHit* hit) {
  return query("coray_intersect1", scene, [&](Scene& s) {
    require_pointer(ray, "ray");
    require_pointer(hit, "hit");
    Scene::Reader reader(s);
    s.device().kernels().query->intersect1(reader.accel(), *ray, *hit);
  });
}

extern "C" CORAY_API CorayStatus coray_occluded1(CorayScene scene, const CorayRay* ray, int32_t* occluded) {
  return query("coray_occluded1", scene, [&](Scene& s) {
    require_pointer(ray, "ray");
    require_pointer(occluded, "occluded");
    Scene::Reader reader(s);
    *occluded = s.device().kernels().query->occluded1(reader.accel(), *ray) ? 1 : 0;
  });
}

#define CORAY_PACKET_QUERIES(W, ALIGN)                                                            \
  extern "C" CORAY_API CorayStatus coray_intersect##W(const int32_t* valid, CorayScene scene,     \
                                                      const CorayRay##W* rays, CorayHit##W* hits) { \
    return query("coray_intersect" #W, scene, [&](Scene& s) {                                     \
      require_pointer(valid, "valid");                                                            \
      require_aligned<ALIGN>(rays, "rays");                                                       \
      require_aligned<ALIGN>(hits, "hits");                                                       \
      Scene::Reader reader(s);                                                                    \
      s.device().kernels().query->intersect##W(reader.accel(), valid, *rays, *hits);                     \
    });                                                                                           \
  }                                                                                               \
  extern "C" CORAY_API CorayStatus coray_occluded##W(const int32_t* valid, CorayScene scene,      \
                                                     const CorayRay##W* rays, int32_t* occluded) { \
    return query("coray_occluded" #W, scene, [&](Scene& s) {                                      \
      require_pointer(valid, "valid");                                                            \
      require_aligned<ALIGN>(rays, "rays");                                                       \
      require_pointer(occluded, "occluded");                                                      \
      Scene::Reader reader(s);                                                                    \
      s.device().kernels().query->occluded##W(reader.accel(), valid, *rays, occluded);                   \
    });                                                                                           \
  }

CORAY_PACKET_QUERIES(4, 16)
CORAY_PACKET_QUERIES(8, 32)
CORAY_PACKET_QUERIES(16, 64)

extern "C" CORAY_API CorayStatus coray_intersect_packets16(const int32_t* valid, CorayScene scene,
                                                           const CorayRay16* rays, CorayHit16* hits, size_t count) {
  return query("coray_intersect_packets16", scene, [&](Scene& s) {
    if (count > 0) {
      require_pointer(valid, "valid");
      require_aligned<64>(rays, "rays");
      require_aligned<64>(hits, "hits");
    }
    Scene::Reader reader(s);
    if (count > 0) s.device().kernels().query->intersect_packets16(reader.accel(), valid, rays, hits, count);
  });
}

extern "C" CORAY_API CorayStatus coray_occluded_packets16(const int32_t* valid, CorayScene scene,
                                                          const CorayRay16* rays, int32_t* occluded, size_t count) {
  return query("coray_occluded_packets16", scene, [&](Scene& s) {
    if (count > 0) {
      require_pointer(valid, "valid");
      require_aligned<64>(rays, "rays");
      require_pointer(occluded, "occluded");
    }
    Scene::Reader reader(s);
    if (count > 0) s.device().kernels().query->occluded_packets16(reader.accel(), valid, rays, occluded, count);
  });
}

extern "C" CORAY_API CorayStatus coray_intersect_stream(CorayScene scene, const CorayRay* rays,
                                                        CorayHit* hits, size_t count) {
  return query("coray_intersect_stream", scene, [&](Scene& s) {
    if (count > 0) {
      require_pointer(rays, "rays");
      require_pointer(hits, "hits");
    }
    Scene::Reader reader(s);
    if (count > 0) s.device().kernels().query->intersect_stream(reader.accel(), rays, hits, count);
  });
}

extern "C" CORAY_API CorayStatus coray_occluded_stream(CorayScene scene, const CorayRay* rays,
                                                       uint8_t* occluded, size_t count) {
  return query("coray_occluded_stream", scene, [&](Scene& s) {
    if (count > 0) {
      require_pointer(rays, "rays");
      require_pointer(occluded, "occluded");
    }
    Scene::Reader reader(s);
    if (count > 0) s.device().kernels().query->occluded_stream(reader.accel(), rays, occluded, count);
  });
}

extern "C" CORAY_API CorayStatus coray_intersect_all1(CorayScene scene, const CorayRay* ray, CorayHit* hits,
                                                      uint32_t capacity, uint32_t* out_count) {
  return query("coray_intersect_all1", scene, [&](Scene& s) {
    require_pointer(ray, "ray");
    require_pointer(out_count, "out_count");
    if (capacity > 0) require_pointer(hits, "hits");
    Scene::Reader reader(s);
    *out_count = s.device().kernels().query->intersect_all1(reader.accel(), *ray, hits, capacity);
  });
}
