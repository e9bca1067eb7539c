//! Tests of the rendering API: textures, materials, lights, cameras, framebuffers and
//! their views, tone mapping and files, `render` (photometry, commits, settings,
//! progress, cancellation, panics in the callback) and `load_scene`.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use coray::*;

const SIZE: u32 = 33; // odd: the centre pixel looks straight down the axis
const C: u32 = SIZE / 2;
const EYE: f64 = 5.0;
const INTENSITY: f32 = 100.0;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

fn device() -> Device {
    Device::with_defaults().expect("device")
}

/// Luminance rho / pi * I / r^2 of a Lambertian surface facing a point light.
fn lambert(rho: f64, intensity: f64, distance: f64) -> f64 {
    rho / PI * intensity / (distance * distance)
}

fn within(got: f32, want: f64, rel: f64) -> bool {
    (f64::from(got) - want).abs() <= rel * want.abs()
}

fn square(device: &Device, half: f32, z: f32) -> Geometry {
    let mut g = Geometry::new(device).unwrap();
    g.set_vertices(&[[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]]).unwrap();
    g.set_indices(&[[0, 1, 2], [0, 2, 3]]).unwrap();
    g.set_texcoords(&[[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]).unwrap();
    g.commit().unwrap();
    g
}

/// A 20 x 20 plane at z = 0 facing +z under an omni light at the default camera.
struct LitPlane {
    scene: Scene,
    geometry: Geometry,
    instance: Instance,
    light: Light,
    camera: Camera,
}

fn lit_plane(device: &Device) -> LitPlane {
    let geometry = square(device, 10.0, 0.0);
    let instance = Instance::new(device, &geometry).unwrap();
    let mut scene = Scene::new(device).unwrap();
    scene.attach(&instance).unwrap();
    let light = Light::new(device, &LightDesc::omni([0.0, 0.0, EYE as f32], INTENSITY)).unwrap();
    assert_eq!(scene.attach_light(&light).unwrap(), 0);
    scene.commit().unwrap();
    let camera = Camera::new(device, &CameraDesc::default()).unwrap();
    LitPlane { scene, geometry, instance, light, camera }
}

fn centre(fb: &Framebuffer) -> f32 {
    fb.luminance(fb.width() / 2, fb.height() / 2).unwrap()
}

fn render_default(lp: &LitPlane, fb: &mut Framebuffer) -> RenderStats {
    render(&lp.scene, &lp.camera, fb, &RenderSettings::default(), None).unwrap()
}

// --- descriptors -------------------------------------------------------------------

#[test]
fn descriptor_defaults_are_the_c_defaults() {
    let m = MaterialDesc::default();
    assert_eq!((m.kind, m.diffuse, m.specular, m.exponent, m.ior), (MaterialType::Phong, [0.8; 3], [0.0; 3], 32.0, 1.5));
    assert_eq!((m.opacity, m.diffuse_texture.is_none(), m.uv_scale), (1.0, true, [1.0, 1.0]));
    let l = LightDesc::default();
    assert_eq!((l.kind, l.intensity, l.direction, l.color), (LightType::Omni, 100.0, [0.0, 0.0, -1.0], [1.0; 3]));
    assert_eq!(LightDesc::new(LightType::Spot).kind, LightType::Spot);
    let c = CameraDesc::default();
    assert_eq!((c.kind, c.position, c.look_at, c.vertical_fov_degrees), (CameraType::Pinhole, [0.0, 0.0, 5.0], [0.0; 3], 45.0));
    let s = RenderSettings::default();
    assert_eq!((s.samples_per_pixel, s.max_depth, s.width, s.height), (1, 5, 640, 480));
    let t = TonemapDesc::default();
    assert_eq!((t.operator, t.encoding, t.dither), (TonemapOperator::Reinhard, OutputEncoding::Srgb, false));
    assert_eq!(MaterialType::from_raw(MaterialType::Dielectric.to_raw()), MaterialType::Dielectric);
    assert_eq!(LightType::from_raw(99), LightType::Unknown(99));
}

// --- textures ----------------------------------------------------------------------

#[test]
fn textures_from_texels_and_files() {
    let device = device();
    let t = Texture::from_rgba(&device, 16, 8, &[[0.5, 0.5, 0.5, 1.0]; 128]).unwrap();
    assert_eq!(t.size().unwrap(), TextureSize { width: 16, height: 8, levels: 5 });
    let rows = vec![0.25f32; 6 * 4 * 2]; // 2 rows of 4 texels, 6 texels apart
    assert_eq!(Texture::from_rgba_strided(&device, 4, 2, &rows, 24).unwrap().size().unwrap().width, 4);
    let tiles = Texture::from_file(&device, repo().join("scenes/textures/floor_tiles.png"), TextureEncoding::Srgb).unwrap();
    assert_eq!(tiles.size().unwrap(), TextureSize { width: 256, height: 256, levels: 9 });
    let mut wrapped = tiles.clone();
    wrapped.set_wrap(TextureWrap::Clamp, TextureWrap::Repeat).unwrap();
    assert_eq!(wrapped, tiles); // clones are the same texture
}

#[test]
fn texture_errors() {
    let device = device();
    let short = Texture::from_rgba(&device, 2, 2, &[[0.0; 4]; 3]).unwrap_err();
    assert_eq!(short.status(), Status::InvalidArgument);
    assert!(short.message().contains("needs 4"), "{}", short.message());
    let empty = Texture::from_rgba(&device, 0, 4, &[]).unwrap_err();
    assert!(empty.message().contains("both must be at least 1"), "{}", empty.message());
    let nan = Texture::from_rgba(&device, 2, 1, &[[0.0; 4], [0.0, f32::NAN, 0.0, 1.0]]).unwrap_err();
    assert!(nan.message().contains("(x = 1, y = 0) channel 1 (G) = nan"), "{}", nan.message());
    let missing = Texture::from_file(&device, "/no/such/texture.png", TextureEncoding::Srgb).unwrap_err();
    assert_eq!(missing.status(), Status::Io);
    assert!(missing.message().contains("/no/such/texture.png"), "{}", missing.message());
    let not_image = Texture::from_file(&device, repo().join("scenes/demo.json"), TextureEncoding::Linear).unwrap_err();
    assert_eq!(not_image.status(), Status::Parse);
    let bad_encoding =
        Texture::from_file(&device, repo().join("scenes/textures/floor_tiles.png"), TextureEncoding::Unknown(9)).unwrap_err();
    assert!(bad_encoding.message().contains("is not a CorayTextureEncoding"), "{}", bad_encoding.message());
    let mut t = Texture::from_rgba(&device, 1, 1, &[[1.0; 4]]).unwrap();
    let wrap = t.set_wrap(TextureWrap::Unknown(7), TextureWrap::Clamp).unwrap_err();
    assert!(wrap.message().contains("wrap_u = 7 is not a CorayTextureWrap"), "{}", wrap.message());
    assert!(Texture::from_file(&device, "a\0b.png", TextureEncoding::Srgb).unwrap_err().message().contains("NUL"));
}

// --- materials, lights, cameras ----------------------------------------------------

#[test]
fn materials_round_trip_and_name_bad_fields() {
    let device = device();
    let texture = Texture::from_rgba(&device, 2, 2, &[[1.0; 4]; 4]).unwrap();
    let desc = MaterialDesc::phong()
        .diffuse([0.5, 0.25, 0.125])
        .specular([0.25; 3])
        .exponent(64.0)
        .diffuse_texture(Some(&texture))
        .texture_alpha_is_opacity(true)
        .uv_transform([2.0, 3.0], [0.5, 0.0]);
    let mut m = Material::new(&device, &desc).unwrap();
    assert_eq!(m.get().unwrap(), desc);
    drop(texture); // the material keeps it
    assert_eq!(m.get().unwrap().diffuse_texture.unwrap().size().unwrap().width, 2);
    for (bad, words) in [
        (MaterialDesc::phong().diffuse([0.5, 1.5, 0.5]), "diffuse[1] = 1.5 is outside [0, 1]"),
        (MaterialDesc::phong().specular([0.1, 0.3, 0.1]), "diffuse[1] + specular[1] = 1.1 > 1"),
        (MaterialDesc::dielectric(0.5), "ior = 0.5 is outside [1, 4]"),
        (MaterialDesc::phong().opacity(f32::NAN), "opacity = nan is outside [0, 1]"),
        (MaterialDesc::phong().emission([0.0, 0.0, -2.0]), "emission[2] = -2 must be finite and >= 0"),
        (MaterialDesc::phong().kind(MaterialType::Unknown(0x4000_0000)), "is not a CorayMaterialType"),
    ] {
        let err = Material::new(&device, &bad).unwrap_err();
        assert_eq!(err.status(), Status::InvalidArgument);
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
        let before = m.get().unwrap();
        assert!(m.set(&bad).is_err());
        assert_eq!(m.get().unwrap(), before, "a failed set changes nothing");
    }
    m.set(&MaterialDesc::mirror([0.9; 3])).unwrap();
    let got = m.get().unwrap();
    assert_eq!((got.kind, got.specular, got.diffuse_texture), (MaterialType::Mirror, [0.9; 3], None));
    let other = Device::with_defaults().unwrap();
    let foreign = Material::new(&other, &MaterialDesc::default()).unwrap();
    let mut g = square(&device, 1.0, 0.0);
    assert!(g.set_material(Some(&foreign)).unwrap_err().message().contains("another device"));
    let mut i = Instance::new(&device, &g).unwrap();
    assert!(i.set_material(Some(&foreign)).unwrap_err().message().contains("another device"));
    g.set_material(Some(&m)).unwrap();
    i.set_material(None).unwrap();
}

#[test]
fn lights_round_trip_and_name_bad_fields() {
    let device = device();
    let spot = LightDesc::spot([0.0, 3.0, 0.0], [0.0, -1.0, 0.0], 1000.0).angles(0.2, 0.4).color([1.0, 0.9, 0.8]);
    let mut light = Light::new(&device, &spot).unwrap();
    assert_eq!(light.get().unwrap(), spot);
    let directed = LightDesc::directed([0.0; 3], [1.0, 0.0, 0.0], 50.0, 4.0);
    light.set(&directed).unwrap();
    assert_eq!(light.get().unwrap(), directed);
    for (bad, words) in [
        (spot.angles(0.3, 0.2), "inner_angle = 0.3 rad"),
        (spot.angles(0.1, 2.0), "outer_angle = 2 rad"),
        (spot.direction([0.0; 3]), "direction = (0, 0, 0) must be non-zero"),
        (LightDesc::omni([0.0; 3], -1.0), "intensity = -1 must be finite and >= 0"),
        (LightDesc::omni([0.0; 3], 1.0).color([0.0; 3]), "has luminance 0"),
        (LightDesc::new(LightType::Unknown(0x4000_0000)), "is not a CorayLightType"),
    ] {
        let err = Light::new(&device, &bad).unwrap_err();
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
        assert!(light.set(&bad).is_err());
        assert_eq!(light.get().unwrap(), directed);
    }
    let mut scene = Scene::new(&device).unwrap();
    assert_eq!(scene.attach_light(&light).unwrap(), 0);
    assert!(scene.attach_light(&light).unwrap_err().message().contains("already attached"));
    let second = Light::new(&device, &LightDesc::parallel([0.0, -1.0, 0.0], 1000.0)).unwrap();
    assert_eq!(scene.attach_light(&second).unwrap(), 1);
    scene.detach_light(0).unwrap();
    assert!(scene.detach_light(0).unwrap_err().message().contains("light_id = 0 is not attached"));
    assert_eq!(scene.attach_light(&light).unwrap(), 0);
    let other = Device::with_defaults().unwrap();
    let foreign = Light::new(&other, &LightDesc::default()).unwrap();
    assert!(scene.attach_light(&foreign).unwrap_err().message().contains("another device"));
    scene.commit().unwrap();
}

#[test]
fn area_lights() {
    let device = device();
    let panel = LightDesc::rectangle([-0.5, 3.0, -0.5], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 250.0).samples(4);
    let mut light = Light::new(&device, &panel).unwrap();
    assert_eq!(light.get().unwrap(), panel);
    assert_eq!(LightDesc::new(LightType::Disk).samples, 16);
    let disk = LightDesc::disk([0.0, 3.0, 0.0], [0.0, -1.0, 0.0], 0.25, 100.0);
    light.set(&disk).unwrap();
    assert_eq!(light.get().unwrap().kind, LightType::Disk);
    assert_eq!(LightType::from_raw(LightType::Rectangle.to_raw()), LightType::Rectangle);
    for (bad, words) in [
        (LightDesc { radius: 0.0, ..disk }, "radius = 0 must be finite and > 0"),
        (panel.samples(0), "samples = 0 is outside [1, 4096]"),
        (LightDesc::linear([0.0; 3], [0.0; 3], 10.0), "edge_u = (0, 0, 0) must be non-zero"),
    ] {
        let err = Light::new(&device, &bad).unwrap_err();
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
    }
}

#[test]
fn cameras_round_trip_and_name_bad_fields() {
    let device = device();
    let desc = CameraDesc::looking_at([0.0, 1.0, 4.0], [0.0, 1.0, 0.0]).fov(30.0).thin_lens(0.05, 3.0);
    let mut camera = Camera::new(&device, &desc).unwrap();
    assert_eq!(camera.get().unwrap(), desc);
    for (bad, words) in [
        (CameraDesc::looking_at([1.0; 3], [1.0; 3]), "equals position"),
        (CameraDesc::default().up([0.0, 0.0, 2.0]), "up = (0, 0, 2) is parallel to the view direction"),
        (CameraDesc::default().fov(180.0), "vertical_fov_degrees = 180 is outside (0, 180)"),
        (CameraDesc::default().thin_lens(-1.0, 0.0), "aperture_radius = -1 must be finite and >= 0"),
        (CameraDesc { kind: CameraType::Unknown(5), ..CameraDesc::default() }, "is not a CorayCameraType"),
    ] {
        let err = Camera::new(&device, &bad).unwrap_err();
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
        assert!(camera.set(&bad).is_err());
        assert_eq!(camera.get().unwrap(), desc);
    }
}

// --- framebuffers --------------------------------------------------------------------

#[test]
fn framebuffer_views_are_zero_copy_with_the_row_stride() {
    let device = device();
    let mut fb = Framebuffer::new(&device, 33, 5, Aovs::DEPTH | Aovs::PRIMITIVE_ID).unwrap();
    assert_eq!((fb.width(), fb.height(), fb.size()), (33, 5, (33, 5)));
    assert!(fb.aovs().contains(Aovs::DEPTH) && !fb.aovs().contains(Aovs::NORMAL));
    let (mut data, mut stride) = (std::ptr::null_mut(), 0usize);
    // SAFETY: a live framebuffer, valid out pointers.
    assert_eq!(unsafe { sys::coray_framebuffer_map(fb.as_raw(), sys::CORAY_PLANE_RGBA, &mut data, &mut stride) }, sys::CORAY_OK);
    {
        let view = fb.rgba().unwrap();
        assert_eq!(view.as_ptr(), data.cast::<u8>().cast_const()); // no copy
        assert_eq!(view.row_stride_bytes(), stride);
        assert!(stride >= 33 * 16);
        assert_eq!(view.row(4).len(), 33);
        assert_eq!(view.rows().count(), 5);
    }
    {
        let mut rgba = fb.rgba_mut().unwrap();
        rgba.fill([0.0; 4]);
        rgba.row_mut(2)[7] = [1.0, 2.0, 3.0, 1.0];
    }
    // SAFETY: reading the mapped memory directly: row 2, pixel 7.
    let pixel = unsafe { *data.cast::<u8>().add(2 * stride).cast::<[f32; 4]>().add(7) };
    assert_eq!(pixel, [1.0, 2.0, 3.0, 1.0]);
    assert_eq!(fb.rgba().unwrap().get(7, 2), [1.0, 2.0, 3.0, 1.0]);
    assert_eq!(fb.rgba().unwrap().to_vec().len(), 33 * 5);
    assert!((fb.luminance(7, 2).unwrap() - (0.2126 + 0.7152 * 2.0 + 0.0722 * 3.0)).abs() < 1e-5);
    assert_eq!(fb.depth().unwrap().row(0).len(), 33);
    assert_eq!(fb.primitive_id().unwrap().height(), 5);
    let missing = fb.normal().unwrap_err();
    assert!(missing.message().contains("has no normal plane"), "{}", missing.message());
    assert!(fb.albedo().is_err());
}

#[test]
fn framebuffer_errors() {
    let device = device();
    for (w, h, aovs, words) in [
        (0, 4, Aovs::NONE, "width = 0 is outside 1..65536"),
        (4, 65537, Aovs::NONE, "height = 65537 is outside 1..65536"),
        (4, 4, Aovs::from_bits(0x4000_0000), "has unknown bits"),
    ] {
        let err = Framebuffer::new(&device, w, h, aovs).unwrap_err();
        assert_eq!(err.status(), Status::InvalidArgument);
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
    }
}

#[test]
fn tone_mapping_and_files() {
    let device = device();
    let mut fb = Framebuffer::new(&device, 4, 2, Aovs::ALL).unwrap();
    fb.rgba_mut().unwrap().fill([0.25, 0.25, 0.25, 1.0]);
    let exposure = TonemapDesc::exposure(2.0).encoding(OutputEncoding::Linear);
    let bytes = fb.tonemap_rgba8(Some(&exposure)).unwrap();
    assert_eq!(bytes.len(), 4 * 4 * 2);
    assert!(bytes.chunks(4).all(|p| p == [255, 255, 255, 255]), "{bytes:?}");
    let clamp = TonemapDesc::default().operator(TonemapOperator::Clamp).encoding(OutputEncoding::Linear);
    assert!(fb.tonemap_rgba8(Some(&clamp)).unwrap().chunks(4).all(|p| p[0] == 64 || p[0] == 63));
    assert_eq!(fb.tonemap_rgba8(None).unwrap().len(), 32);
    let mut strided = vec![0u8; 24 * 2];
    fb.tonemap_rgba8_into(Some(&exposure), &mut strided, 24).unwrap();
    assert!(strided[..16].iter().all(|&b| b == 255) && strided[16..24].iter().all(|&b| b == 0));
    assert_eq!(fb.tonemap_rgba8_into(None, &mut [0u8; 8], 0).unwrap_err().status(), Status::InvalidArgument);
    let bad_key = fb.tonemap_rgba8(Some(&TonemapDesc { key: 0.0, ..TonemapDesc::default() })).unwrap_err();
    assert!(bad_key.message().contains("key"), "{}", bad_key.message());
    let short = fb.tonemap_rgba8_into(None, &mut [0u8; 64], 8).unwrap_err();
    assert!(short.message().contains("dst_row_stride_bytes = 8 is below 4 * width = 16"), "{}", short.message());

    let dir = std::env::temp_dir().join(format!("coray-rust-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    fb.write_exr(dir.join("half.exr"), ExrFlags::HALF).unwrap();
    fb.write_exr(dir.join("float.exr"), ExrFlags::FLOAT | ExrFlags::AOVS).unwrap();
    fb.write_png(dir.join("image.png"), Some(&exposure)).unwrap();
    assert_eq!(&std::fs::read(dir.join("half.exr")).unwrap()[..4], &[0x76, 0x2f, 0x31, 0x01]);
    assert_eq!(&std::fs::read(dir.join("image.png")).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let io = fb.write_png(dir.join("no/such/dir/image.png"), None).unwrap_err();
    assert_eq!(io.status(), Status::Io);
    assert!(io.message().contains("no/such/dir"), "{}", io.message());
    assert_eq!(fb.write_exr(dir.join("x.exr"), ExrFlags::from_bits(0x100)).unwrap_err().status(), Status::InvalidArgument);
    std::fs::remove_dir_all(&dir).unwrap();
}

// --- rendering -----------------------------------------------------------------------

#[test]
fn a_lambertian_plane_under_an_omni_light() {
    let device = device();
    let lp = lit_plane(&device);
    let mut fb = Framebuffer::new(&device, SIZE, SIZE, Aovs::DEPTH | Aovs::ALBEDO | Aovs::PRIMITIVE_ID).unwrap();
    let stats = render_default(&lp, &mut fb);
    let want = lambert(0.8, INTENSITY.into(), EYE);
    assert!(within(centre(&fb), want, 0.01), "{} vs {want}", centre(&fb));
    assert_eq!(fb.rgba().unwrap().get(C, C)[3], 1.0);
    assert!((fb.depth().unwrap().get(C, C) - EYE as f32).abs() < 1e-3);
    assert_eq!(fb.albedo().unwrap().get(C, C), [0.8; 3]);
    assert!(fb.primitive_id().unwrap().get(C, C) < 2);
    let n = u64::from(SIZE * SIZE);
    assert_eq!((stats.primary_rays, stats.shadow_rays, stats.secondary_rays), (n, n, 0));
    // Off-axis pixels follow E = I cos / r^2 along the camera rays.
    let tan_half = (22.5f64).to_radians().tan();
    for x in [0, 10, 30] {
        let ndc = (2.0 * (f64::from(x) + 0.5) / f64::from(SIZE) - 1.0) * tan_half;
        let r2 = EYE * EYE * (1.0 + ndc * ndc);
        let expected = 0.8 / PI * f64::from(INTENSITY) * (EYE / r2.sqrt()) / r2;
        assert!(within(fb.luminance(x, C).unwrap(), expected, 1e-3), "x = {x}");
    }
}

#[test]
fn materials_and_lights_show_after_the_next_commit() {
    let device = device();
    let mut lp = lit_plane(&device);
    let mut fb = Framebuffer::new(&device, SIZE, SIZE, Aovs::NONE).unwrap();
    let half = Material::new(&device, &MaterialDesc::phong().diffuse([0.4; 3])).unwrap();
    lp.geometry.set_material(Some(&half)).unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.8, 100.0, EYE), 1e-3)); // not committed yet
    lp.scene.commit().unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.4, 100.0, EYE), 1e-3));
    let mut dark = Material::new(&device, &MaterialDesc::phong().diffuse([0.2; 3])).unwrap();
    lp.instance.set_material(Some(&dark)).unwrap();
    lp.scene.commit().unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.2, 100.0, EYE), 1e-3));
    dark.set(&MaterialDesc::phong().diffuse([0.6; 3])).unwrap();
    lp.light.set(&LightDesc::omni([0.0, 0.0, EYE as f32], 200.0)).unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.2, 100.0, EYE), 1e-3));
    lp.scene.commit().unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.6, 200.0, EYE), 1e-3));
    // A texture multiplies the diffuse reflectance; shading normals tilt the cosine.
    let texture = Texture::from_rgba(&device, 4, 4, &[[0.5, 0.5, 0.5, 1.0]; 16]).unwrap();
    let textured = Material::new(&device, &MaterialDesc::phong().diffuse([1.0; 3]).diffuse_texture(Some(&texture))).unwrap();
    lp.instance.set_material(Some(&textured)).unwrap();
    let tilted = [0.0, 0.6f32.sqrt(), 0.4f32.sqrt()];
    lp.geometry.set_normals(&[tilted; 4]).unwrap();
    lp.geometry.commit().unwrap();
    lp.scene.commit().unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.5, 200.0, EYE) * f64::from(tilted[2]), 1e-3));
    lp.geometry.set_normals(&[]).unwrap();
    lp.geometry.set_texcoords(&[]).unwrap();
    lp.geometry.commit().unwrap();
    lp.scene.commit().unwrap();
    render_default(&lp, &mut fb);
    assert!(within(centre(&fb), lambert(0.5, 200.0, EYE), 1e-3));
}

