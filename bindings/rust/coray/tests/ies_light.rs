//! Goniometric (IES) lights through the safe API: `Light::from_ies` and
//! `Light::from_ies_data`, their errors (`Status::Io`, `Status::Parse`,
//! `Status::InvalidArgument`), `set` keeping the photometry, `flux` of every type, the
//! committed scene's illuminance against I cos / r^2, the lamp tilt and `up`.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use coray::{Device, Light, LightDesc, LightType, Scene, Status};

/// 100 cd below the horizon, 0 above: an axial 0-90 web (100 at 0, 80 at 45, 0 at 90
/// degrees), 1000 lm lamp.
const DOWNLIGHT: &str = "IESNA:LM-63-2002\n[TEST] downlight\n[MANUFAC] coray tests\nTILT=NONE\n\
                         1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 80 0\n";

/// 100 cd over the lower hemisphere with a lamp-tilt table: factor 1 in the
/// photometric position, 0.8 tilted by 45 degrees, 0.5 by 90.
const TILTED: &str = "IESNA:LM-63-2002\n[TEST] tilt\nTILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.8 0.5\n\
                      1 1000 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n100 100\n";

/// 2 pi * the integral of a linear I(theta) sin(theta) over one cell (radians).
fn cell_flux(t0: f64, t1: f64, i0: f64, i1: f64) -> f64 {
    let b = (i1 - i0) / (t1 - t0);
    let a = i0 - b * t0;
    let f = |t: f64| -a * t.cos() + b * (t.sin() - t * t.cos());
    2.0 * PI * (f(t1) - f(t0))
}

fn downlight_flux() -> f64 {
    cell_flux(0.0, PI / 4.0, 100.0, 80.0) + cell_flux(PI / 4.0, PI / 2.0, 80.0, 0.0)
}

fn downlight_candela(theta_deg: f64) -> f64 {
    if theta_deg <= 45.0 {
        100.0 - 20.0 * theta_deg / 45.0
    } else if theta_deg <= 90.0 {
        80.0 - 80.0 * (theta_deg - 45.0) / 45.0
    } else {
        0.0
    }
}

fn close(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

fn device() -> Device {
    Device::with_defaults().unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("coray-rust-ies-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A file of the repository's test data (tests/data/ies, see tests/data/SOURCES.md).
fn data_ies(file: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../tests/data/ies").join(file);
    assert!(path.is_file(), "test data file {} is missing from the repository", path.display());
    path
}

#[test]
fn goniometric_defaults() {
    let d = LightDesc::new(LightType::Goniometric);
    assert_eq!((d.kind, d.intensity, d.direction), (LightType::Goniometric, 1.0, [0.0, -1.0, 0.0]));
    assert_eq!((d.edge_u, d.up), ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]));
    assert_eq!(LightDesc::default().up, [0.0, 1.0, 0.0]);
    assert_eq!(LightType::from_raw(7), LightType::Goniometric);
    assert_eq!(LightType::Goniometric.to_raw(), coray::sys::CORAY_LIGHT_GONIOMETRIC);
    let aimed = LightDesc::goniometric([1.0, 2.0, 3.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]).up([0.0, 0.0, 1.0]);
    assert_eq!((aimed.position, aimed.direction), ([1.0, 2.0, 3.0], [0.0, 0.0, -1.0]));
    assert_eq!((aimed.edge_u, aimed.up), ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]));
}

#[test]
fn from_ies_data_with_and_without_a_desc() {
    let device = device();
    let light = Light::from_ies_data(&device, DOWNLIGHT.as_bytes(), Some("downlight.ies"), None).unwrap();
    assert_eq!(light.get().unwrap(), LightDesc::new(LightType::Goniometric));
    assert!(close(light.flux().unwrap(), downlight_flux(), 1e-9));
    let desc =
        LightDesc::goniometric([0.0, 3.0, 0.0], [0.0, -1.0, 0.2], [0.0, 0.0, 1.0]).intensity(2.5).up([0.0, 0.0, 1.0]);
    let placed = Light::from_ies_data(&device, DOWNLIGHT.as_bytes(), None, Some(&desc)).unwrap();
    assert_eq!(placed.get().unwrap(), desc);
    assert!(close(placed.flux().unwrap(), 2.5 * downlight_flux(), 1e-7));
}

