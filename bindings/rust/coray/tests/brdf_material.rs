//! Tabulated-BRDF materials through the safe API: `Material::from_brdf` and
//! `Material::from_brdf_data` (coray text and binary tables, a Mitsuba .pbsdf), their
//! errors (`Status::Io`, `Status::Parse`, `Status::InvalidArgument`), `set` keeping the
//! table, the texture refusal, and rendered pixels against the table.

use std::path::{Path, PathBuf};

use coray::*;

/// 1 / pi: the table value of a white Lambertian surface.
const INV_PI: f32 = std::f32::consts::FRAC_1_PI;

/// An isotropic table on a 3 x 2 x 2 grid in the text form: `rgb(i)` gives node i's
/// value (C order: theta_in slowest, phi_diff fastest).
fn text_table(name: &str, rgb: impl Fn(usize) -> [f32; 3]) -> String {
    let mut t = format!(
        "coray_brdf_text 1\n# a test table\nkind isotropic\nname {name}\naxis theta_in 3\n0 0.5 1.5707964\n\
         axis theta_out 2\n0 1.5707964\naxis phi_diff 2\n0 3.1415927\ndata\n"
    );
    for i in 0..12 {
        let [r, g, b] = rgb(i);
        t += &format!("{r:?} {g:?} {b:?}\n");
    }
    t + "end\n"
}

/// A grey Lambertian table of albedo `rho` (f = rho / pi everywhere).
fn lambert_table(rho: f32) -> String {
    text_table("lambert", |_| [rho * INV_PI; 3])
}

/// The same kind of table in the binary form (docs/brdf_format.md: magic, version,
/// kind, axis count, sizes, name, axes, rgb; little-endian).
fn binary_table(rgb: [f32; 3]) -> Vec<u8> {
    let mut b = b"\x89CBRDF\r\n".to_vec();
    for v in [1u32, 1, 3, 3, 2, 2] {
        b.extend(v.to_le_bytes());
    }
    let name = b"binary lambert";
    b.extend((name.len() as u32).to_le_bytes());
    b.extend(name);
    for v in [0.0f32, 0.5, 1.5707964, 0.0, 1.5707964, 0.0, 3.1415927] {
        b.extend(v.to_le_bytes());
    }
    for _ in 0..12 {
        for v in rgb {
            b.extend(v.to_le_bytes());
        }
    }
    b
}

