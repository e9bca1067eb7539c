//! `Geometry`: a triangle mesh with its own kd-tree (`CorayGeometry`).

use std::ops::BitOr;
use std::ptr::{self, NonNull};
use std::sync::{Arc, Mutex};

use coray_sys as sys;

use crate::device::{Device, DeviceShared};
use crate::error::{check, Error, Result, Status};
use crate::handle::{handle_impls, lock};
use crate::material::Material;

/// Geometry flags (`CorayGeometryFlags`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct GeometryFlags(u32);

impl GeometryFlags {
    /// Default: the geometry stops rays.
    pub const OPAQUE: GeometryFlags = GeometryFlags(sys::CORAY_GEOMETRY_OPAQUE);
    /// Reported and passed through by [`Scene::intersect_all`](crate::Scene::intersect_all);
    /// first-hit and occlusion queries still report it.
    pub const TRANSPARENT: GeometryFlags = GeometryFlags(sys::CORAY_GEOMETRY_TRANSPARENT);

    /// The flags of raw bits (unknown bits are rejected by `set_flags`).
    pub const fn from_bits(bits: u32) -> GeometryFlags {
        GeometryFlags(bits)
    }
    /// The raw bits.
    pub const fn bits(self) -> u32 {
        self.0
    }
    /// Whether all bits of `other` are set.
    pub const fn contains(self, other: GeometryFlags) -> bool {
        self.0 & other.0 == other.0
    }
}

impl BitOr for GeometryFlags {
    type Output = GeometryFlags;
    fn bitor(self, rhs: GeometryFlags) -> GeometryFlags {
        GeometryFlags(self.0 | rhs.0)
    }
}

/// How much work a kd-tree build does for the speed of the rays that later traverse
/// it (`CorayBuildQuality`): a geometry's own tree ([`Geometry::set_build_quality`])
/// or a scene's top-level tree over its instances
/// ([`Scene::set_build_quality`](crate::Scene::set_build_quality)).
///
/// Every level gives the same query results (only where a ray meets an edge shared by
/// triangles at the same t may another of them be reported); only build time, trace
/// speed and the tree's memory differ. `coray.h` (`CorayBuildQuality`) says more.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BuildQuality {
    /// Binned SAH, straddling triangles not clipped: the cheapest build, slower rays.
    /// For geometry rebuilt often and top levels whose instances move.
    Low,
    /// Binned SAH with perfect splits (straddling triangles clipped to each child
    /// cell), the default: a dearer build than `Low`'s, faster rays.
    #[default]
    Medium,
    /// The exact O(N log N) SAH sweep with perfect splits at every node: the slowest
    /// build, the fastest rays. For static geometry traced many times.
    High,
    /// A raw value this binding does not know (the library rejects it unless newer).
    Unknown(u32),
}

impl BuildQuality {
    /// The build quality of a raw `CorayBuildQuality`.
    pub fn from_raw(raw: sys::CorayBuildQuality) -> BuildQuality {
        match raw {
            sys::CORAY_BUILD_QUALITY_LOW => BuildQuality::Low,
            sys::CORAY_BUILD_QUALITY_MEDIUM => BuildQuality::Medium,
            sys::CORAY_BUILD_QUALITY_HIGH => BuildQuality::High,
            other => BuildQuality::Unknown(other),
        }
    }

    /// The raw `CorayBuildQuality`.
    pub fn to_raw(self) -> sys::CorayBuildQuality {
        match self {
            BuildQuality::Low => sys::CORAY_BUILD_QUALITY_LOW,
            BuildQuality::Medium => sys::CORAY_BUILD_QUALITY_MEDIUM,
            BuildQuality::High => sys::CORAY_BUILD_QUALITY_HIGH,
            BuildQuality::Unknown(raw) => raw,
        }
    }
}

/// Statistics of a geometry's last successful commit (`CorayGeometryInfo`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeometryInfo {
    pub geometry_id: u32,
    /// Triangles as given.
    pub triangle_count: u32,
    /// Degenerate triangles, skipped.
    pub degenerate_count: u32,
    pub vertex_count: u32,
    /// kd-tree nodes.
    pub node_count: u32,
    pub leaf_count: u32,
    pub tree_depth: u32,
    /// Bytes of the built data (tree and triangle records).
    pub byte_size: u64,
    /// Wall time of the last build.
    pub build_seconds: f64,
    /// kd-tree builds so far (0 before commit).
    pub build_count: u64,
    /// Whether a commit has succeeded.
    pub committed: bool,
    /// Flags of the committed state.
    pub flags: GeometryFlags,
    /// The level the committed tree was built with (`Low` before the first commit).
    pub build_quality: BuildQuality,
}

