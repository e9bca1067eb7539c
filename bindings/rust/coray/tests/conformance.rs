//! The Rust runner of the conformance cases (tests/conformance/FORMAT.md): executes
//! every `tests/conformance/cases/*.json` through the safe `coray` API and reports
//! each case by name. Fails if any case fails or if there are no cases.
//!
//! Misuse that safe Rust cannot express (a step on a released handle: double release,
//! use after release) runs through `coray-sys` with the dead raw handle, so every step
//! still runs and its status and message are checked.
//!
//! Environment: `CORAY_CONFORMANCE_CASES` (another case directory; `scene_load` paths
//! are relative to its parent), `CORAY_CONFORMANCE_OUT` (where `record` steps write
//! `rust/<case>.<name>.bin`: hits, the rendered RGBA plane, lux, or a flux).

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};

use coray::sys;
use coray::{
    AaMode, Aovs, BuildQuality, Camera, CameraDesc, CameraType, Device, Framebuffer, Geometry, GeometryFlags, Hit, HitPacket, Instance,
    DaylightDesc, EnvironmentDesc, Light, LightDesc, LightType, Material, MaterialDesc, MaterialType, Ray, RayPacket, RenderSettings, Scene,
    SceneFlags, Status, Texture, TextureWrap,
};
use serde_json::Value;

type Fail = String;

enum Obj {
    Device(Device),
    Geometry(Geometry),
    Instance(Instance),
    Scene(Scene),
    Texture(Texture),
    Material(Material),
    Light(Light),
    Camera(Camera),
    Framebuffer(Framebuffer),
}

impl Obj {
    fn raw(&self) -> *mut c_void {
        match self {
            Obj::Device(o) => o.as_raw().cast(),
            Obj::Geometry(o) => o.as_raw().cast(),
            Obj::Instance(o) => o.as_raw().cast(),
            Obj::Scene(o) => o.as_raw().cast(),
            Obj::Texture(o) => o.as_raw().cast(),
            Obj::Material(o) => o.as_raw().cast(),
            Obj::Light(o) => o.as_raw().cast(),
            Obj::Camera(o) => o.as_raw().cast(),
            Obj::Framebuffer(o) => o.as_raw().cast(),
        }
    }
}

/// A named handle: the object while it lives, the (dead) raw pointer after release.
struct Bound {
    name: String,
    raw: *mut c_void,
    obj: Option<Obj>,
}

#[derive(Default)]
struct Handles {
    bound: Vec<Bound>,
}

impl Drop for Handles {
    fn drop(&mut self) {
        // Release what is still owned, newest first (as the C runner does).
        while let Some(b) = self.bound.pop() {
            drop(b.obj);
        }
    }
}

impl Handles {
    fn find(&mut self, step: &Value, field: &str) -> Result<&mut Bound, Fail> {
        let name = str_field(step, field)?;
        self.bound
            .iter_mut()
            .rev()
            .find(|b| b.name == name)
            .ok_or_else(|| format!("step refers to unknown handle '{name}'"))
    }

    fn raw(&mut self, step: &Value, field: &str) -> Result<*mut c_void, Fail> {
        Ok(self.find(step, field)?.raw)
    }

    fn is_dead(&mut self, step: &Value, field: &str) -> Result<bool, Fail> {
        Ok(self.find(step, field)?.obj.is_none())
    }

    fn bind(&mut self, step: &Value, obj: Obj) -> Result<(), Fail> {
        let name = str_field(step, "as")?.to_string();
        self.bind_name(name, obj);
        Ok(())
    }

    fn bind_name(&mut self, name: String, obj: Obj) {
        self.bound.push(Bound { name, raw: obj.raw(), obj: Some(obj) });
    }

    /// The raw handle of an optional handle field (`null`: NULL).
    fn raw_optional(&mut self, step: &Value, field: &str) -> Result<*mut c_void, Fail> {
        if step.get(field).is_some_and(Value::is_null) {
            return Ok(std::ptr::null_mut());
        }
        self.raw(step, field)
    }
}

macro_rules! live {
    ($handles:expr, $step:expr, $field:literal, $variant:ident) => {
        match $handles.find($step, $field)?.obj.as_mut() {
            Some(Obj::$variant(o)) => o,
            Some(_) => return Err(format!("'{}' is not a {}", $field, stringify!($variant))),
            None => unreachable!("dead handles take the raw path"),
        }
    };
}

/// A clone (one more reference) of a live object, so that several can be used at once.
macro_rules! live_clone {
    ($handles:expr, $step:expr, $field:literal, $variant:ident) => {{
        let o = live!($handles, $step, $field, $variant);
        o.clone()
    }};
}

// ---------------------------------------------------------------------------------
// JSON helpers

fn str_field<'a>(step: &'a Value, field: &str) -> Result<&'a str, Fail> {
    step.get(field).and_then(Value::as_str).ok_or_else(|| format!("missing string field '{field}'"))
}

fn field<'a>(step: &'a Value, name: &str) -> Result<&'a Value, Fail> {
    step.get(name).ok_or_else(|| format!("missing field '{name}'"))
}

fn num(v: &Value) -> Result<f64, Fail> {
    match v {
        Value::Number(n) => n.as_f64().ok_or_else(|| format!("bad number {n}")),
        Value::String(s) => match s.as_str() {
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            "nan" => Ok(f64::NAN),
            "-0" => Ok(-0.0),
            other => Err(format!("bad number string '{other}'")),
        },
        other => Err(format!("expected a number, got {other}")),
    }
}

fn u32_of(v: &Value) -> Result<u32, Fail> {
    v.as_u64().and_then(|x| u32::try_from(x).ok()).ok_or_else(|| format!("expected a u32, got {v}"))
}

fn array<'a>(v: &'a Value, what: &str) -> Result<&'a Vec<Value>, Fail> {
    v.as_array().ok_or_else(|| format!("'{what}' is not an array"))
}

fn vec3(v: &Value) -> Result<[f32; 3], Fail> {
    let a = array(v, "vector")?;
    if a.len() != 3 {
        return Err(format!("vector of {} numbers", a.len()));
    }
    Ok([num(&a[0])? as f32, num(&a[1])? as f32, num(&a[2])? as f32])
}

fn ray_from(v: &Value) -> Result<Ray, Fail> {
    let org = vec3(field(v, "org")?)?;
    let dir = vec3(field(v, "dir")?)?;
    let tnear = v.get("tnear").map(num).transpose()?.unwrap_or(0.0) as f32;
    let tfar = v.get("tfar").map(num).transpose()?.unwrap_or(f64::INFINITY) as f32;
    Ok(Ray { org, tnear, dir, tfar })
}

fn rays_from(v: &Value) -> Result<Vec<Ray>, Fail> {
    array(v, "rays")?.iter().map(ray_from).collect()
}

fn bools(v: &Value, what: &str) -> Result<Vec<bool>, Fail> {
    array(v, what)?.iter().map(|b| b.as_bool().ok_or_else(|| format!("'{what}' entry {b} is not a bool"))).collect()
}

fn flags_from(v: &Value, scene: bool) -> Result<u32, Fail> {
    let mut f = 0u32;
    for name in array(v, "flags")? {
        f |= match (scene, name.as_str()) {
            (false, Some("transparent")) => GeometryFlags::TRANSPARENT.bits(),
            (true, Some("robust")) => SceneFlags::ROBUST.bits(),
            (true, Some("dynamic")) => SceneFlags::DYNAMIC.bits(),
            (true, Some("fast_triangles")) => SceneFlags::FAST_TRIANGLES.bits(),
            _ => 0x4000_0000, // unknown names: an unknown bit the library must reject
        };
    }
    Ok(f)
}

fn check_hit(e: &Value, h: &Hit, where_: &str) -> Result<(), Fail> {
    let bad = |what: &str| {
        Err(format!(
            "{where_}: {what} (got t={} u={} v={} ids g={} p={} i={} Ng={:?})",
            h.t, h.u, h.v, h.geometry_id, h.primitive_id, h.instance_id, h.ng
        ))
    };
    if e.get("miss").and_then(Value::as_bool).unwrap_or(false) {
        let inv = coray::INVALID_ID;
        if !(h.t.is_infinite() && h.t > 0.0) || h.geometry_id != inv || h.primitive_id != inv || h.instance_id != inv {
            return bad("expected a miss");
        }
        return Ok(());
    }
    if !h.is_hit() {
        return bad("expected a hit");
    }
    if let Some(t) = e.get("t") {
        let t = num(t)?;
        let tol = e.get("t_tol").map(num).transpose()?.unwrap_or(1e-5);
        if !((h.t as f64 - t).abs() <= tol * t.abs().max(1.0)) {
            return bad(&format!("t differs from {t}"));
        }
    }
    let uv_tol = e.get("uv_tol").map(num).transpose()?.unwrap_or(1e-5);
    for (key, got) in [("u", h.u), ("v", h.v)] {
        if let Some(x) = e.get(key) {
            if !((got as f64 - num(x)?).abs() <= uv_tol) {
                return bad(&format!("{key} differs"));
            }
        }
    }
    for (key, got) in [("geometry_id", h.geometry_id), ("primitive_id", h.primitive_id), ("instance_id", h.instance_id)] {
        if let Some(x) = e.get(key) {
            let want = u32_of(x)?;
            if got != want {
                return bad(&format!("{key} differs from {want}"));
            }
        }
    }
    if let Some(n) = e.get("Ng_dir") {
        let want = vec3(n)?;
        let ng = h.ng.map(f64::from);
        let len = (ng[0] * ng[0] + ng[1] * ng[1] + ng[2] * ng[2]).sqrt();
        if !(len > 0.0) {
            return bad("Ng is zero");
        }
        if (0..3).any(|k| !((ng[k] / len - want[k] as f64).abs() <= 1e-5)) {
            return bad("Ng direction differs");
        }
    }
    Ok(())
}

fn check_info(expect: &Value, get: impl Fn(&str) -> Option<u64>, where_: &str) -> Result<(), Fail> {
    let expect = expect.as_object().ok_or_else(|| format!("{where_}: 'expect' is not an object"))?;
    for (key, value) in expect {
        let got = get(key).ok_or_else(|| format!("{where_}: unknown info field {key}"))?;
        // A name is an enumerator (the build qualities), compared by its raw value.
        let want = match value.as_str() {
            Some(_) => u64::from(quality_from(value)?.to_raw()),
            None => value.as_u64().ok_or_else(|| format!("{where_}: {key} is not a count"))?,
        };
        if got != want {
            return Err(format!("{where_}: {key} = {got}, expected {want}"));
        }
    }
    Ok(())
}

fn record(case: &str, name: &str, hits: &[Hit]) -> Result<(), Fail> {
    let bytes: Vec<u8> = hits.iter().flat_map(|h| h.to_bytes()).collect();
    record_bytes(case, name, &bytes)
}