fn device() -> Device {
    Device::with_defaults().unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("coray-rust-brdf-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A file of the repository's test data (tests/data/brdf, see tests/data/SOURCES.md).
fn data_brdf(file: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../tests/data/brdf").join(file);
    assert!(path.is_file(), "test data file {} is missing from the repository", path.display());
    path
}

fn expect_error<T>(r: Result<T>, status: Status, words: &str) {
    let err = r.err().unwrap_or_else(|| panic!("succeeded, expected {status}: {words}"));
    assert_eq!(err.status(), status, "{}", err.message());
    assert!(err.message().contains(words), "'{}' lacks '{words}'", err.message());
}

#[test]
fn tabulated_type_and_defaults() {
    assert_eq!(MaterialType::from_raw(3), MaterialType::Tabulated);
    assert_eq!(MaterialType::Tabulated.to_raw(), coray::sys::CORAY_MATERIAL_TABULATED);
    let d = MaterialDesc::tabulated();
    assert_eq!(d, MaterialDesc { kind: MaterialType::Tabulated, ..MaterialDesc::default() });
    assert_eq!(MaterialDesc::phong().kind(MaterialType::Tabulated), d);
}

#[test]
fn from_brdf_data_text_and_binary_with_and_without_a_desc() {
    let device = device();
    let m = Material::from_brdf_data(&device, lambert_table(0.5).as_bytes(), Some("lambert.txt"), None).unwrap();
    assert_eq!(m.get().unwrap(), MaterialDesc::tabulated());
    let desc = MaterialDesc::tabulated().emission([0.25, 0.5, 1.0]).opacity(0.75);
    let m = Material::from_brdf_data(&device, &binary_table([0.1, 0.2, 0.3]), None, Some(&desc)).unwrap();
    assert_eq!(m.get().unwrap(), desc);
    // A clone is the same material.
    assert_eq!(m.clone().get().unwrap(), desc);
}

#[test]
fn from_brdf_reads_coray_files_and_a_pbsdf() {
    let device = device();
    let dir = temp_dir("files");
    let text = dir.join("lambert.txt");
    std::fs::write(&text, lambert_table(0.8)).unwrap();
    let binary = dir.join("lambert.cbrdf");
    std::fs::write(&binary, binary_table([0.2; 3])).unwrap();
    let desc = MaterialDesc::tabulated().emission([3.0; 3]);
    for made in [
        Material::from_brdf(&device, &text, None),
        Material::from_brdf(&device, text.to_str().unwrap(), None),
        Material::from_brdf(&device, &binary, Some(&desc)),
        Material::from_brdf(&device, data_brdf("pbsdf/spectralon_lowres.pbsdf"), None),
    ] {
        assert_eq!(made.unwrap().get().unwrap().kind, MaterialType::Tabulated);
    }
    assert_eq!(Material::from_brdf(&device, &binary, Some(&desc)).unwrap().get().unwrap(), desc);
    // The file's name stands in parse messages.
    let cut = dir.join("cut.cbrdf");
    let bytes = binary_table([0.2; 3]);
    std::fs::write(&cut, &bytes[..bytes.len() - 5]).unwrap();
    expect_error(Material::from_brdf(&device, &cut, None), Status::Parse, "cut.cbrdf");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn io_parse_and_argument_errors() {
    let device = device();
    expect_error(Material::from_brdf(&device, "no/such/table.cbrdf", None), Status::Io, "no/such/table.cbrdf");
    let table = lambert_table(0.5);
    let truncated = &table.as_bytes()[..table.len() - 4];
    expect_error(Material::from_brdf_data(&device, truncated, Some("cut.txt"), None), Status::Parse, "cut.txt:");
    expect_error(
        Material::from_brdf_data(&device, b"hello", None, None),
        Status::Parse,
        "brdf data: not a coray BRDF table",
    );
    expect_error(Material::from_brdf_data(&device, b"", Some("empty.txt"), None), Status::Parse, "empty.txt");
    let decreasing = table.replace("0 0.5 1.5707964", "0 0.5 0.4");
    expect_error(
        Material::from_brdf_data(&device, decreasing.as_bytes(), Some("d.txt"), None),
        Status::Parse,
        "d.txt:",
    );
    // Albedo pi * 0.5 > 1 + 1e-3: refused with the incident angle named.
    let hot = text_table("hot", |_| [0.1, 0.5, 0.1]);
    expect_error(
        Material::from_brdf_data(&device, hot.as_bytes(), Some("hot.txt"), None),
        Status::Parse,
        "hot.txt: the table reflects more energy than it receives: directional albedo 1.5708 (channel g) at theta_in",
    );
    // Descriptors: another type, a bad field, a texture, named by the library.
    let cases = [
        (MaterialDesc::phong(), "desc->type = 0: a BRDF table makes a tabulated material (type 3)"),
        (MaterialDesc::mirror([0.9; 3]), "desc->type = 1"),
        (MaterialDesc::tabulated().opacity(2.0), "opacity = 2"),
        (MaterialDesc::tabulated().emission([-1.0, 0.0, 0.0]), "emission[0] = -1"),
    ];
    for (desc, words) in cases {
        expect_error(
            Material::from_brdf_data(&device, table.as_bytes(), None, Some(&desc)),
            Status::InvalidArgument,
            words,
        );
    }
    let texture = Texture::from_rgba(&device, 1, 1, &[[1.0; 4]]).unwrap();
    let textured = MaterialDesc::tabulated().diffuse_texture(Some(&texture));
    expect_error(
        Material::from_brdf_data(&device, table.as_bytes(), None, Some(&textured)),
        Status::InvalidArgument,
        "a tabulated material takes no texture",
    );
    // Strings with a NUL byte cannot reach C.
    expect_error(
        Material::from_brdf_data(&device, table.as_bytes(), Some("a\0b"), None),
        Status::InvalidArgument,
        "NUL",
    );
    expect_error(Material::from_brdf(&device, "a\0.cbrdf", None), Status::InvalidArgument, "NUL");
    // No tabulated material without a table.
    expect_error(Material::new(&device, &MaterialDesc::tabulated()), Status::InvalidArgument, "needs its BRDF table");
}

#[test]
fn set_keeps_the_table_and_refuses_a_texture() {
    let device = device();
    let mut m = Material::from_brdf_data(&device, lambert_table(0.5).as_bytes(), None, None).unwrap();
    let changed = MaterialDesc::tabulated().emission([1.0, 2.0, 3.0]).opacity(0.5);
    m.set(&changed).unwrap();
    assert_eq!(m.get().unwrap(), changed);
    // Another type and back: the table stays.
    m.set(&MaterialDesc::phong().diffuse([0.3; 3])).unwrap();
    assert_eq!(m.get().unwrap().kind, MaterialType::Phong);
    m.set(&MaterialDesc::tabulated()).unwrap();
    assert_eq!(m.get().unwrap(), MaterialDesc::tabulated());
    // A texture does not apply to a table: refused, nothing changes.
    let texture = Texture::from_rgba(&device, 1, 1, &[[0.5; 4]]).unwrap();
    expect_error(
        m.set(&MaterialDesc::tabulated().diffuse_texture(Some(&texture))),
        Status::InvalidArgument,
        "a tabulated material takes no texture",
    );
    assert_eq!(m.get().unwrap(), MaterialDesc::tabulated());
    // ... while the same material as Phong may take one.
    m.set(&MaterialDesc::phong().diffuse_texture(Some(&texture))).unwrap();
    assert_eq!(m.get().unwrap().diffuse_texture.as_ref().map(Texture::as_raw), Some(texture.as_raw()));
    // A material made without a table cannot become tabulated.
    let mut plain = Material::new(&device, &MaterialDesc::phong()).unwrap();
    expect_error(
        plain.set(&MaterialDesc::tabulated()),
        Status::InvalidArgument,
        "a tabulated material needs its BRDF table",
    );
    assert_eq!(plain.get().unwrap(), MaterialDesc::phong());
}

/// A 20 x 20 plane at z = 0 (u along +x) under an omni light of 100 cd at the default
/// camera (0, 0, 5), rendered 33 x 33 with `material`.
fn render_plane(device: &Device, material: &Material) -> Framebuffer {
    let mut g = Geometry::new(device).unwrap();
    g.set_vertices(&[[-10.0, -10.0, 0.0], [10.0, -10.0, 0.0], [10.0, 10.0, 0.0], [-10.0, 10.0, 0.0]]).unwrap();
    g.set_indices(&[[0, 1, 2], [0, 2, 3]]).unwrap();
    g.set_texcoords(&[[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]).unwrap();
    g.set_material(Some(material)).unwrap();
    g.commit().unwrap();
    let instance = Instance::new(device, &g).unwrap();
    let mut scene = Scene::new(device).unwrap();
    scene.attach(&instance).unwrap();
    let light = Light::new(device, &LightDesc::omni([0.0, 0.0, 5.0], 100.0)).unwrap();
    scene.attach_light(&light).unwrap();
    scene.commit().unwrap();
    let camera = Camera::new(device, &CameraDesc::default()).unwrap();
    let mut fb = Framebuffer::new(device, 33, 33, Aovs::NONE).unwrap();
    render(&scene, &camera, &mut fb, &RenderSettings::default(), None).unwrap();
    fb
}

#[test]
fn a_lambert_table_renders_as_phong_and_a_table_keeps_its_colour() {
    let device = device();
    let table = Material::from_brdf_data(&device, lambert_table(0.5).as_bytes(), None, None).unwrap();
    let phong = Material::new(&device, &MaterialDesc::phong().diffuse([0.5; 3])).unwrap();
    let (a, b) = (render_plane(&device, &table), render_plane(&device, &phong));
    for (y, x) in [(16, 16), (0, 0), (5, 27), (32, 16)] {
        let (ta, pb) = (a.rgba().unwrap().get(x, y), b.rgba().unwrap().get(x, y));
        for c in 0..3 {
            assert!((ta[c] - pb[c]).abs() <= 1e-5 * pb[c] + 1e-7, "pixel ({x}, {y}): {ta:?} vs {pb:?}");
        }
    }
    // The centre pixel sees wi = wo = the normal: the nodes at theta_in = theta_out = 0
    // (0 .. 1), whatever phi_diff, times E = 100 / 25 lux.
    let coloured = text_table("coloured", |i| if i < 2 { [0.2, 0.1, 0.05] } else { [0.01; 3] });
    let m = Material::from_brdf_data(&device, coloured.as_bytes(), None, None).unwrap();
    let centre = render_plane(&device, &m).rgba().unwrap().get(16, 16);
    for (got, f) in centre.iter().zip([0.2f64, 0.1, 0.05]) {
        let want = f * 100.0 / 25.0;
        assert!((f64::from(*got) - want).abs() <= 1e-5 * want, "centre {centre:?}, want {want} in a channel");
    }
}
