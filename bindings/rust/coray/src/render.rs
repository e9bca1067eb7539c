//! Rendering (`coray_render`) with a progress callback, and scene files
//! (`coray_scene_load`).

use std::any::Any;
use std::ffi::{c_int, c_void};
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::ptr;

use coray_sys as sys;

use crate::camera::Camera;
use crate::device::Device;
use crate::error::{check, Result};
use crate::framebuffer::{Aovs, Framebuffer};
use crate::handle::path_cstring;
use crate::scene::Scene;
use crate::tonemap::TonemapDesc;

/// Anti-aliasing modes (`CorayAaMode`, [`RenderSettings::aa_mode`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AaMode {
    /// `samples_per_pixel` stratified jitter samples (1: the pixel centre).
    #[default]
    Uniform,
    /// One sample at the pixel centre, whatever `samples_per_pixel` says.
    Off,
    /// More rays only at discontinuities, a 4x visibility map.
    Adaptive,
    /// The same with a 6x visibility map.
    AdaptiveHigh,
    /// A raw value this binding does not know (the library rejects it unless newer).
    Unknown(u32),
}

impl AaMode {
    /// The mode of a raw `CorayAaMode`.
    pub fn from_raw(raw: u32) -> AaMode {
        match raw {
            sys::CORAY_AA_UNIFORM => AaMode::Uniform,
            sys::CORAY_AA_OFF => AaMode::Off,
            sys::CORAY_AA_ADAPTIVE => AaMode::Adaptive,
            sys::CORAY_AA_ADAPTIVE_HIGH => AaMode::AdaptiveHigh,
            other => AaMode::Unknown(other),
        }
    }

    /// The raw `CorayAaMode`.
    pub fn to_raw(self) -> u32 {
        match self {
            AaMode::Uniform => sys::CORAY_AA_UNIFORM,
            AaMode::Off => sys::CORAY_AA_OFF,
            AaMode::Adaptive => sys::CORAY_AA_ADAPTIVE,
            AaMode::AdaptiveHigh => sys::CORAY_AA_ADAPTIVE_HIGH,
            AaMode::Unknown(raw) => raw,
        }
    }
}

/// How to render (`CorayRenderSettings`). [`Default`] gives the defaults of
/// `coray_render_settings_init`: 1 sample per pixel (its centre), 5 bounces, seed 0,
/// black background, no ambient term, 640 x 480, [`AaMode::Uniform`].
///
/// ```
/// let settings = coray::RenderSettings::default().samples_per_pixel(4).ambient([0.5; 3]);
/// assert_eq!((settings.samples_per_pixel, settings.max_depth), (4, 5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderSettings {
    /// >= 1; 1 samples the pixel centre, more are stratified jitter.
    pub samples_per_pixel: u32,
    /// Reflection/refraction bounces (0..64).
    pub max_depth: u32,
    /// The same seed gives the same image at any thread count.
    pub seed: u32,
    /// Radiance of rays that miss, cd/m^2.
    pub background: [f32; 3],
    /// A constant term adding ambient * diffuse reflectance, cd/m^2.
    pub ambient: [f32; 3],
    /// The suggested framebuffer size (scene files set it).
    pub width: u32,
    pub height: u32,
    /// The anti-aliasing mode; a value the library does not know is refused by
    /// [`render`] ([`Status::InvalidArgument`](crate::Status::InvalidArgument)).
    pub aa_mode: AaMode,
    /// A window of a larger image: the whole image's size (0 x 0, the default: the
    /// framebuffer is the whole image) ...
    pub image_width: u32,
    pub image_height: u32,
    /// ... and the image pixel at the framebuffer's top left. Every pixel is
    /// bit-identical to the same pixel of a render of the whole image (see
    /// [`window`](RenderSettings::window)).
    pub window_x: u32,
    pub window_y: u32,
}

impl Default for RenderSettings {
    fn default() -> RenderSettings {
        let mut s = sys::CorayRenderSettings::default();
        // SAFETY: a valid, writable settings struct.
        unsafe { sys::coray_render_settings_init(&mut s) };
        RenderSettings::from_raw(&s)
    }
}