fn record_bytes(case: &str, name: &str, bytes: &[u8]) -> Result<(), Fail> {
    let Some(dir) = std::env::var_os("CORAY_CONFORMANCE_OUT") else { return Ok(()) };
    let dir = PathBuf::from(dir).join("rust");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let path = dir.join(format!("{case}.{name}.bin"));
    std::fs::write(&path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

// ---------------------------------------------------------------------------------
// Steps

/// What a step returned: `None` for CORAY_OK, else the error (status and message).
type Outcome = Option<coray::Error>;

fn outcome<T>(r: coray::Result<T>) -> (Outcome, Option<T>) {
    match r {
        Ok(v) => (None, Some(v)),
        Err(e) => (Some(e), None),
    }
}

/// The handle fields each op refers to.
fn handle_fields(op: &str) -> &'static [&'static str] {
    match op {
        "geometry_create" | "scene_create" => &["device"],
        "geometry_set_vertices" | "geometry_set_indices" | "geometry_set_flags" | "geometry_commit"
        | "geometry_info" | "geometry_set_build_quality" | "geometry_get_build_quality" => &["geometry"],
        "instance_create" => &["device", "geometry"],
        "instance_set_transform" => &["instance"],
        "scene_attach_instance" => &["scene", "instance"],
        "release" => &["handle"],
        "scene_set_flags" | "scene_set_build_quality" | "scene_get_build_quality" | "scene_detach_instance"
        | "scene_commit" | "scene_info" | "intersect1" | "occluded1"
        | "intersect_packet" | "occluded_packet" | "intersect_packets16" | "occluded_packets16"
        | "intersect_stream" | "occluded_stream" | "intersect_all1" | "scene_detach_light" | "illuminance" | "scene_get_instance" | "scene_get_light" => &["scene"],
        "scene_set_environment" => &["scene", "texture"],
        "geometry_set_normals" | "geometry_set_texcoords" => &["geometry"],
        "geometry_set_material" => &["geometry", "material"],
        "instance_set_material" => &["instance", "material"],
        "texture_create_rgba" | "material_create" | "light_create" | "camera_create" | "framebuffer_create"
        | "scene_load" | "light_create_from_ies" | "light_create_from_ies_data" | "material_create_from_brdf"
        | "material_create_from_brdf_data" | "light_create_sun" => &["device"],
        "scene_set_sky" => &["scene"],
        "texture_set_wrap" | "texture_size" => &["texture"],
        "material_set" | "material_get" => &["material"],
        "light_set" | "light_get" | "light_get_flux" => &["light"],
        "camera_set" | "camera_get" => &["camera"],
        "framebuffer_size" => &["framebuffer"],
        "scene_attach_light" => &["scene", "light"],
        "render" => &["scene", "camera", "framebuffer"],
        _ => &[],
    }
}

fn raw_outcome(status: sys::CorayStatus) -> Outcome {
    if status == sys::CORAY_OK {
        return None;
    }
    // SAFETY: coray_last_error returns a valid string for this thread.
    let message = unsafe { CStr::from_ptr(sys::coray_last_error()) }.to_string_lossy().into_owned();
    Some(coray::Error::new(Status::from_raw(status), message))
}

/// A step on at least one released handle, run through coray-sys: only its status
/// and message are checked (a dead handle cannot give results to check).
fn run_raw_step(op: &str, step: &Value, h: &mut Handles) -> Result<Outcome, Fail> {
    let s = |h: &mut Handles, f: &str| h.raw(step, f);
    let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0]);
    let r: *const sys::CorayRay = (&ray as *const Ray).cast();
    let mut hit = Hit::MISS;
    let hp: *mut sys::CorayHit = (&mut hit as *mut Hit).cast();
    let mut u32_out = 0u32;
    let mut i32_out = 0i32;
    // SAFETY: the library reports dead handles (coray.h: "A released handle is dead:
    // passing it again ... returns CORAY_ERROR_INVALID_ARGUMENT ... it never crashes");
    // every other pointer is valid.
    let status = unsafe {
        match op {
            "release" => sys::coray_release(s(h, "handle")?),
            "geometry_create" => {
                let mut g = std::ptr::null_mut();
                let st = sys::coray_geometry_create(s(h, "device")?.cast(), &mut g);
                sys::coray_release(g.cast());
                st
            }
            "scene_create" => {
                let mut sc = std::ptr::null_mut();
                let st = sys::coray_scene_create(s(h, "device")?.cast(), &mut sc);
                sys::coray_release(sc.cast());
                st
            }
            "instance_create" => {
                let mut i = std::ptr::null_mut();
                let st = sys::coray_instance_create(s(h, "device")?.cast(), s(h, "geometry")?.cast(), &mut i);
                sys::coray_release(i.cast());
                st
            }
            "geometry_set_vertices" => {
                let v: Vec<[f32; 3]> = array(field(step, "vertices")?, "vertices")?.iter().map(vec3).collect::<Result<_, _>>()?;
                sys::coray_geometry_set_vertices(s(h, "geometry")?.cast(), v.as_ptr().cast(), v.len(), 0, sys::CORAY_BUFFER_COPY)
            }
            "geometry_set_indices" => {
                let v = indices_from(step)?;
                sys::coray_geometry_set_indices(s(h, "geometry")?.cast(), v.as_ptr().cast(), v.len(), 0, sys::CORAY_BUFFER_COPY)
            }
            "geometry_set_flags" => sys::coray_geometry_set_flags(s(h, "geometry")?.cast(), flags_from(field(step, "flags")?, false)?),
            "geometry_commit" => sys::coray_geometry_commit(s(h, "geometry")?.cast()),
            "geometry_set_build_quality" => {
                sys::coray_geometry_set_build_quality(s(h, "geometry")?.cast(), quality_from(field(step, "quality")?)?.to_raw())
            }
            "geometry_get_build_quality" => {
                let mut q = sys::CORAY_BUILD_QUALITY_MEDIUM;
                sys::coray_geometry_get_build_quality(s(h, "geometry")?.cast(), &mut q)
            }
            "scene_set_build_quality" => {
                sys::coray_scene_set_build_quality(s(h, "scene")?.cast(), quality_from(field(step, "quality")?)?.to_raw())
            }
            "scene_get_build_quality" => {
                let mut q = sys::CORAY_BUILD_QUALITY_MEDIUM;
                sys::coray_scene_get_build_quality(s(h, "scene")?.cast(), &mut q)
            }
            "geometry_info" => {
                let mut info = sys::CorayGeometryInfo { struct_size: std::mem::size_of::<sys::CorayGeometryInfo>() as u32, ..Default::default() };
                sys::coray_geometry_get_info(s(h, "geometry")?.cast(), &mut info)
            }
            "instance_set_transform" => {
                let m = transform_from(step)?;
                sys::coray_instance_set_transform(s(h, "instance")?.cast(), m.as_ptr())
            }
            "scene_set_flags" => sys::coray_scene_set_flags(s(h, "scene")?.cast(), flags_from(field(step, "flags")?, true)?),
            "scene_attach_instance" => sys::coray_scene_attach_instance(s(h, "scene")?.cast(), s(h, "instance")?.cast(), &mut u32_out),
            "scene_detach_instance" => sys::coray_scene_detach_instance(s(h, "scene")?.cast(), u32_of(field(step, "id")?)?),
            "scene_commit" => sys::coray_scene_commit(s(h, "scene")?.cast()),
            "scene_info" => {
                let mut info = sys::CoraySceneInfo { struct_size: std::mem::size_of::<sys::CoraySceneInfo>() as u32, ..Default::default() };
                sys::coray_scene_get_info(s(h, "scene")?.cast(), &mut info)
            }
            "intersect1" => sys::coray_intersect1(s(h, "scene")?.cast(), r, hp),
            "occluded1" => sys::coray_occluded1(s(h, "scene")?.cast(), r, &mut i32_out),
            "intersect_stream" => sys::coray_intersect_stream(s(h, "scene")?.cast(), r, hp, 1),
            "occluded_stream" => {
                let mut o = 0u8;
                sys::coray_occluded_stream(s(h, "scene")?.cast(), r, &mut o, 1)
            }
            "intersect_all1" => sys::coray_intersect_all1(s(h, "scene")?.cast(), r, hp, 1, &mut u32_out),
            "intersect_packet" | "occluded_packet" => {
                let valid = [-1i32; 16];
                let rays = coray::Ray16::default();
                let mut hits = coray::Hit16::misses();
                let mut occ = [0i32; 16];
                let sc = s(h, "scene")?.cast();
                match (op, step.get("width").and_then(Value::as_u64)) {
                    ("intersect_packet", Some(4)) => sys::coray_intersect4(valid.as_ptr(), sc, (&rays as *const coray::Ray16).cast(), (&mut hits as *mut coray::Hit16).cast()),
                    ("intersect_packet", Some(8)) => sys::coray_intersect8(valid.as_ptr(), sc, (&rays as *const coray::Ray16).cast(), (&mut hits as *mut coray::Hit16).cast()),
                    ("intersect_packet", Some(16)) => sys::coray_intersect16(valid.as_ptr(), sc, &rays, &mut hits),
                    ("occluded_packet", Some(4)) => sys::coray_occluded4(valid.as_ptr(), sc, (&rays as *const coray::Ray16).cast(), occ.as_mut_ptr()),
                    ("occluded_packet", Some(8)) => sys::coray_occluded8(valid.as_ptr(), sc, (&rays as *const coray::Ray16).cast(), occ.as_mut_ptr()),
                    ("occluded_packet", Some(16)) => sys::coray_occluded16(valid.as_ptr(), sc, &rays, occ.as_mut_ptr()),
                    _ => return Err("bad packet width".into()),
                }
            }
            "intersect_packets16" | "occluded_packets16" => {
                let valid = [-1i32; 16];
                let rays = coray::Ray16::default();
                let mut hits = coray::Hit16::misses();
                let mut occ = [0i32; 16];
                let sc = s(h, "scene")?.cast();
                if op == "intersect_packets16" {
                    sys::coray_intersect_packets16(valid.as_ptr(), sc, &rays, &mut hits, 1)
                } else {
                    sys::coray_occluded_packets16(valid.as_ptr(), sc, &rays, occ.as_mut_ptr(), 1)
                }
            }
            "geometry_set_normals" => {
                let v: Vec<[f32; 3]> = array(field(step, "normals")?, "normals")?.iter().map(vec3).collect::<Result<_, _>>()?;
                let p = if v.is_empty() { std::ptr::null() } else { v.as_ptr().cast() };
                sys::coray_geometry_set_normals(s(h, "geometry")?.cast(), p, v.len(), 0, sys::CORAY_BUFFER_COPY)
            }
            "geometry_set_texcoords" => {
                let v = texcoords_from(step)?;
                let p = if v.is_empty() { std::ptr::null() } else { v.as_ptr().cast() };
                sys::coray_geometry_set_texcoords(s(h, "geometry")?.cast(), p, v.len(), 0, sys::CORAY_BUFFER_COPY)
            }
            "geometry_set_material" => {
                sys::coray_geometry_set_material(s(h, "geometry")?.cast(), h.raw_optional(step, "material")?.cast())
            }
            "instance_set_material" => {
                sys::coray_instance_set_material(s(h, "instance")?.cast(), h.raw_optional(step, "material")?.cast())
            }
            "texture_create_rgba" => {
                let texels = texels_from(step)?;
                let mut t = std::ptr::null_mut();
                let p = if texels.is_empty() { std::ptr::null() } else { texels.as_ptr().cast() };
                let st = sys::coray_texture_create_from_rgba32f(
                    s(h, "device")?.cast(), u32_of(field(step, "width")?)?, u32_of(field(step, "height")?)?, p, 0, &mut t);
                sys::coray_release(t.cast());
                st
            }
            "texture_set_wrap" => sys::coray_texture_set_wrap(
                s(h, "texture")?.cast(), wrap_from(field(step, "wrap_u")?)?.to_raw(), wrap_from(field(step, "wrap_v")?)?.to_raw()),
            "texture_size" => {
                let (mut a, mut b, mut c) = (0u32, 0u32, 0u32);
                sys::coray_texture_get_size(s(h, "texture")?.cast(), &mut a, &mut b, &mut c)
            }
            "material_create" | "material_set" => {
                let fields = field(step, "fields")?;
                let mut d = material_desc_from(fields, None)?.to_raw();
                d.diffuse_texture = h.raw_optional(fields, "diffuse_texture").unwrap_or(std::ptr::null_mut()).cast();
                if op == "material_set" {
                    sys::coray_material_set(s(h, "material")?.cast(), &d)
                } else {
                    let mut m = std::ptr::null_mut();
                    let st = sys::coray_material_create(s(h, "device")?.cast(), &d, &mut m);
                    sys::coray_release(m.cast());
                    st
                }
            }
            "material_create_from_brdf" | "material_create_from_brdf_data" => {
                let fields = step.get("fields");
                let d = brdf_desc_from(step, None)?.map(|d| {
                    let mut d = d.to_raw();
                    d.diffuse_texture = fields
                        .and_then(|f| h.raw_optional(f, "diffuse_texture").ok())
                        .unwrap_or(std::ptr::null_mut())
                        .cast();
                    d
                });
                let dp = d.as_ref().map_or(std::ptr::null(), |d| d as *const sys::CorayMaterialDesc);
                let mut m = std::ptr::null_mut();
                let st = if op == "material_create_from_brdf" {
                    let path = conformance_dir().join(str_field(step, "path")?).to_string_lossy().into_owned();
                    let path = std::ffi::CString::new(path).map_err(|_| "a NUL in the path".to_string())?;
                    sys::coray_material_create_from_brdf(s(h, "device")?.cast(), path.as_ptr(), dp, &mut m)
                } else {
                    let data = str_field(step, "data")?;
                    sys::coray_material_create_from_brdf_data(s(h, "device")?.cast(), data.as_ptr().cast(), data.len(),
                                                              std::ptr::null(), dp, &mut m)
                };
                sys::coray_release(m.cast());
                st
            }
            "material_get" => {
                let mut d = sys::CorayMaterialDesc { struct_size: std::mem::size_of::<sys::CorayMaterialDesc>() as u32, ..Default::default() };
                sys::coray_material_get(s(h, "material")?.cast(), &mut d)
            }
            "light_create" | "light_set" => {
                let d = light_desc_from(field(step, "fields")?)?.to_raw();
                if op == "light_set" {
                    sys::coray_light_set(s(h, "light")?.cast(), &d)
                } else {
                    let mut l = std::ptr::null_mut();
                    let st = sys::coray_light_create(s(h, "device")?.cast(), &d, &mut l);
                    sys::coray_release(l.cast());
                    st
                }
            }
            "light_get" => {
                let mut d = sys::CorayLightDesc { struct_size: std::mem::size_of::<sys::CorayLightDesc>() as u32, ..Default::default() };
                sys::coray_light_get(s(h, "light")?.cast(), &mut d)
            }
            "light_get_flux" => {
                let mut lumens = 0.0f64;
                sys::coray_light_get_flux(s(h, "light")?.cast(), &mut lumens)
            }
            "light_create_from_ies" | "light_create_from_ies_data" => {
                let d = ies_desc_from(step)?.map(|d| d.to_raw());
                let dp = d.as_ref().map_or(std::ptr::null(), |d| d as *const sys::CorayLightDesc);
                let mut l = std::ptr::null_mut();
                let st = if op == "light_create_from_ies" {
                    let path = conformance_dir().join(str_field(step, "path")?).to_string_lossy().into_owned();
                    let path = std::ffi::CString::new(path).map_err(|_| "a NUL in the path".to_string())?;
                    sys::coray_light_create_from_ies(s(h, "device")?.cast(), path.as_ptr(), dp, &mut l)
                } else {
                    let data = str_field(step, "data")?;
                    sys::coray_light_create_from_ies_data(s(h, "device")?.cast(), data.as_ptr().cast(), data.len(),
                                                          std::ptr::null(), dp, &mut l)
                };
                sys::coray_release(l.cast());
                st
            }
            "camera_create" | "camera_set" => {
                let d = camera_desc_from(field(step, "fields")?)?.to_raw();
                if op == "camera_set" {
                    sys::coray_camera_set(s(h, "camera")?.cast(), &d)
                } else {
                    let mut c = std::ptr::null_mut();
                    let st = sys::coray_camera_create(s(h, "device")?.cast(), &d, &mut c);
                    sys::coray_release(c.cast());
                    st
                }
            }
            "camera_get" => {
                let mut d = sys::CorayCameraDesc { struct_size: std::mem::size_of::<sys::CorayCameraDesc>() as u32, ..Default::default() };
                sys::coray_camera_get(s(h, "camera")?.cast(), &mut d)
            }
            "framebuffer_create" => {
                let mut f = std::ptr::null_mut();
                let aovs = aovs_from(step.get("aovs").unwrap_or(&Value::Array(vec![])))?;
                let st = sys::coray_framebuffer_create(
                    s(h, "device")?.cast(), u32_of(field(step, "width")?)?, u32_of(field(step, "height")?)?, aovs.bits(), &mut f);
                sys::coray_release(f.cast());
                st
            }
            "framebuffer_size" => {
                let (mut a, mut b, mut c) = (0u32, 0u32, 0u32);
                sys::coray_framebuffer_get_size(s(h, "framebuffer")?.cast(), &mut a, &mut b, &mut c)
            }
            "scene_attach_light" => sys::coray_scene_attach_light(s(h, "scene")?.cast(), s(h, "light")?.cast(), &mut u32_out),
            "scene_detach_light" => sys::coray_scene_detach_light(s(h, "scene")?.cast(), u32_of(field(step, "id")?)?),
            "scene_get_instance" => {
                let mut i = std::ptr::null_mut();
                let st = sys::coray_scene_get_instance(s(h, "scene")?.cast(), u32_of(field(step, "id")?)?, &mut i);
                sys::coray_release(i.cast());
                st
            }
            "scene_get_light" => {
                let mut l = std::ptr::null_mut();
                let st = sys::coray_scene_get_light(s(h, "scene")?.cast(), u32_of(field(step, "id")?)?, &mut l);
                sys::coray_release(l.cast());
                st
            }
            "render" => {
                let settings = step.get("settings").map(render_settings_from).transpose()?.map(|r| r.to_raw());
                let sp = settings.as_ref().map_or(std::ptr::null(), |r| r as *const sys::CorayRenderSettings);
                sys::coray_render(s(h, "scene")?.cast(), s(h, "camera")?.cast(), s(h, "framebuffer")?.cast(), sp, None,
                                  std::ptr::null_mut(), std::ptr::null_mut())
            }
            "scene_load" => {
                let path = std::ffi::CString::new(conformance_dir().join(str_field(step, "path")?).to_string_lossy().into_owned())
                    .map_err(|_| "a NUL in the path".to_string())?;
                let mut sc = std::ptr::null_mut();
                let st = sys::coray_scene_load(s(h, "device")?.cast(), path.as_ptr(), &mut sc, std::ptr::null_mut(),
                                               std::ptr::null_mut(), std::ptr::null_mut());
                sys::coray_release(sc.cast());
                st
            }
            "illuminance" => {
                let (points, normals) = (vec3s(field(step, "points")?)?, vec3s(field(step, "normals")?)?);
                let mut lux = vec![0.0f32; points.len().min(normals.len())];
                sys::coray_illuminance(s(h, "scene")?.cast(), points.as_ptr().cast(), normals.as_ptr().cast(), lux.len(),
                                       lux.as_mut_ptr(), std::ptr::null())
            }
            "scene_set_environment" => {
                let desc = environment_desc_from(step)?.to_raw();
                sys::coray_scene_set_environment(s(h, "scene")?.cast(), h.raw_optional(step, "texture")?.cast(), &desc)
            }
            "light_create_sun" => {
                let d = daylight_desc_from(field(step, "fields")?)?.to_raw();
                let mut l = std::ptr::null_mut();
                let st = sys::coray_light_create_sun(s(h, "device")?.cast(), &d, &mut l);
                sys::coray_release(l.cast());
                st
            }
            "scene_set_sky" => {
                let d = daylight_desc_from(field(step, "fields")?)?.to_raw();
                sys::coray_scene_set_sky(s(h, "scene")?.cast(), &d)
            }
            other => return Err(format!("unknown op '{other}' (on a released handle)")),
        }
    };
    let out = raw_outcome(status);
    if out.is_none() && op != "release" {
        return Err(format!("{op} on a released handle returned CORAY_OK"));
    }
    Ok(out)
}

