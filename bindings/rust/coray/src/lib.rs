//! Safe Rust binding of **coray**, a coherent packet ray tracing library, over its C
//! API (`coray.h`, raw bindings in the `coray-sys` crate).
//!
//! The objects are RAII handles: [`Device`], [`Geometry`] (a triangle mesh with its
//! own kd-tree), [`Instance`] (a geometry with a transform), [`Scene`] (instances,
//! lights and a top-level tree), and the rendering objects below. `Clone` adds a reference (`coray_retain`), `Drop` gives one
//! back (`coray_release`). Every fallible call returns [`Result`], whose [`Error`]
//! carries the C [`Status`] and the message of `coray_last_error()`.
//!
//! As in C: set buffers and parameters, then `commit`; a failed commit keeps the
//! previous committed state. Changes take `&mut self`. Queries take `&self` and may run
//! from many threads at once on a committed scene (`Scene: Sync`).
//!
//! ```
//! use coray::{Device, Geometry, Instance, Ray, Scene};
//!
//! let device = Device::with_defaults()?;
//! let mut mesh = Geometry::new(&device)?;
//! mesh.set_vertices(&[[0.0, 0.0, 5.0], [1.0, 0.0, 5.0], [0.0, 1.0, 5.0]])?;
//! mesh.set_indices(&[[0, 1, 2]])?;
//! mesh.commit()?;
//!
//! let mut instance = Instance::new(&device, &mesh)?;
//! instance.set_transform([1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0])?; // z += 1
//! let mut scene = Scene::new(&device)?;
//! scene.attach(&instance)?;
//! scene.commit()?;
//!
//! let hit = scene.intersect(&Ray::new([0.25, 0.25, 0.0], [0.0, 0.0, 1.0]))?;
//! assert!((hit.t - 6.0).abs() < 1e-4);
//! assert_eq!(hit.geometry_id, mesh.id()?);
//! # Ok::<(), coray::Error>(())
//! ```
//!
//! Rendering: [`Material`], [`Texture`], [`Light`] and [`Camera`] handles with plain
//! descriptor values ([`MaterialDesc`], [`LightDesc`], [`CameraDesc`]); a
//! [`Framebuffer`] whose planes are borrowed zero-copy views, tone mapped to 8-bit
//! or written as EXR/PNG; [`render`] with a progress callback that can cancel; and
//! [`load_scene`] for scene files.
//!
//! ```
//! use coray::*;
//!
//! let device = Device::with_defaults()?;
//! let mut plane = Geometry::new(&device)?;
//! plane.set_vertices(&[[-5.0, -5.0, 0.0], [5.0, -5.0, 0.0], [5.0, 5.0, 0.0], [-5.0, 5.0, 0.0]])?;
//! plane.set_indices(&[[0, 1, 2], [0, 2, 3]])?;
//! plane.set_material(Some(&Material::new(&device, &MaterialDesc::phong().diffuse([0.5; 3]))?))?;
//! plane.commit()?;
//! let mut scene = Scene::new(&device)?;
//! scene.attach(&Instance::new(&device, &plane)?)?;
//! scene.attach_light(&Light::new(&device, &LightDesc::omni([0.0, 0.0, 5.0], 100.0))?)?;
//! scene.commit()?;
//!
//! let camera = Camera::new(&device, &CameraDesc::default())?; // at (0, 0, 5) looking at the origin
//! let mut fb = Framebuffer::new(&device, 33, 33, Aovs::NONE)?;
//! let stats = render(&scene, &camera, &mut fb, &RenderSettings::default(), None)?;
//! let expected = 0.5 / std::f32::consts::PI * 100.0 / 25.0; // rho / pi * I / r^2, cd/m^2
//! assert!((fb.luminance(16, 16)? - expected).abs() < 1e-3 * expected);
//! assert_eq!(stats.primary_rays, 33 * 33);
//! # Ok::<(), coray::Error>(())
//! ```
#![warn(missing_debug_implementations)]

mod camera;
mod daylight;
mod device;
mod error;
mod framebuffer;
mod geometry;
mod handle;
mod instance;
mod light;
mod material;
mod ray;
mod render;
mod scene;
mod texture;
mod tonemap;

pub use camera::{Camera, CameraDesc, CameraType};
pub use coray_sys as sys;
pub use daylight::{daylight_compute, DaylightDesc, DaylightInfo};
pub use device::{check_version, version, version_number, Device, Isa};
pub use error::{Error, Result, Status};
pub use framebuffer::{Aovs, ExrFlags, Framebuffer, PlanePixel, PlaneView, PlaneViewMut};
pub use geometry::{BuildQuality, Geometry, GeometryFlags, GeometryInfo};
pub use instance::{Instance, IDENTITY};
pub use light::{Light, LightDesc, LightType};
pub use material::{Material, MaterialDesc, MaterialType};
pub use ray::{
    offset_ray_origin, offset_ray_origins, Hit, Hit16, Hit4, Hit8, HitPacket, Ray, Ray16, Ray4, Ray8, RayPacket, INVALID_ID,
};
pub use render::{load_scene, render, AaMode, LoadedScene, RenderSettings, RenderStats};
pub use scene::{EnvironmentDesc, Scene, SceneFlags, SceneInfo};
pub use texture::{Texture, TextureEncoding, TextureSize, TextureWrap};
pub use tonemap::{OutputEncoding, TonemapDesc, TonemapOperator};

/// The header version this crate was built against (`CORAY_VERSION_NUMBER`).
pub const HEADER_VERSION_NUMBER: u32 = coray_sys::CORAY_VERSION_NUMBER;

/// The largest vertex coordinate magnitude a geometry accepts: 2^60 (`CORAY_MAX_COORDINATE`).
/// Beyond it [`Geometry::commit`] fails with `InvalidArgument` naming the entry.
pub const MAX_COORDINATE: f32 = coray_sys::CORAY_MAX_COORDINATE as f32;
