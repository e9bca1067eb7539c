/*
 * coray.h — the C API of coray, a coherent packet ray tracing library.
 *
 * This is the only public header. It is strict C99 (also valid C++), exports only
 * symbols named coray_*, and is versioned: fields are only ever appended to
 * descriptors, enum values are never renumbered.
 *
 * CONVENTIONS (they hold for every declaration below unless it says otherwise)
 *
 * Handles.  CorayDevice, CorayGeometry, CorayInstance, CorayScene, CorayTexture,
 *   CorayMaterial, CorayLight, CorayCamera and CorayFramebuffer are opaque handles. Every CONSTRUCTOR returns one reference that the caller owns and gives
 *   back with coray_release(). coray_retain() adds a reference. A device owns what is
 *   made from it: objects keep their device alive, so the device may be released
 *   before them. Objects that use other objects (an instance its geometry, a scene
 *   its instances) hold their own internal references, so releasing a handle the
 *   caller no longer needs is always safe. A released handle is dead: passing it
 *   again (use after free, double release) returns CORAY_ERROR_INVALID_ARGUMENT with
 *   a message, in every build; it never crashes or corrupts memory.
 *
 * Errors.  Every fallible call returns CorayStatus; CORAY_OK is 0. On failure the
 *   call changed nothing, and coray_last_error() returns a message for the calling
 *   thread naming the argument and the value ("index buffer entry 4711 = 90000 >=
 *   vertex count 34835"). The device's error callback, if set, receives the same.
 *   No call aborts the process or lets a C++ exception escape.
 *
 * Build then commit.  Setters change the pending state of an object and mark it
 *   dirty; coray_*_commit() validates it and builds what queries need. A failed
 *   commit leaves the previously committed state intact and usable.
 *
 * Threading.  Queries (coray_intersect*, coray_occluded*) on a committed scene may run
 *   from any number of threads at once. Changes (setters, attach/detach, commits) to
 *   one object must be serialized by the caller; changes to different objects may
 *   run concurrently. A scene commit builds its new state while queries go on with
 *   the old one, then waits for the running queries to finish and swaps; a query
 *   that starts during that swap returns CORAY_ERROR_INVALID_OPERATION, and two
 *   threads committing one scene at once get the same for one of them. Neither is
 *   ever undefined behaviour. coray_last_error() is per thread.
 *
 * Descriptors.  Every descriptor and result struct starts with uint32_t struct_size,
 *   the size of the struct as the caller's program was compiled (sizeof). The
 *   library reads and writes only fields that lie wholly within struct_size: a field
 *   beyond it takes its default on input and is not written on output, so a program
 *   built against an older, smaller struct keeps working with a newer library. The
 *   coray_*_desc_init() and coray_render_settings_init() functions read struct_size
 *   first: a value from 8 to the library's sizeof - 1 names an older struct, and only
 *   that many bytes are filled (struct_size is kept); 0, or any value at least the
 *   library's sizeof, fills the library's whole struct and sets struct_size to its
 *   size. So set struct_size (or zero the struct) before an init call:
 *       CorayCameraDesc camera = {sizeof(CorayCameraDesc)};  or  = {0};
 *       coray_camera_desc_init(&camera);
 *   An uninitialised struct_size may be read as a small size. The *_INIT macros do
 *   this for the result structs.
 *
 * Versions.  CORAY_VERSION_MAJOR/MINOR/PATCH and CORAY_VERSION_NUMBER give the
 *   header's version, coray_version() and coray_version_number() the library's. A
 *   program runs with any library of the same major version and a minor version at
 *   least the header's; within a major version, symbols are only added and struct
 *   fields only appended (checked against a stored ABI baseline, abi/), and the
 *   shared library's soname (libcoray.so.0) changes only with the major version.
 *
 * Units and coordinates.  Right-handed world space, any unit of length; t is the
 *   ray parameter: hit point = org + t * dir (dir need not be normalized).
 */
#ifndef CORAY_H
#define CORAY_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------ */
/* Version                                                                          */

/** The header's version. A new major version may change the ABI (and the soname); a
 * new minor version adds symbols, enum values or appended struct fields; a patch
 * version changes neither. Compare with coray_version_number() at run time. */
#define CORAY_VERSION_MAJOR 0
#define CORAY_VERSION_MINOR 1
#define CORAY_VERSION_PATCH 0
/** Header version as one number: major * 10000 + minor * 100 + patch. */
#define CORAY_VERSION_NUMBER \
  (CORAY_VERSION_MAJOR * 10000 + CORAY_VERSION_MINOR * 100 + CORAY_VERSION_PATCH)
/** Header version as text, as coray_version() returns the library's. */
#define CORAY_VERSION_STRING "0.1.0"

#if defined(_WIN32) && !defined(CORAY_STATIC)
#  if defined(CORAY_BUILDING_LIBRARY)
#    define CORAY_API __declspec(dllexport)
#  else
#    define CORAY_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define CORAY_API __attribute__((visibility("default")))
#else
#  define CORAY_API
#endif

#if defined(_MSC_VER)
#  define CORAY_ALIGN(n) __declspec(align(n))
#else
#  define CORAY_ALIGN(n) __attribute__((aligned(n)))
#endif

/**
 * coray_version — the library's version string, e.g. "0.1.0".
 * Returns a static string; never NULL. Thread-safe.
 */
CORAY_API const char* coray_version(void);

/**
 * coray_version_number — the library's version as CORAY_VERSION_NUMBER computes it.
 * A program (or binding) compares it with CORAY_VERSION_NUMBER of the header it was
 * compiled with: the major versions must match, and the library's minor version must
 * be at least the header's. Thread-safe.
 */
CORAY_API uint32_t coray_version_number(void);

/* ------------------------------------------------------------------------------ */
/* Status                                                                           */

/** Result of every fallible call. New codes may be added; existing ones never change. */
typedef enum CorayStatus {
  CORAY_OK = 0,
  CORAY_ERROR_INVALID_ARGUMENT = 1,  /* a NULL, dead or wrong-type handle, a bad value */
  CORAY_ERROR_INVALID_OPERATION = 2, /* right arguments, wrong state (query before commit) */
  CORAY_ERROR_OUT_OF_MEMORY = 3,
  CORAY_ERROR_UNSUPPORTED = 4,       /* e.g. an ISA this CPU or build lacks */
  CORAY_ERROR_IO = 5,
  CORAY_ERROR_PARSE = 6,
  CORAY_ERROR_CANCELLED = 7,         /* a progress callback asked to stop */
  CORAY_ERROR_INTERNAL = 8,          /* a bug in coray; please report it */
  CORAY_STATUS_FORCE32 = 0x7FFFFFFF
} CorayStatus;

/**
 * coray_last_error — the message of the calling thread's last failing call.
 * Returns "" when no call of this thread has failed yet. The string stays valid
 * until the next failing coray call on the same thread; copy it to keep it.
 * A successful call does not clear it. Thread-safe (the message is per thread).
 */
CORAY_API const char* coray_last_error(void);

/**
 * coray_status_name — the enumerator's name ("CORAY_ERROR_PARSE"), or
 * "CORAY_STATUS_UNKNOWN" for a value this library does not know. Static string.
 */
CORAY_API const char* coray_status_name(CorayStatus status);

/* ------------------------------------------------------------------------------ */
/* Handles and reference counting                                                   */

typedef struct CorayDeviceImpl* CorayDevice;
typedef struct CorayGeometryImpl* CorayGeometry;
typedef struct CorayInstanceImpl* CorayInstance;
typedef struct CoraySceneImpl* CorayScene;
typedef struct CorayTextureImpl* CorayTexture;
typedef struct CorayMaterialImpl* CorayMaterial;
typedef struct CorayLightImpl* CorayLight;
typedef struct CorayCameraImpl* CorayCamera;
typedef struct CorayFramebufferImpl* CorayFramebuffer;

/** Id reported in hits where there is none (a miss). */
#define CORAY_INVALID_ID 0xFFFFFFFFu

/**
 * coray_retain — METHOD (any handle): add one reference to a live handle.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT if the handle is NULL or dead.
 * Thread-safe.
 */
CORAY_API CorayStatus coray_retain(void* handle);

/**
 * coray_release — DESTRUCTOR (any handle): give back one reference; the last one
 * kills the handle. The object itself lives on while other coray objects use it
 * (a scene keeps its instances, an instance its geometry).
 * A NULL handle is a no-op returning CORAY_OK.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle (double release), with a
 * message naming the handle's type. Thread-safe.
 */
CORAY_API CorayStatus coray_release(void* handle);

/* ------------------------------------------------------------------------------ */
/* Device                                                                           */

/** Instruction sets of the query kernels. Values are the native SIMD width. */
typedef enum CorayIsa {
  CORAY_ISA_SCALAR = 1, /* no SIMD: the reference and the baseline */
  CORAY_ISA_SSE4 = 4,   /* SSE4.2, 4 lanes */
  CORAY_ISA_AVX2 = 8,   /* AVX2 + FMA, 8 lanes */
  CORAY_ISA_AVX512 = 16, /* AVX-512 F/DQ/BW/VL, 16 lanes */
  CORAY_ISA_FORCE32 = 0x7FFFFFFF
} CorayIsa;

/** Read-only device properties for coray_device_get_property(). */
typedef enum CorayDeviceProperty {
  CORAY_DEVICE_PROPERTY_VERSION_NUMBER = 0, /* coray_version_number() */
  CORAY_DEVICE_PROPERTY_ISA = 1,            /* the CorayIsa the device chose */
  CORAY_DEVICE_PROPERTY_NATIVE_WIDTH = 2,   /* lanes of its native packets: 1/4/8/16 */
  CORAY_DEVICE_PROPERTY_THREADS = 3,        /* worker threads it uses */
  CORAY_DEVICE_PROPERTY_CPU_ISAS = 4,       /* bit set of what the CPU supports:
                                               1 scalar, 2 sse4, 4 avx2, 8 avx512 */
  CORAY_DEVICE_PROPERTY_FORCE32 = 0x7FFFFFFF
} CorayDeviceProperty;

/**
 * Error callback: receives every failing call's status and message, on the thread
 * that made the call. The message is valid only during the callback. It must not
 * call back into coray with the same device's objects being changed. A coray call
 * that fails inside the callback is not reported to the callback again, and once the
 * callback returns, coray_last_error() gives the outer call's message.
 */
typedef void (*CorayErrorCallback)(void* user_data, CorayStatus status, const char* message);

/**
 * coray_device_create — CONSTRUCTOR.
 * config: NULL or "" for defaults, else comma-separated key=value pairs:
 *   isa=auto|scalar|sse4|avx2|avx512   kernels to use (default auto: the widest the
 *                                      CPU has and this build compiled)
 *   threads=N                          worker threads (default: all cores; 0 = all)
 *   verbose=0|1|2                      print what was chosen to stderr
 *   max_file_bytes=N, max_image_texels=N, max_mesh_triangles=N,
 *   max_polygon_vertices=N, max_json_depth=N   the limits below
 * Limits: what a file may make the device's calls read or allocate
 * (coray_scene_load and every file it reads, coray_texture_create_from_file,
 * coray_material_create_from_brdf, coray_light_create_from_ies):
 *   max_file_bytes        any one file's size; default 2^30 (1 GiB), 1..2^40
 *   max_image_texels      width * height of an image file, checked from its header
 *                         before decoding (a decoded texel is 16 bytes); default 2^27,
 *                         1..2^28
 *   max_mesh_triangles    triangles, and vertices, of one mesh of a scene file;
 *                         default 2^27, 1..2^31
 *   max_polygon_vertices  corners of one OBJ face (quads split along the shorter
 *                         diagonal, larger faces fan-triangulated); default 2^20, 3..2^31
 *   max_json_depth        nesting of arrays and objects in JSON scene and glTF files,
 *                         checked before parsing; default 64, 1..512
 * A file over a limit is refused: CORAY_ERROR_IO for max_file_bytes, else
 * CORAY_ERROR_PARSE; the message names the path, the value and the limit. Only
 * regular files are read: a folder, FIFO or device is CORAY_ERROR_IO ("not a regular
 * file (a FIFO)"), refused without blocking.
 * On success *out_device receives one reference the caller owns.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a NULL out_device, an unknown key or a bad
 *   value (the message names it); CORAY_ERROR_UNSUPPORTED for an ISA this CPU lacks
 *   ("isa=avx512: this CPU lacks AVX-512 (it has scalar, sse4, avx2)").
 * Thread-safe.
 */