fn indices_from(step: &Value) -> Result<Vec<[u32; 3]>, Fail> {
    array(field(step, "indices")?, "indices")?
        .iter()
        .map(|t| {
            let a = array(t, "triangle")?;
            if a.len() != 3 {
                return Err(format!("triangle of {} indices", a.len()));
            }
            Ok([u32_of(&a[0])?, u32_of(&a[1])?, u32_of(&a[2])?])
        })
        .collect()
}

fn transform_from(step: &Value) -> Result<[f32; 12], Fail> {
    let a = array(field(step, "transform")?, "transform")?;
    if a.len() != 12 {
        return Err(format!("transform of {} numbers", a.len()));
    }
    let mut m = [0.0f32; 12];
    for (k, x) in a.iter().enumerate() {
        m[k] = num(x)? as f32;
    }
    Ok(m)
}

/// The hit value the packet runner fills hits with to detect writes to inactive lanes.
fn poison_hit() -> Hit {
    let p = f32::from_bits(0xEEEE_EEEE);
    Hit { t: p, u: p, v: p, ng: [p; 3], geometry_id: 0xEEEE_EEEE, primitive_id: 0xEEEE_EEEE, instance_id: 0xEEEE_EEEE }
}

fn run_intersect_packet<R: RayPacket, H: HitPacket>(
    step: &Value,
    where_: &str,
    query: impl FnOnce(&[bool], &R, &mut H) -> coray::Result<()>,
) -> Result<Outcome, Fail> {
    let rays = rays_from(field(step, "rays")?)?;
    let valid = bools(field(step, "valid")?, "valid")?;
    if rays.len() != R::WIDTH || valid.len() != R::WIDTH {
        return Err(format!("packet needs exactly {} rays and valid flags", R::WIDTH));
    }
    let packet = R::from_rays(&rays);
    let mut hits = H::misses();
    for k in 0..H::WIDTH {
        hits.set_lane(k, &poison_hit());
    }
    if let (Some(e), _) = outcome(query(&valid, &packet, &mut hits)) {
        return Ok(Some(e));
    }
    let expect = array(field(step, "expect_hits")?, "expect_hits")?;
    for k in 0..H::WIDTH {
        let lane = format!("{where_} lane {k}");
        let e = expect.get(k).ok_or_else(|| format!("{lane}: no expectation"))?;
        if e.is_null() {
            if hits.lane(k).t.to_bits() != 0xEEEE_EEEE {
                return Err(format!("{lane}: inactive lane was written"));
            }
        } else {
            check_hit(e, &hits.lane(k), &lane)?;
        }
    }
    Ok(None)
}

/// The packets and masks of an `intersect_packets16` / `occluded_packets16` step (16 *
/// count rays, packet p being rays 16 p .. 16 p + 15) and its expectations.
fn packet_array_from<'a>(
    step: &'a Value,
    expect_field: &str,
) -> Result<(Vec<coray::Ray16>, Vec<[bool; 16]>, &'a Vec<Value>), Fail> {
    let rays = rays_from(field(step, "rays")?)?;
    let valid = bools(field(step, "valid")?, "valid")?;
    let expect = array(field(step, expect_field)?, expect_field)?;
    if rays.len() % 16 != 0 || valid.len() != rays.len() || expect.len() != rays.len() {
        return Err(format!(
            "16 * count rays, valid flags and expectations are needed, not {}, {} and {}",
            rays.len(),
            valid.len(),
            expect.len()
        ));
    }
    let packets = rays.chunks(16).map(coray::Ray16::from_rays).collect();
    let masks = valid.chunks(16).map(|c| <[bool; 16]>::try_from(c).expect("16 lanes")).collect();
    Ok((packets, masks, expect))
}

/// A packet-array step on `"scene": null`, which safe Rust cannot express: the C call
/// through coray-sys with a NULL scene (only its status and message are checked).
fn null_scene_packets(op: &str, packets: &[coray::Ray16], masks: &[[bool; 16]]) -> Outcome {
    let mask: Vec<i32> = masks.iter().flatten().map(|&b| i32::from(b)).collect();
    let count = packets.len();
    let mut hits = vec![coray::Hit16::misses(); count];
    let mut occluded = vec![0i32; 16 * count];
    // SAFETY: each array holds `count` packets (16 entries each for the masks and the
    // flags), as coray_*_packets16 reads and writes; the NULL scene is the misuse.
    let status = unsafe {
        if op == "intersect_packets16" {
            sys::coray_intersect_packets16(mask.as_ptr(), std::ptr::null_mut(), packets.as_ptr(), hits.as_mut_ptr(), count)
        } else {
            sys::coray_occluded_packets16(mask.as_ptr(), std::ptr::null_mut(), packets.as_ptr(), occluded.as_mut_ptr(), count)
        }
    };
    raw_outcome(status)
}

