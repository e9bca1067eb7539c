//! `Light`: point sources in photometric units (`CorayLight`), goniometric lights
//! measured on an IES photometric web, and their parameters, [`LightDesc`].

use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::{Arc, Mutex};

use coray_sys as sys;

use crate::daylight::DaylightDesc;
use crate::device::{Device, DeviceShared};
use crate::error::{check, Error, Result, Status};
use crate::handle::{handle_impls, lock, optional_name_cstring, path_cstring};

/// `CorayLightType`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LightType {
    /// A uniform point source: I = intensity (cd).
    #[default]
    Omni,
    /// A cone about direction, with a smooth edge from inner_angle to outer_angle.
    Spot,
    /// A distant source along direction; intensity is in lux.
    Parallel,
    /// A cosine lobe: I = intensity * cos^exponent.
    Directed,
    /// A segment from position to position + edge_u of isotropic elements; intensity
    /// is the candela of the whole segment.
    Linear,
    /// A one-sided Lambertian disk (radius) facing direction; intensity is the candela
    /// along its normal.
    Disk,
    /// A one-sided Lambertian parallelogram (corner position, edges edge_u, edge_v)
    /// facing edge_u x edge_v; intensity is the candela along its normal.
    Rectangle,
    /// A luminaire measured on a photometric web (an IES LM-63 file), made by
    /// [`Light::from_ies`] or [`Light::from_ies_data`]; intensity is a multiplier of
    /// the file's candela (1: as measured).
    Goniometric,
    /// A raw value this binding does not know (the library rejects it unless newer).
    Unknown(u32),
}

impl LightType {
    /// The type of a raw `CorayLightType`.
    pub fn from_raw(raw: sys::CorayLightType) -> LightType {
        match raw {
            sys::CORAY_LIGHT_OMNI => LightType::Omni,
            sys::CORAY_LIGHT_SPOT => LightType::Spot,
            sys::CORAY_LIGHT_PARALLEL => LightType::Parallel,
            sys::CORAY_LIGHT_DIRECTED => LightType::Directed,
            sys::CORAY_LIGHT_LINEAR => LightType::Linear,
            sys::CORAY_LIGHT_DISK => LightType::Disk,
            sys::CORAY_LIGHT_RECTANGLE => LightType::Rectangle,
            sys::CORAY_LIGHT_GONIOMETRIC => LightType::Goniometric,
            other => LightType::Unknown(other),
        }
    }

    /// The raw `CorayLightType`.
    pub fn to_raw(self) -> sys::CorayLightType {
        match self {
            LightType::Omni => sys::CORAY_LIGHT_OMNI,
            LightType::Spot => sys::CORAY_LIGHT_SPOT,
            LightType::Parallel => sys::CORAY_LIGHT_PARALLEL,
            LightType::Directed => sys::CORAY_LIGHT_DIRECTED,
            LightType::Linear => sys::CORAY_LIGHT_LINEAR,
            LightType::Disk => sys::CORAY_LIGHT_DISK,
            LightType::Rectangle => sys::CORAY_LIGHT_RECTANGLE,
            LightType::Goniometric => sys::CORAY_LIGHT_GONIOMETRIC,
            LightType::Unknown(raw) => raw,
        }
    }
}