impl RenderSettings {
    /// With this many samples per pixel.
    pub fn samples_per_pixel(self, samples_per_pixel: u32) -> RenderSettings {
        RenderSettings { samples_per_pixel, ..self }
    }
    /// With this many bounces.
    pub fn max_depth(self, max_depth: u32) -> RenderSettings {
        RenderSettings { max_depth, ..self }
    }
    /// With this seed.
    pub fn seed(self, seed: u32) -> RenderSettings {
        RenderSettings { seed, ..self }
    }
    /// With this background radiance.
    pub fn background(self, background: [f32; 3]) -> RenderSettings {
        RenderSettings { background, ..self }
    }
    /// With this ambient term.
    pub fn ambient(self, ambient: [f32; 3]) -> RenderSettings {
        RenderSettings { ambient, ..self }
    }
    /// With this suggested size.
    pub fn size(self, width: u32, height: u32) -> RenderSettings {
        RenderSettings { width, height, ..self }
    }
    /// With this anti-aliasing mode.
    pub fn aa_mode(self, aa_mode: AaMode) -> RenderSettings {
        RenderSettings { aa_mode, ..self }
    }
    /// Rendering the window from pixel (`x`, `y`) of an image of `image_width` x
    /// `image_height` (a tile of a frame rendered in pieces): the framebuffer's size
    /// is the window's, and its pixels equal those of the whole image bit for bit.
    ///
    /// ```
    /// use coray::*;
    /// let device = Device::with_defaults()?;
    /// let mut scene = Scene::new(&device)?;
    /// scene.commit()?;
    /// let camera = Camera::new(&device, &CameraDesc::default())?;
    /// let mut tile = Framebuffer::new(&device, 64, 32, Aovs::NONE)?;
    /// let settings = RenderSettings::default().background([1.0; 3]).window(64, 32, 200, 100);
    /// assert_eq!((settings.image_width, settings.window_x), (200, 64));
    /// render(&scene, &camera, &mut tile, &settings, None)?;
    /// let mut too_big = Framebuffer::new(&device, 160, 32, Aovs::NONE)?;
    /// let error = render(&scene, &camera, &mut too_big, &settings, None).unwrap_err();
    /// assert!(error.message().contains("window_x + framebuffer width = 64 + 160 > image_width = 200"));
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn window(self, x: u32, y: u32, image_width: u32, image_height: u32) -> RenderSettings {
        RenderSettings { image_width, image_height, window_x: x, window_y: y, ..self }
    }

    /// The C struct.
    pub fn to_raw(&self) -> sys::CorayRenderSettings {
        let mut s = sys::CorayRenderSettings::default();
        // SAFETY: a valid, writable settings struct.
        unsafe { sys::coray_render_settings_init(&mut s) };
        s.samples_per_pixel = self.samples_per_pixel;
        s.max_depth = self.max_depth;
        s.seed = self.seed;
        s.background = self.background;
        s.ambient = self.ambient;
        s.width = self.width;
        s.height = self.height;
        s.aa_mode = self.aa_mode.to_raw();
        s.image_width = self.image_width;
        s.image_height = self.image_height;
        s.window_x = self.window_x;
        s.window_y = self.window_y;
        s
    }

    fn from_raw(s: &sys::CorayRenderSettings) -> RenderSettings {
        RenderSettings {
            samples_per_pixel: s.samples_per_pixel,
            max_depth: s.max_depth,
            seed: s.seed,
            background: s.background,
            ambient: s.ambient,
            width: s.width,
            height: s.height,
            aa_mode: AaMode::from_raw(s.aa_mode),
            image_width: s.image_width,
            image_height: s.image_height,
            window_x: s.window_x,
            window_y: s.window_y,
        }
    }
}

