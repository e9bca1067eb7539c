//! `Scene`: instances and a top-level kd-tree over them (`CorayScene`), and the ray
//! queries.

use std::ops::BitOr;
use std::ptr::{self, NonNull};
use std::sync::{Arc, Mutex};

use coray_sys as sys;

use crate::daylight::DaylightDesc;
use crate::device::{Device, DeviceShared};
use crate::error::{check, Error, Result, Status};
use crate::geometry::BuildQuality;
use crate::handle::{handle_impls, lock};
use crate::instance::Instance;
use crate::light::Light;
use crate::ray::{Hit, Hit16, Hit4, Hit8, Ray, Ray16, Ray4, Ray8};
use crate::texture::Texture;

/// Scene flags (`CoraySceneFlags`), combined with `|`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct SceneFlags(u32);

impl SceneFlags {
    /// Default: the watertight triangle test (Woop, Benthin, Wald 2013), the same bits
    /// from single rays, packets and streams; top-level tree built for speed of queries.
    pub const DEFAULT: SceneFlags = SceneFlags(sys::CORAY_SCENE_DEFAULT);
    /// The watertight test, which is the default: kept for code written before it was.
    /// Cannot be combined with [`SceneFlags::FAST_TRIANGLES`].
    pub const ROBUST: SceneFlags = SceneFlags(sys::CORAY_SCENE_ROBUST);
    /// Instances move often: the top-level tree is built for build speed, at
    /// [`BuildQuality::Low`] whatever [`Scene::set_build_quality`] says.
    pub const DYNAMIC: SceneFlags = SceneFlags(sys::CORAY_SCENE_DYNAMIC);
    /// Wald's projection test instead of the watertight one: about 10% of rays aimed
    /// exactly at a shared edge pass through, and it needs 48 more bytes a triangle.
    pub const FAST_TRIANGLES: SceneFlags = SceneFlags(sys::CORAY_SCENE_FAST_TRIANGLES);

    /// The flags of raw bits.
    pub const fn from_bits(bits: u32) -> SceneFlags {
        SceneFlags(bits)
    }
    /// The raw bits.
    pub const fn bits(self) -> u32 {
        self.0
    }
    /// Whether all bits of `other` are set.
    pub const fn contains(self, other: SceneFlags) -> bool {
        self.0 & other.0 == other.0
    }
}

impl BitOr for SceneFlags {
    type Output = SceneFlags;
    fn bitor(self, rhs: SceneFlags) -> SceneFlags {
        SceneFlags(self.0 | rhs.0)
    }
}

/// Statistics of a scene's committed state (`CoraySceneInfo`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SceneInfo {
    pub instance_count: u32,
    /// Over all instances (instanced triangles count again).
    pub triangle_count: u64,
    pub bounds_lo: [f32; 3],
    pub bounds_hi: [f32; 3],
    pub top_node_count: u32,
    pub top_depth: u32,
    /// Wall time of the last top-level build.
    pub top_build_seconds: f64,
    /// Successful commits so far.
    pub commit_count: u64,
    pub committed: bool,
    pub flags: SceneFlags,
    /// The level the committed top-level tree was built with: the scene's build
    /// quality, or `Low` under [`SceneFlags::DYNAMIC`] (`Low` before the first commit).
    pub top_build_quality: BuildQuality,
}