CORAY_API CorayStatus coray_device_create(const char* config, CorayDevice* out_device);

/**
 * coray_device_set_error_callback — METHOD: set (or, with NULL, clear) the callback
 * that receives every failing call of this device's objects. user_data is passed
 * back unchanged; it must stay valid until the next call of this function or until
 * the caller's last reference to the device is released (coray_release of the
 * device handle), which clears the callback even though the device itself lives on
 * inside the objects made from it.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle. Thread-safe: the callback
 * may be changed while other threads use the device's objects; a failure racing the
 * change reaches either the old or the new callback.
 */
CORAY_API CorayStatus coray_device_set_error_callback(CorayDevice device,
                                                      CorayErrorCallback callback,
                                                      void* user_data);

/**
 * coray_device_get_property — METHOD: read a property into *out_value.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle, NULL out_value or an
 * unknown property. Thread-safe.
 */
CORAY_API CorayStatus coray_device_get_property(CorayDevice device, CorayDeviceProperty property,
                                                int64_t* out_value);

/* ------------------------------------------------------------------------------ */
/* Geometry: a triangle mesh with its own kd-tree                                   */

/** How a setter treats the caller's buffer. */
typedef enum CorayBufferMode {
  /* The data is copied during the call; the caller may free it at once. */
  CORAY_BUFFER_COPY = 0,
  /* The geometry keeps the pointer and reads the buffer at every commit of the
     geometry. The caller keeps it alive and unchanged from the call until the
     geometry is released or the buffer is replaced by another setter call; to change
     its contents, change them, then commit the geometry again. After a successful
     commit the queries never read a shared buffer (they use data built from it). */
  CORAY_BUFFER_SHARED = 1,
  CORAY_BUFFER_MODE_FORCE32 = 0x7FFFFFFF
} CorayBufferMode;

/** Geometry flags for coray_geometry_set_flags(). */
typedef enum CorayGeometryFlags {
  CORAY_GEOMETRY_OPAQUE = 0,      /* default: stops rays */
  CORAY_GEOMETRY_TRANSPARENT = 1, /* reported by coray_intersect_all1 and passed
                                     through by it; first-hit and occlusion
                                     queries still report it */
  CORAY_GEOMETRY_FLAGS_FORCE32 = 0x7FFFFFFF
} CorayGeometryFlags;

/**
 * How much work a kd-tree build does for the speed of the rays that later traverse
 * the tree: a geometry's own tree (coray_geometry_set_build_quality(), built at
 * coray_geometry_commit()) and a scene's top-level tree over its instances
 * (coray_scene_set_build_quality(), built at coray_scene_commit()). Every level
 * gives the same query results: the same nearest triangle with the same t, u, v, Ng
 * and ids, the same occlusion and all-hits lists, except that where a ray meets an
 * edge or vertex shared by several triangles at the same t either may be reported.
 * Only build time, trace speed and the tree's memory differ.
 *
 * CORAY_BUILD_QUALITY_LOW: binned SAH (a fixed number of candidate planes per axis,
 *   O(n) per node), and triangles straddling a split plane are not clipped to the
 *   child cells (each child references the whole triangle's box). The cheapest
 *   build; the trees take more node steps and triangle tests per ray. For geometry
 *   rebuilt often (deforming meshes, every frame) and for top levels whose instances
 *   move.
 * CORAY_BUILD_QUALITY_MEDIUM (the default): binned SAH with perfect splits
 *   (straddling triangles clipped to each child cell, so leaves hold fewer
 *   references). The clipping makes the build dearer than LOW's and the rays
 *   faster; the right choice unless a mesh is rebuilt every frame or traced for a
 *   long time.
 * CORAY_BUILD_QUALITY_HIGH: the exact O(N log N) SAH event sweep with perfect splits
 *   at every node (Wald and Havran 2006): every plane candidate weighed, not a
 *   binned few. The slowest build and the fastest rays: for static geometry traced
 *   many times (final renders, lighting studies).
 * A scene's top level is built over the instances' boxes, which are never clipped:
 * there LOW and MEDIUM build the same tree.
 *
 * `make bench` measures each level's build time, memory and trace speed
 * (bench/build_bench.cpp). On meshes of 10^4 to 10^6 triangles (2026-12, one core
 * of an AMD EPYC): LOW builds in 0.7-1.0 of MEDIUM's time and HIGH in 7-8 times it;
 * primary rays on LOW's and MEDIUM's trees run at 0.88-1.06 of their speed on HIGH's;
 * a geometry takes 58-61 bytes a triangle at LOW, 62-65 at MEDIUM and 64-68 at HIGH
 * (the tree and its box nodes for single rays; 48 more once a scene with
 * CORAY_SCENE_FAST_TRIANGLES uses it).
 */
typedef enum CorayBuildQuality {
  CORAY_BUILD_QUALITY_LOW = 0,
  CORAY_BUILD_QUALITY_MEDIUM = 1,
  CORAY_BUILD_QUALITY_HIGH = 2,
  CORAY_BUILD_QUALITY_FORCE32 = 0x7FFFFFFF
} CorayBuildQuality;

/**
 * coray_geometry_create — CONSTRUCTOR: an empty triangle mesh owned by device.
 * Its id (reported in hits as geometry_id) is given at creation: 0, 1, 2, ... in
 * the order geometries are created on the device; coray_geometry_get_id() reads it.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead device, NULL out). Thread-safe.
 */
CORAY_API CorayStatus coray_geometry_create(CorayDevice device, CorayGeometry* out_geometry);

/**
 * coray_geometry_set_vertices — METHOD: vertex positions, three floats (x, y, z) per
 * vertex; vertex i starts at byte i * stride_bytes (stride 0 means 12, tightly
 * packed; else at least 12 and a multiple of 4). vertex_count may be 0 (an empty
 * mesh). Values are validated at commit (NaN and Inf are rejected there).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL data with count > 0,
 *   bad stride, count above 2^30, bad mode); CORAY_ERROR_OUT_OF_MEMORY.
 */
CORAY_API CorayStatus coray_geometry_set_vertices(CorayGeometry geometry, const float* data,
                                                  size_t vertex_count, size_t stride_bytes,
                                                  CorayBufferMode mode);

/**
 * coray_geometry_set_indices — METHOD: triangles as three uint32 vertex indices
 * each; triangle i starts at byte i * stride_bytes (0 means 12). Indices are
 * validated at commit against the vertex count.
 * Errors: as coray_geometry_set_vertices().
 */
CORAY_API CorayStatus coray_geometry_set_indices(CorayGeometry geometry, const uint32_t* data,
                                                 size_t triangle_count, size_t stride_bytes,
                                                 CorayBufferMode mode);

/**
 * coray_geometry_set_flags — METHOD: CorayGeometryFlags. Takes effect at the next
 * commit of every scene that uses the geometry.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle or unknown flag bits.
 */
CORAY_API CorayStatus coray_geometry_set_flags(CorayGeometry geometry, uint32_t flags);

/**
 * coray_geometry_set_build_quality — METHOD: the CorayBuildQuality of the geometry's
 * kd-tree (default CORAY_BUILD_QUALITY_MEDIUM). Takes effect at the next
 * coray_geometry_commit(), which builds the tree at this level; the committed tree
 * keeps the level it was built with until then (CorayGeometryInfo.build_quality).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle or a value that is not a
 *   CorayBuildQuality ("quality = 7 is not a CorayBuildQuality (0 low, 1 medium,
 *   2 high)"); the previous value stays.
 * Not thread-safe for the same geometry (serialize with its other changes and
 * commits).
 */
CORAY_API CorayStatus coray_geometry_set_build_quality(CorayGeometry geometry, CorayBuildQuality quality);

/**
 * coray_geometry_get_build_quality — METHOD: the pending CorayBuildQuality, as last
 * set (CORAY_BUILD_QUALITY_MEDIUM if never set), into *out_quality.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL out_quality). Thread-safe.
 */
CORAY_API CorayStatus coray_geometry_get_build_quality(CorayGeometry geometry, CorayBuildQuality* out_quality);

/** The largest vertex coordinate magnitude a geometry accepts: 2^60 (about 1.15e18).
 * Up to it the triangle test's products cannot overflow float (vertices and ray
 * origins within 2^60 of the origin give edge functions below 2^125), so no accepted
 * triangle yields a non-finite normal, and a watertight hit is found wherever one
 * exists. */
#define CORAY_MAX_COORDINATE 1152921504606846976.0f

/**
 * coray_geometry_commit — METHOD: validate the buffers and build the kd-tree.
 * Validation: every index < vertex count, every coordinate finite and of magnitude
 * at most CORAY_MAX_COORDINATE. Degenerate
 * triangles (zero area, repeated indices, or too thin to intersect in float) are
 * counted (CorayGeometryInfo.degenerate_count) and skipped, never an error.
 * A scene sees the new state at its next commit.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT with the entry named ("index buffer entry
 *   4711 = 90000 >= vertex count 34835", "vertex 12 has y = nan", "vertex buffer
 *   entry 3 has x = 1e+20, beyond CORAY_MAX_COORDINATE = 2^60"), or for a missing
 *   vertex buffer when there are triangles; CORAY_ERROR_OUT_OF_MEMORY. On any error
 *   the previously committed state is kept and stays usable.
 * Not thread-safe for the same geometry; commits of different geometries may run
 * concurrently.
 */
CORAY_API CorayStatus coray_geometry_commit(CorayGeometry geometry);

/** Statistics of a geometry's last successful commit. */
typedef struct CorayGeometryInfo {
  uint32_t struct_size;        /* set by the caller to sizeof(CorayGeometryInfo) */
  uint32_t geometry_id;
  uint32_t triangle_count;     /* as given */
  uint32_t degenerate_count;   /* skipped */
  uint32_t vertex_count;
  uint32_t node_count;         /* kd-tree nodes */
  uint32_t leaf_count;
  uint32_t tree_depth;
  uint64_t byte_size;          /* bytes of the built data (tree and triangle records) */
  double build_seconds;        /* wall time of the last build */
  uint64_t build_count;        /* number of kd-tree builds so far (0 before commit) */
  uint32_t committed;          /* 1 once a commit succeeded */
  uint32_t flags;              /* CorayGeometryFlags of the committed state */
  /* Appended (a shorter struct_size does not receive it): the level the committed
     tree was built with (0 before the first commit). */
  CorayBuildQuality build_quality;
} CorayGeometryInfo;
#define CORAY_GEOMETRY_INFO_INIT \
  {sizeof(CorayGeometryInfo), 0, 0, 0, 0, 0, 0, 0, 0, 0.0, 0, 0, 0, CORAY_BUILD_QUALITY_LOW}