/// What a render did (`CorayRenderStats`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RenderStats {
    /// Wall time.
    pub seconds: f64,
    pub primary_rays: u64,
    pub shadow_rays: u64,
    /// Reflection and refraction rays.
    pub secondary_rays: u64,
    /// Adaptive anti-aliasing: the samples of the visibility maps (id-only rays, or as many
    /// rasterized samples); else 0.
    pub visibility_rays: u64,
    /// Adaptive anti-aliasing: the pixels that needed more than their corners.
    pub refined_pixels: u64,
}

/// What the C progress trampoline reaches through user_data.
struct ProgressRelay<'a> {
    callback: &'a mut dyn FnMut(f32) -> bool,
    panic: Option<Box<dyn Any + Send + 'static>>,
    stopped: bool,
}

/// The C progress callback of every render: 0 to go on, 1 to stop. A panic in the
/// Rust callback never unwinds into C: it is caught, stops the render, and is resumed
/// by [`render`] once `coray_render` has returned.
extern "C" fn progress_trampoline(user_data: *mut c_void, fraction: f32) -> c_int {
    // SAFETY: user_data is the &mut ProgressRelay that `render` passed, alive for the
    // whole coray_render call; the library calls back on the calling thread only and
    // never concurrently (coray.h), so this is the only reference in use.
    let relay = unsafe { &mut *user_data.cast::<ProgressRelay<'_>>() };
    if relay.panic.is_some() || relay.stopped {
        return 1;
    }
    match panic::catch_unwind(AssertUnwindSafe(|| (relay.callback)(fraction))) {
        Ok(true) => 0,
        Ok(false) => {
            relay.stopped = true;
            1
        }
        Err(payload) => {
            relay.panic = Some(payload);
            1
        }
    }
}

/// Renders the committed `scene` through `camera` into `framebuffer` (`coray_render`):
/// every pixel and AOV plane is written, linear RGB in cd/m^2 and coverage alpha.
///
/// `progress` receives the fraction of tiles done, on this thread, at least once per
/// finished batch of tiles and last with 1.0; it returns `true` to go on and `false`
/// to cancel (the render then returns [`Status::Cancelled`](crate::Status::Cancelled);
/// the framebuffer holds the finished tiles, the others are cleared). A panic in it
/// cancels the render and is resumed here once the library has returned.
///
/// Errors: [`Status::InvalidOperation`](crate::Status::InvalidOperation) (the scene
/// never committed, a commit swapping), [`Status::InvalidArgument`](crate::Status::InvalidArgument)
/// (objects of another device, bad settings named).
///
/// ```
/// use coray::*;
/// let device = Device::with_defaults()?;
/// let mut scene = Scene::new(&device)?;
/// scene.commit()?; // empty: every ray sees the background
/// let camera = Camera::new(&device, &CameraDesc::default())?;
/// let mut fb = Framebuffer::new(&device, 8, 8, Aovs::NONE)?;
/// let mut calls = 0;
/// let stats = render(&scene, &camera, &mut fb, &RenderSettings::default().background([2.0; 3]),
///                    Some(&mut |_f: f32| { calls += 1; true }))?;
/// assert_eq!(stats.primary_rays, 64);
/// assert_eq!(fb.rgba()?.get(3, 3), [2.0, 2.0, 2.0, 0.0]);
/// assert!(calls >= 1);
/// # Ok::<(), coray::Error>(())
/// ```
pub fn render(
    scene: &Scene,
    camera: &Camera,
    framebuffer: &mut Framebuffer,
    settings: &RenderSettings,
    progress: Option<&mut dyn FnMut(f32) -> bool>,
) -> Result<RenderStats> {
    let raw_settings = settings.to_raw();
    let mut stats =
        sys::CorayRenderStats { struct_size: std::mem::size_of::<sys::CorayRenderStats>() as u32, ..Default::default() };
    let status = match progress {
        None => {
            // SAFETY: live handles (the framebuffer borrowed exclusively), valid structs.
            unsafe {
                sys::coray_render(scene.as_raw(), camera.as_raw(), framebuffer.as_raw(), &raw_settings, None, ptr::null_mut(), &mut stats)
            }
        }
        Some(callback) => {
            let mut relay = ProgressRelay { callback, panic: None, stopped: false };
            // SAFETY: as above; user_data points at `relay`, which outlives the call.
            let status = unsafe {
                sys::coray_render(
                    scene.as_raw(),
                    camera.as_raw(),
                    framebuffer.as_raw(),
                    &raw_settings,
                    Some(progress_trampoline),
                    (&mut relay as *mut ProgressRelay<'_>).cast(),
                    &mut stats,
                )
            };
            if let Some(payload) = relay.panic.take() {
                panic::resume_unwind(payload);
            }
            status
        }
    };
    check(status)?;
    Ok(RenderStats {
        seconds: stats.seconds,
        primary_rays: stats.primary_rays,
        shadow_rays: stats.shadow_rays,
        secondary_rays: stats.secondary_rays,
        visibility_rays: stats.visibility_rays,
        refined_pixels: stats.refined_pixels,
    })
}

/// What [`load_scene`] read: a committed scene, the file's camera (or one framing the
/// scene), and its render and tone mapping settings.
#[derive(Debug, Clone)]
pub struct LoadedScene {
    pub scene: Scene,
    pub camera: Camera,
    pub settings: RenderSettings,
    pub tonemap: TonemapDesc,
}

impl LoadedScene {
    /// A framebuffer of the file's size (`settings.width x settings.height`).
    pub fn framebuffer(&self, device: &Device, aovs: Aovs) -> Result<Framebuffer> {
        Framebuffer::new(device, self.settings.width, self.settings.height, aovs)
    }

    /// [`render`] of the scene through its camera with the file's settings.
    pub fn render(&self, framebuffer: &mut Framebuffer, progress: Option<&mut dyn FnMut(f32) -> bool>) -> Result<RenderStats> {
        render(&self.scene, &self.camera, framebuffer, &self.settings, progress)
    }
}

/// Loads a scene file (`coray_scene_load`; by extension: `.json` coray's format,
/// `.gltf`/`.glb` glTF 2.0 with KHR_lights_punctual, `.obj` with its `.mtl`) into a new
/// committed scene on `device`.
///
/// Errors: [`Status::Io`](crate::Status::Io) when a file (the scene, a mesh or texture
/// it names) cannot be read, [`Status::Parse`](crate::Status::Parse) for bad syntax or
/// values (the message names the file, the position and the problem). On any error
/// nothing is created.
///
/// ```no_run
/// let device = coray::Device::with_defaults()?;
/// let loaded = coray::load_scene(&device, "scenes/demo.json")?;
/// let mut fb = coray::Framebuffer::new(&device, 320, 240, coray::Aovs::NONE)?;
/// loaded.render(&mut fb, None)?;
/// fb.write_png("demo.png", Some(&loaded.tonemap))?;
/// # Ok::<(), coray::Error>(())
/// ```
pub fn load_scene(device: &Device, path: impl AsRef<Path>) -> Result<LoadedScene> {
    let path = path_cstring(path.as_ref())?;
    let mut raw_scene: sys::CorayScene = ptr::null_mut();
    let mut raw_camera: sys::CorayCamera = ptr::null_mut();
    let mut settings =
        sys::CorayRenderSettings { struct_size: std::mem::size_of::<sys::CorayRenderSettings>() as u32, ..Default::default() };
    let mut tonemap =
        sys::CorayTonemapDesc { struct_size: std::mem::size_of::<sys::CorayTonemapDesc>() as u32, ..Default::default() };
    // SAFETY: live device, NUL-terminated path, valid out pointers with struct_size set.
    check(unsafe {
        sys::coray_scene_load(device.as_raw(), path.as_ptr(), &mut raw_scene, &mut raw_camera, &mut settings, &mut tonemap)
    })?;
    // Adopted one by one: if the camera is missing, the scene is still released.
    let scene = Scene::adopt(raw_scene, device.shared.clone(), "coray_scene_load")?;
    let camera = Camera::adopt(raw_camera, device.shared.clone(), "coray_scene_load")?;
    Ok(LoadedScene { scene, camera, settings: RenderSettings::from_raw(&settings), tonemap: TonemapDesc::from_raw(&tonemap) })
}