#[test]
fn settings_stats_and_errors() {
    let device = device();
    let lp = lit_plane(&device);
    let mut fb = Framebuffer::new(&device, 16, 16, Aovs::NONE).unwrap();
    let four = RenderSettings::default().samples_per_pixel(4).ambient([2.0; 3]).seed(9);
    let stats = render(&lp.scene, &lp.camera, &mut fb, &four, None).unwrap();
    assert_eq!(stats.primary_rays, 16 * 16 * 4);
    assert!(stats.seconds >= 0.0);
    let again = fb.rgba().unwrap().to_vec();
    render(&lp.scene, &lp.camera, &mut fb, &four, None).unwrap();
    assert_eq!(fb.rgba().unwrap().to_vec(), again, "same seed, same image");
    for (bad, words) in [
        (RenderSettings::default().samples_per_pixel(0), "samples_per_pixel = 0 is outside [1, 65536]"),
        (RenderSettings::default().max_depth(65), "max_depth = 65 is outside [0, 64]"),
        (RenderSettings::default().background([0.0, -1.0, 0.0]), "background[1] = -1 must be finite and >= 0"),
        (RenderSettings::default().ambient([f32::NAN; 3]), "ambient[0] = nan must be finite and >= 0"),
    ] {
        let err = render(&lp.scene, &lp.camera, &mut fb, &bad, None).unwrap_err();
        assert_eq!(err.status(), Status::InvalidArgument);
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
    }
    let fresh = Scene::new(&device).unwrap();
    let err = render(&fresh, &lp.camera, &mut fb, &RenderSettings::default(), None).unwrap_err();
    assert_eq!(err.status(), Status::InvalidOperation);
    assert!(err.message().contains("not been committed"), "{}", err.message());
    let other = Device::with_defaults().unwrap();
    let foreign = Camera::new(&other, &CameraDesc::default()).unwrap();
    let err = render(&lp.scene, &foreign, &mut fb, &RenderSettings::default(), None).unwrap_err();
    assert!(err.message().contains("camera belongs to another device"), "{}", err.message());
    // Misses show the background, uncovered.
    let mut empty = Scene::new(&device).unwrap();
    empty.commit().unwrap();
    render(&empty, &lp.camera, &mut fb, &RenderSettings::default().background([1.0, 2.0, 3.0]), None).unwrap();
    assert!(fb.rgba().unwrap().to_vec().iter().all(|p| *p == [1.0, 2.0, 3.0, 0.0]));
}

