//! `Material`: how a surface reflects, refracts and emits (`CorayMaterial`), tabulated
//! materials whose BRDF is a measured or sampled table, and their parameters,
//! [`MaterialDesc`].

use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::{Arc, Mutex};

use coray_sys as sys;

use crate::device::{Device, DeviceShared};
use crate::error::{check, Error, Result, Status};
use crate::handle::{handle_impls, lock, optional_name_cstring, path_cstring};
use crate::texture::Texture;

/// `CorayMaterialType`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MaterialType {
    /// Energy-normalized Phong: diffuse / pi + a specular lobe.
    #[default]
    Phong,
    /// An ideal mirror, reflectance = specular.
    Mirror,
    /// Glass: Fresnel reflection and refraction by ior.
    Dielectric,
    /// A measured or sampled BRDF table (RGB, 1/sr, `docs/brdf_format.md`), made by
    /// [`Material::from_brdf`] or [`Material::from_brdf_data`].
    Tabulated,
    /// A raw value this binding does not know (the library rejects it unless newer).
    Unknown(u32),
}

impl MaterialType {
    /// The type of a raw `CorayMaterialType`.
    pub fn from_raw(raw: sys::CorayMaterialType) -> MaterialType {
        match raw {
            sys::CORAY_MATERIAL_PHONG => MaterialType::Phong,
            sys::CORAY_MATERIAL_MIRROR => MaterialType::Mirror,
            sys::CORAY_MATERIAL_DIELECTRIC => MaterialType::Dielectric,
            sys::CORAY_MATERIAL_TABULATED => MaterialType::Tabulated,
            other => MaterialType::Unknown(other),
        }
    }

    /// The raw `CorayMaterialType`.
    pub fn to_raw(self) -> sys::CorayMaterialType {
        match self {
            MaterialType::Phong => sys::CORAY_MATERIAL_PHONG,
            MaterialType::Mirror => sys::CORAY_MATERIAL_MIRROR,
            MaterialType::Dielectric => sys::CORAY_MATERIAL_DIELECTRIC,
            MaterialType::Tabulated => sys::CORAY_MATERIAL_TABULATED,
            MaterialType::Unknown(raw) => raw,
        }
    }
}

/// A material's parameters (`CorayMaterialDesc`). [`Default`] gives the defaults of
/// `coray_material_desc_init`: a diffuse Phong grey of reflectance 0.8.
///
/// Phong: f = diffuse / pi + specular * (exponent + 2) / (2 pi) * cos^exponent(alpha);
/// diffuse + specular <= 1 per channel. Every type: emission in cd/m^2 (seen, lights
/// nothing), opacity in [0, 1]. `diffuse_texture` multiplies diffuse by its RGB (and,
/// with `texture_alpha_is_opacity`, opacity by its alpha) at uv * uv_scale + uv_offset.
/// The library checks the values and names the first bad field.
///
/// Tabulated ([`MaterialType::Tabulated`], [`MaterialDesc::tabulated`]): f is the table
/// in the local shading frame (normal = the shading normal, tangent = dp/du of the
/// texture coordinates, else the first triangle edge), lit by the lights like Phong with
/// no reflected rays; diffuse, specular and exponent do not apply and a texture is
/// refused; emission and opacity apply.
///
/// The builder methods return the changed descriptor:
///
/// ```
/// use coray::{MaterialDesc, MaterialType};
/// let plastic = MaterialDesc::phong().diffuse([0.6, 0.1, 0.1]).specular([0.3; 3]).exponent(80.0);
/// assert_eq!(plastic.kind, MaterialType::Phong);
/// let glass = MaterialDesc::dielectric(1.5);
/// assert_eq!(glass.ior, 1.5);
/// assert_eq!(MaterialDesc::default().diffuse, [0.8; 3]);
/// let glowing_table = MaterialDesc::tabulated().emission([0.5; 3]);
/// assert_eq!(glowing_table.kind, MaterialType::Tabulated);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialDesc {
    /// `type`.
    pub kind: MaterialType,
    pub diffuse: [f32; 3],
    pub specular: [f32; 3],
    pub exponent: f32,
    pub ior: f32,
    pub transmission: [f32; 3],
    pub opacity: f32,
    pub emission: [f32; 3],
    pub diffuse_texture: Option<Texture>,
    pub texture_alpha_is_opacity: bool,
    pub uv_scale: [f32; 2],
    pub uv_offset: [f32; 2],
}

fn raw_defaults() -> sys::CorayMaterialDesc {
    let mut d = sys::CorayMaterialDesc::default();
    // SAFETY: a valid, writable descriptor.
    unsafe { sys::coray_material_desc_init(&mut d) };
    d
}