/**
 * coray_geometry_get_info — METHOD: fill *info (its struct_size first: fields beyond
 * it are not written, so older callers stay compatible).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL info, struct_size < 8).
 * Thread-safe with queries; not with a commit of the same geometry.
 */
CORAY_API CorayStatus coray_geometry_get_info(CorayGeometry geometry, CorayGeometryInfo* info);

/** coray_geometry_get_id — METHOD: the id reported in hits (fixed at creation).
 * Errors: as get_info. Thread-safe. */
CORAY_API CorayStatus coray_geometry_get_id(CorayGeometry geometry, uint32_t* out_id);

/* ------------------------------------------------------------------------------ */
/* Instance: a geometry placed with an affine transform                             */

/**
 * coray_instance_create — CONSTRUCTOR: an instance of geometry (which it retains)
 * with the identity transform. The geometry need not be committed yet; it must be
 * by the time a scene using the instance commits.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handles, NULL out, handles of two
 * different devices). Thread-safe.
 */
CORAY_API CorayStatus coray_instance_create(CorayDevice device, CorayGeometry geometry,
                                            CorayInstance* out_instance);

/**
 * coray_instance_set_transform — METHOD: world_from_object as a row-major 3x4
 * matrix (12 floats: row 0 = m00 m01 m02 t0, ...): p_world = M * p_object + t.
 * Any invertible affine map: rotation, non-uniform scale, shear, mirroring.
 * Takes effect at the next commit of each scene holding the instance; that commit
 * rebuilds only the scene's top-level tree, never a geometry's.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle, NULL matrix, a non-finite
 * entry or a singular matrix (|det| below 1e-30, or its inverse not finite). On
 * error the previous transform stays.
 */
CORAY_API CorayStatus coray_instance_set_transform(CorayInstance instance,
                                                   const float world_from_object[12]);

/** coray_instance_get_transform — METHOD: read the pending transform (12 floats).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL matrix). Thread-safe. */
CORAY_API CorayStatus coray_instance_get_transform(CorayInstance instance,
                                                   float world_from_object[12]);

/* ------------------------------------------------------------------------------ */
/* Scene: instances and a top-level kd-tree over them                               */

/** Scene flags for coray_scene_set_flags(). */
typedef enum CoraySceneFlags {
  /* The watertight triangle test (Woop, Benthin, Wald 2013): no ray slips through a
     shared edge or vertex of a closed mesh, at any distance from the origin. Every
     query of one device (single rays, packets of 4, 8 and 16, streams, all hits)
     computes the same t, u and v bits for a ray and a triangle: they run the same
     float operations (0 ulp apart); devices of different ISAs may differ in the last
     bits, since only some fuse a multiply and an add. */
  CORAY_SCENE_DEFAULT = 0,
  /* The watertight test, which is the default: accepted and kept for sources written
     when the default was the projection test. Cannot be combined with
     CORAY_SCENE_FAST_TRIANGLES. */
  CORAY_SCENE_ROBUST = 1,
  /* Instances move often: the top-level tree is built for build speed, at
     CORAY_BUILD_QUALITY_LOW whatever coray_scene_set_build_quality() says
     (CoraySceneInfo.top_build_quality reports the level a commit used). */
  CORAY_SCENE_DYNAMIC = 2,
  /* Wald's projection test (2004) instead of the watertight one: about 10% of rays
     aimed exactly at a shared edge of a closed mesh pass through it, and more far
     from the origin; packets and single rays may differ in the last bits of t. It
     needs 48 more bytes a triangle, built at the first commit of such a scene that
     uses the geometry (CorayGeometryInfo.byte_size counts them from then on). Use it
     only where a measurement shows it faster for your scene (docs/benchmarks.md). */
  CORAY_SCENE_FAST_TRIANGLES = 4,
  CORAY_SCENE_FLAGS_FORCE32 = 0x7FFFFFFF
} CoraySceneFlags;

/**
 * coray_scene_create — CONSTRUCTOR: an empty scene. An empty committed scene is
 * valid: every ray misses.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT. Thread-safe.
 */
CORAY_API CorayStatus coray_scene_create(CorayDevice device, CorayScene* out_scene);

/** coray_scene_set_flags — METHOD: CoraySceneFlags, effective at the next commit.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle, unknown bits, or
 * CORAY_SCENE_ROBUST with CORAY_SCENE_FAST_TRIANGLES; the previous flags stay. Not
 * thread-safe for the same scene (serialize with its other changes and commits). */
CORAY_API CorayStatus coray_scene_set_flags(CorayScene scene, uint32_t flags);

/**
 * coray_scene_set_build_quality — METHOD: the CorayBuildQuality of the scene's
 * top-level tree over its instances (default CORAY_BUILD_QUALITY_MEDIUM); the
 * geometries' own trees have their own level (coray_geometry_set_build_quality()).
 * Takes effect at the next coray_scene_commit(), which builds the top level at this
 * level, or at CORAY_BUILD_QUALITY_LOW while the scene has the CORAY_SCENE_DYNAMIC
 * flag (CoraySceneInfo.top_build_quality tells which).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for a dead handle or a value that is not a
 *   CorayBuildQuality (the message names the value); the previous value stays.
 * Not thread-safe for the same scene (serialize with its other changes and commits).
 */
CORAY_API CorayStatus coray_scene_set_build_quality(CorayScene scene, CorayBuildQuality quality);

/**
 * coray_scene_get_build_quality — METHOD: the pending CorayBuildQuality of the top
 * level, as last set (CORAY_BUILD_QUALITY_MEDIUM if never set), into *out_quality;
 * CORAY_SCENE_DYNAMIC does not change what it reads.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL out_quality). Thread-safe.
 */
CORAY_API CorayStatus coray_scene_get_build_quality(CorayScene scene, CorayBuildQuality* out_quality);

/**
 * coray_scene_attach_instance — METHOD: add an instance (retained by the scene).
 * *out_instance_id receives its id in this scene, reported in hits: the lowest id
 * not in use, starting at 0. One instance may be attached to several scenes, and
 * more than once to one scene (each attachment gets its own id).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handles, another device's instance).
 * Not thread-safe for the same scene (serialize with its other changes and commits).
 */
CORAY_API CorayStatus coray_scene_attach_instance(CorayScene scene, CorayInstance instance,
                                                  uint32_t* out_instance_id);

/**
 * coray_scene_detach_instance — METHOD: remove the attachment with this id (its id
 * may be reused later). Effective at the next commit.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT for an id not attached. Not thread-safe for
 * the same scene.
 */
CORAY_API CorayStatus coray_scene_detach_instance(CorayScene scene, uint32_t instance_id);

/**
 * coray_scene_get_instance — CONSTRUCTOR: a new handle (one reference, the caller
 * releases it) to the instance attached with this id, e.g. one that
 * coray_scene_load() made. Through it the instance can be changed as if the caller
 * had made it (coray_instance_set_transform, coray_instance_set_material): the
 * changes reach every scene it is attached to at that scene's next commit. Each call
 * returns a new handle; several handles of one instance may be live at once.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead scene handle, NULL out_instance, or
 * "instance_id = N is not attached to this scene"); *out_instance is then untouched.
 * Not thread-safe with attach/detach of the same scene.
 */
CORAY_API CorayStatus coray_scene_get_instance(CorayScene scene, uint32_t instance_id,
                                               CorayInstance* out_instance);

/**
 * coray_scene_commit — METHOD: take the current transforms, flags and committed
 * geometries of all attached instances and build the top-level tree. Geometry trees
 * are never rebuilt here. For coray_render() it also copies the current parameters of
 * the instances' materials (and their textures' wrap modes) and of the attached
 * lights; later changes to them show at the next commit.
 * While it builds, queries keep using the previous state; to swap in the new one it
 * waits for the queries (and renders) already running to finish, and refuses (with
 * CORAY_ERROR_INVALID_OPERATION) queries that start during the swap.
 * Errors: CORAY_ERROR_INVALID_OPERATION if an attached instance's geometry has never
 *   been committed (the message names the instance id and geometry id), or if
 *   another thread is committing the same scene (a commit that starts while another
 *   runs is refused at once; the running one completes); CORAY_ERROR_INVALID_ARGUMENT
 *   if an instance's transform puts its geometry's bounds beyond CORAY_MAX_COORDINATE
 *   or scales areas beyond float (its hit normals would be infinite; the message names
 *   the instance); CORAY_ERROR_OUT_OF_MEMORY. On any error the previous committed
 *   state stays and queries keep working.
 */
CORAY_API CorayStatus coray_scene_commit(CorayScene scene);

/** Statistics of a scene's committed state. */
typedef struct CoraySceneInfo {
  uint32_t struct_size;        /* set by the caller to sizeof(CoraySceneInfo) */
  uint32_t instance_count;
  uint64_t triangle_count;     /* over all instances (instanced triangles count again) */
  float bounds_lo[3];
  float bounds_hi[3];
  uint32_t top_node_count;
  uint32_t top_depth;
  double top_build_seconds;    /* wall time of the last top-level build */
  uint64_t commit_count;       /* successful commits so far */
  uint32_t committed;
  uint32_t flags;
  /* Appended (a shorter struct_size does not receive it): the level the committed
     top-level tree was built with: the scene's build quality, or
     CORAY_BUILD_QUALITY_LOW under CORAY_SCENE_DYNAMIC (0 before the first commit). */
  CorayBuildQuality top_build_quality;
} CoraySceneInfo;
#define CORAY_SCENE_INFO_INIT \
  {sizeof(CoraySceneInfo), 0, 0, {0, 0, 0}, {0, 0, 0}, 0, 0, 0.0, 0, 0, 0, CORAY_BUILD_QUALITY_LOW}

/** coray_scene_get_info — METHOD: as coray_geometry_get_info(), for a scene.
 * Thread-safe with queries; not with changes or commits of the same scene. */
CORAY_API CorayStatus coray_scene_get_info(CorayScene scene, CoraySceneInfo* info);

/* ------------------------------------------------------------------------------ */
/* Rays and hits                                                                    */

/**
 * One ray: the segment org + t * dir for t in [tnear, tfar], with 0 <= tnear <= tfar;
 * tfar may be INFINITY. Directions need not be normalized; -0 and +0 components are
 * both fine.
 * Invalid rays miss: a ray with a NaN in any field, a non-finite origin or direction,
 * a zero direction, tnear > tfar or a negative tnear finds nothing in every query
 * (coray_intersect1/4/8/16 and the stream report a miss, coray_occluded* 0,
 * coray_intersect_all1 no hits); it is never an error. A negative tnear is not
 * clamped to 0: a segment that starts behind its origin is taken for a mistake, and
 * every query path treats it the same way. tnear = -0 counts as 0.
 * A ray that leaves a surface (shadow, reflection, refraction) starts at the origin
 * coray_offset_ray_origins() gives for the hit, with tnear = 0: from the hit point
 * itself about half such rays hit the surface they leave, and a small positive tnear
 * instead is right at one scale only.
 */
typedef struct CorayRay {
  float org_x, org_y, org_z;
  float tnear;
  float dir_x, dir_y, dir_z;
  float tfar;
} CorayRay;

/**
 * One hit. On a miss: t = INFINITY, u = v = 0, Ng = 0 and all ids CORAY_INVALID_ID.
 * (u, v): barycentrics, hit point = (1-u-v) p0 + u p1 + v p2 of the triangle's
 * vertices p0, p1, p2 in index order. Ng: the geometric normal in world space, not
 * normalized: the cross product (p1 - p0) x (p2 - p0) of the transformed triangle
 * (it therefore follows the vertex order, and flips under a mirroring transform).
 */