#[test]
fn a_spot_edge_and_a_mirror() {
    let device = device();
    let plane = square(&device, 10.0, 0.0);
    let mut instance = Instance::new(&device, &plane).unwrap();
    let mut scene = Scene::new(&device).unwrap();
    scene.attach(&instance).unwrap();
    let spot = Light::new(&device, &LightDesc::spot([0.0, 0.0, 5.0], [0.0, 0.0, -1.0], 100.0).angles(0.1, 0.2)).unwrap();
    scene.attach_light(&spot).unwrap();
    scene.commit().unwrap();
    let camera = Camera::new(&device, &CameraDesc::default()).unwrap();
    let mut fb = Framebuffer::new(&device, SIZE, SIZE, Aovs::NONE).unwrap();
    render(&scene, &camera, &mut fb, &RenderSettings::default(), None).unwrap();
    assert!(within(centre(&fb), lambert(0.8, 100.0, EYE), 1e-3));
    assert_eq!(fb.luminance(0, C).unwrap(), 0.0); // far outside the cone
    // A mirror shows the background times its reflectance.
    scene.detach_light(0).unwrap();
    instance.set_material(Some(&Material::new(&device, &MaterialDesc::mirror([0.5; 3])).unwrap())).unwrap();
    scene.commit().unwrap();
    let stats = render(&scene, &camera, &mut fb, &RenderSettings::default().background([2.0; 3]), None).unwrap();
    let [r, g, b, _] = fb.rgba().unwrap().get(C, C);
    assert!([r, g, b].iter().all(|v| (v - 1.0).abs() < 1e-5), "{r} {g} {b}");
    assert_eq!(stats.secondary_rays, u64::from(SIZE * SIZE));
}