impl Default for MaterialDesc {
    fn default() -> MaterialDesc {
        MaterialDesc::from_raw(&raw_defaults(), None)
    }
}

impl MaterialDesc {
    /// The default Phong material (grey 0.8).
    pub fn phong() -> MaterialDesc {
        MaterialDesc::default()
    }

    /// An ideal mirror of reflectance `specular`.
    pub fn mirror(specular: [f32; 3]) -> MaterialDesc {
        MaterialDesc { kind: MaterialType::Mirror, specular, ..MaterialDesc::default() }
    }

    /// Glass of index of refraction `ior`.
    pub fn dielectric(ior: f32) -> MaterialDesc {
        MaterialDesc { kind: MaterialType::Dielectric, ior, ..MaterialDesc::default() }
    }

    /// The defaults with type [`MaterialType::Tabulated`], what
    /// [`Material::from_brdf`] takes for `None` (the table comes from there or from
    /// [`Material::from_brdf_data`]; only emission and opacity apply).
    pub fn tabulated() -> MaterialDesc {
        MaterialDesc { kind: MaterialType::Tabulated, ..MaterialDesc::default() }
    }

    /// With `type` = kind.
    pub fn kind(self, kind: MaterialType) -> MaterialDesc {
        MaterialDesc { kind, ..self }
    }
    /// With this diffuse reflectance.
    pub fn diffuse(self, diffuse: [f32; 3]) -> MaterialDesc {
        MaterialDesc { diffuse, ..self }
    }
    /// With this specular reflectance.
    pub fn specular(self, specular: [f32; 3]) -> MaterialDesc {
        MaterialDesc { specular, ..self }
    }
    /// With this Phong exponent.
    pub fn exponent(self, exponent: f32) -> MaterialDesc {
        MaterialDesc { exponent, ..self }
    }
    /// With this index of refraction.
    pub fn ior(self, ior: f32) -> MaterialDesc {
        MaterialDesc { ior, ..self }
    }
    /// With this dielectric tint.
    pub fn transmission(self, transmission: [f32; 3]) -> MaterialDesc {
        MaterialDesc { transmission, ..self }
    }
    /// With this opacity.
    pub fn opacity(self, opacity: f32) -> MaterialDesc {
        MaterialDesc { opacity, ..self }
    }
    /// With this emission (cd/m^2).
    pub fn emission(self, emission: [f32; 3]) -> MaterialDesc {
        MaterialDesc { emission, ..self }
    }
    /// With this diffuse texture (or none).
    pub fn diffuse_texture(self, texture: Option<&Texture>) -> MaterialDesc {
        MaterialDesc { diffuse_texture: texture.cloned(), ..self }
    }
    /// Whether the texture's alpha multiplies the opacity.
    pub fn texture_alpha_is_opacity(self, on: bool) -> MaterialDesc {
        MaterialDesc { texture_alpha_is_opacity: on, ..self }
    }
    /// With this texture coordinate transform, uv * scale + offset.
    pub fn uv_transform(self, uv_scale: [f32; 2], uv_offset: [f32; 2]) -> MaterialDesc {
        MaterialDesc { uv_scale, uv_offset, ..self }
    }

    /// The C descriptor (the texture handle borrowed from `self`).
    pub fn to_raw(&self) -> sys::CorayMaterialDesc {
        let mut d = raw_defaults();
        d.type_ = self.kind.to_raw();
        d.diffuse = self.diffuse;
        d.specular = self.specular;
        d.exponent = self.exponent;
        d.ior = self.ior;
        d.transmission = self.transmission;
        d.opacity = self.opacity;
        d.emission = self.emission;
        d.diffuse_texture = self.diffuse_texture.as_ref().map_or(ptr::null_mut(), Texture::as_raw);
        d.texture_alpha_is_opacity = u32::from(self.texture_alpha_is_opacity);
        d.uv_scale = self.uv_scale;
        d.uv_offset = self.uv_offset;
        d
    }

    fn from_raw(d: &sys::CorayMaterialDesc, texture: Option<Texture>) -> MaterialDesc {
        MaterialDesc {
            kind: MaterialType::from_raw(d.type_),
            diffuse: d.diffuse,
            specular: d.specular,
            exponent: d.exponent,
            ior: d.ior,
            transmission: d.transmission,
            opacity: d.opacity,
            emission: d.emission,
            diffuse_texture: texture,
            texture_alpha_is_opacity: d.texture_alpha_is_opacity != 0,
            uv_scale: d.uv_scale,
            uv_offset: d.uv_offset,
        }
    }
}

