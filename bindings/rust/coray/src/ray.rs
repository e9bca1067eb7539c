//! `Ray` and `Hit` (layout-identical to `CorayRay` and `CorayHit`, so slices pass to
//! the stream queries without copies), the aligned SoA packets of 4, 8 and 16, and the
//! origins of rays that leave hits (`offset_ray_origins`).

use std::ptr;

use coray_sys as sys;

use crate::error::{check, Error, Result, Status};

/// Id reported in hits where there is none (a miss): `CORAY_INVALID_ID`.
pub const INVALID_ID: u32 = sys::CORAY_INVALID_ID;

/// One ray: the segment `org + t * dir` for `t` in `[tnear, tfar]`, `0 <= tnear <=
/// tfar` (layout-identical to `CorayRay`). `dir` need not be normalized.
///
/// An invalid ray simply misses in every query (never an error): a NaN, a non-finite
/// origin or direction, a zero direction, `tnear > tfar` or a negative `tnear` (not
/// clamped to 0; `-0.0` counts as 0). A ray that leaves a surface starts at
/// [`offset_ray_origin`] of its hit, with `tnear = 0`.
///
/// ```
/// let ray = coray::Ray::new([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
/// assert_eq!((ray.tnear, ray.tfar), (0.0, f32::INFINITY));
/// let segment = ray.with_range(0.5, 2.0);
/// assert_eq!(segment.tfar, 2.0);
/// ```
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ray {
    pub org: [f32; 3],
    pub tnear: f32,
    pub dir: [f32; 3],
    pub tfar: f32,
}

impl Ray {
    /// A ray from `org` along `dir` with `tnear = 0`, `tfar = inf`.
    pub const fn new(org: [f32; 3], dir: [f32; 3]) -> Ray {
        Ray { org, tnear: 0.0, dir, tfar: f32::INFINITY }
    }

    /// The same ray restricted to `[tnear, tfar]`.
    pub const fn with_range(self, tnear: f32, tfar: f32) -> Ray {
        Ray { tnear, tfar, ..self }
    }

    /// The point `org + t * dir`.
    pub fn at(&self, t: f32) -> [f32; 3] {
        [self.org[0] + t * self.dir[0], self.org[1] + t * self.dir[1], self.org[2] + t * self.dir[2]]
    }
}

/// One hit (layout-identical to `CorayHit`). On a miss `t = inf`, `u = v = 0`,
/// `ng = 0` and all ids [`INVALID_ID`]; see [`Hit::is_hit`] and [`Hit::get`].
///
/// `(u, v)` are barycentrics: hit point = `(1-u-v) p0 + u p1 + v p2`. `ng` is the
/// geometric normal in world space, not normalized: `(p1 - p0) x (p2 - p0)`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
    /// The geometric normal `Ng`, not normalized.
    pub ng: [f32; 3],
    pub geometry_id: u32,
    /// Triangle index in the geometry's index buffer.
    pub primitive_id: u32,
    /// Attachment id in the scene.
    pub instance_id: u32,
}

impl Hit {
    /// The miss value.
    pub const MISS: Hit = Hit {
        t: f32::INFINITY,
        u: 0.0,
        v: 0.0,
        ng: [0.0; 3],
        geometry_id: INVALID_ID,
        primitive_id: INVALID_ID,
        instance_id: INVALID_ID,
    };

    /// Whether the ray hit something.
    pub fn is_hit(&self) -> bool {
        self.geometry_id != INVALID_ID
    }

    /// `Some(self)` for a hit, `None` for a miss.
    pub fn get(&self) -> Option<&Hit> {
        self.is_hit().then_some(self)
    }

    /// The hit's bytes as the C API lays them out (36 bytes, little-endian).
    pub fn to_bytes(&self) -> [u8; 36] {
        let mut out = [0u8; 36];
        let words = [
            self.t.to_bits(),
            self.u.to_bits(),
            self.v.to_bits(),
            self.ng[0].to_bits(),
            self.ng[1].to_bits(),
            self.ng[2].to_bits(),
            self.geometry_id,
            self.primitive_id,
            self.instance_id,
        ];
        for (chunk, w) in out.chunks_exact_mut(4).zip(words) {
            chunk.copy_from_slice(&w.to_le_bytes());
        }
        out
    }
}

impl Default for Hit {
    fn default() -> Hit {
        Hit::MISS
    }
}