/// A light's parameters (`CorayLightDesc`). [`LightDesc::new`] gives the defaults of
/// `coray_light_desc_init` for a type (100 cd, white, at the origin, direction -z,
/// spot half-angles 0.3/0.5 rad, exponent 1, edges +x and +y, radius 0.5, 16
/// samples, world up +y; goniometric: intensity 1, direction -y, edge_u +x);
/// [`Default`] those of an omni light.
///
/// `intensity` is in candela along the brightest direction (for
/// [`LightType::Parallel`]: lux on a surface facing the light; for
/// [`LightType::Goniometric`]: a multiplier of the file's candela); `color` is a
/// relative tint normalized to luminance 1. A surface at distance r whose normal makes
/// angle theta with the direction to the light receives E = I cos(theta) / r^2 lux.
///
/// A parallel light with `angular_radius` r > 0 (radians, [0, pi/2); the sun's is
/// 0.2666 deg = 0.004653 rad) is a disk of half-angle r about -`direction`, sampled
/// with `samples` directions per shading point (uniform in its solid angle,
/// stratified): soft shadows whose penumbra is the disk's width. `limb_darkening`
/// ([0, 1]) is u of the linear law L(mu) = L0 (1 - u (1 - mu)) (0.6: the sun in the
/// visible); a surface facing the disk still receives `intensity` lux.
///
/// A goniometric light (type C photometry) points its nadir (vertical angle 0) along
/// `direction`, its horizontal angle 0 (the 0-180 plane) along `edge_u` made
/// perpendicular to `direction`; `up` is the world's up, from which the lamp's tilt
/// is measured for a `TILT=INCLUDE` table.
///
/// ```
/// use coray::{LightDesc, LightType};
/// let spot = LightDesc::spot([0.0, 3.0, 0.0], [0.0, -1.0, 0.0], 1000.0).angles(0.2, 0.4);
/// assert_eq!((spot.kind, spot.inner_angle, spot.outer_angle), (LightType::Spot, 0.2, 0.4));
/// let sun = LightDesc::parallel([0.0, -1.0, -1.0], 80_000.0).angular_radius(0.2666_f32.to_radians()).limb_darkening(0.6);
/// assert_eq!((sun.intensity, sun.limb_darkening), (80_000.0, 0.6));
/// let aimed = LightDesc::goniometric([0.0, 4.0, 0.0], [0.0, -1.0, 0.2], [1.0, 0.0, 0.0]).intensity(2.0);
/// assert_eq!((aimed.kind, aimed.up), (LightType::Goniometric, [0.0, 1.0, 0.0]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightDesc {
    /// `type`.
    pub kind: LightType,
    pub position: [f32; 3],
    /// The axis (spot, directed), the travel direction (parallel), the facing (disk) or
    /// the nadir (goniometric); need not be unit length.
    pub direction: [f32; 3],
    pub color: [f32; 3],
    pub intensity: f32,
    /// Spot: half-angle of full intensity, radians.
    pub inner_angle: f32,
    /// Spot: half-angle of zero intensity, radians (<= pi/2).
    pub outer_angle: f32,
    /// Directed: the cosine exponent.
    pub exponent: f32,
    /// Linear: the segment; rectangle: the first edge; goniometric: the direction of
    /// horizontal angle 0 (made perpendicular to `direction`).
    pub edge_u: [f32; 3],
    /// Rectangle: the second edge.
    pub edge_v: [f32; 3],
    /// Disk: the radius, > 0.
    pub radius: f32,
    /// Area lights: stratified points per shading point (1..4096), each with its own
    /// shadow ray; default 16, the fastest count to a 0.5% error at one pixel sample
    /// for rectangles and segments a light's size away
    /// (about 16 / samples_per_pixel with more pixel samples, which are stratified
    /// together with the light's). Chosen by solid angle near the light and by area far
    /// away (bounded weights, see coray.h).
    pub samples: u32,
    /// Goniometric: the world's up (non-zero), from which the luminaire's tilt is
    /// measured for its lamp-tilt table; default +y.
    pub up: [f32; 3],
    /// Parallel: the half-angle of the source's disk in radians, [0, pi/2); 0 (the
    /// default): a point, one direction, hard shadows.
    pub angular_radius: f32,
    /// Parallel with a disk: u of the linear limb-darkening law, [0, 1]; default 0.
    pub limb_darkening: f32,
}

fn raw_defaults(kind: LightType) -> sys::CorayLightDesc {
    let mut d = sys::CorayLightDesc::default();
    // SAFETY: a valid, writable descriptor of this header's size.
    unsafe { sys::coray_light_desc_init(kind.to_raw(), &mut d) };
    d
}