#[test]
fn from_ies_reads_files_and_tilt_files() {
    let device = device();
    let dir = temp_dir("files");
    let path = dir.join("downlight.ies");
    std::fs::write(&path, DOWNLIGHT).unwrap();
    let desc = LightDesc::new(LightType::Goniometric).intensity(2.0);
    for light in [
        Light::from_ies(&device, &path, Some(&desc)).unwrap(),
        Light::from_ies(&device, path.to_str().unwrap(), Some(&desc)).unwrap(),
    ] {
        assert_eq!(light.get().unwrap().kind, LightType::Goniometric);
        assert!(close(light.flux().unwrap(), 2.0 * downlight_flux(), 1e-9));
    }
    // TILT=<file>: read beside the IES file, refused from memory.
    std::fs::write(dir.join("lamp.tlt"), "1\n3\n0 45 90\n1.0 0.8 0.5\n").unwrap();
    let with_tilt = DOWNLIGHT.replace("TILT=NONE", "TILT=lamp.tlt");
    std::fs::write(dir.join("tilted.ies"), &with_tilt).unwrap();
    // Aimed sideways (+x) with the world's up +y: tilted 90 degrees, factor 0.5.
    let sideways = LightDesc::goniometric([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    let light = Light::from_ies(&device, dir.join("tilted.ies"), Some(&sideways)).unwrap();
    assert!(close(light.flux().unwrap(), 0.5 * downlight_flux(), 1e-6));
    let err = Light::from_ies_data(&device, with_tilt.as_bytes(), Some("t.ies"), None).unwrap_err();
    assert_eq!(err.status(), Status::Parse);
    assert!(err.message().contains("t.ies:4: TILT=lamp.tlt"), "{}", err.message());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_shared_roadway_file() {
    let device = device();
    let mut light = Light::from_ies(&device, data_ies("roadway_lm63-1995_os8988_60w.ies"), None).unwrap();
    assert!(close(light.flux().unwrap(), 9155.4, 0.002)); // SOURCES.md: stated 9155.7 lm
    light.set(&light.get().unwrap().intensity(2.0)).unwrap();
    assert!(close(light.flux().unwrap(), 2.0 * 9155.4, 0.002));
}

#[test]
fn io_parse_and_argument_errors() {
    let device = device();
    let err = Light::from_ies(&device, "no/such/luminaire.ies", None).unwrap_err();
    assert_eq!(err.status(), Status::Io);
    assert!(err.message().contains("no/such/luminaire.ies"), "{}", err.message());
    let type_a = DOWNLIGHT.replace("1 1000 1 3 1 1 2", "1 1000 1 3 1 3 2");
    let err = Light::from_ies_data(&device, type_a.as_bytes(), Some("type_a.ies"), None).unwrap_err();
    assert_eq!(err.status(), Status::Parse);
    let message = err.message();
    assert!(message.contains("type_a.ies:") && message.contains("photometric type 3"), "{message}");
    let truncated = &DOWNLIGHT.as_bytes()[..DOWNLIGHT.len() - 8];
    let err = Light::from_ies_data(&device, truncated, None, None).unwrap_err();
    assert_eq!(err.status(), Status::Parse);
    assert!(err.message().contains("ies data:"), "{}", err.message());
    assert_eq!(Light::from_ies_data(&device, b"", Some("empty.ies"), None).unwrap_err().status(), Status::Parse);
    // Descriptors: another type, bad fields, named by the library.
    let cases = [
        (LightDesc::new(LightType::Spot), "desc->type = 1: an IES file makes a goniometric light (type 7)"),
        (LightDesc::new(LightType::Goniometric).intensity(-2.0), "intensity = -2"),
        (
            LightDesc { edge_u: [0.0, 3.0, 0.0], ..LightDesc::new(LightType::Goniometric) },
            "edge_u = (0, 3, 0) is parallel to direction = (0, -1, 0)",
        ),
        (LightDesc::new(LightType::Goniometric).up([0.0; 3]), "up = (0, 0, 0) must be non-zero"),
    ];
    for (desc, words) in cases {
        let err = Light::from_ies_data(&device, DOWNLIGHT.as_bytes(), None, Some(&desc)).unwrap_err();
        assert_eq!(err.status(), Status::InvalidArgument);
        assert!(err.message().contains(words), "{} lacks {words}", err.message());
    }
    // Strings with a NUL byte cannot reach C.
    let err = Light::from_ies_data(&device, DOWNLIGHT.as_bytes(), Some("a\0b"), None).unwrap_err();
    assert!(err.status() == Status::InvalidArgument && err.message().contains("NUL"), "{}", err.message());
    let err = Light::from_ies(&device, "a\0.ies", None).unwrap_err();
    assert!(err.status() == Status::InvalidArgument && err.message().contains("NUL"), "{}", err.message());
    // No goniometric light without photometry.
    let err = Light::new(&device, &LightDesc::new(LightType::Goniometric)).unwrap_err();
    assert!(err.message().contains("a goniometric light needs its photometry"), "{}", err.message());
}

#[test]
fn set_keeps_the_photometry() {
    let device = device();
    let mut light = Light::from_ies_data(&device, DOWNLIGHT.as_bytes(), None, None).unwrap();
    let moved = LightDesc::goniometric([1.0, 4.0, 0.0], [1.0, -1.0, 0.0], [1.0, 0.0, 0.0]).intensity(2.0);
    light.set(&moved).unwrap();
    assert_eq!(light.get().unwrap(), moved);
    assert!(close(light.flux().unwrap(), 2.0 * downlight_flux(), 1e-7));
    let err = light.set(&LightDesc { edge_u: [1.0, -1.0, 0.0], ..moved }).unwrap_err();
    assert!(err.message().contains("edge_u = (1, -1, 0) is parallel to direction"), "{}", err.message());
    assert!(light.set(&moved.up([0.0; 3])).unwrap_err().message().contains("up = (0, 0, 0) must be non-zero"));
    assert_eq!(light.get().unwrap(), moved);
    // Another type and back: the web stays.
    light.set(&LightDesc::omni([0.0; 3], 100.0)).unwrap();
    assert!(close(light.flux().unwrap(), 400.0 * PI, 1e-12));
    light.set(&LightDesc::new(LightType::Goniometric)).unwrap();
    assert!(close(light.flux().unwrap(), downlight_flux(), 1e-7));
    // A clone is the same light.
    assert!(close(light.clone().flux().unwrap(), downlight_flux(), 1e-7));
    // A light made without photometry cannot become goniometric.
    let mut omni = Light::new(&device, &LightDesc::omni([0.0; 3], 100.0)).unwrap();
    let err = omni.set(&LightDesc::new(LightType::Goniometric)).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(err.message().contains("needs its photometry"), "{}", err.message());
    assert_eq!(omni.get().unwrap().kind, LightType::Omni);
}

#[test]
fn flux_of_every_type() {
    let device = device();
    let flux = |d: LightDesc| Light::new(&device, &d).unwrap().flux();
    assert!(close(flux(LightDesc::omni([0.0; 3], 100.0)).unwrap(), 4.0 * PI * 100.0, 1e-12));
    let (ci, co) = ((0.2f32 as f64).cos(), (0.6f32 as f64).cos());
    let spot = LightDesc::spot([0.0; 3], [0.0, 0.0, -1.0], 100.0).angles(0.2, 0.6);
    assert!(close(flux(spot).unwrap(), 2.0 * PI * 100.0 * ((1.0 - ci) + (ci - co) / 2.0), 1e-12));
    let directed = LightDesc::directed([0.0; 3], [0.0, 0.0, -1.0], 100.0, 3.0);
    assert!(close(flux(directed).unwrap(), 2.0 * PI * 100.0 / 4.0, 1e-12));
    assert!(close(flux(LightDesc::disk([0.0; 3], [0.0, 0.0, -1.0], 0.5, 100.0)).unwrap(), PI * 100.0, 1e-12));
    let rectangle = LightDesc::rectangle([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 100.0);
    assert!(close(flux(rectangle).unwrap(), PI * 100.0, 1e-12));
    assert!(close(flux(LightDesc::linear([0.0; 3], [1.0, 0.0, 0.0], 100.0)).unwrap(), 4.0 * PI * 100.0, 1e-12));
    let err = flux(LightDesc::parallel([0.0, -1.0, 0.0], 1000.0)).unwrap_err();
    assert_eq!(err.status(), Status::InvalidOperation);
    assert!(err.message().contains("a parallel light has no finite luminous flux"), "{}", err.message());
}

#[test]
fn lamp_tilt_follows_orientation_and_up() {
    let device = device();
    let hemisphere = 2.0 * PI * 100.0;
    let sideways = LightDesc::goniometric([0.0; 3], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let mut light = Light::from_ies_data(&device, TILTED.as_bytes(), Some("tilt.ies"), Some(&sideways)).unwrap();
    assert!(close(light.flux().unwrap(), 0.5 * hemisphere, 1e-6)); // nadir +z, up +y: tilted 90 degrees
    light.set(&sideways.up([0.0, 0.0, -1.0])).unwrap(); // the photometric position
    assert!(close(light.flux().unwrap(), hemisphere, 1e-6));
    light.set(&LightDesc::goniometric([0.0; 3], [1.0, -1.0, 0.0], [0.0, 0.0, 1.0])).unwrap(); // 45 degrees
    assert!(close(light.flux().unwrap(), 0.8 * hemisphere, 1e-5));
}

#[test]
fn illuminance_of_the_committed_light() {
    let device = device();
    let mut scene = Scene::new(&device).unwrap();
    let desc = LightDesc::goniometric([0.0, 2.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]).intensity(1.5);
    let mut light =
        Light::from_ies_data(&device, DOWNLIGHT.as_bytes(), Some("downlight.ies"), Some(&desc)).unwrap();
    scene.attach_light(&light).unwrap();
    scene.commit().unwrap();
    let thetas = [0.0f64, 22.5, 45.0, 60.0, 89.0];
    let points: Vec<[f32; 3]> = thetas.iter().map(|t| [(2.0 * t.to_radians().tan()) as f32, 0.0, 0.0]).collect();
    let normals = vec![[0.0f32, 1.0, 0.0]; thetas.len()];
    let expected = |multiplier: f64, theta: f64| {
        let c = theta.to_radians().cos();
        multiplier * downlight_candela(theta) * c / (2.0 / c).powi(2)
    };
    let lux = scene.illuminance(&points, &normals, 0).unwrap();
    for (got, theta) in lux.iter().zip(thetas) {
        let want = expected(1.5, theta);
        assert!((*got as f64 - want).abs() <= 1e-4 * want + 1e-6, "theta {theta}: {got} lux, want {want}");
    }
    // The scene sees a change at its next commit.
    light.set(&desc.intensity(3.0)).unwrap();
    assert!(close(scene.illuminance(&points, &normals, 0).unwrap()[0] as f64, expected(1.5, 0.0), 1e-4));
    scene.commit().unwrap();
    assert!(close(scene.illuminance(&points, &normals, 0).unwrap()[0] as f64, expected(3.0, 0.0), 1e-4));
    // Aimed up: the floor lies in the dark upper hemisphere.
    light.set(&desc.direction([0.0, 1.0, 0.0])).unwrap();
    scene.commit().unwrap();
    assert!(scene.illuminance(&points, &normals, 0).unwrap().iter().all(|&e| e == 0.0));
}