typedef struct CorayHit {
  float t;
  float u, v;
  float Ng_x, Ng_y, Ng_z;
  uint32_t geometry_id;
  uint32_t primitive_id; /* triangle index in the geometry's index buffer */
  uint32_t instance_id;  /* attachment id in the scene */
} CorayHit;

/* Packets of 4, 8 and 16 rays in SoA form, aligned to 16, 32 and 64 bytes; the
   caller must provide that alignment. Lane i of a packet is ray i. */
typedef struct CORAY_ALIGN(16) CorayRay4 {
  float org_x[4], org_y[4], org_z[4], tnear[4];
  float dir_x[4], dir_y[4], dir_z[4], tfar[4];
} CorayRay4;
typedef struct CORAY_ALIGN(16) CorayHit4 {
  float t[4], u[4], v[4], Ng_x[4], Ng_y[4], Ng_z[4];
  uint32_t geometry_id[4], primitive_id[4], instance_id[4];
} CorayHit4;
typedef struct CORAY_ALIGN(32) CorayRay8 {
  float org_x[8], org_y[8], org_z[8], tnear[8];
  float dir_x[8], dir_y[8], dir_z[8], tfar[8];
} CorayRay8;
typedef struct CORAY_ALIGN(32) CorayHit8 {
  float t[8], u[8], v[8], Ng_x[8], Ng_y[8], Ng_z[8];
  uint32_t geometry_id[8], primitive_id[8], instance_id[8];
} CorayHit8;
typedef struct CORAY_ALIGN(64) CorayRay16 {
  float org_x[16], org_y[16], org_z[16], tnear[16];
  float dir_x[16], dir_y[16], dir_z[16], tfar[16];
} CorayRay16;
typedef struct CORAY_ALIGN(64) CorayHit16 {
  float t[16], u[16], v[16], Ng_x[16], Ng_y[16], Ng_z[16];
  uint32_t geometry_id[16], primitive_id[16], instance_id[16];
} CorayHit16;

/**
 * coray_offset_ray_origins — origins for count rays that leave surfaces: each hit
 * point moved off its triangle just far enough that the new ray does not hit the
 * surface it leaves, at any distance from the world origin (Waechter and Binder
 * 2019, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems
 * ch. 6). coray_render() and coray_illuminance() start their shadow, reflection and
 * refraction rays with the same code (coray_render() moving points on large triangles
 * first, see "Large triangles" below). Start the new ray at out_origins[i] with
 * tnear = 0.
 *
 * Three floats (x, y, z) per ray, packed, in each array:
 *   points[i]      the hit point in world space. Best the triangle's barycentric
 *                  point (1-u-v) p0 + u p1 + v p2 (CorayHit's u, v, the triangle's
 *                  world-space vertices); org + t * dir of the ray that hit works as
 *                  long as t * |dir| is not much larger than the point's distance
 *                  from the world origin (its rounding grows with t * |dir|).
 *   normals[i]     the hit's geometric normal, CorayHit's Ng: any length, either
 *                  orientation. Not a shading normal: the side is decided against
 *                  the triangle itself.
 *   directions[i]  the new ray's direction, any length. The point moves to the side
 *                  the ray leaves toward: along Ng where dot(Ng, dir) >= 0 (a
 *                  direction in the surface's plane takes Ng's side), along -Ng where
 *                  it is < 0 (transmission, refraction).
 *   out_origins[i] receives the origin; out_origins may be points itself (in place),
 *                  else the arrays must not overlap.
 *
 * How far: with n = Ng / |Ng|, each coordinate p_i steps trunc(256 * |n_i|) units in
 * the last place of its float value away from the surface, at most
 * 2^-15 |n_i| |p_i| (1 + 2^-14); a coordinate with |p_i| < 1/32 moves by 2^-16 n_i
 * instead. In all, |out - point| <= (2^-16 + 2^-15 * max_i |p_i|) * (1 + 2^-13):
 * at most 1.5e-5 near the world origin, 0.003 at a distance of 100, 3 at 100000 (in
 * scene units; 256 float steps of the coordinates there).
 *
 * Large triangles: a barycentric point carries the rounding of the triangle's
 * vertices, not of its own coordinates. Where the vertices lie much farther from the
 * world origin than the point (a large floor seen near the origin), first move the
 * point along n by 2^-15 * sum_i |n_i| * max_k |v_k,i| (v_k the world-space vertices),
 * as coray_render() does: with the step above alone, shadow rays from points near the
 * origin on a 120-unit quad found the quad itself (11% of the light lost).
 *
 * A pure function: no device, no scene; any thread, any number of threads at once.
 * The arrays are borrowed for the call only. The result is the same bits whatever
 * the device's ISA or the binding.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (no device callback: there is no device) for
 *   NULL arrays with count > 0, a non-finite value, a zero normal or direction, or a
 *   point with a coordinate within 256 ulps of FLT_MAX (its offset would overflow),
 *   named by array and index ("normals[3] = (0, 0, 0) is zero"); then nothing is
 *   written. count = 0 does nothing (the arrays may then be NULL).
 */
CORAY_API CorayStatus coray_offset_ray_origins(const float* points, const float* normals,
                                               const float* directions, size_t count,
                                               float* out_origins);

/* ------------------------------------------------------------------------------ */
/* Queries                                                                          */
/*
 * All queries need a committed scene (else CORAY_ERROR_INVALID_OPERATION) and may
 * run from any number of threads at once. They never fail for a bad ray: an invalid
 * ray (see CorayRay: NaN, a non-finite origin or direction, a zero direction,
 * tnear < 0 or tnear > tfar) simply misses (occluded = 0, no all-hits).
 * Errors common to all: CORAY_ERROR_INVALID_ARGUMENT for a dead scene or a NULL or
 * misaligned pointer; CORAY_ERROR_INVALID_OPERATION before the first commit or
 * while a commit of the scene is swapping in its new state.
 */

/** coray_intersect1 — METHOD: the first hit along one ray, into *hit. */
CORAY_API CorayStatus coray_intersect1(CorayScene scene, const CorayRay* ray, CorayHit* hit);

/** coray_occluded1 — METHOD: *occluded = 1 if anything lies on the ray's segment, else 0. */
CORAY_API CorayStatus coray_occluded1(CorayScene scene, const CorayRay* ray, int32_t* occluded);

/**
 * coray_intersect4/8/16 — METHOD: first hits of a packet. valid[i] != 0 marks lane
 * i active; inactive lanes of *hits are not written. Lanes whose direction signs
 * differ are traced as coherent sub-packets; the results equal those of
 * coray_intersect1 lane by lane (same primitive; t within a few ulps), except that
 * where a ray passes exactly through an edge or vertex shared by several triangles
 * at the same t, either of them may be reported.
 */
CORAY_API CorayStatus coray_intersect4(const int32_t* valid, CorayScene scene,
                                       const CorayRay4* rays, CorayHit4* hits);
CORAY_API CorayStatus coray_intersect8(const int32_t* valid, CorayScene scene,
                                       const CorayRay8* rays, CorayHit8* hits);
CORAY_API CorayStatus coray_intersect16(const int32_t* valid, CorayScene scene,
                                        const CorayRay16* rays, CorayHit16* hits);

/**
 * coray_occluded4/8/16 — METHOD: occluded[i] = 1 or 0 for each active lane;
 * inactive lanes are not written.
 */
CORAY_API CorayStatus coray_occluded4(const int32_t* valid, CorayScene scene,
                                      const CorayRay4* rays, int32_t* occluded);
CORAY_API CorayStatus coray_occluded8(const int32_t* valid, CorayScene scene,
                                      const CorayRay8* rays, int32_t* occluded);
CORAY_API CorayStatus coray_occluded16(const int32_t* valid, CorayScene scene,
                                       const CorayRay16* rays, int32_t* occluded);

/**
 * coray_intersect_packets16 — METHOD: first hits of `count` packets of 16 rays, the
 * large coherent packets of the API. Every run of four consecutive packets (64 rays:
 * an 8x8 pixel tile as four 4x4 packets, the shadow rays of 64 points towards one
 * light when traced from the light) whose active lanes share one origin and one
 * direction octant walks the kd-tree once, as a frustum: each node is decided for
 * all 64 rays with interval arithmetic, and at a leaf only the lanes whose segment
 * meets the leaf's cell test its triangles. Other runs are traced packet by packet.
 * Order the packets so that neighbours are coherent (4x4 pixel packets in Morton or
 * row order of 8x8 tiles); incoherent input costs no more than coray_intersect16 on
 * each packet.
 *
 * valid holds 16 entries per packet (lane i of packet p at valid[16 p + i], nonzero:
 * active); rays and hits are arrays of count packets, 64-byte aligned. Inactive lanes
 * of hits are not written. The results equal coray_intersect16's lane by lane, with
 * its caveat on rays through a shared edge or vertex. count may be 0 (the pointers may
 * then be NULL). Thread-safe like every query: many threads may trace one committed
 * scene at once.
 */
CORAY_API CorayStatus coray_intersect_packets16(const int32_t* valid, CorayScene scene,
                                                const CorayRay16* rays, CorayHit16* hits, size_t count);

/**
 * coray_occluded_packets16 — METHOD: occlusion of `count` packets of 16 rays, traced
 * as in coray_intersect_packets16; occluded[16 p + i] = 1 or 0 for each active lane i
 * of packet p (inactive lanes are not written).
 */
CORAY_API CorayStatus coray_occluded_packets16(const int32_t* valid, CorayScene scene,
                                               const CorayRay16* rays, int32_t* occluded, size_t count);

/**
 * coray_intersect_stream — METHOD: first hits of count arbitrary rays (AoS). The
 * library sorts them into coherent packets of its native width internally; rays that
 * share neither origin nor direction with their neighbours (bounce or ambient-occlusion
 * rays from all over a scene) are traced one by one instead, several at a time. With
 * the default (watertight) triangle test every hits[i] is bit for bit what
 * coray_intersect1 gives rays[i]. count may be 0 (rays and hits may then be NULL).
 * Runs on the calling thread: the device's `threads` do not split a stream; to use
 * several cores, call it from several threads on parts of the rays (the scene may be
 * shared).
 */
CORAY_API CorayStatus coray_intersect_stream(CorayScene scene, const CorayRay* rays,
                                             CorayHit* hits, size_t count);

/** coray_occluded_stream — METHOD: occluded[i] = 1 or 0 for rays[i] (as
 *  coray_occluded1 gives it; grouped as coray_intersect_stream groups). */
CORAY_API CorayStatus coray_occluded_stream(CorayScene scene, const CorayRay* rays,
                                            uint8_t* occluded, size_t count);

/**
 * coray_intersect_all1 — METHOD: every hit along the ray up to and including the
 * first opaque one, in increasing t: the hits on transparent geometry in front of
 * the first opaque hit, then that opaque hit (if any). A surface is reported once
 * even where the ray meets an edge or vertex shared by several of its triangles
 * (hits of one instance closer than 1e-6 * max(1, t) in t count as one).
 * Up to capacity hits are written (the nearest ones); *out_count receives the
 * total number found, which may exceed capacity. hits may be NULL if capacity is 0.
 */
CORAY_API CorayStatus coray_intersect_all1(CorayScene scene, const CorayRay* ray,
                                           CorayHit* hits, uint32_t capacity,
                                           uint32_t* out_count);

/* ------------------------------------------------------------------------------ */
/* Shading attributes of a geometry                                                 */