impl Default for LightDesc {
    fn default() -> LightDesc {
        LightDesc::new(LightType::Omni)
    }
}

impl LightDesc {
    /// The defaults of a light type (`coray_light_desc_init`).
    pub fn new(kind: LightType) -> LightDesc {
        LightDesc::from_raw(&raw_defaults(kind))
    }

    /// A uniform point source of `intensity` cd at `position`.
    pub fn omni(position: [f32; 3], intensity: f32) -> LightDesc {
        LightDesc { position, intensity, ..LightDesc::new(LightType::Omni) }
    }

    /// A spot at `position` along `direction` of `intensity` cd (default angles 0.3/0.5 rad).
    pub fn spot(position: [f32; 3], direction: [f32; 3], intensity: f32) -> LightDesc {
        LightDesc { position, direction, intensity, ..LightDesc::new(LightType::Spot) }
    }

    /// A distant source whose light travels along `direction`, giving `lux` on a
    /// surface facing it.
    pub fn parallel(direction: [f32; 3], lux: f32) -> LightDesc {
        LightDesc { direction, intensity: lux, ..LightDesc::new(LightType::Parallel) }
    }

    /// A cosine lobe at `position` about `direction`: I = intensity * cos^exponent.
    pub fn directed(position: [f32; 3], direction: [f32; 3], intensity: f32, exponent: f32) -> LightDesc {
        LightDesc { position, direction, intensity, exponent, ..LightDesc::new(LightType::Directed) }
    }

    /// A line of isotropic elements from `start` to `start + edge` of `intensity` cd in all.
    pub fn linear(start: [f32; 3], edge: [f32; 3], intensity: f32) -> LightDesc {
        LightDesc { position: start, edge_u: edge, intensity, ..LightDesc::new(LightType::Linear) }
    }

    /// A one-sided Lambertian disk of `radius` at `position` facing `direction`.
    pub fn disk(position: [f32; 3], direction: [f32; 3], radius: f32, intensity: f32) -> LightDesc {
        LightDesc { position, direction, radius, intensity, ..LightDesc::new(LightType::Disk) }
    }

    /// A one-sided Lambertian parallelogram at `corner` with edges `edge_u`, `edge_v`,
    /// facing `edge_u x edge_v`.
    pub fn rectangle(corner: [f32; 3], edge_u: [f32; 3], edge_v: [f32; 3], intensity: f32) -> LightDesc {
        LightDesc { position: corner, edge_u, edge_v, intensity, ..LightDesc::new(LightType::Rectangle) }
    }

    /// A goniometric light's placement (the photometry comes from [`Light::from_ies`]
    /// or [`Light::from_ies_data`]): at `position`, its nadir along `direction`, its
    /// horizontal angle 0 along `zero_plane` (made perpendicular to `direction`);
    /// multiplier 1, world up +y.
    pub fn goniometric(position: [f32; 3], direction: [f32; 3], zero_plane: [f32; 3]) -> LightDesc {
        LightDesc { position, direction, edge_u: zero_plane, ..LightDesc::new(LightType::Goniometric) }
    }

    /// With this world up (goniometric lights: the lamp tilt is measured from it).
    pub fn up(self, up: [f32; 3]) -> LightDesc {
        LightDesc { up, ..self }
    }

    /// With a disk of this half-angle in radians (parallel lights; 0: a point).
    pub fn angular_radius(self, angular_radius: f32) -> LightDesc {
        LightDesc { angular_radius, ..self }
    }
    /// With this limb darkening of the disk (parallel lights).
    pub fn limb_darkening(self, limb_darkening: f32) -> LightDesc {
        LightDesc { limb_darkening, ..self }
    }

    /// With this many samples per shading point (area lights, parallel lights with a disk).
    pub fn samples(self, samples: u32) -> LightDesc {
        LightDesc { samples, ..self }
    }