// --- progress, cancellation, panics ----------------------------------------------------

#[test]
fn progress_runs_on_the_calling_thread_and_ends_at_one() {
    let device = device();
    let lp = lit_plane(&device);
    let mut fb = Framebuffer::new(&device, 300, 200, Aovs::NONE).unwrap(); // 5 x 4 tiles
    let caller = std::thread::current().id();
    let mut seen = Vec::new();
    let mut log = |f: f32| {
        seen.push((f, std::thread::current().id()));
        true
    };
    render(&lp.scene, &lp.camera, &mut fb, &RenderSettings::default(), Some(&mut log)).unwrap();
    assert_eq!(seen.last().unwrap().0, 1.0);
    assert!(seen.windows(2).all(|w| w[0].0 <= w[1].0));
    assert!(seen.iter().all(|(f, t)| (0.0..=1.0).contains(f) && *t == caller));
}

/// The lit plane on a device whose calling thread renders every tile, so a cancel at
/// the first call always takes effect.
fn one_thread() -> (Device, LitPlane) {
    let device = Device::new("threads=1").unwrap();
    let lp = lit_plane(&device);
    (device, lp)
}

#[test]
fn returning_false_cancels() {
    let (device, lp) = one_thread();
    let mut fb = Framebuffer::new(&device, 256, 256, Aovs::NONE).unwrap(); // 16 tiles
    let mut calls = Vec::new();
    let mut stop = |f: f32| {
        calls.push(f);
        false
    };
    let err = render(&lp.scene, &lp.camera, &mut fb, &RenderSettings::default(), Some(&mut stop)).unwrap_err();
    assert_eq!(err.status(), Status::Cancelled);
    assert_eq!(calls.len(), 1, "{calls:?}");
    assert!(calls[0] < 1.0);
    // The framebuffer holds the finished tile, the others are cleared; the device goes on.
    assert_eq!(fb.rgba().unwrap().get(255, 255), [0.0; 4]);
    let stats = render(&lp.scene, &lp.camera, &mut fb, &RenderSettings::default(), None).unwrap();
    assert_eq!(stats.primary_rays, 256 * 256);
}

