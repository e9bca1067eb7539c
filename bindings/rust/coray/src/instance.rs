//! `Instance`: a geometry placed with an affine transform (`CorayInstance`).

use std::ptr::{self, NonNull};
use std::sync::{Arc, Mutex};

use coray_sys as sys;

use crate::device::{Device, DeviceShared};
use crate::error::{check, Error, Result, Status};
use crate::geometry::Geometry;
use crate::handle::{handle_impls, lock};
use crate::material::Material;

/// The identity `world_from_object` transform (row-major 3x4).
pub const IDENTITY: [f32; 12] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];

/// A geometry placed in a scene with an affine transform (`CorayInstance`). The
/// instance keeps its geometry alive.
///
/// ```
/// let device = coray::Device::with_defaults()?;
/// let geometry = coray::Geometry::new(&device)?;
/// let mut instance = coray::Instance::new(&device, &geometry)?;
/// assert_eq!(instance.transform()?, coray::IDENTITY);
/// let moved = [1.0, 0.0, 0.0, 5.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
/// instance.set_transform(moved)?;
/// assert_eq!(instance.transform()?, moved);
/// let singular = [0.0; 12];
/// assert_eq!(instance.set_transform(singular).unwrap_err().status(), coray::Status::InvalidArgument);
/// # Ok::<(), coray::Error>(())
/// ```
pub struct Instance {
    raw: NonNull<sys::CorayInstanceImpl>,
    state: Arc<Mutex<()>>,
    device: Arc<DeviceShared>,
}

handle_impls!(Instance, sys::CorayInstance, "instance");

// SAFETY: coray.h lets objects move between threads. Changes take `&mut self` and
// the mutex shared by all clones, so changes to one instance are serialized.
unsafe impl Send for Instance {}
// SAFETY: the only `&self` call, `transform`, takes the same mutex as `set_transform`.
unsafe impl Sync for Instance {}

impl Instance {
    /// An instance of `geometry` with the identity transform (`coray_instance_create`).
    /// The geometry need not be committed yet; it must be when a scene using the
    /// instance commits.
    pub fn new(device: &Device, geometry: &Geometry) -> Result<Instance> {
        let mut raw: sys::CorayInstance = ptr::null_mut();
        // SAFETY: live handles, valid out pointer.
        check(unsafe { sys::coray_instance_create(device.as_raw(), geometry.as_raw(), &mut raw) })?;
        Instance::adopt_shared(raw, device.shared.clone(), "coray_instance_create")
    }

    /// Owns the one reference a CONSTRUCTOR returned (also `coray_scene_get_instance`).
    pub(crate) fn adopt_shared(raw: sys::CorayInstance, device: Arc<DeviceShared>, what: &str) -> Result<Instance> {
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(Status::Internal, format!("{what} gave NULL")))?;
        Ok(Instance { raw, state: Arc::default(), device })
    }

    /// Sets `world_from_object`, a row-major 3x4 matrix (`p_world = M * p_object + t`,
    /// row 0 = m00 m01 m02 t0, ...). Any invertible affine map; a non-finite entry or
    /// a singular matrix is an error and keeps the previous transform. Takes effect at
    /// the next commit of each scene holding the instance.
    pub fn set_transform(&mut self, world_from_object: [f32; 12]) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle, 12 floats.
        check(unsafe { sys::coray_instance_set_transform(self.raw.as_ptr(), world_from_object.as_ptr()) })
    }

    /// The instance's own material, overriding its geometry's (`None`: use the
    /// geometry's); effective at the next scene commit.
    pub fn set_material(&mut self, material: Option<&Material>) -> Result<()> {
        let _state = lock(&self.state);
        let raw = material.map_or(ptr::null_mut(), Material::as_raw);
        // SAFETY: live handles (or NULL).
        check(unsafe { sys::coray_instance_set_material(self.raw.as_ptr(), raw) })
    }

    /// The pending transform.
    pub fn transform(&self) -> Result<[f32; 12]> {
        let _state = lock(&self.state);
        let mut m = [0.0f32; 12];
        // SAFETY: live handle, room for 12 floats.
        check(unsafe { sys::coray_instance_get_transform(self.raw.as_ptr(), m.as_mut_ptr()) })?;
        Ok(m)
    }
}