/// Buffers handed over in shared mode, kept alive while any handle of the geometry
/// exists; also the lock that serializes changes made through different clones.
#[derive(Default)]
pub(crate) struct GeometryState {
    vertices: Option<Arc<[[f32; 3]]>>,
    indices: Option<Arc<[[u32; 3]]>>,
}

/// A triangle mesh with its own kd-tree (`CorayGeometry`).
///
/// Set vertices and indices, then [`commit`](Geometry::commit): the commit validates
/// them and builds the tree. Setters take `&mut self` (coray.h: changes to one object
/// must be serialized); clones of one geometry additionally serialize through an
/// internal lock.
///
/// ```
/// let device = coray::Device::with_defaults()?;
/// let mut quad = coray::Geometry::new(&device)?;
/// quad.set_vertices(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])?;
/// quad.set_indices(&[[0, 1, 2], [0, 2, 3]])?;
/// quad.commit()?;
/// let info = quad.info()?;
/// assert!(info.committed);
/// assert_eq!(info.triangle_count, 2);
/// # Ok::<(), coray::Error>(())
/// ```
pub struct Geometry {
    raw: NonNull<sys::CorayGeometryImpl>,
    state: Arc<Mutex<GeometryState>>,
    pub(crate) device: Arc<DeviceShared>,
}

handle_impls!(Geometry, sys::CorayGeometry, "geometry");

// SAFETY: coray.h lets objects move between threads. Every change goes through
// `&mut self` and the `state` mutex shared by all clones, so changes to one geometry
// are serialized as coray.h requires; `info` takes the same mutex (coray.h: get_info
// is not thread-safe with a commit of the same geometry).
unsafe impl Send for Geometry {}
// SAFETY: the `&self` methods `info` and `id` take the same mutex as the changes, so
// they never overlap a change or commit of this geometry; `as_raw` only copies.
unsafe impl Sync for Geometry {}

impl Geometry {
    /// An empty triangle mesh on `device` (`coray_geometry_create`). Its id, reported
    /// in hits, is 0, 1, 2, ... in the order geometries are created on the device.
    pub fn new(device: &Device) -> Result<Geometry> {
        let mut raw: sys::CorayGeometry = ptr::null_mut();
        // SAFETY: live device, valid out pointer.
        check(unsafe { sys::coray_geometry_create(device.as_raw(), &mut raw) })?;
        let raw = NonNull::new(raw)
            .ok_or_else(|| Error::new(Status::Internal, "coray_geometry_create gave NULL"))?;
        Ok(Geometry { raw, state: Arc::default(), device: device.shared.clone() })
    }