#[test]
fn a_panic_in_the_callback_cancels_and_is_resumed() {
    let (device, lp) = one_thread();
    let mut fb = Framebuffer::new(&device, 256, 256, Aovs::NONE).unwrap();
    let mut calls = 0;
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut boom = |_f: f32| -> bool {
            calls += 1;
            panic!("the callback failed");
        };
        render(&lp.scene, &lp.camera, &mut fb, &RenderSettings::default(), Some(&mut boom))
    }));
    let payload = result.expect_err("the panic must be resumed after coray_render returned");
    assert_eq!(payload.downcast_ref::<&str>(), Some(&"the callback failed"));
    assert_eq!(calls, 1, "cancelled at once, never called again");
    render(&lp.scene, &lp.camera, &mut fb, &RenderSettings::default(), None).unwrap(); // still usable
}

// --- scene files -------------------------------------------------------------------------

#[test]
fn load_and_render_the_demo_scene_small() {
    let device = device();
    let loaded = load_scene(&device, repo().join("scenes/demo.json")).unwrap();
    assert_eq!((loaded.settings.width, loaded.settings.height, loaded.settings.seed), (1024, 768, 1));
    assert_eq!(loaded.settings.ambient, [1.5; 3]);
    assert_eq!(loaded.tonemap.operator, TonemapOperator::Reinhard);
    assert_eq!(loaded.camera.get().unwrap().vertical_fov_degrees, 55.0);
    assert!(loaded.scene.info().unwrap().committed);
    let mut fb = Framebuffer::new(&device, 64, 48, Aovs::NONE).unwrap();
    let mut last = 0.0;
    let stats = loaded.render(&mut fb, Some(&mut |f| {
        last = f;
        true
    }))
    .unwrap();
    assert_eq!(last, 1.0);
    assert_eq!(stats.primary_rays, 64 * 48);
    assert!(stats.shadow_rays > 0 && stats.secondary_rays > 0);
    let pixels = fb.rgba().unwrap().to_vec();
    assert!(pixels.iter().all(|p| p.iter().all(|c| c.is_finite() && *c >= 0.0)));
    let mean: f32 = (0..48).flat_map(|y| (0..64).map(move |x| (x, y))).map(|(x, y)| fb.luminance(x, y).unwrap()).sum::<f32>() / 3072.0;
    assert!(mean > 1.0 && mean < 1000.0, "{mean} cd/m^2");
    let png = std::env::temp_dir().join(format!("coray-rust-demo-{}.png", std::process::id()));
    fb.write_png(&png, Some(&loaded.tonemap)).unwrap();
    assert!(std::fs::metadata(&png).unwrap().len() > 100);
    std::fs::remove_file(&png).unwrap();
    assert_eq!(loaded.framebuffer(&device, Aovs::NONE).unwrap().size(), (1024, 768));
}