/// A material (`CorayMaterial`). Set it on a [`Geometry`](crate::Geometry) or an
/// [`Instance`](crate::Instance); scenes see it, and changes to it, at their next
/// commit.
///
/// ```
/// let device = coray::Device::with_defaults()?;
/// let mut red = coray::Material::new(&device, &coray::MaterialDesc::phong().diffuse([0.8, 0.1, 0.1]))?;
/// let err = red.set(&coray::MaterialDesc::phong().specular([0.5; 3])).unwrap_err(); // 0.8 + 0.5 > 1
/// assert!(err.message().contains("would create energy"));
/// assert_eq!(red.get()?.diffuse, [0.8, 0.1, 0.1]); // a failed set changes nothing
/// # Ok::<(), coray::Error>(())
/// ```
///
/// A tabulated material from the text form of a BRDF table (`docs/brdf_format.md`): a
/// Lambertian 0.5 / pi on a 2 x 2 x 2 grid, given an emission:
///
/// ```
/// use coray::{Device, Material, MaterialDesc, MaterialType, Status};
/// let device = Device::with_defaults()?;
/// let table = "coray_brdf_text 1\nkind isotropic\nname grey\n\
///              axis theta_in 2\n0 1.5707964\naxis theta_out 2\n0 1.5707964\n\
///              axis phi_diff 2\n0 3.1415927\ndata\n"
///     .to_string()
///     + &"0.15915494 0.15915494 0.15915494\n".repeat(8)
///     + "end\n";
/// let desc = MaterialDesc::tabulated().emission([0.1; 3]);
/// let mut grey = Material::from_brdf_data(&device, table.as_bytes(), Some("grey.txt"), Some(&desc))?;
/// assert_eq!(grey.get()?, desc);
/// grey.set(&desc.clone().opacity(0.5))?; // the table stays
/// assert_eq!(grey.get()?.kind, MaterialType::Tabulated);
/// // A table that reflects more than it receives is refused.
/// let hot = table.replace("0.15915494", "0.5");
/// let err = Material::from_brdf_data(&device, hot.as_bytes(), Some("hot.txt"), None).unwrap_err();
/// assert_eq!(err.status(), Status::Parse);
/// assert!(err.message().contains("hot.txt: the table reflects more energy than it receives"));
/// # Ok::<(), coray::Error>(())
/// ```
pub struct Material {
    raw: NonNull<sys::CorayMaterialImpl>,
    /// The texture of the current parameters, kept for `get`; also the lock that
    /// serializes changes made through different clones.
    state: Arc<Mutex<Option<Texture>>>,
    device: Arc<DeviceShared>,
}

handle_impls!(Material, sys::CorayMaterial, "material");

// SAFETY: coray.h lets objects move between threads. Changes (`set`) take `&mut self`
// and the mutex shared by all clones.
unsafe impl Send for Material {}
// SAFETY: `get` takes the same mutex as `set`, so it never overlaps a change.
unsafe impl Sync for Material {}

impl Material {
    /// A material with `desc`'s parameters (`coray_material_create`). The material
    /// keeps its texture alive. Errors: [`Status::InvalidArgument`] naming the first
    /// bad field ("diffuse[1] + specular[1] = 1.3 > 1: the material would create energy").
    pub fn new(device: &Device, desc: &MaterialDesc) -> Result<Material> {
        let raw_desc = desc.to_raw();
        let mut raw: sys::CorayMaterial = ptr::null_mut();
        // SAFETY: live device; the descriptor (and its texture handle) valid for the call.
        check(unsafe { sys::coray_material_create(device.as_raw(), &raw_desc, &mut raw) })?;
        Material::adopt(raw, device, desc.diffuse_texture.clone(), "coray_material_create")
    }