const _: () = {
    assert!(std::mem::size_of::<Ray>() == std::mem::size_of::<sys::CorayRay>());
    assert!(std::mem::align_of::<Ray>() == std::mem::align_of::<sys::CorayRay>());
    assert!(std::mem::offset_of!(Ray, tnear) == std::mem::offset_of!(sys::CorayRay, tnear));
    assert!(std::mem::offset_of!(Ray, dir) == std::mem::offset_of!(sys::CorayRay, dir_x));
    assert!(std::mem::offset_of!(Ray, tfar) == std::mem::offset_of!(sys::CorayRay, tfar));
    assert!(std::mem::size_of::<Hit>() == std::mem::size_of::<sys::CorayHit>());
    assert!(std::mem::align_of::<Hit>() == std::mem::align_of::<sys::CorayHit>());
    assert!(std::mem::offset_of!(Hit, ng) == std::mem::offset_of!(sys::CorayHit, Ng_x));
    assert!(std::mem::offset_of!(Hit, geometry_id) == std::mem::offset_of!(sys::CorayHit, geometry_id));
    assert!(std::mem::offset_of!(Hit, instance_id) == std::mem::offset_of!(sys::CorayHit, instance_id));
};

/// A packet of 4 rays in SoA form, 16-byte aligned (`CorayRay4`).
pub type Ray4 = sys::CorayRay4;
/// A packet of 8 rays, 32-byte aligned (`CorayRay8`).
pub type Ray8 = sys::CorayRay8;
/// A packet of 16 rays, 64-byte aligned (`CorayRay16`).
pub type Ray16 = sys::CorayRay16;
/// Hits of a packet of 4, 16-byte aligned (`CorayHit4`).
pub type Hit4 = sys::CorayHit4;
/// Hits of a packet of 8, 32-byte aligned (`CorayHit8`).
pub type Hit8 = sys::CorayHit8;
/// Hits of a packet of 16, 64-byte aligned (`CorayHit16`).
pub type Hit16 = sys::CorayHit16;

/// Lane access to the ray packets [`Ray4`], [`Ray8`] and [`Ray16`].
///
/// ```
/// use coray::RayPacket;
/// let mut packet = coray::Ray8::default();
/// packet.set_lane(3, &coray::Ray::new([1.0, 2.0, 3.0], [0.0, 0.0, 1.0]));
/// assert_eq!(packet.lane(3).org, [1.0, 2.0, 3.0]);
/// assert_eq!(std::mem::align_of::<coray::Ray8>(), 32);
/// ```
pub trait RayPacket: Copy + Default {
    /// Lanes in the packet.
    const WIDTH: usize;
    /// A packet with every lane set to `rays[i]` (missing lanes: default rays).
    fn from_rays(rays: &[Ray]) -> Self {
        let mut p = Self::default();
        for (i, r) in rays.iter().take(Self::WIDTH).enumerate() {
            p.set_lane(i, r);
        }
        p
    }
    /// Ray `i`. Panics if `i >= WIDTH`.
    fn lane(&self, i: usize) -> Ray;
    /// Sets ray `i`. Panics if `i >= WIDTH`.
    fn set_lane(&mut self, i: usize, ray: &Ray);
}

/// Lane access to the hit packets [`Hit4`], [`Hit8`] and [`Hit16`].
pub trait HitPacket: Copy {
    /// Lanes in the packet.
    const WIDTH: usize;
    /// A packet with every lane a miss.
    fn misses() -> Self;
    /// Hit `i`. Panics if `i >= WIDTH`.
    fn lane(&self, i: usize) -> Hit;
    /// Sets hit `i`. Panics if `i >= WIDTH`.
    fn set_lane(&mut self, i: usize, hit: &Hit);
}

macro_rules! packet_impls {
    ($ray:ty, $hit:ty, $w:literal) => {
        impl RayPacket for $ray {
            const WIDTH: usize = $w;
            fn lane(&self, i: usize) -> Ray {
                Ray {
                    org: [self.org_x[i], self.org_y[i], self.org_z[i]],
                    tnear: self.tnear[i],
                    dir: [self.dir_x[i], self.dir_y[i], self.dir_z[i]],
                    tfar: self.tfar[i],
                }
            }
            fn set_lane(&mut self, i: usize, r: &Ray) {
                self.org_x[i] = r.org[0];
                self.org_y[i] = r.org[1];
                self.org_z[i] = r.org[2];
                self.tnear[i] = r.tnear;
                self.dir_x[i] = r.dir[0];
                self.dir_y[i] = r.dir[1];
                self.dir_z[i] = r.dir[2];
                self.tfar[i] = r.tfar;
            }
        }

        impl HitPacket for $hit {
            const WIDTH: usize = $w;
            fn misses() -> Self {
                let mut p = <$hit>::default();
                for i in 0..$w {
                    p.set_lane(i, &Hit::MISS);
                }
                p
            }
            fn lane(&self, i: usize) -> Hit {
                Hit {
                    t: self.t[i],
                    u: self.u[i],
                    v: self.v[i],
                    ng: [self.Ng_x[i], self.Ng_y[i], self.Ng_z[i]],
                    geometry_id: self.geometry_id[i],
                    primitive_id: self.primitive_id[i],
                    instance_id: self.instance_id[i],
                }
            }
            fn set_lane(&mut self, i: usize, h: &Hit) {
                self.t[i] = h.t;
                self.u[i] = h.u;
                self.v[i] = h.v;
                self.Ng_x[i] = h.ng[0];
                self.Ng_y[i] = h.ng[1];
                self.Ng_z[i] = h.ng[2];
                self.geometry_id[i] = h.geometry_id;
                self.primitive_id[i] = h.primitive_id;
                self.instance_id[i] = h.instance_id;
            }
        }
    };
}