#[test]
fn load_errors() {
    let device = device();
    let data = repo().join("tests/conformance/data");
    let parse = load_scene(&device, data.join("syntax_error.json")).unwrap_err();
    assert_eq!(parse.status(), Status::Parse);
    assert!(parse.message().contains("syntax_error.json:4:1"), "{}", parse.message());
    let value = load_scene(&device, data.join("bad_value.json")).unwrap_err();
    assert!(value.message().contains("diffuse[1] = 1.5 is outside [0, 1]"), "{}", value.message());
    let missing = load_scene(&device, data.join("no_such_scene.json")).unwrap_err();
    assert_eq!(missing.status(), Status::Io);
    assert!(missing.message().contains("no_such_scene.json"), "{}", missing.message());
    assert_eq!(load_scene(&device, data.join("missing_texture.json")).unwrap_err().status(), Status::Io);
    assert_eq!(load_scene(&device, data.join("notes.txt")).unwrap_err().status(), Status::Parse);
    let obj = load_scene(&device, data.join("quad.obj")).unwrap();
    assert_eq!(obj.scene.info().unwrap().triangle_count, 2);
}

// --- threads -------------------------------------------------------------------------------

#[test]
fn renders_into_different_framebuffers_run_concurrently() {
    let device = device();
    let lp = lit_plane(&device);
    let want = lambert(0.8, 100.0, EYE);
    std::thread::scope(|s| {
        for _ in 0..3 {
            let (scene, camera, device) = (&lp.scene, &lp.camera, &device);
            s.spawn(move || {
                let mut fb = Framebuffer::new(device, SIZE, SIZE, Aovs::NONE).unwrap();
                render(scene, camera, &mut fb, &RenderSettings::default(), None).unwrap();
                assert!(within(centre(&fb), want, 1e-3));
            });
        }
    });
}