fn run_intersect_packets16(step: &Value, h: &mut Handles, where_: &str) -> Result<Outcome, Fail> {
    let (packets, masks, expect) = packet_array_from(step, "expect_hits")?;
    if step.get("scene").is_some_and(Value::is_null) {
        return Ok(null_scene_packets("intersect_packets16", &packets, &masks));
    }
    let poison = {
        let mut p = coray::Hit16::misses();
        for k in 0..16 {
            p.set_lane(k, &poison_hit());
        }
        p
    };
    let mut hits = vec![poison; packets.len()];
    if let Some(e) = live!(h, step, "scene", Scene).intersect_packets16(&masks, &packets, &mut hits).err() {
        return Ok(Some(e));
    }
    for (k, e) in expect.iter().enumerate() {
        let lane = format!("{where_} packet {} lane {}", k / 16, k % 16);
        let got = hits[k / 16].lane(k % 16);
        if e.is_null() {
            if got.to_bytes() != poison_hit().to_bytes() {
                return Err(format!("{lane}: inactive lane was written"));
            }
        } else {
            check_hit(e, &got, &lane)?;
        }
    }
    Ok(None)
}

fn run_occluded_packets16(step: &Value, h: &mut Handles, where_: &str) -> Result<Outcome, Fail> {
    let (packets, masks, expect) = packet_array_from(step, "expect_occluded")?;
    if step.get("scene").is_some_and(Value::is_null) {
        return Ok(null_scene_packets("occluded_packets16", &packets, &masks));
    }
    let scene = live!(h, step, "scene", Scene);
    // Run twice, inactive lanes preset to true then false: a write to one shows in one run.
    for preset in [true, false] {
        let mut occluded = vec![[preset; 16]; packets.len()];
        if let Some(e) = scene.occluded_packets16(&masks, &packets, &mut occluded).err() {
            return Ok(Some(e));
        }
        for (k, e) in expect.iter().enumerate() {
            let lane = format!("{where_} packet {} lane {}", k / 16, k % 16);
            let got = occluded[k / 16][k % 16];
            match e {
                Value::Null if got != preset => return Err(format!("{lane}: inactive lane was written")),
                Value::Null => {}
                Value::Bool(want) if got != *want => return Err(format!("{lane}: occlusion differs")),
                Value::Bool(_) => {}
                _ => return Err(format!("{lane}: bad expectation")),
            }
        }
    }
    Ok(None)
}

fn run_occluded_packet<R: RayPacket>(
    step: &Value,
    where_: &str,
    mut query: impl FnMut(&[bool], &R, &mut [bool]) -> coray::Result<()>,
) -> Result<Outcome, Fail> {
    let rays = rays_from(field(step, "rays")?)?;
    let valid = bools(field(step, "valid")?, "valid")?;
    if rays.len() != R::WIDTH || valid.len() != R::WIDTH {
        return Err(format!("packet needs exactly {} rays and valid flags", R::WIDTH));
    }
    let packet = R::from_rays(&rays);
    let expect = array(field(step, "expect_occluded")?, "expect_occluded")?;
    // Run twice, inactive lanes preset to true then false: a write to one shows in one run.
    for preset in [true, false] {
        let mut occluded = vec![preset; R::WIDTH];
        if let (Some(e), _) = outcome(query(&valid, &packet, &mut occluded)) {
            return Ok(Some(e));
        }
        for k in 0..R::WIDTH {
            let lane = format!("{where_} lane {k}");
            match expect.get(k) {
                Some(Value::Null) => {
                    if occluded[k] != preset {
                        return Err(format!("{lane}: inactive lane was written"));
                    }
                }
                Some(Value::Bool(want)) => {
                    if occluded[k] != *want {
                        return Err(format!("{lane}: occlusion differs"));
                    }
                }
                _ => return Err(format!("{lane}: bad expectation")),
            }
        }
    }
    Ok(None)
}

