//! Daylight: the NREL SPA test vector through `daylight_compute`, the sun light, the
//! sky on a horizontal sensor, night, and argument errors.

use coray::*;

/// NREL SPA's test vector: 2003-10-17 12:30:30 at UTC-7, Golden, Colorado.
fn golden() -> DaylightDesc {
    DaylightDesc {
        year: 2003,
        month: 10,
        day: 17,
        hour: 12,
        minute: 30,
        second: 30.0,
        timezone_hours: -7.0,
        latitude: 39.742476,
        longitude: -105.1786,
        elevation_m: 1830.14,
        pressure_mbar: 820.0,
        temperature_c: 11.0,
        ..Default::default()
    }
}

#[test]
fn defaults_are_the_c_defaults() {
    let d = DaylightDesc::default();
    assert_eq!((d.year, d.month, d.day, d.hour, d.minute, d.second), (2000, 1, 1, 12, 0, 0.0));
    assert_eq!((d.timezone_hours, d.latitude, d.longitude, d.turbidity, d.ground_albedo), (0.0, 0.0, 0.0, 3.0, 0.0));
    assert_eq!((d.up, d.north), ([0.0, 1.0, 0.0], [0.0, 0.0, -1.0]));
    assert_eq!((d.sky_width, d.sky_height, d.sky_samples), (256, 128, 64));
}

#[test]
fn the_spa_test_vector() {
    let info = daylight_compute(&golden()).unwrap();
    assert!((info.zenith_degrees - 50.111622).abs() < 1e-3, "{info:?}");
    assert!((info.azimuth_degrees - 194.340241).abs() < 1e-3, "{info:?}");
    let (z, a) = (info.zenith_degrees.to_radians(), info.azimuth_degrees.to_radians());
    let want = [z.sin() * a.sin(), z.cos(), -z.sin() * a.cos()]; // Y up, north -Z
    for k in 0..3 {
        assert!((f64::from(info.to_sun[k]) - want[k]).abs() < 1e-5, "{info:?}");
    }
    assert!(info.sun_illuminance_lux > 60000.0 && info.sun_illuminance_lux < 120000.0);
    assert!(info.sky_horizontal_lux > 3000.0 && info.sky_horizontal_lux < 30000.0);
}

#[test]
fn the_sun_light_and_the_sky() {
    let device = Device::with_defaults().unwrap();
    let d = DaylightDesc { sky_samples: 2048, ..golden() };
    let info = daylight_compute(&d).unwrap();
    let sun = Light::sun(&device, &d).unwrap();
    let ld = sun.get().unwrap();
    assert_eq!(ld.kind, LightType::Parallel);
    assert!((f64::from(ld.intensity) - info.sun_illuminance_lux).abs() <= 1e-3 * f64::from(ld.intensity));
    for k in 0..3 {
        assert!((ld.direction[k] + info.to_sun[k]).abs() < 1e-6);
    }
    let mut scene = Scene::new(&device).unwrap();
    scene.set_sky(&d).unwrap();
    scene.commit().unwrap();
    let sky = f64::from(scene.illuminance(&[[0.0; 3]], &[[0.0, 1.0, 0.0]], 0).unwrap()[0]);
    assert!((sky - info.sky_horizontal_lux).abs() <= 0.03 * info.sky_horizontal_lux, "{sky} vs {info:?}");
    scene.attach_light(&sun).unwrap();
    scene.commit().unwrap();
    let both = f64::from(scene.illuminance(&[[0.0; 3]], &[[0.0, 1.0, 0.0]], 0).unwrap()[0]);
    let want = info.sun_illuminance_lux * info.zenith_degrees.to_radians().cos() + sky;
    assert!((both - want).abs() < 1e-3 * want, "{both} vs {want}");
}

#[test]
fn night() {
    let device = Device::with_defaults().unwrap();
    let night = DaylightDesc { hour: 2, ..golden() };
    assert_eq!(daylight_compute(&night).unwrap().sun_illuminance_lux, 0.0);
    assert_eq!(Light::sun(&device, &night).unwrap().get().unwrap().intensity, 0.0);
    let mut scene = Scene::new(&device).unwrap();
    scene.set_sky(&night).unwrap();
    scene.commit().unwrap();
    assert_eq!(scene.illuminance(&[[0.0; 3]], &[[0.0, 1.0, 0.0]], 0).unwrap()[0], 0.0);
}

#[test]
fn errors() {
    let e = daylight_compute(&DaylightDesc { month: 13, ..golden() }).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("month = 13"), "{}", e.message());
    let bad_north = DaylightDesc { north: [0.0, 1.0, 0.0], ..golden() };
    let e = daylight_compute(&bad_north).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("not perpendicular"), "{}", e.message());
    let device = Device::with_defaults().unwrap();
    let e = Light::sun(&device, &DaylightDesc { month: 13, ..golden() }).unwrap_err();
    assert!(e.message().contains("month = 13"), "{}", e.message());
    let mut scene = Scene::new(&device).unwrap();
    let e = scene.set_sky(&bad_north).unwrap_err();
    assert!(e.message().contains("not perpendicular"), "{}", e.message());
}

#[test]
fn the_sun_disk() {
    // The sun's mean apparent radius by default; 0 and limb darkening on request.
    let d = DaylightDesc::default();
    assert!((d.sun_angular_radius_degrees - 0.26645).abs() < 1e-4 && d.sun_limb_darkening == 0.0);
    let device = Device::with_defaults().unwrap();
    let sun = Light::sun(&device, &golden()).unwrap().get().unwrap();
    assert!((f64::from(sun.angular_radius) - 0.26645_f64.to_radians()).abs() < 1e-7);
    assert_eq!(sun.samples, 16);
    let point = DaylightDesc { sun_angular_radius_degrees: 0.0, sun_limb_darkening: 0.6, ..golden() };
    let p = Light::sun(&device, &point).unwrap().get().unwrap();
    assert_eq!((p.angular_radius, p.limb_darkening), (0.0, 0.6));
    // A parallel light with a disk, unoccluded: E = I cos(theta).
    let desc = LightDesc::parallel([0.0, 0.0, -1.0], 1000.0).angular_radius(0.05).limb_darkening(0.6).samples(256);
    let light = Light::new(&device, &desc).unwrap();
    assert_eq!(light.get().unwrap(), desc);
    let mut scene = Scene::new(&device).unwrap();
    scene.attach_light(&light).unwrap();
    scene.commit().unwrap();
    let lux = scene.illuminance(&[[0.0; 3]], &[[0.0, 0.6, 0.8]], 0).unwrap()[0];
    assert!((lux - 800.0).abs() < 1.0, "{lux}");
    // Errors name the value.
    let e = Light::new(&device, &desc.angular_radius(-0.1)).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("angular_radius = -0.1 rad"), "{}", e.message());
    let e = Light::new(&device, &desc.angular_radius(f32::NAN)).unwrap_err();
    assert!(e.message().contains("angular_radius = nan"), "{}", e.message());
    let e = Light::new(&device, &desc.angular_radius(std::f32::consts::FRAC_PI_2)).unwrap_err();
    assert!(e.message().contains("is outside [0, pi/2)"), "{}", e.message());
    let e = Light::new(&device, &desc.limb_darkening(1.5)).unwrap_err();
    assert!(e.message().contains("limb_darkening = 1.5 is outside [0, 1]"), "{}", e.message());
    let e = Light::sun(&device, &DaylightDesc { sun_angular_radius_degrees: 90.0, ..golden() }).unwrap_err();
    assert!(e.message().contains("sun_angular_radius_degrees = 90 is outside [0, 90)"), "{}", e.message());
}