/// How an equirectangular panorama surrounds a scene (`CorayEnvironmentDesc`), for
/// [`Scene::set_environment`]. [`Default`] gives the defaults of
/// `coray_environment_desc_init`: scale 1, no rotation, up +y, 16 samples.
///
/// The panorama's row 0 is the zenith, its column 0 looks down -z (before the
/// rotation); texel values times `scale` are the radiance in cd/m^2. `up` maps the
/// zenith onto a world direction (`[0.0, 0.0, 1.0]` for z-up scenes);
/// `rotation_degrees` then turns it about that axis (right-handed).
///
/// ```
/// let desc = coray::EnvironmentDesc { samples: 256, ..Default::default() };
/// assert_eq!((desc.scale, desc.up, desc.samples), (1.0, [0.0, 1.0, 0.0], 256));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvironmentDesc {
    /// Radiance scale, >= 0.
    pub scale: f32,
    /// Rotation about `up`, degrees, right-handed.
    pub rotation_degrees: f32,
    /// The world direction of the panorama's zenith; non-zero.
    pub up: [f32; 3],
    /// Importance samples per shading point, 1..4096.
    pub samples: u32,
}

impl Default for EnvironmentDesc {
    fn default() -> EnvironmentDesc {
        let mut d = sys::CorayEnvironmentDesc::default();
        // SAFETY: a valid, writable descriptor of this header's size.
        unsafe { sys::coray_environment_desc_init(&mut d) };
        EnvironmentDesc { scale: d.scale, rotation_degrees: d.rotation_degrees, up: d.up, samples: d.samples }
    }
}

impl EnvironmentDesc {
    /// The C descriptor.
    pub fn to_raw(&self) -> sys::CorayEnvironmentDesc {
        let mut d = sys::CorayEnvironmentDesc::default();
        // SAFETY: as in `default`.
        unsafe { sys::coray_environment_desc_init(&mut d) };
        d.scale = self.scale;
        d.rotation_degrees = self.rotation_degrees;
        d.up = self.up;
        d.samples = self.samples;
        d
    }
}

/// A scene: attached instances and a top-level kd-tree over them (`CorayScene`).
///
/// Changes ([`attach`](Scene::attach), [`detach`](Scene::detach),
/// [`set_flags`](Scene::set_flags), [`commit`](Scene::commit)) take `&mut self`; the
/// queries take `&self` and may run from any number of threads at once on a
/// committed scene (share it as `Arc<Scene>`).
///
/// ```
/// let device = coray::Device::with_defaults()?;
/// let mut triangle = coray::Geometry::new(&device)?;
/// triangle.set_vertices(&[[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]])?;
/// triangle.set_indices(&[[0, 1, 2]])?;
/// triangle.commit()?;
/// let mut scene = coray::Scene::new(&device)?;
/// let id = scene.attach(&coray::Instance::new(&device, &triangle)?)?;
/// scene.commit()?;
///
/// let hit = scene.intersect(&coray::Ray::new([0.0, 0.0, -2.0], [0.0, 0.0, 1.0]))?;
/// assert!(hit.is_hit());
/// assert!((hit.t - 2.0).abs() < 1e-5);
/// assert_eq!((hit.instance_id, hit.primitive_id), (id, 0));
/// assert!(!scene.occluded(&coray::Ray::new([0.0, 0.0, -2.0], [0.0, 0.0, -1.0]))?);
/// # Ok::<(), coray::Error>(())
/// ```
pub struct Scene {
    raw: NonNull<sys::CoraySceneImpl>,
    state: Arc<Mutex<()>>,
    device: Arc<DeviceShared>,
}

handle_impls!(Scene, sys::CorayScene, "scene");

// SAFETY: coray.h lets objects move between threads. Changes take `&mut self` and
// the mutex shared by all clones, so changes to one scene are serialized.
unsafe impl Send for Scene {}
// SAFETY: coray.h: "Queries (coray_intersect*, coray_occluded*) on a committed scene
// may run from any number of threads at once", and a query racing a commit (made
// through another clone) is detected and reported as CORAY_ERROR_INVALID_OPERATION,
// never undefined behaviour. `info` takes the changes' mutex (get_info is not
// thread-safe with a commit).
unsafe impl Sync for Scene {}

fn length_mismatch(what: &str, a: usize, b: usize) -> Error {
    Error::new(Status::InvalidArgument, format!("{what}: {a} rays but room for {b} results"))
}