#[test]
fn adaptive_anti_aliasing_refines_edges() {
    // A small square on a black background: its edges need more than the corners.
    let device = device();
    let geometry = square(&device, 1.0, 0.0);
    let instance = Instance::new(&device, &geometry).unwrap();
    let mut scene = Scene::new(&device).unwrap();
    scene.attach(&instance).unwrap();
    let light = Light::new(&device, &LightDesc::omni([0.0, 0.0, EYE as f32], INTENSITY)).unwrap();
    scene.attach_light(&light).unwrap();
    scene.commit().unwrap();
    let camera = Camera::new(&device, &CameraDesc::default()).unwrap();
    assert_eq!(RenderSettings::default().aa_mode, AaMode::Uniform);
    assert_eq!(
        [AaMode::Uniform, AaMode::Off, AaMode::Adaptive, AaMode::AdaptiveHigh].map(AaMode::to_raw),
        [0, 1, 2, 3]
    );
    assert_eq!(AaMode::from_raw(3), AaMode::AdaptiveHigh);
    assert_eq!(AaMode::from_raw(77), AaMode::Unknown(77));
    let mut fb = Framebuffer::new(&device, 32, 32, Aovs::NONE).unwrap();
    for mode in [AaMode::Adaptive, AaMode::AdaptiveHigh] {
        let stats = render(&scene, &camera, &mut fb, &RenderSettings::default().aa_mode(mode), None).unwrap();
        assert!(stats.visibility_rays > 0 && stats.refined_pixels > 0, "{mode:?}: {stats:?}");
        assert!(stats.refined_pixels < 32 * 32, "{mode:?}: {stats:?}");
    }
    let uniform = render(&scene, &camera, &mut fb, &RenderSettings::default(), None).unwrap();
    assert_eq!((uniform.visibility_rays, uniform.refined_pixels), (0, 0));
    let off = render(&scene, &camera, &mut fb, &RenderSettings::default().aa_mode(AaMode::Off).samples_per_pixel(4), None)
        .unwrap();
    assert_eq!(off.primary_rays, 32 * 32);
    let e = render(&scene, &camera, &mut fb, &RenderSettings::default().aa_mode(AaMode::Unknown(99)), None).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("aa_mode"), "{}", e.message());
}