/**
 * coray_geometry_set_normals — METHOD: per-vertex shading normals, three floats per
 * vertex (stride as in coray_geometry_set_vertices; they need not be unit length,
 * the renderer normalizes the interpolated normal). NULL data with count 0 removes
 * them (the geometric normal is used). At commit the count must equal the vertex
 * count and every value be finite. Used by coray_render() only.
 * Errors: as coray_geometry_set_vertices().
 */
CORAY_API CorayStatus coray_geometry_set_normals(CorayGeometry geometry, const float* data,
                                                 size_t count, size_t stride_bytes,
                                                 CorayBufferMode mode);

/**
 * coray_geometry_set_texcoords — METHOD: per-vertex texture coordinates, two floats
 * (u, v) per vertex (stride 0 means 8; else at least 8, a multiple of 4); v = 0 is
 * the texture image's top row. NULL with count 0 removes them (every hit then has
 * uv = the hit's barycentrics). Checked at commit as the normals are.
 * Errors: as coray_geometry_set_vertices().
 */
CORAY_API CorayStatus coray_geometry_set_texcoords(CorayGeometry geometry, const float* data,
                                                   size_t count, size_t stride_bytes,
                                                   CorayBufferMode mode);

/**
 * coray_geometry_set_material — METHOD: the material of every triangle (NULL: the
 * default, a diffuse grey of reflectance 0.8). The geometry holds a reference. Takes
 * effect at the next commit of the scenes that use the geometry; an instance's own
 * material (coray_instance_set_material) overrides it.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handles, a material of another device).
 */
CORAY_API CorayStatus coray_geometry_set_material(CorayGeometry geometry, CorayMaterial material);

/**
 * coray_instance_set_material — METHOD: the instance's material, overriding its
 * geometry's (NULL: use the geometry's). Takes effect at the next scene commit.
 * Errors: as coray_geometry_set_material().
 */
CORAY_API CorayStatus coray_instance_set_material(CorayInstance instance, CorayMaterial material);

/* ------------------------------------------------------------------------------ */
/* Textures                                                                         */

/** How integer-encoded texels (PNG, JPEG) are read. Float images are always linear. */
typedef enum CorayTextureEncoding {
  CORAY_TEXTURE_SRGB = 0,   /* colour map: RGB decoded from sRGB */
  CORAY_TEXTURE_LINEAR = 1, /* data map: values as stored */
  CORAY_TEXTURE_ENCODING_FORCE32 = 0x7FFFFFFF
} CorayTextureEncoding;

/** Texture coordinates outside [0, 1), per axis. */
typedef enum CorayTextureWrap {
  CORAY_TEXTURE_WRAP_REPEAT = 0,
  CORAY_TEXTURE_WRAP_CLAMP = 1,
  CORAY_TEXTURE_WRAP_FORCE32 = 0x7FFFFFFF
} CorayTextureWrap;

/**
 * coray_texture_create_from_file — CONSTRUCTOR: reads a PNG, JPEG, Radiance HDR or
 * OpenEXR image (recognised by its bytes) and builds its mip pyramid (box-filtered
 * levels down to 1x1, sRGB decoded before filtering for CORAY_TEXTURE_SRGB). Wrap
 * starts as repeat on both axes.
 * Errors: CORAY_ERROR_IO (cannot open/read, message names the path),
 *   CORAY_ERROR_PARSE (not a decodable image), CORAY_ERROR_INVALID_ARGUMENT (NULL
 *   path/out, bad encoding), CORAY_ERROR_OUT_OF_MEMORY. Thread-safe.
 */
CORAY_API CorayStatus coray_texture_create_from_file(CorayDevice device, const char* path,
                                                     CorayTextureEncoding encoding,
                                                     CorayTexture* out_texture);

/**
 * coray_texture_create_from_rgba32f — CONSTRUCTOR: a texture from linear float RGBA
 * texels (copied), row 0 at the top; row_stride_bytes 0 means 16 * width. Every
 * value must be finite.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (size < 1 or above 2^28 texels, NULL data,
 *   a stride below 16 * width, a non-finite texel named by x, y, channel).
 */
CORAY_API CorayStatus coray_texture_create_from_rgba32f(CorayDevice device, uint32_t width,
                                                        uint32_t height, const float* rgba,
                                                        size_t row_stride_bytes,
                                                        CorayTexture* out_texture);

/** coray_texture_set_wrap — METHOD: wrap modes; take effect at the next scene commit
 * (a committed scene keeps the modes it was committed with).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, a value not a CorayTextureWrap). */
CORAY_API CorayStatus coray_texture_set_wrap(CorayTexture texture, CorayTextureWrap wrap_u,
                                             CorayTextureWrap wrap_v);

/** coray_texture_get_size — METHOD: level-0 size and the number of mip levels (each
 * output pointer may be NULL). Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle). */
CORAY_API CorayStatus coray_texture_get_size(CorayTexture texture, uint32_t* out_width,
                                             uint32_t* out_height, uint32_t* out_levels);

/* ------------------------------------------------------------------------------ */
/* Materials                                                                        */

typedef enum CorayMaterialType {
  CORAY_MATERIAL_PHONG = 0,      /* energy-normalized Phong: diffuse/pi + specular lobe */
  CORAY_MATERIAL_MIRROR = 1,     /* ideal mirror, reflectance = specular */
  CORAY_MATERIAL_DIELECTRIC = 2, /* glass: Fresnel reflection and refraction by ior */
  CORAY_MATERIAL_TABULATED = 3,  /* a measured or sampled BRDF table, created by
                                    coray_material_create_from_brdf() */
  CORAY_MATERIAL_TYPE_FORCE32 = 0x7FFFFFFF
} CorayMaterialType;

/**
 * A material's parameters (coray_material_desc_init() fills the defaults).
 * Phong: f = diffuse / pi + specular * (exponent + 2) / (2 pi) * cos^exponent(alpha),
 * alpha the angle between the light's mirror direction and the view direction; it
 * conserves energy when diffuse + specular <= 1 per channel, which is required.
 * Every type: emission (cd/m^2, seen directly and in reflections, lights nothing),
 * opacity in [0, 1] (below 1 the surface lets (1 - opacity) of the light through,
 * for camera and shadow rays). diffuse_texture multiplies diffuse by its RGB (and,
 * with texture_alpha_is_opacity, opacity by its alpha) at uv * uv_scale + uv_offset.
 * Tabulated: f = the table (RGB, 1/sr; docs/brdf_format.md) in the local shading
 * frame (normal = shading normal, tangent = dp/du of the texture coordinates, else the
 * first triangle edge); lit by the lights like Phong, no reflected rays; diffuse,
 * specular, exponent and textures do not apply (a texture is refused); emission and
 * opacity do. The render settings' ambient term reaches it times the table's
 * directional albedo at normal incidence (which also fills the albedo AOV).
 */
typedef struct CorayMaterialDesc {
  uint32_t struct_size;            /* sizeof(CorayMaterialDesc) */
  CorayMaterialType type;
  float diffuse[3];                /* reflectance in [0, 1]; default 0.8 grey */
  float specular[3];               /* [0, 1]; default 0 */
  float exponent;                  /* Phong exponent >= 0; default 32 */
  float ior;                       /* dielectric index of refraction in [1, 4]; default 1.5 */
  float transmission[3];           /* dielectric tint in [0, 1]; default 1 */
  float opacity;                   /* [0, 1]; default 1 */
  float emission[3];               /* cd/m^2 >= 0; default 0 */
  CorayTexture diffuse_texture;    /* NULL: none */
  uint32_t texture_alpha_is_opacity; /* 0 or 1 */
  float uv_scale[2];               /* default 1, 1 */
  float uv_offset[2];              /* default 0, 0 */
} CorayMaterialDesc;

/** coray_material_desc_init — fill *desc with the defaults, within desc->struct_size as
 * set by the caller (see "Descriptors" above). NULL: no-op. Thread-safe. */
CORAY_API void coray_material_desc_init(CorayMaterialDesc* desc);

/**
 * coray_material_create — CONSTRUCTOR: a material with desc's parameters (NULL:
 * defaults). It holds a reference to its texture.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT naming the first bad field and its value
 *   ("diffuse[1] + specular[1] = 1.3 > 1: the material would create energy").
 */
CORAY_API CorayStatus coray_material_create(CorayDevice device, const CorayMaterialDesc* desc,
                                            CorayMaterial* out_material);

/**
 * coray_material_create_from_brdf — CONSTRUCTOR: a tabulated material from a BRDF
 * table file: coray's binary or text format (docs/brdf_format.md; a table whose
 * directional albedo exceeds 1 + 1e-3 anywhere is refused) or a Mitsuba measured
 * tensor file (.pbsdf: its unpolarized part, resampled and renormalized to albedo <= 1),
 * told apart by their first bytes. desc (NULL: the defaults with type
 * CORAY_MATERIAL_TABULATED) gives emission and opacity; its type must be
 * CORAY_MATERIAL_TABULATED. The material keeps the table for its lifetime:
 * coray_material_set() may change the other fields (type stays tabulated, or becomes
 * another and may come back). Nothing is created on error.
 * Errors: CORAY_ERROR_IO (the file cannot be read; the message names the path),
 *   CORAY_ERROR_PARSE ("<path>: byte 24: ...", the energy refusal naming the incident
 *   angle), CORAY_ERROR_INVALID_ARGUMENT (NULL path/out, a bad desc field).
 *   Thread-safe.
 */
CORAY_API CorayStatus coray_material_create_from_brdf(CorayDevice device, const char* path,
                                                      const CorayMaterialDesc* desc,
                                                      CorayMaterial* out_material);

/**
 * coray_material_create_from_brdf_data — CONSTRUCTOR: as coray_material_create_from_brdf()
 * from the file's bytes in memory (size bytes, copied); name (may be NULL: "brdf data")
 * stands for the file in messages.
 */
CORAY_API CorayStatus coray_material_create_from_brdf_data(CorayDevice device, const void* data,
                                                           size_t size, const char* name,
                                                           const CorayMaterialDesc* desc,
                                                           CorayMaterial* out_material);

/**
 * coray_material_set — METHOD: replace every parameter (validated as at create; on
 * error nothing changes). Scenes see it at their next commit. A material made without
 * a BRDF table cannot become tabulated (INVALID_ARGUMENT).
 */
CORAY_API CorayStatus coray_material_set(CorayMaterial material, const CorayMaterialDesc* desc);

/** coray_material_get — METHOD: the current parameters (desc->struct_size set by the
 * caller; fields beyond it are not written). The texture handle is borrowed, not
 * retained: the material holds a reference on it, so it stays valid while the
 * material uses that texture, even if the caller released its own reference.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL desc, struct_size < 8). */
CORAY_API CorayStatus coray_material_get(CorayMaterial material, CorayMaterialDesc* desc);

/* ------------------------------------------------------------------------------ */
/* Lights                                                                           */

typedef enum CorayLightType {
  CORAY_LIGHT_OMNI = 0,     /* uniform point source: I = intensity (cd) */
  CORAY_LIGHT_SPOT = 1,     /* cone about direction, smooth edge inner..outer angle */
  CORAY_LIGHT_PARALLEL = 2, /* distant source along direction; intensity in lux; a disk
                               of angular_radius (the sun) or a point (0) */
  CORAY_LIGHT_DIRECTED = 3, /* cosine lobe: I = intensity * cos^exponent */
  CORAY_LIGHT_LINEAR = 4,   /* segment position .. position + edge_u of isotropic elements;
                               intensity = candela of the whole segment */
  CORAY_LIGHT_DISK = 5,     /* one-sided Lambertian disk (radius) facing direction;
                               intensity = candela along its normal */
  CORAY_LIGHT_RECTANGLE = 6, /* one-sided Lambertian parallelogram, corner position, edges
                               edge_u, edge_v, facing edge_u x edge_v; intensity = candela
                               along its normal */
  CORAY_LIGHT_GONIOMETRIC = 7, /* a luminaire measured on a photometric web (an IES file):
                               created by coray_light_create_from_ies(); intensity =
                               multiplier of the file's candela (1: as measured) */
  CORAY_LIGHT_TYPE_FORCE32 = 0x7FFFFFFF
} CorayLightType;