impl Scene {
    /// An empty scene (`coray_scene_create`). An empty committed scene is valid:
    /// every ray misses.
    pub fn new(device: &Device) -> Result<Scene> {
        let mut raw: sys::CorayScene = ptr::null_mut();
        // SAFETY: live device, valid out pointer.
        check(unsafe { sys::coray_scene_create(device.as_raw(), &mut raw) })?;
        let raw = NonNull::new(raw)
            .ok_or_else(|| Error::new(Status::Internal, "coray_scene_create gave NULL"))?;
        Ok(Scene { raw, state: Arc::default(), device: device.shared.clone() })
    }

    /// Takes ownership of the one reference a CONSTRUCTOR (coray_scene_load) returned.
    pub(crate) fn adopt(raw: sys::CorayScene, device: Arc<DeviceShared>, what: &str) -> Result<Scene> {
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(Status::Internal, format!("{what} gave no scene")))?;
        Ok(Scene { raw, state: Arc::default(), device })
    }

    /// Sets the flags, effective at the next commit.
    pub fn set_flags(&mut self, flags: SceneFlags) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_scene_set_flags(self.raw.as_ptr(), flags.bits()) })
    }

    /// Sets the [`BuildQuality`] of the top-level tree over the instances
    /// (`coray_scene_set_build_quality`; default `Medium`); the geometries' trees have
    /// their own ([`Geometry::set_build_quality`](crate::Geometry::set_build_quality)).
    /// It takes effect at the next [`commit`](Scene::commit), which builds the top
    /// level at this level, or at `Low` under [`SceneFlags::DYNAMIC`]
    /// ([`SceneInfo::top_build_quality`] tells which). Errors:
    /// [`Status::InvalidArgument`] for an unknown value, which leaves the previous one.
    ///
    /// ```
    /// use coray::{BuildQuality, SceneFlags};
    /// let device = coray::Device::with_defaults()?;
    /// let mut scene = coray::Scene::new(&device)?;
    /// scene.set_build_quality(BuildQuality::High)?;
    /// scene.commit()?;
    /// assert_eq!(scene.info()?.top_build_quality, BuildQuality::High);
    /// scene.set_flags(SceneFlags::DYNAMIC)?;
    /// scene.commit()?;
    /// assert_eq!(scene.info()?.top_build_quality, BuildQuality::Low);
    /// assert_eq!(scene.build_quality()?, BuildQuality::High);
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn set_build_quality(&mut self, quality: BuildQuality) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_scene_set_build_quality(self.raw.as_ptr(), quality.to_raw()) })
    }

    /// The pending [`BuildQuality`] of the top level, as last set
    /// (`coray_scene_get_build_quality`); [`SceneFlags::DYNAMIC`] does not change it.
    pub fn build_quality(&self) -> Result<BuildQuality> {
        let _state = lock(&self.state);
        let mut raw = sys::CORAY_BUILD_QUALITY_MEDIUM;
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::coray_scene_get_build_quality(self.raw.as_ptr(), &mut raw) })?;
        Ok(BuildQuality::from_raw(raw))
    }

    /// Attaches an instance (the scene keeps it alive) and returns its id in this
    /// scene, reported in hits: the lowest id not in use, from 0. An instance may be
    /// attached several times; each attachment gets its own id.
    pub fn attach(&mut self, instance: &Instance) -> Result<u32> {
        let _state = lock(&self.state);
        let mut id = 0u32;
        // SAFETY: live handles, valid out pointer.
        check(unsafe { sys::coray_scene_attach_instance(self.raw.as_ptr(), instance.as_raw(), &mut id) })?;
        Ok(id)
    }

    /// The instance attached with this id (`coray_scene_get_instance`), also one the
    /// scene was loaded with (ids in file order from 0), on a new handle: setting its
    /// transform or material shows at the next commit of every scene holding it.
    /// (The C instance serializes its own changes, so handles of one instance obtained
    /// separately may change it from several threads.) Errors:
    /// [`Status::InvalidArgument`] for an id not attached.
    pub fn instance(&self, instance_id: u32) -> Result<Instance> {
        let _state = lock(&self.state);
        let mut raw: sys::CorayInstance = ptr::null_mut();
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::coray_scene_get_instance(self.raw.as_ptr(), instance_id, &mut raw) })?;
        Instance::adopt_shared(raw, self.device.clone(), "coray_scene_get_instance")
    }

    /// Removes the attachment with this id, effective at the next commit.
    pub fn detach(&mut self, instance_id: u32) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_scene_detach_instance(self.raw.as_ptr(), instance_id) })
    }

    /// Attaches a light (the scene keeps it alive); it lights the scene from the next
    /// commit. Returns its id in this scene, for [`detach_light`](Scene::detach_light).
    /// A light may light several scenes, and one scene once (attaching it again is an
    /// error).
    pub fn attach_light(&mut self, light: &Light) -> Result<u32> {
        let _state = lock(&self.state);
        let mut id = 0u32;
        // SAFETY: live handles, valid out pointer.
        check(unsafe { sys::coray_scene_attach_light(self.raw.as_ptr(), light.as_raw(), &mut id) })?;
        Ok(id)
    }

    /// The light attached with this id (`coray_scene_get_light`), also one the scene
    /// was loaded with (the file's lights from id 0, then a daylight's sun), on a new
    /// handle: a [`Light::set`] shows at the next commit. Errors:
    /// [`Status::InvalidArgument`] for an id not attached.
    pub fn light(&self, light_id: u32) -> Result<Light> {
        let _state = lock(&self.state);
        let mut raw: sys::CorayLight = ptr::null_mut();
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::coray_scene_get_light(self.raw.as_ptr(), light_id, &mut raw) })?;
        Light::adopt_shared(raw, self.device.clone(), "coray_scene_get_light")
    }

    /// Removes the light with this id from the next commit on (the id may be reused).
    pub fn detach_light(&mut self, light_id: u32) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_scene_detach_light(self.raw.as_ptr(), light_id) })
    }

    /// Takes the current transforms, flags and committed geometries of all attached
    /// instances and builds the top-level tree; for rendering it also copies the
    /// current parameters of the instances' materials (and their textures' wrap
    /// modes) and of the attached lights. Errors: [`Status::InvalidOperation`] for an
    /// instance whose geometry was never committed; [`Status::InvalidArgument`] for an
    /// instance whose transform puts its geometry beyond [`MAX_COORDINATE`](crate::MAX_COORDINATE)
    /// or scales areas beyond float (named). On error the previous committed state
    /// stays and queries keep working.
    pub fn commit(&mut self) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_scene_commit(self.raw.as_ptr()) })
    }

    /// Lights the scene with an equirectangular HDR panorama and shows it to rays that
    /// miss, from the next commit on (`coray_scene_set_environment`); `None` removes
    /// it (misses then see the background). The scene copies the texels now; later
    /// changes to the texture do not reach it. Errors: [`Status::InvalidArgument`]
    /// (another device's texture, a bad `desc` field named, negative or non-finite
    /// texels).
    pub fn set_environment(&mut self, texture: Option<&Texture>, desc: &EnvironmentDesc) -> Result<()> {
        let _state = lock(&self.state);
        let raw_desc = desc.to_raw();
        let texture = texture.map_or(ptr::null_mut(), Texture::as_raw);
        // SAFETY: live handles (or NULL), a valid descriptor.
        check(unsafe { sys::coray_scene_set_environment(self.raw.as_ptr(), texture, &raw_desc) })
    }

    /// The clear sky of `daylight` as the scene's environment (`coray_scene_set_sky`,
    /// replacing any), from the next commit on: it lights Phong and tabulated surfaces
    /// and is seen by rays that miss. The sun's disc is not in it (attach
    /// [`Light::sun`](crate::Light::sun)). At night the scene gets no environment.
    /// Errors: as [`daylight_compute`](crate::daylight_compute).
    pub fn set_sky(&mut self, daylight: &DaylightDesc) -> Result<()> {
        let _state = lock(&self.state);
        let raw_desc = daylight.to_raw();
        // SAFETY: live handle, a valid daylight desc.
        check(unsafe { sys::coray_scene_set_sky(self.raw.as_ptr(), &raw_desc) })
    }

    /// Statistics of the committed state.
    pub fn info(&self) -> Result<SceneInfo> {
        let _state = lock(&self.state);
        let mut info = sys::CoraySceneInfo {
            struct_size: std::mem::size_of::<sys::CoraySceneInfo>() as u32,
            ..Default::default()
        };
        // SAFETY: live handle, valid out pointer with struct_size set.
        check(unsafe { sys::coray_scene_get_info(self.raw.as_ptr(), &mut info) })?;
        Ok(SceneInfo {
            instance_count: info.instance_count,
            triangle_count: info.triangle_count,
            bounds_lo: info.bounds_lo,
            bounds_hi: info.bounds_hi,
            top_node_count: info.top_node_count,
            top_depth: info.top_depth,
            top_build_seconds: info.top_build_seconds,
            commit_count: info.commit_count,
            committed: info.committed != 0,
            flags: SceneFlags(info.flags),
            top_build_quality: BuildQuality::from_raw(info.top_build_quality),
        })
    }

    /// The first hit along `ray` (a miss is a [`Hit`] with `is_hit() == false`).
    pub fn intersect(&self, ray: &Ray) -> Result<Hit> {
        let mut hit = Hit::MISS;
        // SAFETY: live handle; Ray and Hit are layout-identical to CorayRay/CorayHit.
        check(unsafe { sys::coray_intersect1(self.raw.as_ptr(), (ray as *const Ray).cast(), (&mut hit as *mut Hit).cast()) })?;
        Ok(hit)
    }

    /// Whether anything lies on the ray's segment `[tnear, tfar]`.
    pub fn occluded(&self, ray: &Ray) -> Result<bool> {
        let mut occluded = 0i32;
        // SAFETY: live handle; layout-identical ray; valid out pointer.
        check(unsafe { sys::coray_occluded1(self.raw.as_ptr(), (ray as *const Ray).cast(), &mut occluded) })?;
        Ok(occluded != 0)
    }

    /// First hits of any number of rays; `hits[i]` belongs to `rays[i]`. The library
    /// sorts the rays into coherent packets. No copies: both slices are passed as
    /// they are. The slices must have the same length.
    ///
    /// ```
    /// # let device = coray::Device::with_defaults()?;
    /// # let mut scene = coray::Scene::new(&device)?;
    /// scene.commit()?; // empty: everything misses
    /// let rays = vec![coray::Ray::new([0.0; 3], [0.0, 0.0, 1.0]); 100];
    /// let mut hits = vec![coray::Hit::MISS; 100];
    /// scene.intersect_stream(&rays, &mut hits)?;
    /// assert!(hits.iter().all(|h| !h.is_hit()));
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn intersect_stream(&self, rays: &[Ray], hits: &mut [Hit]) -> Result<()> {
        if rays.len() != hits.len() {
            return Err(length_mismatch("intersect_stream", rays.len(), hits.len()));
        }
        // SAFETY: live handle; both slices hold `len` layout-identical elements.
        check(unsafe {
            sys::coray_intersect_stream(self.raw.as_ptr(), rays.as_ptr().cast(), hits.as_mut_ptr().cast(), rays.len())
        })
    }

    /// Occlusion of any number of rays: `occluded[i]` for `rays[i]`.
    pub fn occluded_stream(&self, rays: &[Ray], occluded: &mut [bool]) -> Result<()> {
        if rays.len() != occluded.len() {
            return Err(length_mismatch("occluded_stream", rays.len(), occluded.len()));
        }
        // SAFETY: live handle; `bool` is one byte and coray.h promises to write only
        // 1 or 0 (valid bools) into the uint8_t array.
        check(unsafe {
            sys::coray_occluded_stream(self.raw.as_ptr(), rays.as_ptr().cast(), occluded.as_mut_ptr().cast(), rays.len())
        })
    }

    /// The illuminance in lux at sensor points, each facing its normal
    /// (`coray_illuminance`): E = sum of I cos(theta) / r^2 over the visible lights
    /// (and the environment), with the shadows and transparent attenuation of a
    /// render. A normal need not be unit length. `seed` drives area-light and
    /// environment sampling (sensor i uses (seed, i)): a sensor's result depends
    /// neither on the thread count nor on the other sensors. The slices are passed
    /// as they are.
    ///
    /// Errors: [`Status::InvalidArgument`] (slices of different lengths, a
    /// non-finite coordinate or a zero normal named by index: "normal 12 is
    /// (0, 0, 0)"), [`Status::InvalidOperation`] (never committed, a commit running).
    ///
    /// ```
    /// let device = coray::Device::with_defaults()?;
    /// let mut scene = coray::Scene::new(&device)?;
    /// scene.attach_light(&coray::Light::new(&device, &coray::LightDesc::omni([0.0, 0.0, 2.0], 100.0))?)?;
    /// scene.commit()?;
    /// let lux = scene.illuminance(&[[0.0; 3]], &[[0.0, 0.0, 1.0]], 0)?;
    /// assert!((lux[0] - 25.0).abs() < 1e-3);
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn illuminance(&self, points: &[[f32; 3]], normals: &[[f32; 3]], seed: u32) -> Result<Vec<f32>> {
        self.illuminance_from(points, normals, seed, 0)
    }

    /// [`illuminance`](Scene::illuminance) of a chunk of a larger set of sensors whose
    /// first is sensor `first_index` of the set (`CorayIlluminanceSettings::first_index`):
    /// sensor i is sampled as sensor `first_index + i`, so the chunks of a set, each
    /// given its first index, give the lux of one call over the whole set, bit for bit.
    pub fn illuminance_from(
        &self,
        points: &[[f32; 3]],
        normals: &[[f32; 3]],
        seed: u32,
        first_index: u64,
    ) -> Result<Vec<f32>> {
        if points.len() != normals.len() {
            return Err(Error::new(
                Status::InvalidArgument,
                format!("illuminance: {} points but {} normals (one normal per point)", points.len(), normals.len()),
            ));
        }
        let settings = sys::CorayIlluminanceSettings {
            struct_size: std::mem::size_of::<sys::CorayIlluminanceSettings>() as u32,
            seed,
            first_index,
        };
        let mut lux = vec![0.0f32; points.len()];
        let (p, n, out) = if points.is_empty() {
            (ptr::null(), ptr::null(), ptr::null_mut())
        } else {
            (points.as_ptr().cast::<f32>(), normals.as_ptr().cast::<f32>(), lux.as_mut_ptr())
        };
        // SAFETY: live handle; `[f32; 3]` is three packed floats, so both slices hold
        // 3 * len floats and `lux` room for len results (NULL with a zero count).
        check(unsafe { sys::coray_illuminance(self.raw.as_ptr(), p, n, points.len(), out, &settings) })?;
        Ok(lux)
    }

    /// Every hit along the ray up to and including the first opaque one, in
    /// increasing `t`: the hits on transparent geometry in front of it, then the
    /// opaque hit (if any). At most `capacity` hits (the nearest) are returned; see
    /// [`intersect_all_into`](Scene::intersect_all_into) for the total count.
    pub fn intersect_all(&self, ray: &Ray, capacity: u32) -> Result<Vec<Hit>> {
        let mut hits = vec![Hit::MISS; capacity as usize];
        let total = self.intersect_all_into(ray, &mut hits)?;
        hits.truncate(total.min(capacity as usize));
        Ok(hits)
    }

    /// As [`intersect_all`](Scene::intersect_all), writing up to `hits.len()` hits
    /// and returning the total number found (which may exceed `hits.len()`).
    pub fn intersect_all_into(&self, ray: &Ray, hits: &mut [Hit]) -> Result<usize> {
        let capacity = u32::try_from(hits.len()).unwrap_or(u32::MAX);
        let ptr = if capacity == 0 { ptr::null_mut() } else { hits.as_mut_ptr().cast() };
        let mut count = 0u32;
        // SAFETY: live handle; room for `capacity` hits; valid out pointer.
        check(unsafe {
            sys::coray_intersect_all1(self.raw.as_ptr(), (ray as *const Ray).cast(), ptr, capacity, &mut count)
        })?;
        Ok(count as usize)
    }
}

