//! The Rust runner of the conformance cases (tests/conformance/FORMAT.md): executes
//! every `tests/conformance/cases/*.json` through the safe `coray` API and reports
//! each case by name. Fails if any case fails or if there are no cases.
//!
//! Misuse that safe Rust cannot express (a step on a released handle: double release,
//! use after release) runs through `coray-sys` with the dead raw handle, so every step
//! still runs and its status and message are checked.
//!
//! Environment: `CORAY_CONFORMANCE_CASES` (another case directory),
//! `CORAY_CONFORMANCE_OUT` (where `record` steps write `rust/<case>.<name>.bin`).

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};

use coray::sys;
use coray::{
    Device, Geometry, GeometryFlags, Hit, HitPacket, Instance, Ray, RayPacket, Scene, SceneFlags, Status,
};
use serde_json::Value;

type Fail = String;

enum Obj {
    Device(Device),
    Geometry(Geometry),
    Instance(Instance),
    Scene(Scene),
}

impl Obj {
    fn raw(&self) -> *mut c_void {
        match self {
            Obj::Device(o) => o.as_raw().cast(),
            Obj::Geometry(o) => o.as_raw().cast(),
            Obj::Instance(o) => o.as_raw().cast(),
            Obj::Scene(o) => o.as_raw().cast(),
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
        self.bound.push(Bound { name, raw: obj.raw(), obj: Some(obj) });
        Ok(())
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
        let want = value.as_u64().ok_or_else(|| format!("{where_}: {key} is not a count"))?;
        if got != want {
            return Err(format!("{where_}: {key} = {got}, expected {want}"));
        }
    }
    Ok(())
}

fn record(case: &str, name: &str, hits: &[Hit]) -> Result<(), Fail> {
    let Some(dir) = std::env::var_os("CORAY_CONFORMANCE_OUT") else { return Ok(()) };
    let dir = PathBuf::from(dir).join("rust");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let bytes: Vec<u8> = hits.iter().flat_map(|h| h.to_bytes()).collect();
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
        | "geometry_info" => &["geometry"],
        "instance_create" => &["device", "geometry"],
        "instance_set_transform" => &["instance"],
        "scene_attach_instance" => &["scene", "instance"],
        "release" => &["handle"],
        "scene_set_flags" | "scene_detach_instance" | "scene_commit" | "scene_info" | "intersect1" | "occluded1"
        | "intersect_packet" | "occluded_packet" | "intersect_stream" | "occluded_stream" | "intersect_all1" => &["scene"],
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
        if h.is_dead(step, f)? {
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
        other => Err(format!("{where_}: unknown op '{other}'")),
    }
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