fn run_step(case: &str, step: &Value, h: &mut Handles, where_: &str) -> Result<Outcome, Fail> {
    let op = str_field(step, "op")?;
    for f in handle_fields(op) {
        if step.get(*f).is_some_and(Value::is_null) {
            continue; // an optional handle: NULL
        }
        if h.is_dead(step, f)? {
            return run_raw_step(op, step, h);
        }
    }
    if let Some(fields) = step.get("fields") {
        if fields.get("diffuse_texture").is_some_and(|t| !t.is_null()) && h.is_dead(fields, "diffuse_texture")? {
            return run_raw_step(op, step, h);
        }
    }
    match op {
        "device_create" => {
            let config = step.get("config").and_then(Value::as_str).unwrap_or("");
            let (out, dev) = outcome(Device::new(config));
            if let Some(d) = dev {
                h.bind(step, Obj::Device(d))?;
            }
            Ok(out)
        }
        "geometry_create" => {
            let (out, g) = outcome(Geometry::new(live!(h, step, "device", Device)));
            if let Some(g) = g {
                h.bind(step, Obj::Geometry(g))?;
            }
            Ok(out)
        }
        "geometry_set_vertices" => {
            let v: Vec<[f32; 3]> = array(field(step, "vertices")?, "vertices")?.iter().map(vec3).collect::<Result<_, _>>()?;
            Ok(live!(h, step, "geometry", Geometry).set_vertices(&v).err())
        }
        "geometry_set_indices" => {
            let v = indices_from(step)?;
            Ok(live!(h, step, "geometry", Geometry).set_indices(&v).err())
        }
        "geometry_set_flags" => {
            let f = GeometryFlags::from_bits(flags_from(field(step, "flags")?, false)?);
            Ok(live!(h, step, "geometry", Geometry).set_flags(f).err())
        }
        "geometry_commit" => Ok(live!(h, step, "geometry", Geometry).commit().err()),
        "geometry_set_build_quality" => {
            let q = quality_from(field(step, "quality")?)?;
            Ok(live!(h, step, "geometry", Geometry).set_build_quality(q).err())
        }
        "geometry_get_build_quality" => {
            let (out, q) = outcome(live!(h, step, "geometry", Geometry).build_quality());
            if let Some(q) = q {
                expect_quality(q, field(step, "expect")?, where_)?;
            }
            Ok(out)
        }
        "scene_set_build_quality" => {
            let q = quality_from(field(step, "quality")?)?;
            Ok(live!(h, step, "scene", Scene).set_build_quality(q).err())
        }
        "scene_get_build_quality" => {
            let (out, q) = outcome(live!(h, step, "scene", Scene).build_quality());
            if let Some(q) = q {
                expect_quality(q, field(step, "expect")?, where_)?;
            }
            Ok(out)
        }
        "geometry_info" => {
            let (out, info) = outcome(live!(h, step, "geometry", Geometry).info());
            if let Some(i) = info {
                check_info(
                    field(step, "expect")?,
                    |k| match k {
                        "triangle_count" => Some(i.triangle_count as u64),
                        "degenerate_count" => Some(i.degenerate_count as u64),
                        "vertex_count" => Some(i.vertex_count as u64),
                        "committed" => Some(i.committed as u64),
                        "build_count" => Some(i.build_count),
                        "build_quality" => Some(u64::from(i.build_quality.to_raw())),
                        _ => None,
                    },
                    where_,
                )?;
            }
            Ok(out)
        }
        "instance_create" => {
            let device = live!(h, step, "device", Device).clone();
            let (out, i) = outcome(Instance::new(&device, live!(h, step, "geometry", Geometry)));
            if let Some(i) = i {
                h.bind(step, Obj::Instance(i))?;
            }
            Ok(out)
        }
        "instance_set_transform" => {
            let m = transform_from(step)?;
            Ok(live!(h, step, "instance", Instance).set_transform(m).err())
        }
        "scene_create" => {
            let (out, s) = outcome(Scene::new(live!(h, step, "device", Device)));
            if let Some(s) = s {
                h.bind(step, Obj::Scene(s))?;
            }
            Ok(out)
        }
        "scene_set_flags" => {
            let f = SceneFlags::from_bits(flags_from(field(step, "flags")?, true)?);
            Ok(live!(h, step, "scene", Scene).set_flags(f).err())
        }
        "scene_attach_instance" => {
            let instance = live!(h, step, "instance", Instance).clone();
            let (out, id) = outcome(live!(h, step, "scene", Scene).attach(&instance));
            if let (Some(id), Some(want)) = (id, step.get("expect_id")) {
                if id != u32_of(want)? {
                    return Err(format!("{where_}: attached as id {id}"));
                }
            }
            Ok(out)
        }
        "scene_detach_instance" => {
            let id = u32_of(field(step, "id")?)?;
            Ok(live!(h, step, "scene", Scene).detach(id).err())
        }
        "scene_commit" => Ok(live!(h, step, "scene", Scene).commit().err()),
        "scene_info" => {
            let (out, info) = outcome(live!(h, step, "scene", Scene).info());
            if let Some(i) = info {
                check_info(
                    field(step, "expect")?,
                    |k| match k {
                        "instance_count" => Some(i.instance_count as u64),
                        "triangle_count" => Some(i.triangle_count),
                        "committed" => Some(i.committed as u64),
                        "commit_count" => Some(i.commit_count),
                        "top_build_quality" => Some(u64::from(i.top_build_quality.to_raw())),
                        _ => None,
                    },
                    where_,
                )?;
            }
            Ok(out)
        }
        "release" => {
            // Dropping the safe object is coray_release of its one reference.
            let b = h.find(step, "handle")?;
            drop(b.obj.take());
            Ok(None)
        }
        "intersect1" => {
            let ray = ray_from(field(step, "ray")?)?;
            let (out, hit) = outcome(live!(h, step, "scene", Scene).intersect(&ray));
            if let Some(hit) = hit {
                check_hit(field(step, "expect_hit")?, &hit, where_)?;
            }
            Ok(out)
        }
        "occluded1" => {
            let ray = ray_from(field(step, "ray")?)?;
            let (out, occ) = outcome(live!(h, step, "scene", Scene).occluded(&ray));
            if let Some(occ) = occ {
                let want = field(step, "expect_occluded")?.as_bool().ok_or("expect_occluded is not a bool")?;
                if occ != want {
                    return Err(format!("{where_}: occlusion differs"));
                }
            }
            Ok(out)
        }
        "intersect_packet" => {
            let scene = live!(h, step, "scene", Scene);
            match step.get("width").and_then(Value::as_u64) {
                Some(4) => run_intersect_packet(step, where_, |v, r, o| scene.intersect4(v.try_into().unwrap(), r, o)),
                Some(8) => run_intersect_packet(step, where_, |v, r, o| scene.intersect8(v.try_into().unwrap(), r, o)),
                Some(16) => run_intersect_packet(step, where_, |v, r, o| scene.intersect16(v.try_into().unwrap(), r, o)),
                _ => Err(format!("{where_}: bad packet width")),
            }
        }
        "occluded_packet" => {
            let scene = live!(h, step, "scene", Scene);
            match step.get("width").and_then(Value::as_u64) {
                Some(4) => run_occluded_packet::<coray::Ray4>(step, where_, |v, r, o| {
                    scene.occluded4(v.try_into().unwrap(), r, o.try_into().unwrap())
                }),
                Some(8) => run_occluded_packet::<coray::Ray8>(step, where_, |v, r, o| {
                    scene.occluded8(v.try_into().unwrap(), r, o.try_into().unwrap())
                }),
                Some(16) => run_occluded_packet::<coray::Ray16>(step, where_, |v, r, o| {
                    scene.occluded16(v.try_into().unwrap(), r, o.try_into().unwrap())
                }),
                _ => Err(format!("{where_}: bad packet width")),
            }
        }
        "intersect_packets16" => run_intersect_packets16(step, h, where_),
        "occluded_packets16" => run_occluded_packets16(step, h, where_),
        "intersect_stream" => {
            let rays = rays_from(field(step, "rays")?)?;
            let mut hits = vec![poison_hit(); rays.len()];
            if let Some(e) = live!(h, step, "scene", Scene).intersect_stream(&rays, &mut hits).err() {
                return Ok(Some(e));
            }
            let expect = array(field(step, "expect_hits")?, "expect_hits")?;
            if expect.len() != hits.len() {
                return Err(format!("{where_}: {} rays but {} expectations", hits.len(), expect.len()));
            }
            for (k, (e, hit)) in expect.iter().zip(&hits).enumerate() {
                check_hit(e, hit, &format!("{where_} ray {k}"))?;
            }
            if let Some(name) = step.get("record") {
                record(case, name.as_str().ok_or("record is not a string")?, &hits)?;
            }
            Ok(None)
        }
        "occluded_stream" => {
            let rays = rays_from(field(step, "rays")?)?;
            let mut occluded = vec![false; rays.len()];
            if let Some(e) = live!(h, step, "scene", Scene).occluded_stream(&rays, &mut occluded).err() {
                return Ok(Some(e));
            }
            let expect = bools(field(step, "expect_occluded")?, "expect_occluded")?;
            if expect.len() != occluded.len() {
                return Err(format!("{where_}: {} rays but {} expectations", occluded.len(), expect.len()));
            }
            if let Some(k) = (0..expect.len()).find(|&k| expect[k] != occluded[k]) {
                return Err(format!("{where_} ray {k}: occlusion differs"));
            }
            Ok(None)
        }
        "intersect_all1" => {
            let ray = ray_from(field(step, "ray")?)?;
            let capacity = u32_of(field(step, "capacity")?)? as usize;
            let mut hits = vec![Hit::MISS; capacity];
            let (out, count) = outcome(live!(h, step, "scene", Scene).intersect_all_into(&ray, &mut hits));
            if let Some(count) = count {
                let want = u32_of(field(step, "expect_count")?)? as usize;
                if count != want {
                    return Err(format!("{where_}: {count} hits, expected {want}"));
                }
                let expect = array(field(step, "expect_hits")?, "expect_hits")?;
                if expect.len() > hits.len() {
                    return Err(format!("{where_}: more hit expectations than capacity"));
                }
                for (k, e) in expect.iter().enumerate() {
                    check_hit(e, &hits[k], &format!("{where_} hit {k}"))?;
                }
            }
            Ok(out)
        }
        "geometry_set_normals" => {
            let v: Vec<[f32; 3]> = array(field(step, "normals")?, "normals")?.iter().map(vec3).collect::<Result<_, _>>()?;
            Ok(live!(h, step, "geometry", Geometry).set_normals(&v).err())
        }
        "geometry_set_texcoords" => {
            let v = texcoords_from(step)?;
            Ok(live!(h, step, "geometry", Geometry).set_texcoords(&v).err())
        }
        "geometry_set_material" => {
            let material = if field(step, "material")?.is_null() { None } else { Some(live_clone!(h, step, "material", Material)) };
            Ok(live!(h, step, "geometry", Geometry).set_material(material.as_ref()).err())
        }
        "instance_set_material" => {
            let material = if field(step, "material")?.is_null() { None } else { Some(live_clone!(h, step, "material", Material)) };
            Ok(live!(h, step, "instance", Instance).set_material(material.as_ref()).err())
        }
        "texture_create_rgba" => {
            let texels = texels_from(step)?;
            let (width, height) = (u32_of(field(step, "width")?)?, u32_of(field(step, "height")?)?);
            let device = live!(h, step, "device", Device);
            // [] (with a zero size) reaches C as NULL, as from_rgba_strided passes an empty slice.
            let result = if texels.is_empty() {
                Texture::from_rgba_strided(device, width, height, &[], 0)
            } else {
                Texture::from_rgba(device, width, height, &texels)
            };
            let (out, t) = outcome(result);
            if let Some(t) = t {
                h.bind(step, Obj::Texture(t))?;
            }
            Ok(out)
        }
        "texture_set_wrap" => {
            let (u, v) = (wrap_from(field(step, "wrap_u")?)?, wrap_from(field(step, "wrap_v")?)?);
            Ok(live!(h, step, "texture", Texture).set_wrap(u, v).err())
        }
        "texture_size" => {
            let (out, size) = outcome(live!(h, step, "texture", Texture).size());
            if let Some(size) = size {
                check_info(
                    field(step, "expect")?,
                    |k| match k {
                        "width" => Some(size.width as u64),
                        "height" => Some(size.height as u64),
                        "levels" => Some(size.levels as u64),
                        _ => None,
                    },
                    where_,
                )?;
            }
            Ok(out)
        }
        "material_create" | "material_set" => {
            let fields = field(step, "fields")?;
            let texture = match fields.get("diffuse_texture") {
                Some(t) if !t.is_null() => Some(live_clone!(h, fields, "diffuse_texture", Texture)),
                _ => None,
            };
            let desc = material_desc_from(fields, texture)?;
            if op == "material_set" {
                return Ok(live!(h, step, "material", Material).set(&desc).err());
            }
            let (out, m) = outcome(Material::new(live!(h, step, "device", Device), &desc));
            if let Some(m) = m {
                h.bind(step, Obj::Material(m))?;
            }
            Ok(out)
        }
        "material_create_from_brdf" | "material_create_from_brdf_data" => {
            let texture = match step.get("fields").and_then(|f| f.get("diffuse_texture")) {
                Some(t) if !t.is_null() => Some(live_clone!(h, field(step, "fields")?, "diffuse_texture", Texture)),
                _ => None,
            };
            let desc = brdf_desc_from(step, texture)?;
            let device = live!(h, step, "device", Device);
            let made = if op == "material_create_from_brdf" {
                Material::from_brdf(device, conformance_dir().join(str_field(step, "path")?), desc.as_ref())
            } else {
                let data = str_field(step, "data")?;
                let name = match step.get("name") {
                    None | Some(Value::Null) => None,
                    Some(Value::String(n)) => Some(n.as_str()),
                    Some(other) => return Err(format!("{where_}: name {other} is not a string or null")),
                };
                Material::from_brdf_data(device, data.as_bytes(), name, desc.as_ref())
            };
            let (out, m) = outcome(made);
            if let Some(m) = m {
                h.bind(step, Obj::Material(m))?;
            }
            Ok(out)
        }
        "material_get" => {
            let (out, desc) = outcome(live!(h, step, "material", Material).get());
            if let Some(desc) = desc {
                check_material(field(step, "expect")?, &desc, h, where_)?;
            }
            Ok(out)
        }
        "light_create" | "light_set" => {
            let desc = light_desc_from(field(step, "fields")?)?;
            if op == "light_set" {
                return Ok(live!(h, step, "light", Light).set(&desc).err());
            }
            let (out, l) = outcome(Light::new(live!(h, step, "device", Device), &desc));
            if let Some(l) = l {
                h.bind(step, Obj::Light(l))?;
            }
            Ok(out)
        }
        "light_create_from_ies" | "light_create_from_ies_data" => {
            let desc = ies_desc_from(step)?;
            let device = live!(h, step, "device", Device);
            let made = if op == "light_create_from_ies" {
                Light::from_ies(device, conformance_dir().join(str_field(step, "path")?), desc.as_ref())
            } else {
                let data = str_field(step, "data")?;
                let name = match step.get("name") {
                    None | Some(Value::Null) => None,
                    Some(Value::String(n)) => Some(n.as_str()),
                    Some(other) => return Err(format!("{where_}: name {other} is not a string or null")),
                };
                Light::from_ies_data(device, data.as_bytes(), name, desc.as_ref())
            };
            let (out, l) = outcome(made);
            if let Some(l) = l {
                h.bind(step, Obj::Light(l))?;
            }
            Ok(out)
        }
        "light_get_flux" => run_light_get_flux(case, step, h, where_),
        "light_get" => {
            let (out, d) = outcome(live!(h, step, "light", Light).get());
            if let Some(d) = d {
                check_light(field(step, "expect")?, &d, where_)?;
            }
            Ok(out)
        }
        "camera_create" | "camera_set" => {
            let desc = camera_desc_from(field(step, "fields")?)?;
            if op == "camera_set" {
                return Ok(live!(h, step, "camera", Camera).set(&desc).err());
            }
            let (out, c) = outcome(Camera::new(live!(h, step, "device", Device), &desc));
            if let Some(c) = c {
                h.bind(step, Obj::Camera(c))?;
            }
            Ok(out)
        }
        "camera_get" => {
            let (out, d) = outcome(live!(h, step, "camera", Camera).get());
            if let Some(d) = d {
                check_camera(field(step, "expect")?, &d, where_)?;
            }
            Ok(out)
        }
        "framebuffer_create" => {
            let aovs = aovs_from(step.get("aovs").unwrap_or(&Value::Array(vec![])))?;
            let (width, height) = (u32_of(field(step, "width")?)?, u32_of(field(step, "height")?)?);
            let (out, fb) = outcome(Framebuffer::new(live!(h, step, "device", Device), width, height, aovs));
            if let Some(fb) = fb {
                h.bind(step, Obj::Framebuffer(fb))?;
            }
            Ok(out)
        }
        "framebuffer_compare" => {
            known_fields(step, &["framebuffer", "reference", "x", "y"], "framebuffer_compare", where_)?;
            let (x0, y0) = (u32_of(field(step, "x")?)?, u32_of(field(step, "y")?)?);
            // The reference's rows first (one live! borrow of the handles at a time).
            let (ref_width, ref_height, want) = {
                let reference = live!(h, step, "reference", Framebuffer);
                let view = reference.rgba().map_err(|e| e.to_string())?;
                let rows: Vec<Vec<[f32; 4]>> = view.rows().map(|r| r.to_vec()).collect();
                (reference.width(), reference.height(), rows)
            };
            let fb = live!(h, step, "framebuffer", Framebuffer);
            if x0 + fb.width() > ref_width || y0 + fb.height() > ref_height {
                return Err(format!("{where_}: the framebuffer does not fit the reference at (x, y)"));
            }
            let got = fb.rgba().map_err(|e| e.to_string())?;
            for y in 0..fb.height() {
                let a = got.row(y);
                let b = &want[(y0 + y) as usize][x0 as usize..(x0 + fb.width()) as usize];
                let same = a.iter().zip(b).all(|(p, q)| p.iter().zip(q).all(|(u, v)| u.to_bits() == v.to_bits()));
                if !same {
                    return Err(format!("{where_}: row {y} differs from the reference's row {}", y0 + y));
                }
            }
            Ok(None)
        }
        "framebuffer_size" => {
            let fb = live!(h, step, "framebuffer", Framebuffer);
            let expect = field(step, "expect")?.as_object().ok_or("'expect' is not an object")?;
            for (key, want) in expect {
                let (got, wanted) = match key.as_str() {
                    "width" => (fb.width(), u32_of(want)?),
                    "height" => (fb.height(), u32_of(want)?),
                    "aovs" => (fb.aovs().bits(), aovs_from(want)?.bits()),
                    other => return Err(format!("{where_}: unknown framebuffer field {other}")),
                };
                if got != wanted {
                    return Err(format!("{where_}: {key} = {got}, expected {wanted}"));
                }
            }
            Ok(None)
        }
        "scene_attach_light" => {
            let light = live_clone!(h, step, "light", Light);
            let (out, id) = outcome(live!(h, step, "scene", Scene).attach_light(&light));
            if let (Some(id), Some(want)) = (id, step.get("expect_id")) {
                if id != u32_of(want)? {
                    return Err(format!("{where_}: attached as light id {id}"));
                }
            }
            Ok(out)
        }
        "scene_detach_light" => {
            let id = u32_of(field(step, "id")?)?;
            Ok(live!(h, step, "scene", Scene).detach_light(id).err())
        }
        "scene_get_instance" => {
            let id = u32_of(field(step, "id")?)?;
            let (out, i) = outcome(live!(h, step, "scene", Scene).instance(id));
            if let Some(i) = i {
                h.bind(step, Obj::Instance(i))?;
            }
            Ok(out)
        }
        "scene_get_light" => {
            let id = u32_of(field(step, "id")?)?;
            let (out, l) = outcome(live!(h, step, "scene", Scene).light(id));
            if let Some(l) = l {
                h.bind(step, Obj::Light(l))?;
            }
            Ok(out)
        }
        "render" => run_render(case, step, h, where_),
        "scene_load" => {
            let path = conformance_dir().join(str_field(step, "path")?);
            let (out, loaded) = outcome(coray::load_scene(live!(h, step, "device", Device), &path));
            if let Some(loaded) = loaded {
                h.bind(step, Obj::Scene(loaded.scene))?;
                if let Some(name) = step.get("camera_as") {
                    h.bind_name(name.as_str().ok_or("camera_as is not a string")?.to_string(), Obj::Camera(loaded.camera));
                }
                if let Some(expect) = step.get("expect_settings") {
                    check_settings(expect, &loaded.settings, where_)?;
                }
            }
            Ok(out)
        }
        "illuminance" => run_illuminance(case, step, h, where_),
        "scene_set_environment" => {
            let desc = environment_desc_from(step)?;
            let texture = if field(step, "texture")?.is_null() { None } else { Some(live_clone!(h, step, "texture", Texture)) };
            Ok(live!(h, step, "scene", Scene).set_environment(texture.as_ref(), &desc).err())
        }
        "daylight_compute" => run_daylight_compute(case, step, where_),
        "offset_ray_origins" => run_offset_ray_origins(case, step, where_),
        "light_create_sun" => {
            let desc = daylight_desc_from(field(step, "fields")?)?;
            let (out, l) = outcome(Light::sun(live!(h, step, "device", Device), &desc));
            if let Some(l) = l {
                h.bind(step, Obj::Light(l))?;
            }
            Ok(out)
        }
        "scene_set_sky" => {
            let desc = daylight_desc_from(field(step, "fields")?)?;
            Ok(live!(h, step, "scene", Scene).set_sky(&desc).err())
        }
        other => Err(format!("{where_}: unknown op '{other}'")),
    }
}