    /// The geometry's id, reported in hits as `geometry_id` (`coray_geometry_get_id`).
    pub fn id(&self) -> Result<u32> {
        let _state = lock(&self.state);
        let mut id = 0u32;
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::coray_geometry_get_id(self.raw.as_ptr(), &mut id) })?;
        Ok(id)
    }

    /// Vertex positions, copied during the call (`CORAY_BUFFER_COPY`). Values are
    /// validated at commit (NaN and Inf are rejected there).
    pub fn set_vertices(&mut self, vertices: &[[f32; 3]]) -> Result<()> {
        let mut state = lock(&self.state);
        // SAFETY: live handle; the slice is valid for the call and copied by it.
        check(unsafe {
            sys::coray_geometry_set_vertices(
                self.raw.as_ptr(),
                vertices.as_ptr().cast(),
                vertices.len(),
                0,
                sys::CORAY_BUFFER_COPY,
            )
        })?;
        state.vertices = None; // the geometry no longer reads a shared buffer
        Ok(())
    }

    /// Triangles as three vertex indices each, copied during the call. Indices are
    /// validated at commit against the vertex count.
    pub fn set_indices(&mut self, indices: &[[u32; 3]]) -> Result<()> {
        let mut state = lock(&self.state);
        // SAFETY: as set_vertices.
        check(unsafe {
            sys::coray_geometry_set_indices(
                self.raw.as_ptr(),
                indices.as_ptr().cast(),
                indices.len(),
                0,
                sys::CORAY_BUFFER_COPY,
            )
        })?;
        state.indices = None;
        Ok(())
    }

    /// Vertex positions in shared mode (`CORAY_BUFFER_SHARED`): no copy is made; the
    /// geometry reads the buffer at each of its commits.
    ///
    /// The C API requires the buffer to stay alive and unchanged until it is replaced
    /// or the geometry is released. This method enforces that with ownership: the
    /// geometry keeps the `Arc` until a later `set_vertices*` call replaces it or the
    /// last handle (clone) of the geometry is dropped, and an `Arc<[T]>` cannot be
    /// changed while the geometry holds it. To change the vertices, hand over a new
    /// `Arc` and commit again.
    ///
    /// ```
    /// use std::sync::Arc;
    /// let device = coray::Device::with_defaults()?;
    /// let mut tri = coray::Geometry::new(&device)?;
    /// let vertices: Arc<[[f32; 3]]> = Arc::from(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    /// tri.set_vertices_shared(vertices.clone())?;
    /// tri.set_indices_shared(Arc::from(vec![[0u32, 1, 2]]))?;
    /// tri.commit()?;
    /// assert_eq!(Arc::strong_count(&vertices), 2); // ours and the geometry's
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn set_vertices_shared(&mut self, vertices: Arc<[[f32; 3]]>) -> Result<()> {
        let mut state = lock(&self.state);
        // SAFETY: live handle; the buffer stays alive and unchanged while the Arc is in
        // `state`, which lives as long as any handle of this geometry.
        check(unsafe {
            sys::coray_geometry_set_vertices(
                self.raw.as_ptr(),
                vertices.as_ptr().cast(),
                vertices.len(),
                0,
                sys::CORAY_BUFFER_SHARED,
            )
        })?;
        state.vertices = Some(vertices);
        Ok(())
    }

    /// Indices in shared mode; see [`set_vertices_shared`](Geometry::set_vertices_shared).
    pub fn set_indices_shared(&mut self, indices: Arc<[[u32; 3]]>) -> Result<()> {
        let mut state = lock(&self.state);
        // SAFETY: as set_vertices_shared.
        check(unsafe {
            sys::coray_geometry_set_indices(
                self.raw.as_ptr(),
                indices.as_ptr().cast(),
                indices.len(),
                0,
                sys::CORAY_BUFFER_SHARED,
            )
        })?;
        state.indices = Some(indices);
        Ok(())
    }

    /// Per-vertex shading normals, copied (`coray_geometry_set_normals`); they need not
    /// be unit length. An empty slice removes them (the geometric normal is used). At
    /// commit the count must equal the vertex count and every value be finite. Used by
    /// rendering only.
    pub fn set_normals(&mut self, normals: &[[f32; 3]]) -> Result<()> {
        let _state = lock(&self.state);
        let data = if normals.is_empty() { ptr::null() } else { normals.as_ptr().cast() };
        // SAFETY: live handle; the slice is valid for the call and copied by it.
        check(unsafe {
            sys::coray_geometry_set_normals(self.raw.as_ptr(), data, normals.len(), 0, sys::CORAY_BUFFER_COPY)
        })
    }

    /// Per-vertex texture coordinates (u, v), copied (`coray_geometry_set_texcoords`);
    /// v = 0 is the texture image's top row. An empty slice removes them. Checked at
    /// commit as the normals are.
    pub fn set_texcoords(&mut self, texcoords: &[[f32; 2]]) -> Result<()> {
        let _state = lock(&self.state);
        let data = if texcoords.is_empty() { ptr::null() } else { texcoords.as_ptr().cast() };
        // SAFETY: live handle; the slice is valid for the call and copied by it.
        check(unsafe {
            sys::coray_geometry_set_texcoords(self.raw.as_ptr(), data, texcoords.len(), 0, sys::CORAY_BUFFER_COPY)
        })
    }

    /// The material of every triangle (`None`: the default diffuse grey 0.8); the
    /// geometry keeps it alive. An instance's own material overrides it. Takes effect
    /// at the next commit of the scenes using the geometry.
    pub fn set_material(&mut self, material: Option<&Material>) -> Result<()> {
        let _state = lock(&self.state);
        let raw = material.map_or(ptr::null_mut(), Material::as_raw);
        // SAFETY: live handles (or NULL).
        check(unsafe { sys::coray_geometry_set_material(self.raw.as_ptr(), raw) })
    }

    /// Sets the flags; they take effect at the next commit of every scene using the
    /// geometry.
    pub fn set_flags(&mut self, flags: GeometryFlags) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_geometry_set_flags(self.raw.as_ptr(), flags.bits()) })
    }

    /// Sets or clears [`GeometryFlags::TRANSPARENT`].
    pub fn set_transparent(&mut self, transparent: bool) -> Result<()> {
        self.set_flags(if transparent { GeometryFlags::TRANSPARENT } else { GeometryFlags::OPAQUE })
    }

    /// Sets the [`BuildQuality`] of the kd-tree (`coray_geometry_set_build_quality`;
    /// default `Medium`); it takes effect at the next [`commit`](Geometry::commit)
    /// ([`GeometryInfo::build_quality`] tells the level of the committed tree).
    /// Errors: [`Status::InvalidArgument`] for an unknown value, which leaves the
    /// previous one.
    ///
    /// ```
    /// use coray::BuildQuality;
    /// let device = coray::Device::with_defaults()?;
    /// let mut g = coray::Geometry::new(&device)?;
    /// assert_eq!(g.build_quality()?, BuildQuality::Medium);
    /// g.set_build_quality(BuildQuality::High)?;
    /// assert!(g.set_build_quality(BuildQuality::Unknown(9)).is_err());
    /// assert_eq!(g.build_quality()?, BuildQuality::High);
    /// g.commit()?;
    /// assert_eq!(g.info()?.build_quality, BuildQuality::High);
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn set_build_quality(&mut self, quality: BuildQuality) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle.
        check(unsafe { sys::coray_geometry_set_build_quality(self.raw.as_ptr(), quality.to_raw()) })
    }

    /// The pending [`BuildQuality`], as last set (`coray_geometry_get_build_quality`).
    pub fn build_quality(&self) -> Result<BuildQuality> {
        let _state = lock(&self.state);
        let mut raw = sys::CORAY_BUILD_QUALITY_MEDIUM;
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::coray_geometry_get_build_quality(self.raw.as_ptr(), &mut raw) })?;
        Ok(BuildQuality::from_raw(raw))
    }

    /// Validates the buffers and builds the kd-tree. On error the previously
    /// committed state is kept and stays usable.
    ///
    /// ```
    /// let device = coray::Device::with_defaults()?;
    /// let mut g = coray::Geometry::new(&device)?;
    /// g.set_vertices(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])?;
    /// g.set_indices(&[[0, 1, 3]])?;
    /// let err = g.commit().unwrap_err();
    /// assert_eq!(err.status(), coray::Status::InvalidArgument);
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn commit(&mut self) -> Result<()> {
        let _state = lock(&self.state);
        // SAFETY: live handle; shared buffers are kept alive by `state`.
        check(unsafe { sys::coray_geometry_commit(self.raw.as_ptr()) })
    }

    /// Statistics of the last successful commit.
    pub fn info(&self) -> Result<GeometryInfo> {
        let _state = lock(&self.state);
        let mut info = sys::CorayGeometryInfo {
            struct_size: std::mem::size_of::<sys::CorayGeometryInfo>() as u32,
            ..Default::default()
        };
        // SAFETY: live handle, valid out pointer with struct_size set.
        check(unsafe { sys::coray_geometry_get_info(self.raw.as_ptr(), &mut info) })?;
        Ok(GeometryInfo {
            geometry_id: info.geometry_id,
            triangle_count: info.triangle_count,
            degenerate_count: info.degenerate_count,
            vertex_count: info.vertex_count,
            node_count: info.node_count,
            leaf_count: info.leaf_count,
            tree_depth: info.tree_depth,
            byte_size: info.byte_size,
            build_seconds: info.build_seconds,
            build_count: info.build_count,
            committed: info.committed != 0,
            flags: GeometryFlags(info.flags),
            build_quality: BuildQuality::from_raw(info.build_quality),
        })
    }
}