macro_rules! packet_queries {
    ($w:literal, $ray:ty, $hit:ty, $isect:ident, $occl:ident, $cisect:ident, $coccl:ident) => {
        impl Scene {
            #[doc = concat!("First hits of a packet of ", stringify!($w), " rays. `valid[i]` marks lane `i` active;")]
            /// inactive lanes of `hits` are not written. Results equal those of
            /// [`intersect`](Scene::intersect) lane by lane. The packet types carry the
            /// alignment the C API requires.
            pub fn $isect(&self, valid: &[bool; $w], rays: &$ray, hits: &mut $hit) -> Result<()> {
                let mask: [i32; $w] = valid.map(i32::from);
                // SAFETY: live handle; the packet structs have the C layout and alignment.
                check(unsafe { sys::$cisect(mask.as_ptr(), self.raw.as_ptr(), rays, hits) })
            }

            #[doc = concat!("Occlusion of a packet of ", stringify!($w), " rays into `occluded` (inactive lanes untouched).")]
            pub fn $occl(&self, valid: &[bool; $w], rays: &$ray, occluded: &mut [bool; $w]) -> Result<()> {
                let mask: [i32; $w] = valid.map(i32::from);
                let mut out: [i32; $w] = occluded.map(i32::from);
                // SAFETY: live handle; the packet struct has the C layout and alignment.
                check(unsafe { sys::$coccl(mask.as_ptr(), self.raw.as_ptr(), rays, out.as_mut_ptr()) })?;
                for (o, v) in occluded.iter_mut().zip(out) {
                    *o = v != 0;
                }
                Ok(())
            }
        }
    };
}