/**
 * A light's parameters (coray_light_desc_init() fills the defaults for a type).
 * intensity: candela along the brightest direction; for CORAY_LIGHT_PARALLEL the
 * illuminance in lux on a surface facing it. color: a relative RGB tint normalized to
 * luminance 1, so the luminous intensity is exactly `intensity`. A surface at
 * distance r whose normal makes angle theta with the direction to the light receives
 * E = I cos(theta) / r^2 lux. Angles are half-angles in radians,
 * 0 <= inner_angle <= outer_angle <= pi/2 (spot); direction need not be unit length.
 * Area lights (linear, disk, rectangle) are estimated with `samples` stratified
 * points per shading point, each with its own shadow ray (soft shadows); a
 * Lambertian area source of luminance L and area A has intensity = L * A. Near the
 * light the points are chosen by the solid angle it subtends (rectangles with
 * perpendicular edges, disks) or the angle (segments), far away by area: the estimate
 * is unbiased and no sample's weight grows without bound as a surface nears the light
 * (docs/rendering.md, section Area lights). The default of 16 samples was chosen by
 * measured time to error (docs/benchmarks.md): for rectangles and segments a light's
 * size away it is the fastest count to a 0.5% error at one pixel sample. A pixel's
 * samples and the light's are stratified together, so with samples_per_pixel = 4
 * about 4 light samples give the same error.
 * Parallel lights with angular_radius r > 0 (the sun, coray_light_create_sun()) are a
 * disk of half-angle r about -direction instead of one direction: soft shadows whose
 * penumbra is the disk's width (2 r times the distance to the occluding edge, across
 * the beam). The disk's luminance follows the linear limb-darkening law
 * L(mu) = L0 (1 - limb_darkening (1 - mu)) (mu: the cosine at the source's surface),
 * with L0 = intensity / (pi sin^2 r (1 - limb_darkening / 3)), so a surface facing it
 * still receives intensity lux and any surface with the whole disk above its horizon
 * intensity cos(theta). It is estimated with `samples` directions per shading point,
 * uniform in the disk's solid angle and stratified as the area lights' are
 * (docs/rendering.md, section The sun's disk); r = 0 (the default) is the exact
 * parallel light of one direction and one shadow ray, at its old cost.
 * Goniometric lights (type C photometry, docs/ies.md): I(direction) = intensity x the
 * web's candela, bilinear between its angles, times the lamp-tilt factor of a
 * TILT=INCLUDE file. `direction` is where the luminaire's nadir (vertical angle 0)
 * points, `edge_u` the direction of its horizontal angle 0 (the 0-180 plane; made
 * perpendicular to direction), `up` the world's up, from which the lamp's tilt is
 * measured for the TILT table.
 */
typedef struct CorayLightDesc {
  uint32_t struct_size;      /* sizeof(CorayLightDesc) */
  CorayLightType type;
  float position[3];
  float direction[3];
  float color[3];
  float intensity;
  float inner_angle;
  float outer_angle;
  float exponent;
  /* Area lights (appended in 0.1: a caller's older, smaller struct gets the defaults). */
  float edge_u[3];           /* linear: the segment; rectangle: first edge; default (1,0,0) */
  float edge_v[3];           /* rectangle: second edge; default (0,1,0) */
  float radius;              /* disk radius > 0; default 0.5 */
  uint32_t samples;          /* points per shading point, 1..4096, stratified; default 16 */
  /* Goniometric lights (appended in 0.1). */
  float up[3];               /* the world's up, for the lamp tilt; default (0,1,0) */
  /* Parallel lights (appended: a shorter struct_size gets the defaults, 0 and 0; other
     types ignore both). */
  float angular_radius;      /* the disk's half-angle in radians, [0, pi/2); 0: a point
                                (one direction); the sun's is about 0.2666 deg (0.2621 to
                                0.2710 over a year; coray_light_create_sun() uses the
                                mean, 0.26645 deg = 0.0046505 rad); with r > 0 `samples`
                                applies */
  float limb_darkening;      /* u of the linear law L(mu) = L0 (1 - u (1 - mu)), [0, 1];
                                0: a uniform disk (default); 0.6 is the grey-atmosphere
                                (Eddington) law I(mu) = (2 + 3 mu) / 5, near the sun's
                                measured darkening in the visible (Neckel and Labs
                                1994, Solar Physics 153, fit it per wavelength) */
} CorayLightDesc;

/** coray_light_desc_init — fill *desc with the defaults of type (100 cd, white,
 * position 0, direction -z, spot 0.3/0.5 rad, exponent 1, angular_radius 0 and
 * limb_darkening 0; goniometric: intensity 1, direction -y, edge_u +x).
 * Filled within desc->struct_size as set by the caller (see "Descriptors" above).
 * NULL: no-op. Thread-safe. */
CORAY_API void coray_light_desc_init(CorayLightType type, CorayLightDesc* desc);

/**
 * coray_light_create — CONSTRUCTOR (desc NULL: an omni light with the defaults).
 * The caller owns the one reference returned (coray_release()). Thread-safe.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT naming the bad field ("inner_angle = 0.3 rad
 * (...) is outside [0, outer_angle = 0.2 rad (...)]", "direction = (0, 0, 0) must be
 * non-zero"; for a parallel light "angular_radius = -0.1 rad (-5.73 deg) is outside
 * [0, pi/2)", likewise for r >= pi/2 and NaN, "limb_darkening = 1.5 is outside
 * [0, 1]", and with r > 0 "samples = 0 is outside [1, 4096]"), or
 * desc->struct_size < 8.
 */
CORAY_API CorayStatus coray_light_create(CorayDevice device, const CorayLightDesc* desc,
                                         CorayLight* out_light);
/**
 * coray_light_create_from_ies — CONSTRUCTOR: a goniometric light from an IES LM-63
 * file (1986, 1991, 1995, 2002, 2019; photometric type C; TILT=NONE, INCLUDE or a
 * TILT file beside it). desc gives position, orientation and multiplier (NULL: the
 * defaults of CORAY_LIGHT_GONIOMETRIC; its type must be CORAY_LIGHT_GONIOMETRIC). The
 * light keeps the photometry for its lifetime: coray_light_set() may move and re-aim
 * it (type stays goniometric). Nothing is created on error.
 * Errors: CORAY_ERROR_IO (the file cannot be read; the message names the path),
 *   CORAY_ERROR_PARSE ("<path>:<line>: <problem>", e.g. photometric type A or B),
 *   CORAY_ERROR_INVALID_ARGUMENT (NULL path/out, a bad desc field named).
 *   Thread-safe.
 */
CORAY_API CorayStatus coray_light_create_from_ies(CorayDevice device, const char* path,
                                                  const CorayLightDesc* desc, CorayLight* out_light);

/**
 * coray_light_create_from_ies_data — CONSTRUCTOR: as coray_light_create_from_ies() from
 * the file's bytes in memory (size bytes, copied; no terminating zero needed); name
 * (may be NULL: "ies data") prefixes parse messages. A TILT=<file> reference is
 * refused (there is no folder to read it from).
 */
CORAY_API CorayStatus coray_light_create_from_ies_data(CorayDevice device, const void* data, size_t size,
                                                       const char* name, const CorayLightDesc* desc,
                                                       CorayLight* out_light);

/**
 * coray_light_get_flux — METHOD: the light's total luminous flux in lumen as its
 * parameters give it now: omni and linear 4 pi I; spot 2 pi I ((1 - cos inner) +
 * (cos inner - cos outer) / 2); directed 2 pi I / (exponent + 1); disk and rectangle
 * pi I; goniometric the integral of the bilinear web (exact up to rounding) times
 * multiplier and tilt factor.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL out),
 *   CORAY_ERROR_INVALID_OPERATION (a parallel light: its flux is not finite).
 */
CORAY_API CorayStatus coray_light_get_flux(CorayLight light, double* out_lumens);

/** coray_light_set — METHOD: replace the parameters (validated as at create; on error
 * nothing changes); scenes see them at their next commit. A goniometric light keeps its
 * photometry; a light without one cannot become goniometric (INVALID_ARGUMENT). */
CORAY_API CorayStatus coray_light_set(CorayLight light, const CorayLightDesc* desc);
/** coray_light_get — METHOD: the current parameters, within desc->struct_size.
 * Errors (set and get): CORAY_ERROR_INVALID_ARGUMENT (dead handle, NULL desc,
 * struct_size < 8, a bad field named). */
CORAY_API CorayStatus coray_light_get(CorayLight light, CorayLightDesc* desc);

/**
 * coray_scene_attach_light — METHOD: add a light (the scene holds a reference); it
 * lights the scene from the next commit. *out_light_id (may be NULL) receives its id
 * in this scene for coray_scene_detach_light(). A light may be attached to several
 * scenes, and to one scene once.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handles, other device, already attached).
 */
CORAY_API CorayStatus coray_scene_attach_light(CorayScene scene, CorayLight light,
                                               uint32_t* out_light_id);
/** coray_scene_detach_light — METHOD: remove it from the next commit on (its id may be
 * reused). Errors: CORAY_ERROR_INVALID_ARGUMENT for an id not attached. */
CORAY_API CorayStatus coray_scene_detach_light(CorayScene scene, uint32_t light_id);

/**
 * coray_scene_get_light — CONSTRUCTOR: a new handle (one reference, the caller
 * releases it) to the light attached with this id, e.g. one that coray_scene_load()
 * made (file order: the file's lights get ids 0, 1, ... before a daylight's sun).
 * coray_light_get/coray_light_set work on it as on a light the caller made; a change
 * reaches every scene the light is attached to at that scene's next commit. Each call
 * returns a new handle.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead scene handle, NULL out_light, or
 * "light_id = N is not attached to this scene"); *out_light is then untouched.
 * Not thread-safe with attach/detach of the same scene.
 */
CORAY_API CorayStatus coray_scene_get_light(CorayScene scene, uint32_t light_id, CorayLight* out_light);

/* ------------------------------------------------------------------------------ */
/* Camera                                                                           */

typedef enum CorayCameraType {
  CORAY_CAMERA_PINHOLE = 0,
  CORAY_CAMERA_THIN_LENS = 1, /* depth of field: aperture_radius, focus_distance */
  CORAY_CAMERA_TYPE_FORCE32 = 0x7FFFFFFF
} CorayCameraType;

/**
 * A camera at position looking at look_at, with up giving the roll. The image spans
 * vertical_fov_degrees (0 < fov < 180) vertically; the horizontal extent follows from
 * the framebuffer's aspect (square pixels). Thin lens: a lens disk of
 * aperture_radius (world units) focused at focus_distance along the view axis
 * (<= 0: the distance to look_at).
 */
typedef struct CorayCameraDesc {
  uint32_t struct_size;  /* sizeof(CorayCameraDesc) */
  CorayCameraType type;
  float position[3];
  float look_at[3];
  float up[3];
  float vertical_fov_degrees;
  float aperture_radius;
  float focus_distance;
} CorayCameraDesc;

/** coray_camera_desc_init — defaults: pinhole at (0,0,5) looking at 0, up +y, 45 deg;
 * filled within desc->struct_size as set by the caller (see "Descriptors" above).
 * NULL: no-op. Thread-safe. */