    fn adopt(raw: sys::CorayMaterial, device: &Device, texture: Option<Texture>, what: &str) -> Result<Material> {
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(Status::Internal, format!("{what} gave NULL")))?;
        Ok(Material { raw, state: Arc::new(Mutex::new(texture)), device: device.shared.clone() })
    }

    /// A tabulated material from a BRDF table file (`coray_material_create_from_brdf`):
    /// coray's binary or text table (`docs/brdf_format.md`) or a Mitsuba measured tensor
    /// file (`.pbsdf`: its unpolarized part, resampled and renormalized to albedo <= 1),
    /// told apart by their first bytes. `desc` gives emission and opacity (`None`:
    /// [`MaterialDesc::tabulated`]); its `kind` must be [`MaterialType::Tabulated`] and
    /// it takes no texture. The material keeps the table for its lifetime:
    /// [`set`](Material::set) may change the other fields, or the type and back.
    /// Errors: [`Status::Io`] naming the path, [`Status::Parse`] (`"<path>: byte 24:
    /// ..."`, or a coray table whose directional albedo exceeds 1 + 1e-3: "the table
    /// reflects more energy than it receives ..."), [`Status::InvalidArgument`] (another
    /// `kind`: "desc->type = 0: a BRDF table makes a tabulated material (type 3)", a
    /// texture, a bad field named, a path with a NUL byte).
    pub fn from_brdf(device: &Device, path: impl AsRef<Path>, desc: Option<&MaterialDesc>) -> Result<Material> {
        let path = path_cstring(path.as_ref())?;
        let raw_desc = desc.map(MaterialDesc::to_raw);
        let desc_ptr = raw_desc.as_ref().map_or(ptr::null(), |d| d as *const sys::CorayMaterialDesc);
        let mut raw: sys::CorayMaterial = ptr::null_mut();
        // SAFETY: live device, NUL-terminated path, a valid descriptor (its texture
        // handle borrowed from `desc`) or NULL, a valid out pointer.
        check(unsafe { sys::coray_material_create_from_brdf(device.as_raw(), path.as_ptr(), desc_ptr, &mut raw) })?;
        Material::adopt(raw, device, None, "coray_material_create_from_brdf")
    }

    /// As [`from_brdf`](Material::from_brdf), from the file's bytes in memory
    /// (`coray_material_create_from_brdf_data`; copied). `name` (`None`: "brdf data")
    /// stands for the file in messages. Errors: [`Status::Parse`],
    /// [`Status::InvalidArgument`] (another `kind`, a texture, a bad field named, a name
    /// with a NUL byte).
    pub fn from_brdf_data(
        device: &Device,
        data: &[u8],
        name: Option<&str>,
        desc: Option<&MaterialDesc>,
    ) -> Result<Material> {
        let name = optional_name_cstring(name)?;
        let name_ptr = name.as_ref().map_or(ptr::null(), |n| n.as_ptr());
        let raw_desc = desc.map(MaterialDesc::to_raw);
        let desc_ptr = raw_desc.as_ref().map_or(ptr::null(), |d| d as *const sys::CorayMaterialDesc);
        let mut raw: sys::CorayMaterial = ptr::null_mut();
        // SAFETY: live device; data.len() readable bytes (a dangling but non-NULL
        // pointer for an empty slice, which the library does not read); a
        // NUL-terminated name or NULL; a valid descriptor or NULL; a valid out pointer.
        check(unsafe {
            sys::coray_material_create_from_brdf_data(
                device.as_raw(),
                data.as_ptr().cast(),
                data.len(),
                name_ptr,
                desc_ptr,
                &mut raw,
            )
        })?;
        Material::adopt(raw, device, None, "coray_material_create_from_brdf_data")
    }

    /// Replaces every parameter (`coray_material_set`; on error nothing changes). A
    /// tabulated material keeps its table; a material made without one cannot become
    /// tabulated, and a tabulated one takes no texture ([`Status::InvalidArgument`]).
    pub fn set(&mut self, desc: &MaterialDesc) -> Result<()> {
        let mut texture = lock(&self.state);
        let raw_desc = desc.to_raw();
        // SAFETY: live handle; the descriptor valid for the call.
        check(unsafe { sys::coray_material_set(self.raw.as_ptr(), &raw_desc) })?;
        *texture = desc.diffuse_texture.clone();
        Ok(())
    }

    /// The current parameters (`coray_material_get`).
    pub fn get(&self) -> Result<MaterialDesc> {
        let texture = lock(&self.state);
        let mut d = sys::CorayMaterialDesc {
            struct_size: std::mem::size_of::<sys::CorayMaterialDesc>() as u32,
            ..Default::default()
        };
        // SAFETY: live handle, a valid out descriptor with struct_size set.
        check(unsafe { sys::coray_material_get(self.raw.as_ptr(), &mut d) })?;
        let texture = match (d.diffuse_texture.is_null(), texture.as_ref()) {
            (true, _) => None,
            (false, Some(t)) if t.as_raw() == d.diffuse_texture => Some(t.clone()),
            // SAFETY of from_borrowed: the material holds the handle, so it is live.
            (false, _) => Some(Texture::from_borrowed(d.diffuse_texture, self.device.clone())?),
        };
        Ok(MaterialDesc::from_raw(&d, texture))
    }
}