impl Scene {
    /// First hits of an array of 16-ray packets (`coray_intersect_packets16`), the
    /// large coherent packets of the API: each run of four consecutive packets whose
    /// active lanes share one origin and one direction octant (an 8x8 pixel tile as
    /// four 4x4 packets) walks the kd-tree once, as a frustum; other runs are traced
    /// packet by packet. Order the packets so that neighbours are coherent.
    ///
    /// `valid[p][i]` marks lane `i` of packet `p` active; inactive lanes of `hits` are
    /// not written. Results equal those of [`intersect16`](Scene::intersect16) on each
    /// packet, lane by lane. The slices are passed as they are (the packet types carry
    /// the 64-byte alignment the C API requires); only the mask is converted.
    ///
    /// Errors: [`Status::InvalidArgument`] when the three slices differ in length
    /// (one mask and one hit packet per ray packet) or for a dead scene,
    /// [`Status::InvalidOperation`] (never committed, a commit running).
    ///
    /// ```
    /// use coray::{HitPacket, RayPacket};
    /// # let device = coray::Device::with_defaults()?;
    /// # let mut scene = coray::Scene::new(&device)?;
    /// scene.commit()?; // empty: everything misses
    /// let rays = vec![coray::Ray16::from_rays(&[coray::Ray::new([0.0; 3], [0.0, 0.0, 1.0]); 16]); 4];
    /// let mut hits = vec![coray::Hit16::misses(); 4];
    /// scene.intersect_packets16(&[[true; 16]; 4], &rays, &mut hits)?;
    /// assert!(hits.iter().all(|p| (0..16).all(|i| !p.lane(i).is_hit())));
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn intersect_packets16(&self, valid: &[[bool; 16]], rays: &[Ray16], hits: &mut [Hit16]) -> Result<()> {
        if valid.len() != rays.len() || hits.len() != rays.len() {
            return Err(packets_length_mismatch("intersect_packets16", rays.len(), valid.len(), hits.len(), "hit packets"));
        }
        let mask = packet_masks(valid);
        let (v, r, h) = if rays.is_empty() {
            (ptr::null(), ptr::null(), ptr::null_mut())
        } else {
            (mask.as_ptr().cast::<i32>(), rays.as_ptr(), hits.as_mut_ptr())
        };
        // SAFETY: live handle; `mask` holds 16 entries and `rays`/`hits` one 64-byte
        // aligned packet per packet of count (NULL with a zero count).
        check(unsafe { sys::coray_intersect_packets16(v, self.raw.as_ptr(), r, h, rays.len()) })
    }