packet_impls!(Ray4, Hit4, 4);
packet_impls!(Ray8, Hit8, 8);
packet_impls!(Ray16, Hit16, 16);

/// Origins for rays that leave surfaces (`coray_offset_ray_origins`): each hit point
/// moved off its triangle just far enough that the new ray does not hit the surface
/// it leaves, at any distance from the world origin (Waechter and Binder 2019,
/// "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems
/// ch. 6; the renderer's shadow, reflection and refraction rays use the same code).
/// Start each new ray at its origin with `tnear = 0`.
///
/// `points[i]`: the hit point, best the barycentric point `(1-u-v) p0 + u p1 + v p2`
/// of the hit triangle ([`Ray::at`]`(hit.t)` works while `t * |dir|` is not much
/// larger than the point's distance from the origin). `normals[i]`: the hit's
/// geometric normal [`Hit::ng`] (any length, either orientation; not a shading
/// normal). `directions[i]`: the new ray's direction; the point moves to the side the
/// ray leaves toward (along `ng` where `dot(ng, dir) >= 0`, else along `-ng`).
///
/// Each coordinate moves by at most 256 float steps (2^-15 of its magnitude), or
/// 2^-16 within 1/32 of 0: `|origin - point| <= (2^-16 + 2^-15 max|p_i|)(1 + 2^-13)`.
/// A pure function, callable from any thread; the same bits as from C and Python.
///
/// Errors: [`Status::InvalidArgument`] when the slices differ in length, or for a
/// non-finite value, a zero normal or direction, or a coordinate within 256 ulps of
/// `f32::MAX`, named by slice and index (`"normals[3] = (0, 0, 0) is zero"`).
///
/// ```
/// let origins = coray::offset_ray_origins(&[[1.0, 2.0, -3.0]], &[[0.0, 0.0, 5.0]], &[[0.0, 0.0, 1.0]])?;
/// assert_eq!(origins, vec![[1.0, 2.0, -2.99993896484375]]); // 256 ulps of 3 toward +z
/// # Ok::<(), coray::Error>(())
/// ```
pub fn offset_ray_origins(points: &[[f32; 3]], normals: &[[f32; 3]], directions: &[[f32; 3]]) -> Result<Vec<[f32; 3]>> {
    if normals.len() != points.len() || directions.len() != points.len() {
        return Err(Error::new(
            Status::InvalidArgument,
            format!(
                "offset_ray_origins: {} points, {} normals and {} directions (one of each per ray)",
                points.len(),
                normals.len(),
                directions.len()
            ),
        ));
    }
    let mut origins = vec![[0.0f32; 3]; points.len()];
    let (p, n, d, out) = if points.is_empty() {
        (ptr::null(), ptr::null(), ptr::null(), ptr::null_mut())
    } else {
        (
            points.as_ptr().cast::<f32>(),
            normals.as_ptr().cast::<f32>(),
            directions.as_ptr().cast::<f32>(),
            origins.as_mut_ptr().cast::<f32>(),
        )
    };
    // SAFETY: `[f32; 3]` is three packed floats, so each slice holds 3 * len floats and
    // `origins` room for as many (NULL with a zero count); a pure function.
    check(unsafe { sys::coray_offset_ray_origins(p, n, d, points.len(), out) })?;
    Ok(origins)
}

/// One ray's origin: [`offset_ray_origins`] for a single hit.
///
/// ```
/// use coray::{offset_ray_origin, Ray};
/// // A shadow ray from a hit at (4, -4, 7) on a surface with normal (3, 4, 0), toward a light.
/// let light = [10.0, 10.0, 7.0];
/// let hit_point = [4.0, -4.0, 7.0];
/// let to_light = [light[0] - hit_point[0], light[1] - hit_point[1], light[2] - hit_point[2]];
/// let org = offset_ray_origin(hit_point, [3.0, 4.0, 0.0], to_light)?;
/// let shadow = Ray::new(org, to_light).with_range(0.0, 1.0);
/// assert!(org[0] > 4.0 && org[1] > -4.0 && org[2] == 7.0);
/// # let _ = shadow;
/// # Ok::<(), coray::Error>(())
/// ```
pub fn offset_ray_origin(point: [f32; 3], normal: [f32; 3], direction: [f32; 3]) -> Result<[f32; 3]> {
    Ok(offset_ray_origins(&[point], &[normal], &[direction])?[0])
}