CORAY_API void coray_camera_desc_init(CorayCameraDesc* desc);
/** coray_camera_create — CONSTRUCTOR (desc NULL: the defaults). Errors:
 * CORAY_ERROR_INVALID_ARGUMENT naming the bad field ("look_at = (0, 0, 5) equals
 * position", "up = (0, 0, 2) is parallel to the view direction"). */
CORAY_API CorayStatus coray_camera_create(CorayDevice device, const CorayCameraDesc* desc,
                                          CorayCamera* out_camera);
/** coray_camera_set — METHOD: replace the parameters (validated as at create; on error
 * nothing changes). A render copies them when it starts. */
CORAY_API CorayStatus coray_camera_set(CorayCamera camera, const CorayCameraDesc* desc);
/** coray_camera_get — METHOD: the current parameters, within desc->struct_size.
 * Errors (set and get): as coray_light_set()/coray_light_get(). */
CORAY_API CorayStatus coray_camera_get(CorayCamera camera, CorayCameraDesc* desc);

/* ------------------------------------------------------------------------------ */
/* Framebuffer                                                                      */

/** Planes of a framebuffer. The AOV values are bits for coray_framebuffer_create(). */
typedef enum CorayFramebufferPlane {
  CORAY_PLANE_RGBA = 0,          /* always there: 4 floats, linear RGB cd/m^2 + alpha */
  CORAY_PLANE_DEPTH = 1,         /* 1 float: t of the primary hit (+inf: none) */
  CORAY_PLANE_NORMAL = 2,        /* 3 floats: world shading normal */
  CORAY_PLANE_ALBEDO = 4,        /* 3 floats: diffuse reflectance */
  CORAY_PLANE_PRIMITIVE_ID = 8,  /* 1 uint32: primitive id (CORAY_INVALID_ID: none) */
  CORAY_PLANE_FORCE32 = 0x7FFFFFFF
} CorayFramebufferPlane;

/**
 * coray_framebuffer_create — CONSTRUCTOR: width x height pixels (each 1..65536) with
 * the AOV planes in aovs (an OR of CORAY_PLANE_DEPTH/NORMAL/ALBEDO/PRIMITIVE_ID).
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (size, unknown bits), CORAY_ERROR_OUT_OF_MEMORY.
 */
CORAY_API CorayStatus coray_framebuffer_create(CorayDevice device, uint32_t width,
                                               uint32_t height, uint32_t aovs,
                                               CorayFramebuffer* out_framebuffer);

/** coray_framebuffer_get_size — METHOD: width, height and AOV bits (pointers may be NULL). */
CORAY_API CorayStatus coray_framebuffer_get_size(CorayFramebuffer framebuffer,
                                                 uint32_t* out_width, uint32_t* out_height,
                                                 uint32_t* out_aovs);

/**
 * coray_framebuffer_map — METHOD: a plane's memory, without a copy. *out_data points
 * at row 0 (the top row); row y starts at byte y * *out_row_stride_bytes. The memory
 * stays valid while the framebuffer lives; a render writes it, so do not read it
 * during a coray_render() into the same framebuffer.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (a plane the framebuffer lacks, NULL outs).
 */
CORAY_API CorayStatus coray_framebuffer_map(CorayFramebuffer framebuffer,
                                            CorayFramebufferPlane plane, void** out_data,
                                            size_t* out_row_stride_bytes);

typedef enum CorayTonemapOperator {
  CORAY_TONEMAP_REINHARD = 0, /* photographic operator (key, white) on the log-average */
  CORAY_TONEMAP_EXPOSURE = 1, /* scale by 2^exposure_ev */
  CORAY_TONEMAP_CLAMP = 2,    /* values as display values */
  CORAY_TONEMAP_OPERATOR_FORCE32 = 0x7FFFFFFF
} CorayTonemapOperator;

typedef enum CorayOutputEncoding {
  CORAY_ENCODING_SRGB = 0,
  CORAY_ENCODING_GAMMA = 1,
  CORAY_ENCODING_LINEAR = 2,
  CORAY_ENCODING_FORCE32 = 0x7FFFFFFF
} CorayOutputEncoding;

/** Tone mapping parameters (coray_tonemap_desc_init(): Reinhard, key 0.18, auto white, sRGB). */
typedef struct CorayTonemapDesc {
  uint32_t struct_size;        /* sizeof(CorayTonemapDesc) */
  CorayTonemapOperator op;
  float key;                   /* Reinhard key, > 0 */
  float white;                 /* Reinhard white point in scaled units; <= 0: auto */
  float log_average;           /* > 0: use this log-average luminance (cd/m^2) */
  float exposure_ev;           /* CORAY_TONEMAP_EXPOSURE */
  CorayOutputEncoding encoding;
  float gamma;                 /* CORAY_ENCODING_GAMMA */
  uint32_t dither;             /* 0 or 1 */
} CorayTonemapDesc;

/** coray_tonemap_desc_init — fill *desc with the defaults given at the struct.
 * Filled within desc->struct_size as set by the caller (see "Descriptors" above).
 * NULL: no-op. Thread-safe. */
CORAY_API void coray_tonemap_desc_init(CorayTonemapDesc* desc);

/**
 * coray_framebuffer_tonemap_rgba8 — METHOD: tone map the RGBA plane into 8-bit RGBA
 * (dst row y at dst + y * dst_row_stride_bytes, >= 4 * width; 0 means 4 * width).
 * desc NULL: defaults. Runs on the device's threads. The Reinhard operator's
 * statistics (log-average, white point) come from the reduced luminance copy the last
 * coray_render() made tile by tile, so that the image is read once; they are measured
 * from the pixels instead once the RGBA plane has ever been mapped (the caller may
 * have written through the pointer), and after a cancelled render. The output is the
 * same either way, bit for bit.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (NULL dst, short stride, a bad desc field
 *   named), CORAY_ERROR_INVALID_OPERATION while a render into the framebuffer runs.
 * Thread-safe with other tone mappings and writes of the same framebuffer.
 */
CORAY_API CorayStatus coray_framebuffer_tonemap_rgba8(CorayFramebuffer framebuffer,
                                                      const CorayTonemapDesc* desc, uint8_t* dst,
                                                      size_t dst_row_stride_bytes);

/** Flags of coray_framebuffer_write_exr(). */
typedef enum CorayExrFlags {
  CORAY_EXR_HALF = 0,   /* 16-bit half channels (default) */
  CORAY_EXR_FLOAT = 1,  /* 32-bit float channels */
  CORAY_EXR_AOVS = 2,   /* also write every AOV plane as a layer */
  CORAY_EXR_FLAGS_FORCE32 = 0x7FFFFFFF
} CorayExrFlags;

/** coray_framebuffer_write_exr — METHOD: write an OpenEXR file (linear cd/m^2).
 * Errors: CORAY_ERROR_IO naming the path; CORAY_ERROR_INVALID_ARGUMENT (NULL path,
 * unknown flag bits); CORAY_ERROR_INVALID_OPERATION while a render into it runs. */
CORAY_API CorayStatus coray_framebuffer_write_exr(CorayFramebuffer framebuffer, const char* path,
                                                  uint32_t flags);
/** coray_framebuffer_write_png — METHOD: tone map (desc NULL: defaults) and write an
 * 8-bit PNG (encoded as desc says: sRGB by default). Errors: CORAY_ERROR_IO naming the
 * path; otherwise as coray_framebuffer_tonemap_rgba8(). */
CORAY_API CorayStatus coray_framebuffer_write_png(CorayFramebuffer framebuffer, const char* path,
                                                  const CorayTonemapDesc* desc);

/* ------------------------------------------------------------------------------ */
/* Rendering                                                                        */

/**
 * Anti-aliasing modes (CorayRenderSettings.aa_mode). Fixed values; new modes may be
 * added. docs/rendering.md ("Adaptive anti-aliasing") describes the adaptive ones.
 */
typedef enum CorayAaMode {
  CORAY_AA_UNIFORM = 0,       /* samples_per_pixel stratified jitter samples (1: the centre) */
  CORAY_AA_OFF = 1,           /* one sample at the pixel centre, whatever samples_per_pixel says */
  CORAY_AA_ADAPTIVE = 2,      /* more rays at discontinuities, more light samples at noise; 4x visibility map */
  CORAY_AA_ADAPTIVE_HIGH = 3, /* the same with a 6x visibility map */
  CORAY_AA_MODE_FORCE32 = 0x7FFFFFFF
} CorayAaMode;

/** How to render (coray_render_settings_init() fills the defaults). */
typedef struct CorayRenderSettings {
  uint32_t struct_size;        /* sizeof(CorayRenderSettings) */
  uint32_t samples_per_pixel;  /* >= 1; default 1 (pixel centre), else stratified jitter */
  uint32_t max_depth;          /* reflection/refraction bounces; default 5 */
  uint32_t seed;               /* same seed, same image, at any thread count; default 0 */
  float background[3];         /* radiance of rays that miss, cd/m^2; default 0 */
  float ambient[3];            /* constant term: adds ambient * diffuse reflectance, cd/m^2 */
  uint32_t width, height;      /* suggested framebuffer size (scene files set it); 640x480 */
  uint32_t aa_mode;            /* a CorayAaMode; default CORAY_AA_UNIFORM (appended field:
                                  a shorter struct_size gets the default) */
  /* Appended (a shorter struct_size gets the defaults, 0): a window of a larger image,
     for a frame rendered in pieces (tiles on several machines). image_width x
     image_height (each 1..65536) is the whole image the camera spans; 0 x 0: the
     framebuffer is the whole image (window_x, window_y must then be 0). Otherwise the
     framebuffer holds the image's pixels from (window_x, window_y) on and must lie
     inside the image; every pixel and AOV value is bit-identical to the same pixel of a
     render of the whole image with the same settings, in every aa_mode. A window whose
     corners lie on the image's 64-pixel tile grid (or its right and bottom edges) costs
     nothing extra; the 64 x 64 tiles a window off the grid cuts are rendered whole. */
  uint32_t image_width, image_height;
  uint32_t window_x, window_y;
} CorayRenderSettings;

/** coray_render_settings_init — fill *settings with the defaults given at the struct.
 * Filled within settings->struct_size as set by the caller (see "Descriptors" above).
 * NULL: no-op. Thread-safe. */
CORAY_API void coray_render_settings_init(CorayRenderSettings* settings);

/** What a render did. */
typedef struct CorayRenderStats {
  uint32_t struct_size;        /* sizeof(CorayRenderStats) */
  double seconds;              /* wall time */
  uint64_t primary_rays;
  uint64_t shadow_rays;
  uint64_t secondary_rays;     /* reflection and refraction */
  /* Appended (a shorter struct_size does not receive them). primary_rays counts the
     shaded camera rays of every mode, so primary_rays / pixels is the rays per pixel. */
  uint64_t visibility_rays;    /* adaptive AA: samples of the visibility maps (id-only rays, or
                                  as many rasterized samples); else 0 */
  uint64_t refined_pixels;     /* adaptive AA: pixels that needed more than their corners */
} CorayRenderStats;

/**
 * Progress callback: fraction in [0, 1] of the tiles done, called from the thread
 * that called coray_render() (never concurrently), at least once per finished
 * batch of tiles and once with 1.0 at the end. Return non-zero to cancel.
 */
typedef int (*CorayProgressCallback)(void* user_data, float fraction);