    /// With this position.
    pub fn position(self, position: [f32; 3]) -> LightDesc {
        LightDesc { position, ..self }
    }
    /// With this direction.
    pub fn direction(self, direction: [f32; 3]) -> LightDesc {
        LightDesc { direction, ..self }
    }
    /// With this colour tint.
    pub fn color(self, color: [f32; 3]) -> LightDesc {
        LightDesc { color, ..self }
    }
    /// With this intensity (cd; parallel: lux).
    pub fn intensity(self, intensity: f32) -> LightDesc {
        LightDesc { intensity, ..self }
    }
    /// With these spot half-angles (radians).
    pub fn angles(self, inner_angle: f32, outer_angle: f32) -> LightDesc {
        LightDesc { inner_angle, outer_angle, ..self }
    }
    /// With this cosine exponent.
    pub fn exponent(self, exponent: f32) -> LightDesc {
        LightDesc { exponent, ..self }
    }

    /// The C descriptor (fields this type lacks take the `coray_light_desc_init` defaults).
    pub fn to_raw(&self) -> sys::CorayLightDesc {
        let mut d = raw_defaults(self.kind);
        d.position = self.position;
        d.direction = self.direction;
        d.color = self.color;
        d.intensity = self.intensity;
        d.inner_angle = self.inner_angle;
        d.outer_angle = self.outer_angle;
        d.exponent = self.exponent;
        d.edge_u = self.edge_u;
        d.edge_v = self.edge_v;
        d.radius = self.radius;
        d.samples = self.samples;
        d.up = self.up;
        d.angular_radius = self.angular_radius;
        d.limb_darkening = self.limb_darkening;
        d
    }

    fn from_raw(d: &sys::CorayLightDesc) -> LightDesc {
        LightDesc {
            kind: LightType::from_raw(d.type_),
            position: d.position,
            direction: d.direction,
            color: d.color,
            intensity: d.intensity,
            inner_angle: d.inner_angle,
            outer_angle: d.outer_angle,
            exponent: d.exponent,
            edge_u: d.edge_u,
            edge_v: d.edge_v,
            radius: d.radius,
            samples: d.samples,
            up: d.up,
            angular_radius: d.angular_radius,
            limb_darkening: d.limb_darkening,
        }
    }
}

/// A light (`CorayLight`), attached to scenes with [`Scene::attach_light`](crate::Scene::attach_light);
/// scenes see it, and changes to it, at their next commit.
///
/// ```
/// let device = coray::Device::with_defaults()?;
/// let err = coray::Light::new(&device, &coray::LightDesc::spot([0.0; 3], [0.0, 0.0, -1.0], 100.0).angles(0.3, 0.2))
///     .unwrap_err();
/// assert!(err.message().contains("inner_angle = 0.3 rad"));
/// # Ok::<(), coray::Error>(())
/// ```
///
/// A goniometric light from the text of an IES file (100 cd straight down, 80 cd at
/// 45 degrees, nothing at the horizon), hung 3 m up:
///
/// ```
/// use coray::{Device, Light, LightDesc, LightType};
/// let device = Device::with_defaults()?;
/// let ies = "IESNA:LM-63-2002\n[TEST] downlight\nTILT=NONE\n\
///            1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 80 0\n";
/// let desc = LightDesc::goniometric([0.0, 3.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]);
/// let light = Light::from_ies_data(&device, ies.as_bytes(), Some("downlight.ies"), Some(&desc))?;
/// assert_eq!(light.get()?.kind, LightType::Goniometric);
/// assert!(light.flux()? > 0.0); // lm: the integral of the web
/// let err = Light::from_ies_data(&device, b"IESNA:LM-63-2002\nTILT=NONE\n1 1000", None, None).unwrap_err();
/// assert_eq!(err.status(), coray::Status::Parse);
/// assert!(err.message().contains("ies data:")); // the name prefixes the message
/// # Ok::<(), coray::Error>(())
/// ```
pub struct Light {
    raw: NonNull<sys::CorayLightImpl>,
    state: Arc<Mutex<()>>,
    device: Arc<DeviceShared>,
}

handle_impls!(Light, sys::CorayLight, "light");