    /// Occlusion of an array of 16-ray packets (`coray_occluded_packets16`), traced as
    /// in [`intersect_packets16`](Scene::intersect_packets16): `occluded[p][i]` for
    /// each active lane `i` of packet `p` (inactive lanes untouched). Results equal
    /// those of [`occluded16`](Scene::occluded16) on each packet.
    ///
    /// Errors: as for [`intersect_packets16`](Scene::intersect_packets16).
    pub fn occluded_packets16(&self, valid: &[[bool; 16]], rays: &[Ray16], occluded: &mut [[bool; 16]]) -> Result<()> {
        if valid.len() != rays.len() || occluded.len() != rays.len() {
            return Err(packets_length_mismatch(
                "occluded_packets16",
                rays.len(),
                valid.len(),
                occluded.len(),
                "occlusion results",
            ));
        }
        let mask = packet_masks(valid);
        let mut out: Vec<[i32; 16]> = occluded.iter().map(|p| p.map(i32::from)).collect();
        let (v, r, o) = if rays.is_empty() {
            (ptr::null(), ptr::null(), ptr::null_mut())
        } else {
            (mask.as_ptr().cast::<i32>(), rays.as_ptr(), out.as_mut_ptr().cast::<i32>())
        };
        // SAFETY: live handle; `mask` and `out` hold 16 entries and `rays` one 64-byte
        // aligned packet per packet of count (NULL with a zero count).
        check(unsafe { sys::coray_occluded_packets16(v, self.raw.as_ptr(), r, o, rays.len()) })?;
        for (dst, src) in occluded.iter_mut().zip(out) {
            *dst = src.map(|x| x != 0);
        }
        Ok(())
    }
}

/// The C API's mask of packet arrays: 16 `int32_t` per packet.
fn packet_masks(valid: &[[bool; 16]]) -> Vec<[i32; 16]> {
    valid.iter().map(|p| p.map(i32::from)).collect()
}

fn packets_length_mismatch(what: &str, rays: usize, valid: usize, results: usize, results_name: &str) -> Error {
    Error::new(
        Status::InvalidArgument,
        format!(
            "{what}: {rays} ray packets but {valid} valid masks and room for {results} {results_name} \
             (one of each per ray packet)"
        ),
    )
}

packet_queries!(4, Ray4, Hit4, intersect4, occluded4, coray_intersect4, coray_occluded4);
packet_queries!(8, Ray8, Hit8, intersect8, occluded8, coray_intersect8, coray_occluded8);
packet_queries!(16, Ray16, Hit16, intersect16, occluded16, coray_intersect16, coray_occluded16);