fn vec3s(v: &Value) -> Result<Vec<[f32; 3]>, Fail> {
    array(v, "vectors")?.iter().map(vec3).collect()
}

/// The environment fields of a `scene_set_environment` step (the rest keep the
/// `coray_environment_desc_init` defaults).
fn environment_desc_from(step: &Value) -> Result<EnvironmentDesc, Fail> {
    let mut d = EnvironmentDesc::default();
    for (key, value) in step.as_object().ok_or("a step is not an object")? {
        match key.as_str() {
            "scale" => d.scale = f32_of(value)?,
            "rotation_degrees" => d.rotation_degrees = f32_of(value)?,
            "up" => d.up = vec3(value)?,
            "samples" => d.samples = u32_of(value)?,
            "op" | "scene" | "texture" | "expect_status" | "expect_message" => {}
            other => return Err(format!("unknown environment field {other}")),
        }
    }
    Ok(d)
}

/// Fails on a field of the step other than `op`, `expect_status`, `expect_message` and
/// those in `fields`.
fn known_fields(step: &Value, fields: &[&str], what: &str, where_: &str) -> Result<(), Fail> {
    for key in step.as_object().ok_or("a step is not an object")?.keys() {
        if !["op", "expect_status", "expect_message"].contains(&key.as_str()) && !fields.contains(&key.as_str()) {
            return Err(format!("{where_}: unknown {what} field {key}"));
        }
    }
    Ok(())
}

fn run_offset_ray_origins(case: &str, step: &Value, where_: &str) -> Result<Outcome, Fail> {
    known_fields(step, &["points", "normals", "directions", "expect_origins", "record"], "offset_ray_origins", where_)?;
    let points = vec3s(field(step, "points")?)?;
    let normals = vec3s(field(step, "normals")?)?;
    let directions = vec3s(field(step, "directions")?)?;
    if normals.len() != points.len() || directions.len() != points.len() {
        return Err(format!("{where_}: points, normals and directions differ in count"));
    }
    let (out, origins) = outcome(coray::offset_ray_origins(&points, &normals, &directions));
    let Some(origins) = origins else { return Ok(out) };
    if let Some(want) = step.get("expect_origins") {
        let want = vec3s(want)?;
        if want.len() != origins.len() {
            return Err(format!("{where_}: {} origins, expect_origins has {}", origins.len(), want.len()));
        }
        for (k, (got, w)) in origins.iter().zip(&want).enumerate() {
            for axis in 0..3 {
                if got[axis].to_bits() != w[axis].to_bits() {
                    return Err(format!(
                        "{where_}: origin {k} axis {axis} = {:?}, expected {:?} (bit for bit)",
                        got[axis], w[axis]
                    ));
                }
            }
        }
    }
    if let Some(name) = step.get("record") {
        let bytes: Vec<u8> = origins.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        record_bytes(case, name.as_str().ok_or("record is not a string")?, &bytes)?;
    }
    Ok(out)
}

fn run_illuminance(case: &str, step: &Value, h: &mut Handles, where_: &str) -> Result<Outcome, Fail> {
    known_fields(step, &["scene", "points", "normals", "seed", "first_index", "expect_lux", "record"], "illuminance", where_)?;
    let (points, normals) = (vec3s(field(step, "points")?)?, vec3s(field(step, "normals")?)?);
    if points.len() != normals.len() {
        return Err(format!("{where_}: points and normals differ in count"));
    }
    let seed = step.get("seed").map(u32_of).transpose()?.unwrap_or(0);
    let first_index = step.get("first_index").map(|v| v.as_u64().ok_or("first_index is not an integer")).transpose()?;
    let (out, lux) =
        outcome(live!(h, step, "scene", Scene).illuminance_from(&points, &normals, seed, first_index.unwrap_or(0)));
    let Some(lux) = lux else { return Ok(out) };
    if let Some(want) = step.get("expect_lux") {
        let want = array(want, "expect_lux")?;
        if want.len() != lux.len() {
            return Err(format!("{where_}: {} results, expect_lux has {}", lux.len(), want.len()));
        }
        for (k, (got, e)) in lux.iter().zip(want).enumerate() {
            for key in e.as_object().ok_or("a lux expectation is not an object")?.keys() {
                if !["value", "rel", "abs"].contains(&key.as_str()) {
                    return Err(format!("{where_}: unknown lux field {key}"));
                }
            }
            let value = f32_of(field(e, "value")?)? as f64;
            let rel = e.get("rel").map(num).transpose()?.unwrap_or(1e-4);
            let abs_tol = e.get("abs").map(num).transpose()?.unwrap_or(1e-6);
            if !((*got as f64 - value).abs() <= abs_tol + rel * value.abs()) {
                return Err(format!("{where_}: sensor {k} = {got} lux, expected {value} (rel {rel}, abs {abs_tol})"));
            }
        }
    }
    if let Some(name) = step.get("record") {
        let bytes: Vec<u8> = lux.iter().flat_map(|v| v.to_le_bytes()).collect();
        record_bytes(case, name.as_str().ok_or("record is not a string")?, &bytes)?;
    }
    Ok(out)
}

fn i32_of(v: &Value) -> Result<i32, Fail> {
    v.as_i64().and_then(|x| i32::try_from(x).ok()).ok_or_else(|| format!("expected an i32, got {v}"))
}

/// The daylight fields over `coray_daylight_desc_init` (doubles unrounded; `up`,
/// `north` rounded to float32).
fn daylight_desc_from(fields: &Value) -> Result<DaylightDesc, Fail> {
    let mut d = DaylightDesc::default();
    for (key, v) in fields.as_object().ok_or("'fields' is not an object")? {
        match key.as_str() {
            "year" => d.year = i32_of(v)?,
            "month" => d.month = i32_of(v)?,
            "day" => d.day = i32_of(v)?,
            "hour" => d.hour = i32_of(v)?,
            "minute" => d.minute = i32_of(v)?,
            "second" => d.second = num(v)?,
            "timezone_hours" => d.timezone_hours = num(v)?,
            "latitude" => d.latitude = num(v)?,
            "longitude" => d.longitude = num(v)?,
            "elevation_m" => d.elevation_m = num(v)?,
            "pressure_mbar" => d.pressure_mbar = num(v)?,
            "temperature_c" => d.temperature_c = num(v)?,
            "turbidity" => d.turbidity = num(v)?,
            "ground_albedo" => d.ground_albedo = num(v)?,
            "up" => d.up = vec3(v)?,
            "north" => d.north = vec3(v)?,
            "sky_width" => d.sky_width = u32_of(v)?,
            "sky_height" => d.sky_height = u32_of(v)?,
            "sky_samples" => d.sky_samples = u32_of(v)?,
            "sun_angular_radius_degrees" => d.sun_angular_radius_degrees = num(v)?,
            "sun_limb_darkening" => d.sun_limb_darkening = num(v)?,
            other => return Err(format!("unknown daylight field {other}")),
        }
    }
    Ok(d)
}

/// |got - value| <= abs + rel * |value| per component (`{"value", "rel", "abs"}`).
fn expect_close(got: &[f64], e: &Value, key: &str, where_: &str) -> Result<(), Fail> {
    for k in e.as_object().ok_or_else(|| format!("{where_}: the {key} expectation is not an object"))?.keys() {
        if !["value", "rel", "abs"].contains(&k.as_str()) {
            return Err(format!("{where_}: unknown {key} tolerance field {k}"));
        }
    }
    let v = field(e, "value")?;
    let wants: Vec<f64> = if got.len() > 1 { array(v, key)?.iter().map(num).collect::<Result<_, _>>()? } else { vec![num(v)?] };
    if wants.len() != got.len() {
        return Err(format!("{where_}: {key} expects {} numbers", got.len()));
    }
    let rel = e.get("rel").map(num).transpose()?.unwrap_or(1e-9);
    let abs_tol = e.get("abs").map(num).transpose()?.unwrap_or(0.0);
    for (k, (g, w)) in got.iter().zip(&wants).enumerate() {
        if !((g - w).abs() <= abs_tol + rel * w.abs()) {
            return Err(format!("{where_}: {key}[{k}] = {g}, expected {w} (rel {rel}, abs {abs_tol})"));
        }
    }
    Ok(())
}

