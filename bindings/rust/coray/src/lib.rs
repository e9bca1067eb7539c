//! Safe Rust binding of **coray**, a coherent packet ray tracing library, over its C
//! API (`coray.h`, raw bindings in the `coray-sys` crate).
//!
//! The objects are RAII handles: [`Device`], [`Geometry`] (a triangle mesh with its
//! own kd-tree), [`Instance`] (a geometry with a transform) and [`Scene`] (instances
//! and a top-level tree). `Clone` adds a reference (`coray_retain`), `Drop` gives one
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
//! Rendering (`coray_render`, scene files) is not in the C API yet, so it is not here
//! either.
#![warn(missing_debug_implementations)]

mod device;
mod error;
mod geometry;
mod handle;
mod instance;
mod ray;
mod scene;

pub use coray_sys as sys;
pub use device::{check_version, version, version_number, Device, Isa};
pub use error::{Error, Result, Status};
pub use geometry::{Geometry, GeometryFlags, GeometryInfo};
pub use instance::{Instance, IDENTITY};
pub use ray::{Hit, Hit16, Hit4, Hit8, HitPacket, Ray, Ray16, Ray4, Ray8, RayPacket, INVALID_ID};
pub use scene::{Scene, SceneFlags, SceneInfo};

/// The header version this crate was built against (`CORAY_VERSION_NUMBER`).
pub const HEADER_VERSION_NUMBER: u32 = coray_sys::CORAY_VERSION_NUMBER;