/**
 * coray_render — METHOD: render the committed scene through camera into framebuffer
 * (every pixel and AOV plane is written): 64x64 tiles on the device's threads, primary
 * packets of the device's width, Whitted tracing with shadow, reflection and
 * refraction packets. The RGBA plane receives linear RGB in cd/m^2 and coverage alpha.
 * settings NULL: defaults. stats (NULL allowed) receives what the render did.
 * Errors: CORAY_ERROR_INVALID_OPERATION (scene never committed, a commit swapping,
 *   or the framebuffer in use by another render, tone mapping or write),
 *   CORAY_ERROR_INVALID_ARGUMENT (dead handles, objects of another device, bad
 *   settings named, a window that the framebuffer overhangs ("window_x + framebuffer
 *   width = 960 + 128 > image_width = 1024"), settings or stats struct_size < 8),
 *   CORAY_ERROR_CANCELLED (the callback asked to stop: the framebuffer then holds the
 *   finished tiles, the others are cleared; stats are not written).
 * Renders into different framebuffers may run concurrently. The render reads the
 * scene's committed state for its whole duration: a coray_scene_commit() of the scene
 * meanwhile waits for it to finish before swapping (refusing new queries while it
 * waits), so commit between frames.
 */
CORAY_API CorayStatus coray_render(CorayScene scene, CorayCamera camera,
                                   CorayFramebuffer framebuffer,
                                   const CorayRenderSettings* settings,
                                   CorayProgressCallback progress, void* user_data,
                                   CorayRenderStats* stats);

/* ------------------------------------------------------------------------------ */
/* Scene files                                                                      */

/**
 * coray_scene_load — CONSTRUCTOR: load a scene file (by extension: .json coray's
 * format, see docs/scene_format.md; .gltf/.glb glTF 2.0 with KHR_lights_punctual;
 * .obj with its .mtl) into a new committed scene. *out_camera (may be NULL) receives
 * the file's camera (or a default one framing the scene) as a new reference;
 * *settings (may be NULL; struct_size set) and *tonemap (may be NULL) receive the
 * file's render and tone mapping settings (defaults where it has none).
 * Errors: CORAY_ERROR_IO (a file cannot be read), CORAY_ERROR_PARSE (bad syntax or
 *   values; the message names the file, the position and the problem),
 *   CORAY_ERROR_INVALID_ARGUMENT (NULL path or out_scene). On any error no object is
 *   created and the outputs are untouched.
 */
CORAY_API CorayStatus coray_scene_load(CorayDevice device, const char* path,
                                       CorayScene* out_scene, CorayCamera* out_camera,
                                       CorayRenderSettings* settings,
                                       CorayTonemapDesc* tonemap);

/* ------------------------------------------------------------------------------ */
/* Illuminance                                                                      */

/** Settings of coray_illuminance() (NULL: defaults, seed 0, first index 0). */
typedef struct CorayIlluminanceSettings {
  uint32_t struct_size; /* sizeof(CorayIlluminanceSettings) */
  uint32_t seed;        /* area-light sampling: sensor i uses (seed, first_index + i) */
  /* Appended (a shorter struct_size gets 0): the index of this call's first sensor in a
     larger set, so that a set split into chunks (on several threads or machines) gives
     each sensor the lux of one call over the whole set, bit for bit. */
  uint64_t first_index;
} CorayIlluminanceSettings;

/**
 * coray_illuminance — METHOD: the illuminance in lux at count sensor points, each
 * facing its normal, from the scene's lights with the shadows and transparent
 * attenuation of a render (area lights with their own sample counts):
 * E = sum of I cos(theta) / r^2 over visible lights. points and normals hold three
 * floats per sensor (x, y, z), packed; a normal need not be unit length. The figure
 * a lighting designer checks on a work plane. The result for a sensor does not
 * depend on the thread count or on the other sensors (only on its index,
 * settings->first_index + i).
 * Errors: CORAY_ERROR_INVALID_OPERATION (scene never committed, or a commit running),
 *   CORAY_ERROR_INVALID_ARGUMENT (NULL arrays with count > 0, a non-finite
 *   coordinate or a zero normal, named by index: "normal 12 is (0, 0, 0)").
 * Thread-safe with queries and renders of the same scene.
 */
CORAY_API CorayStatus coray_illuminance(CorayScene scene, const float* points, const float* normals,
                                        size_t count, float* out_lux,
                                        const CorayIlluminanceSettings* settings);

/* ------------------------------------------------------------------------------ */
/* Environment                                                                      */

/**
 * How an equirectangular panorama surrounds the scene (coray_environment_desc_init():
 * scale 1, no rotation, up +Y, 16 samples). The panorama's row 0 is the zenith, its
 * column 0 looks down -Z (before the rotation); texel values times scale are the
 * radiance in cd/m^2. up maps the panorama's zenith onto a world direction (e.g.
 * (0, 0, 1) for z-up scenes); rotation_degrees then turns it about that axis.
 */
typedef struct CorayEnvironmentDesc {
  uint32_t struct_size;     /* sizeof(CorayEnvironmentDesc) */
  float scale;              /* >= 0 */
  float rotation_degrees;   /* about up, right-handed */
  float up[3];              /* non-zero */
  uint32_t samples;         /* importance samples per shading point, 1..4096 */
} CorayEnvironmentDesc;

/** coray_environment_desc_init — fill *desc with the defaults given at the struct.
 * Filled within desc->struct_size as set by the caller (see "Descriptors" above).
 * NULL: no-op. Thread-safe. */
CORAY_API void coray_environment_desc_init(CorayEnvironmentDesc* desc);

/**
 * coray_scene_set_environment — METHOD: light the scene with an HDR panorama (an
 * equirectangular texture: EXR or HDR, or any texture) and show it to rays that miss,
 * from the next commit on; NULL texture removes it (misses then see the background).
 * The panorama is importance sampled by luminance for Phong surfaces and for
 * coray_illuminance(). The scene keeps what it needs of the texture (its texels at
 * this call); later texture changes do not reach it.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT (dead handles, another device, a bad desc field
 *   named, negative or non-finite texels).
 */
CORAY_API CorayStatus coray_scene_set_environment(CorayScene scene, CorayTexture texture,
                                                  const CorayEnvironmentDesc* desc);

/* ------------------------------------------------------------------------------ */
/* Daylight: the sun and a clear sky for a place and a time                        */

/**
 * Where, when and how the scene is oriented (coray_daylight_desc_init(): 2000-01-01
 * 12:00 UTC at (0, 0), standard atmosphere, turbidity 3, black ground, up +Y, north
 * -Z, a 256 x 128 sky sampled 64 times, the sun a uniform disk of 0.26645 deg). Local time = UTC + timezone_hours (no
 * daylight-saving lookup). Latitude north positive, longitude east positive, degrees.
 * The sun position is the NREL SPA (+-0.0003 degrees); the sun's illuminance follows
 * the air mass (Kasten-Young); the sky is Preetham et al. 1999 (docs/natural_light.md).
 */
typedef struct CorayDaylightDesc {
  uint32_t struct_size;       /* sizeof(CorayDaylightDesc) */
  int32_t year, month, day;   /* -2000..6000, 1..12, 1..days of the month */
  int32_t hour, minute;       /* 0..24, 0..59, local time */
  double second;              /* [0, 60) */
  double timezone_hours;      /* local - UTC, [-18, 18] */
  double latitude, longitude; /* degrees */
  double elevation_m;         /* above the ellipsoid */
  double pressure_mbar;       /* annual mean, [0, 5000]; 0: no refraction */
  double temperature_c;       /* annual mean */
  double turbidity;           /* 1.7..10: 2 very clear, 3 clear, 6 hazy */
  double ground_albedo;       /* [0, 1]: the ground below the horizon in the sky */
  float up[3];                /* the scene's up */
  float north[3];             /* geographic north in the scene, perpendicular to up */
  uint32_t sky_width, sky_height; /* the baked sky panorama, 8..8192 x 4..4096 */
  uint32_t sky_samples;       /* environment importance samples, 1..4096 */
  /* Appended (a shorter struct_size gets the defaults): the sun light's disk
     (CorayLightDesc angular_radius and limb_darkening, for coray_light_create_sun()). */
  double sun_angular_radius_degrees; /* [0, 90); default 0.26645, the sun's mean apparent
                                        radius (it varies +-1.7% over the year); 0: a
                                        parallel light of one direction (hard shadows) */
  double sun_limb_darkening;  /* [0, 1], the linear law's u; default 0 (uniform); 0.6 is
                                 the sun in the visible (see CorayLightDesc) */
} CorayDaylightDesc;

/** What a daylight desc gives: the sun position and the illuminances. */
typedef struct CorayDaylightInfo {
  uint32_t struct_size;          /* set by the caller: sizeof(CorayDaylightInfo) */
  double zenith_degrees;         /* topocentric, refracted */
  double azimuth_degrees;        /* from north, eastward */
  float to_sun[3];               /* unit, scene axes */
  double sun_illuminance_lux;    /* on a surface facing the sun; 0 at night */
  double sky_horizontal_lux;     /* the sky's illuminance on a horizontal surface */
} CorayDaylightInfo;

/** coray_daylight_desc_init — fill *desc with the defaults given at the struct.
 * Filled within desc->struct_size as set by the caller (see "Descriptors" above).
 * NULL: no-op. Thread-safe. */
CORAY_API void coray_daylight_desc_init(CorayDaylightDesc* desc);

/**
 * coray_daylight_compute — the sun position and illuminances of desc, no scene
 * involved (the sky is baked to integrate sky_horizontal_lux). info->struct_size set
 * by the caller; fields beyond it are not written.
 * Errors: CORAY_ERROR_INVALID_ARGUMENT naming the bad field ("desc->month = 13 ...",
 *   "north = (0, 1, 0) is not perpendicular to up = (0, 1, 0)"), NULL pointers.
 *   Thread-safe.
 */
CORAY_API CorayStatus coray_daylight_compute(const CorayDaylightDesc* desc, CorayDaylightInfo* info);

/**
 * coray_light_create_sun — CONSTRUCTOR: the sun of desc as a parallel light
 * (direction = -to_sun, intensity = sun_illuminance_lux, white) with the sun's disk:
 * angular_radius = desc->sun_angular_radius_degrees in radians (by default the real
 * sun's, 0.26645 deg = 0.0046505 rad: soft shadows whose penumbra is 0.0093 times the
 * distance from the occluding edge, across the beam), limb_darkening =
 * desc->sun_limb_darkening, and the default 16 samples per shading point
 * (coray_light_set() changes them; sun_angular_radius_degrees = 0 gives the old hard
 * shadows of one direction at the cost of one shadow ray). At night its intensity is
 * 0. Attach it like any light. The caller owns the one reference returned.
 * Thread-safe.
 * Errors: as coray_daylight_compute(), and CORAY_ERROR_INVALID_ARGUMENT naming
 *   "sun_angular_radius_degrees = 90 is outside [0, 90)" (also NaN) or
 *   "sun_limb_darkening = 2 is outside [0, 1]".
 */
CORAY_API CorayStatus coray_light_create_sun(CorayDevice device, const CorayDaylightDesc* desc,
                                             CorayLight* out_light);

/**
 * coray_scene_set_sky — METHOD: the clear sky of desc as the scene's environment
 * (replacing any), from the next commit: it lights Phong and tabulated surfaces and is
 * seen by rays that miss. The sun's disc is not in it (use coray_light_create_sun()).
 * At night (the sun's centre below the horizon) the scene gets no environment.
 * Errors: as coray_daylight_compute(), dead scene handle.
 */
CORAY_API CorayStatus coray_scene_set_sky(CorayScene scene, const CorayDaylightDesc* desc);

#ifdef __cplusplus
}
#endif

#endif /* CORAY_H */