// SAFETY: coray.h lets objects move between threads. Changes take `&mut self` and the
// mutex shared by all clones.
unsafe impl Send for Light {}
// SAFETY: `get` takes the same mutex as `set`.
unsafe impl Sync for Light {}

impl Light {
    /// A light with `desc`'s parameters (`coray_light_create`). Errors:
    /// [`Status::InvalidArgument`] naming the bad field ("direction = (0, 0, 0) must be
    /// non-zero"); a [`LightType::Goniometric`] `desc` (its photometry comes from
    /// [`from_ies`](Light::from_ies) or [`from_ies_data`](Light::from_ies_data)).
    pub fn new(device: &Device, desc: &LightDesc) -> Result<Light> {
        let raw_desc = desc.to_raw();
        let mut raw: sys::CorayLight = ptr::null_mut();
        // SAFETY: live device, a valid descriptor, a valid out pointer.
        check(unsafe { sys::coray_light_create(device.as_raw(), &raw_desc, &mut raw) })?;
        Light::adopt(raw, device, "coray_light_create")
    }

    fn adopt(raw: sys::CorayLight, device: &Device, what: &str) -> Result<Light> {
        Light::adopt_shared(raw, device.shared.clone(), what)
    }

    /// Owns the one reference a CONSTRUCTOR returned (also `coray_scene_get_light`).
    pub(crate) fn adopt_shared(raw: sys::CorayLight, device: Arc<DeviceShared>, what: &str) -> Result<Light> {
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(Status::Internal, format!("{what} gave NULL")))?;
        Ok(Light { raw, state: Arc::default(), device })
    }

    /// The sun of `daylight` as a parallel light (`coray_light_create_sun`: direction
    /// = -to_sun, intensity = the sun's illuminance in lux, white) with the sun's disk
    /// (`sun_angular_radius_degrees`, by default its mean apparent radius 0.26645 deg:
    /// soft shadows; `sun_limb_darkening`; 16 samples); at night its intensity is 0.
    /// Errors: as [`daylight_compute`](crate::daylight_compute), and a bad disk field
    /// named.
    pub fn sun(device: &Device, daylight: &DaylightDesc) -> Result<Light> {
        let raw_desc = daylight.to_raw();
        let mut raw: sys::CorayLight = ptr::null_mut();
        // SAFETY: live device, a valid daylight desc, a valid out pointer.
        check(unsafe { sys::coray_light_create_sun(device.as_raw(), &raw_desc, &mut raw) })?;
        Light::adopt(raw, device, "coray_light_create_sun")
    }

    /// A goniometric light from an IES LM-63 file (`coray_light_create_from_ies`;
    /// LM-63-1986 to 2019, photometric type C, `TILT=NONE`, `INCLUDE` or a tilt file
    /// beside it). `desc` places, aims and scales it (`None`: the defaults of
    /// [`LightType::Goniometric`]); its `kind` must be [`LightType::Goniometric`]. The
    /// light keeps the photometry for its lifetime: [`set`](Light::set) may move and
    /// re-aim it, or even change its type and back. Errors: [`Status::Io`] naming the
    /// path, [`Status::Parse`] (`"<path>:<line>: <problem>"`), [`Status::InvalidArgument`]
    /// (another `kind`, a bad field named, a path with a NUL byte).
    pub fn from_ies(device: &Device, path: impl AsRef<Path>, desc: Option<&LightDesc>) -> Result<Light> {
        let path = path_cstring(path.as_ref())?;
        let raw_desc = desc.map(LightDesc::to_raw);
        let desc_ptr = raw_desc.as_ref().map_or(ptr::null(), |d| d as *const sys::CorayLightDesc);
        let mut raw: sys::CorayLight = ptr::null_mut();
        // SAFETY: live device, NUL-terminated path, a valid descriptor or NULL, a valid out pointer.
        check(unsafe { sys::coray_light_create_from_ies(device.as_raw(), path.as_ptr(), desc_ptr, &mut raw) })?;
        Light::adopt(raw, device, "coray_light_create_from_ies")
    }

    /// As [`from_ies`](Light::from_ies), from the file's bytes in memory
    /// (`coray_light_create_from_ies_data`; copied). `name` (`None`: "ies data")
    /// prefixes parse messages; a `TILT=<file>` reference is refused as there is no
    /// folder to read it from. Errors: [`Status::Parse`], [`Status::InvalidArgument`]
    /// (another `kind`, a bad field named, a name with a NUL byte).
    pub fn from_ies_data(device: &Device, data: &[u8], name: Option<&str>, desc: Option<&LightDesc>) -> Result<Light> {
        let name = optional_name_cstring(name)?;
        let name_ptr = name.as_ref().map_or(ptr::null(), |n| n.as_ptr());
        let raw_desc = desc.map(LightDesc::to_raw);
        let desc_ptr = raw_desc.as_ref().map_or(ptr::null(), |d| d as *const sys::CorayLightDesc);
        let mut raw: sys::CorayLight = ptr::null_mut();
        // SAFETY: live device; data.len() readable bytes (a dangling but non-NULL
        // pointer for an empty slice, which the library does not read); a
        // NUL-terminated name or NULL; a valid descriptor or NULL; a valid out pointer.
        check(unsafe {
            sys::coray_light_create_from_ies_data(
                device.as_raw(),
                data.as_ptr().cast(),
                data.len(),
                name_ptr,
                desc_ptr,
                &mut raw,
            )
        })?;
        Light::adopt(raw, device, "coray_light_create_from_ies_data")
    }

    /// The total luminous flux in lumen as the current parameters give it
    /// (`coray_light_get_flux`): omni and linear 4 pi I; spot
    /// 2 pi I ((1 - cos inner) + (cos inner - cos outer) / 2); directed
    /// 2 pi I / (exponent + 1); disk and rectangle pi I; goniometric the exact integral
    /// of the bilinear web times the multiplier and the lamp-tilt factor. Errors:
    /// [`Status::InvalidOperation`] for a parallel light (its flux is not finite).
    ///
    /// ```
    /// let device = coray::Device::with_defaults()?;
    /// let omni = coray::Light::new(&device, &coray::LightDesc::omni([0.0; 3], 100.0))?;
    /// assert!((omni.flux()? - 400.0 * std::f64::consts::PI).abs() < 1e-9);
    /// let sun = coray::Light::new(&device, &coray::LightDesc::parallel([0.0, -1.0, 0.0], 1e5))?;
    /// assert_eq!(sun.flux().unwrap_err().status(), coray::Status::InvalidOperation);
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn flux(&self) -> Result<f64> {
        let _state = lock(&self.state);
        let mut lumens = 0.0f64;
        // SAFETY: live handle, a valid out pointer.
        check(unsafe { sys::coray_light_get_flux(self.raw.as_ptr(), &mut lumens) })?;
        Ok(lumens)
    }

    /// Replaces the parameters (`coray_light_set`; on error nothing changes). A
    /// goniometric light keeps its photometry; a light made without one cannot become
    /// goniometric ([`Status::InvalidArgument`]).
    pub fn set(&mut self, desc: &LightDesc) -> Result<()> {
        let _state = lock(&self.state);
        let raw_desc = desc.to_raw();
        // SAFETY: live handle, a valid descriptor.
        check(unsafe { sys::coray_light_set(self.raw.as_ptr(), &raw_desc) })
    }

    /// The current parameters (`coray_light_get`).
    pub fn get(&self) -> Result<LightDesc> {
        let _state = lock(&self.state);
        let mut d = sys::CorayLightDesc { struct_size: std::mem::size_of::<sys::CorayLightDesc>() as u32, ..Default::default() };
        // SAFETY: live handle, a valid out descriptor with struct_size set.
        check(unsafe { sys::coray_light_get(self.raw.as_ptr(), &mut d) })?;
        Ok(LightDesc::from_raw(&d))
    }
}