fn run_daylight_compute(case: &str, step: &Value, where_: &str) -> Result<Outcome, Fail> {
    known_fields(step, &["fields", "expect", "record"], "daylight_compute", where_)?;
    let desc = daylight_desc_from(field(step, "fields")?)?;
    let (out, info) = outcome(coray::daylight_compute(&desc));
    let Some(info) = info else { return Ok(out) };
    if let Some(expect) = step.get("expect") {
        for (key, e) in expect.as_object().ok_or("'expect' is not an object")? {
            let got: Vec<f64> = match key.as_str() {
                "zenith_degrees" => vec![info.zenith_degrees],
                "azimuth_degrees" => vec![info.azimuth_degrees],
                "sun_illuminance_lux" => vec![info.sun_illuminance_lux],
                "sky_horizontal_lux" => vec![info.sky_horizontal_lux],
                "to_sun" => info.to_sun.iter().map(|&x| x as f64).collect(),
                other => return Err(format!("{where_}: unknown daylight info field {other}")),
            };
            expect_close(&got, e, key, where_)?;
        }
    }
    if let Some(name) = step.get("record") {
        // zenith, azimuth (f64), to_sun (3 f32), sun lux, sky lux (f64): 44 bytes.
        let mut bytes = Vec::with_capacity(44);
        bytes.extend_from_slice(&info.zenith_degrees.to_le_bytes());
        bytes.extend_from_slice(&info.azimuth_degrees.to_le_bytes());
        for v in info.to_sun {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(&info.sun_illuminance_lux.to_le_bytes());
        bytes.extend_from_slice(&info.sky_horizontal_lux.to_le_bytes());
        record_bytes(case, name.as_str().ok_or("record is not a string")?, &bytes)?;
    }
    Ok(out)
}

fn run_light_get_flux(case: &str, step: &Value, h: &mut Handles, where_: &str) -> Result<Outcome, Fail> {
    known_fields(step, &["light", "expect_lumens", "record"], "flux", where_)?;
    let (out, lumens) = outcome(live!(h, step, "light", Light).flux());
    let Some(lumens) = lumens else { return Ok(out) };
    if let Some(e) = step.get("expect_lumens") {
        for key in e.as_object().ok_or("expect_lumens is not an object")?.keys() {
            if !["value", "rel", "abs"].contains(&key.as_str()) {
                return Err(format!("{where_}: unknown lumens field {key}"));
            }
        }
        // In double: the flux is a double.
        let value = num(field(e, "value")?)?;
        let rel = e.get("rel").map(num).transpose()?.unwrap_or(1e-9);
        let abs_tol = e.get("abs").map(num).transpose()?.unwrap_or(0.0);
        if !((lumens - value).abs() <= abs_tol + rel * value.abs()) {
            return Err(format!("{where_}: flux = {lumens} lm, expected {value} (rel {rel}, abs {abs_tol})"));
        }
    }
    if let Some(name) = step.get("record") {
        record_bytes(case, name.as_str().ok_or("record is not a string")?, &lumens.to_le_bytes())?;
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------
// Rendering: descriptors from fields, expectations, the render step

const UNKNOWN_ENUM: u32 = 0x4000_0000;

fn material_type_from(v: &Value) -> Result<MaterialType, Fail> {
    Ok(match v.as_str().ok_or("a type is not a name")? {
        "phong" => MaterialType::Phong,
        "mirror" => MaterialType::Mirror,
        "dielectric" => MaterialType::Dielectric,
        "tabulated" => MaterialType::Tabulated,
        _ => MaterialType::Unknown(UNKNOWN_ENUM),
    })
}

fn light_type_from(v: &Value) -> Result<LightType, Fail> {
    Ok(match v.as_str().ok_or("a type is not a name")? {
        "omni" => LightType::Omni,
        "spot" => LightType::Spot,
        "parallel" => LightType::Parallel,
        "directed" => LightType::Directed,
        "linear" => LightType::Linear,
        "disk" => LightType::Disk,
        "rectangle" => LightType::Rectangle,
        "goniometric" => LightType::Goniometric,
        _ => LightType::Unknown(UNKNOWN_ENUM),
    })
}

fn camera_type_from(v: &Value) -> Result<CameraType, Fail> {
    Ok(match v.as_str().ok_or("a type is not a name")? {
        "pinhole" => CameraType::Pinhole,
        "thin_lens" => CameraType::ThinLens,
        _ => CameraType::Unknown(UNKNOWN_ENUM),
    })
}

fn aa_mode_from(v: &Value) -> Result<AaMode, Fail> {
    Ok(match v.as_str().ok_or("an aa_mode is not a name")? {
        "uniform" => AaMode::Uniform,
        "off" => AaMode::Off,
        "adaptive" => AaMode::Adaptive,
        "adaptive_high" => AaMode::AdaptiveHigh,
        _ => AaMode::Unknown(UNKNOWN_ENUM),
    })
}

fn wrap_from(v: &Value) -> Result<TextureWrap, Fail> {
    Ok(match v.as_str().ok_or("a wrap mode is not a name")? {
        "repeat" => TextureWrap::Repeat,
        "clamp" => TextureWrap::Clamp,
        _ => TextureWrap::Unknown(UNKNOWN_ENUM),
    })
}

fn quality_from(v: &Value) -> Result<BuildQuality, Fail> {
    Ok(match v.as_str().ok_or("a build quality is not a name")? {
        "low" => BuildQuality::Low,
        "medium" => BuildQuality::Medium,
        "high" => BuildQuality::High,
        _ => BuildQuality::Unknown(UNKNOWN_ENUM),
    })
}

/// A build quality read back against the expected name.
fn expect_quality(got: BuildQuality, want: &Value, where_: &str) -> Result<(), Fail> {
    if got != quality_from(want)? {
        return Err(format!("{where_}: build quality = {got:?}, expected {want}"));
    }
    Ok(())
}

fn aovs_from(v: &Value) -> Result<Aovs, Fail> {
    let mut bits = 0u32;
    for name in array(v, "aovs")? {
        bits |= match name.as_str() {
            Some("depth") => Aovs::DEPTH.bits(),
            Some("normal") => Aovs::NORMAL.bits(),
            Some("albedo") => Aovs::ALBEDO.bits(),
            Some("primitive_id") => Aovs::PRIMITIVE_ID.bits(),
            _ => 0x4000_0000,
        };
    }
    Ok(Aovs::from_bits(bits))
}

fn vec2(v: &Value) -> Result<[f32; 2], Fail> {
    let a = array(v, "vector")?;
    if a.len() != 2 {
        return Err(format!("vector of {} numbers, expected 2", a.len()));
    }
    Ok([num(&a[0])? as f32, num(&a[1])? as f32])
}

fn f32_of(v: &Value) -> Result<f32, Fail> {
    Ok(num(v)? as f32)
}

fn texcoords_from(step: &Value) -> Result<Vec<[f32; 2]>, Fail> {
    array(field(step, "texcoords")?, "texcoords")?.iter().map(vec2).collect()
}

fn texels_from(step: &Value) -> Result<Vec<[f32; 4]>, Fail> {
    array(field(step, "texels")?, "texels")?
        .iter()
        .map(|t| {
            let a = array(t, "texel")?;
            if a.len() != 4 {
                return Err(format!("texel of {} numbers", a.len()));
            }
            Ok([f32_of(&a[0])?, f32_of(&a[1])?, f32_of(&a[2])?, f32_of(&a[3])?])
        })
        .collect()
}

fn material_desc_from(fields: &Value, texture: Option<Texture>) -> Result<MaterialDesc, Fail> {
    material_desc_of(fields, texture, MaterialType::Phong)
}

/// The `fields` of a BRDF step over the defaults with their type (default tabulated), or
/// `None` (a NULL desc) without `fields`.
fn brdf_desc_from(step: &Value, texture: Option<Texture>) -> Result<Option<MaterialDesc>, Fail> {
    step.get("fields").map(|f| material_desc_of(f, texture, MaterialType::Tabulated)).transpose()
}

fn material_desc_of(
    fields: &Value,
    texture: Option<Texture>,
    default_kind: MaterialType,
) -> Result<MaterialDesc, Fail> {
    let mut d = MaterialDesc::default().kind(default_kind);
    for (key, v) in fields.as_object().ok_or("'fields' is not an object")? {
        match key.as_str() {
            "type" => d.kind = material_type_from(v)?,
            "diffuse" => d.diffuse = vec3(v)?,
            "specular" => d.specular = vec3(v)?,
            "transmission" => d.transmission = vec3(v)?,
            "emission" => d.emission = vec3(v)?,
            "uv_scale" => d.uv_scale = vec2(v)?,
            "uv_offset" => d.uv_offset = vec2(v)?,
            "exponent" => d.exponent = f32_of(v)?,
            "ior" => d.ior = f32_of(v)?,
            "opacity" => d.opacity = f32_of(v)?,
            "diffuse_texture" => {}
            "texture_alpha_is_opacity" => d.texture_alpha_is_opacity = v.as_bool().ok_or("not a bool")?,
            other => return Err(format!("unknown material field {other}")),
        }
    }
    d.diffuse_texture = texture;
    Ok(d)
}

fn light_desc_from(fields: &Value) -> Result<LightDesc, Fail> {
    light_desc_of(fields, LightType::Omni)
}

/// The `fields` of an IES step over the defaults of their type (default goniometric),
/// or `None` (a NULL desc) without `fields`.
fn ies_desc_from(step: &Value) -> Result<Option<LightDesc>, Fail> {
    step.get("fields").map(|f| light_desc_of(f, LightType::Goniometric)).transpose()
}

fn light_desc_of(fields: &Value, default_kind: LightType) -> Result<LightDesc, Fail> {
    let kind = fields.get("type").map(light_type_from).transpose()?.unwrap_or(default_kind);
    let mut d = LightDesc::new(kind);
    for (key, v) in fields.as_object().ok_or("'fields' is not an object")? {
        match key.as_str() {
            "type" => {}
            "position" => d.position = vec3(v)?,
            "direction" => d.direction = vec3(v)?,
            "color" => d.color = vec3(v)?,
            "intensity" => d.intensity = f32_of(v)?,
            "inner_angle" => d.inner_angle = f32_of(v)?,
            "outer_angle" => d.outer_angle = f32_of(v)?,
            "exponent" => d.exponent = f32_of(v)?,
            "edge_u" => d.edge_u = vec3(v)?,
            "edge_v" => d.edge_v = vec3(v)?,
            "radius" => d.radius = f32_of(v)?,
            "samples" => d.samples = u32_of(v)?,
            "up" => d.up = vec3(v)?,
            "angular_radius" => d.angular_radius = f32_of(v)?,
            "limb_darkening" => d.limb_darkening = f32_of(v)?,
            other => return Err(format!("unknown light field {other}")),
        }
    }
    Ok(d)
}

fn camera_desc_from(fields: &Value) -> Result<CameraDesc, Fail> {
    let mut d = CameraDesc::default();
    for (key, v) in fields.as_object().ok_or("'fields' is not an object")? {
        match key.as_str() {
            "type" => d.kind = camera_type_from(v)?,
            "position" => d.position = vec3(v)?,
            "look_at" => d.look_at = vec3(v)?,
            "up" => d.up = vec3(v)?,
            "vertical_fov_degrees" => d.vertical_fov_degrees = f32_of(v)?,
            "aperture_radius" => d.aperture_radius = f32_of(v)?,
            "focus_distance" => d.focus_distance = f32_of(v)?,
            other => return Err(format!("unknown camera field {other}")),
        }
    }
    Ok(d)
}

fn render_settings_from(fields: &Value) -> Result<RenderSettings, Fail> {
    let mut s = RenderSettings::default();
    for (key, v) in fields.as_object().ok_or("'settings' is not an object")? {
        match key.as_str() {
            "samples_per_pixel" => s.samples_per_pixel = u32_of(v)?,
            "max_depth" => s.max_depth = u32_of(v)?,
            "seed" => s.seed = u32_of(v)?,
            "width" => s.width = u32_of(v)?,
            "height" => s.height = u32_of(v)?,
            "background" => s.background = vec3(v)?,
            "ambient" => s.ambient = vec3(v)?,
            "aa_mode" => s.aa_mode = aa_mode_from(v)?,
            "image_width" => s.image_width = u32_of(v)?,
            "image_height" => s.image_height = u32_of(v)?,
            "window_x" => s.window_x = u32_of(v)?,
            "window_y" => s.window_y = u32_of(v)?,
            other => return Err(format!("unknown render settings field {other}")),
        }
    }
    Ok(s)
}

/// A number or vector of the expectation, rounded to float32, against a get's value.
fn expect_floats(got: &[f32], want: &Value, key: &str, where_: &str) -> Result<(), Fail> {
    let wanted: Vec<f32> = if got.len() == 1 {
        vec![f32_of(want)?]
    } else {
        array(want, key)?.iter().map(f32_of).collect::<Result<_, _>>()?
    };
    if wanted.len() != got.len() || got.iter().zip(&wanted).any(|(g, w)| g != w) {
        return Err(format!("{where_}: {key} = {got:?}, expected {wanted:?}"));
    }
    Ok(())
}

fn check_material(expect: &Value, d: &MaterialDesc, h: &mut Handles, where_: &str) -> Result<(), Fail> {
    for (key, v) in expect.as_object().ok_or("'expect' is not an object")? {
        match key.as_str() {
            "type" => {
                if d.kind != material_type_from(v)? {
                    return Err(format!("{where_}: type = {:?}", d.kind));
                }
            }
            "diffuse" => expect_floats(&d.diffuse, v, key, where_)?,
            "specular" => expect_floats(&d.specular, v, key, where_)?,
            "transmission" => expect_floats(&d.transmission, v, key, where_)?,
            "emission" => expect_floats(&d.emission, v, key, where_)?,
            "uv_scale" => expect_floats(&d.uv_scale, v, key, where_)?,
            "uv_offset" => expect_floats(&d.uv_offset, v, key, where_)?,
            "exponent" => expect_floats(&[d.exponent], v, key, where_)?,
            "ior" => expect_floats(&[d.ior], v, key, where_)?,
            "opacity" => expect_floats(&[d.opacity], v, key, where_)?,
            "diffuse_texture" => {
                let want = h.raw_optional(expect, "diffuse_texture")?;
                let got = d.diffuse_texture.as_ref().map_or(std::ptr::null_mut(), |t| t.as_raw().cast::<c_void>());
                if got != want {
                    return Err(format!("{where_}: diffuse_texture is another handle"));
                }
            }
            "texture_alpha_is_opacity" => {
                if d.texture_alpha_is_opacity != v.as_bool().ok_or("not a bool")? {
                    return Err(format!("{where_}: texture_alpha_is_opacity differs"));
                }
            }
            other => return Err(format!("{where_}: unknown material field {other}")),
        }
    }
    Ok(())
}

fn check_light(expect: &Value, d: &LightDesc, where_: &str) -> Result<(), Fail> {
    for (key, v) in expect.as_object().ok_or("'expect' is not an object")? {
        match key.as_str() {
            "type" => {
                if d.kind != light_type_from(v)? {
                    return Err(format!("{where_}: type = {:?}", d.kind));
                }
            }
            "position" => expect_floats(&d.position, v, key, where_)?,
            "direction" => expect_floats(&d.direction, v, key, where_)?,
            "color" => expect_floats(&d.color, v, key, where_)?,
            "intensity" => expect_floats(&[d.intensity], v, key, where_)?,
            "inner_angle" => expect_floats(&[d.inner_angle], v, key, where_)?,
            "outer_angle" => expect_floats(&[d.outer_angle], v, key, where_)?,
            "exponent" => expect_floats(&[d.exponent], v, key, where_)?,
            "edge_u" => expect_floats(&d.edge_u, v, key, where_)?,
            "edge_v" => expect_floats(&d.edge_v, v, key, where_)?,
            "radius" => expect_floats(&[d.radius], v, key, where_)?,
            "up" => expect_floats(&d.up, v, key, where_)?,
            "angular_radius" => expect_floats(&[d.angular_radius], v, key, where_)?,
            "limb_darkening" => expect_floats(&[d.limb_darkening], v, key, where_)?,
            "samples" => {
                if d.samples != u32_of(v)? {
                    return Err(format!("{where_}: samples = {}", d.samples));
                }
            }
            other => return Err(format!("{where_}: unknown light field {other}")),
        }
    }
    Ok(())
}

fn check_camera(expect: &Value, d: &CameraDesc, where_: &str) -> Result<(), Fail> {
    for (key, v) in expect.as_object().ok_or("'expect' is not an object")? {
        match key.as_str() {
            "type" => {
                if d.kind != camera_type_from(v)? {
                    return Err(format!("{where_}: type = {:?}", d.kind));
                }
            }
            "position" => expect_floats(&d.position, v, key, where_)?,
            "look_at" => expect_floats(&d.look_at, v, key, where_)?,
            "up" => expect_floats(&d.up, v, key, where_)?,
            "vertical_fov_degrees" => expect_floats(&[d.vertical_fov_degrees], v, key, where_)?,
            "aperture_radius" => expect_floats(&[d.aperture_radius], v, key, where_)?,
            "focus_distance" => expect_floats(&[d.focus_distance], v, key, where_)?,
            other => return Err(format!("{where_}: unknown camera field {other}")),
        }
    }
    Ok(())
}

fn check_settings(expect: &Value, s: &RenderSettings, where_: &str) -> Result<(), Fail> {
    for (key, v) in expect.as_object().ok_or("'expect_settings' is not an object")? {
        let integer = |got: u32| -> Result<(), Fail> {
            let want = u32_of(v)?;
            if got != want {
                return Err(format!("{where_}: settings {key} = {got}, expected {want}"));
            }
            Ok(())
        };
        match key.as_str() {
            "samples_per_pixel" => integer(s.samples_per_pixel)?,
            "max_depth" => integer(s.max_depth)?,
            "seed" => integer(s.seed)?,
            "width" => integer(s.width)?,
            "height" => integer(s.height)?,
            "image_width" => integer(s.image_width)?,
            "image_height" => integer(s.image_height)?,
            "window_x" => integer(s.window_x)?,
            "window_y" => integer(s.window_y)?,
            "background" => expect_floats(&s.background, v, key, where_)?,
            "ambient" => expect_floats(&s.ambient, v, key, where_)?,
            "aa_mode" => {
                let want = aa_mode_from(v)?;
                if s.aa_mode.to_raw() != want.to_raw() {
                    return Err(format!("{where_}: settings aa_mode = {:?}, expected {want:?}", s.aa_mode));
                }
            }
            other => return Err(format!("{where_}: unknown render settings field {other}")),
        }
    }
    Ok(())
}

fn check_progress(fractions: &[f32], finished: bool, cancel_at: Option<u64>, where_: &str) -> Result<(), Fail> {
    if fractions.iter().any(|f| !(0.0..=1.0).contains(f)) || fractions.windows(2).any(|w| w[1] < w[0]) {
        return Err(format!("{where_}: progress fractions {fractions:?} leave [0, 1] or decrease"));
    }
    if finished && fractions.last() != Some(&1.0) {
        return Err(format!("{where_}: the last progress call was not 1.0 ({:?})", fractions.last()));
    }
    if let (false, Some(k)) = (finished, cancel_at) {
        if fractions.len() as u64 != k + 1 {
            return Err(format!("{where_}: {} progress calls, cancelled at call {k}", fractions.len()));
        }
    }
    Ok(())
}

fn check_pixel(p: &Value, fb: &Framebuffer, where_: &str) -> Result<(), Fail> {
    for key in p.as_object().ok_or("a pixel expectation is not an object")?.keys() {
        if !["x", "y", "rgba", "luminance", "depth", "rel", "abs"].contains(&key.as_str()) {
            return Err(format!("{where_}: unknown pixel field {key}"));
        }
    }
    let (x, y) = (u32_of(field(p, "x")?)?, u32_of(field(p, "y")?)?);
    if x >= fb.width() || y >= fb.height() {
        return Err(format!("{where_}: pixel ({x}, {y}) is outside the image"));
    }
    let rel = p.get("rel").map(num).transpose()?.unwrap_or(1e-3);
    let abs = p.get("abs").map(num).transpose()?.unwrap_or(1e-6);
    let rgba = fb.rgba().map_err(|e| e.to_string())?.get(x, y).map(f64::from);
    let (got, want): (Vec<f64>, Vec<f64>) = if let Some(w) = p.get("rgba") {
        (rgba.to_vec(), array(w, "rgba")?.iter().map(num).collect::<Result<_, _>>()?)
    } else if let Some(w) = p.get("luminance") {
        (vec![0.2126 * rgba[0] + 0.7152 * rgba[1] + 0.0722 * rgba[2]], vec![num(w)?])
    } else if let Some(w) = p.get("depth") {
        let depth = fb.depth().map_err(|e| format!("{where_}: {e}"))?.get(x, y);
        (vec![f64::from(depth)], vec![num(w)?])
    } else {
        return Err(format!("{where_}: a pixel expectation needs rgba, luminance or depth"));
    };
    for (g, w) in got.iter().zip(&want) {
        if !((g - w).abs() <= abs + rel * w.abs()) {
            return Err(format!("{where_}: ({x}, {y}) = {got:?}, expected {want:?} (rel {rel}, abs {abs})"));
        }
    }
    Ok(())
}

fn run_render(case: &str, step: &Value, h: &mut Handles, where_: &str) -> Result<Outcome, Fail> {
    const KNOWN: [&str; 12] = ["op", "scene", "camera", "framebuffer", "settings", "cancel_at", "expect_progress",
        "expect_pixels", "expect_stats", "record", "expect_status", "expect_message"];
    if let Some(k) = step.as_object().and_then(|o| o.keys().find(|k| !KNOWN.contains(&k.as_str()))) {
        return Err(format!("{where_}: unknown render field {k}"));
    }
    let scene = live_clone!(h, step, "scene", Scene);
    let camera = live_clone!(h, step, "camera", Camera);
    let settings = step.get("settings").map(render_settings_from).transpose()?;
    let cancel_at = step.get("cancel_at").map(|v| v.as_u64().ok_or("cancel_at is not a count")).transpose()?;
    let expect_progress = step.get("expect_progress").and_then(Value::as_bool).unwrap_or(false);
    let fb = live!(h, step, "framebuffer", Framebuffer);
    let mut fractions: Vec<f32> = Vec::new();
    let mut callback = |f: f32| {
        fractions.push(f);
        cancel_at != Some(fractions.len() as u64 - 1)
    };
    let progress: Option<&mut dyn FnMut(f32) -> bool> =
        if cancel_at.is_some() || expect_progress { Some(&mut callback) } else { None };
    // No settings: the safe API always passes a struct, so it passes the defaults of
    // coray_render_settings_init (what NULL means).
    let result = coray::render(&scene, &camera, fb, &settings.unwrap_or_default(), progress);
    if expect_progress {
        let status = result.as_ref().err().map(coray::Error::status);
        if matches!(status, None | Some(Status::Cancelled)) {
            check_progress(&fractions, status.is_none(), cancel_at, where_)?;
        }
    }
    let stats = match result {
        Ok(stats) => stats,
        Err(e) => return Ok(Some(e)),
    };
    for (k, p) in array(field(step, "expect_pixels")?, "expect_pixels")?.iter().enumerate() {
        check_pixel(p, fb, &format!("{where_} pixel {k}"))?;
    }
    if let Some(expect) = step.get("expect_stats") {
        for (key, want) in expect.as_object().ok_or("expect_stats is not an object")? {
            let got = match key.as_str() {
                "primary_rays" => stats.primary_rays,
                "shadow_rays" => stats.shadow_rays,
                "secondary_rays" => stats.secondary_rays,
                "visibility_rays" => stats.visibility_rays,
                "refined_pixels" => stats.refined_pixels,
                other => return Err(format!("{where_}: unknown stats field {other}")),
            };
            let (lo, hi) = match want {
                Value::Array(r) if r.len() == 2 => (r[0].as_u64().unwrap_or(u64::MAX), r[1].as_u64().unwrap_or(0)),
                v => {
                    let n = v.as_u64().ok_or("a stats expectation is not a count")?;
                    (n, n)
                }
            };
            if got < lo || got > hi {
                return Err(format!("{where_}: {key} = {got}, expected {want}"));
            }
        }
    }
    if let Some(name) = step.get("record") {
        let bytes: Vec<u8> = fb
            .rgba()
            .map_err(|e| e.to_string())?
            .rows()
            .flat_map(|row| row.iter().flat_map(|px| px.iter().flat_map(|c| c.to_le_bytes())))
            .collect();
        record_bytes(case, name.as_str().ok_or("record is not a string")?, &bytes)?;
    }
    Ok(None)
}

fn conformance_dir() -> PathBuf {
    let cases = cases_dir();
    cases.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn run_case(path: &Path) -> Result<(), Fail> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"))?;
    let doc: Value = serde_json::from_str(&text).map_err(|e| format!("malformed case: {e}"))?;
    let name = str_field(&doc, "name")?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    if name != stem {
        return Err(format!("case name '{name}' differs from its file name '{stem}'"));
    }
    let mut handles = Handles::default();
    for (index, step) in array(field(&doc, "steps")?, "steps")?.iter().enumerate() {
        let op = str_field(step, "op")?;
        let where_ = format!("{name} step {index} ({op})");
        let expected_name = step.get("expect_status").and_then(Value::as_str).unwrap_or("CORAY_OK");
        let expected =
            Status::from_name(expected_name).ok_or_else(|| format!("{where_}: unknown status name {expected_name}"))?;
        let got = run_step(name, step, &mut handles, &where_).map_err(|e| {
            if e.starts_with(name) { e } else { format!("{where_}: {e}") }
        })?;
        let got_status = got.as_ref().map_or(Status::Ok, |e| e.status());
        let message = got.as_ref().map_or("", |e| e.message());
        if got_status != expected {
            return Err(format!("{where_}: returned {got_status}, expected {expected} (message: {message})"));
        }
        if expected != Status::Ok {
            if let Some(part) = step.get("expect_message").and_then(Value::as_str) {
                if !message.contains(part) {
                    return Err(format!("{where_}: message '{message}' lacks '{part}'"));
                }
            }
        }
    }
    Ok(())
}

fn cases_dir() -> PathBuf {
    match std::env::var_os("CORAY_CONFORMANCE_CASES") {
        Some(d) if !d.is_empty() => PathBuf::from(d),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../tests/conformance/cases"),
    }
}

#[test]
fn conformance_cases() {
    let dir = cases_dir();
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read the case directory {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no conformance cases in {}", dir.display());

    let mut failures = Vec::new();
    for path in &cases {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let result = std::panic::catch_unwind(|| run_case(path))
            .unwrap_or_else(|p| Err(format!("panicked: {:?}", p.downcast_ref::<String>().map(String::as_str).or(p.downcast_ref::<&str>().copied()))));
        match result {
            Ok(()) => println!("conformance {name} ... ok"),
            Err(e) => {
                println!("conformance {name} ... FAILED\n    {e}");
                failures.push(name);
            }
        }
    }
    println!("conformance: {} passed, {} failed", cases.len() - failures.len(), failures.len());
    assert!(failures.is_empty(), "conformance cases failed: {}", failures.join(", "));
}
