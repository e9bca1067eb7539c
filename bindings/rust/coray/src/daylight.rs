//! Daylight: the sun and a clear sky for a place and a time (`CorayDaylightDesc`,
//! `coray_daylight_compute`; [`Light::sun`](crate::Light::sun) and
//! [`Scene::set_sky`](crate::Scene::set_sky) use it).

use coray_sys as sys;

use crate::error::{check, Result};

/// Where, when and how the scene is oriented (`CorayDaylightDesc`). [`Default`]
/// gives the defaults of `coray_daylight_desc_init`: 2000-01-01 12:00 UTC at (0, 0),
/// a standard atmosphere, turbidity 3, a black ground, up +Y, north -Z, a 256 x 128
/// sky sampled 64 times.
///
/// Local time = UTC + `timezone_hours` (no daylight-saving lookup); latitude north
/// positive, longitude east positive, degrees. The library checks the ranges
/// (year -2000..6000, month 1..12, day 1..days of the month, hour 0..24, minute
/// 0..59, second [0, 60), timezone [-18, 18], pressure [0, 5000] mbar (0: no
/// refraction), turbidity 1.7..10, ground albedo [0, 1], north perpendicular to up,
/// sky 8..8192 x 4..4096, 1..4096 samples, the sun's disk [0, 90) degrees, limb
/// darkening [0, 1]) and names a bad field.
///
/// ```
/// let noon = coray::DaylightDesc { latitude: 48.0, month: 6, day: 21, ..Default::default() };
/// let info = coray::daylight_compute(&noon)?;
/// assert!((info.zenith_degrees - 24.6).abs() < 1.0);
/// # Ok::<(), coray::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DaylightDesc {
    pub year: i32,
    pub month: i32,
    pub day: i32,
    /// Local time.
    pub hour: i32,
    pub minute: i32,
    pub second: f64,
    /// Local - UTC.
    pub timezone_hours: f64,
    pub latitude: f64,
    pub longitude: f64,
    /// Above the ellipsoid.
    pub elevation_m: f64,
    /// Annual mean; 0: no refraction.
    pub pressure_mbar: f64,
    /// Annual mean.
    pub temperature_c: f64,
    /// 2 very clear, 3 clear, 6 hazy.
    pub turbidity: f64,
    /// The ground below the horizon in the sky.
    pub ground_albedo: f64,
    /// The scene's up.
    pub up: [f32; 3],
    /// Geographic north in the scene, perpendicular to `up`.
    pub north: [f32; 3],
    /// The baked sky panorama.
    pub sky_width: u32,
    pub sky_height: u32,
    /// Environment importance samples.
    pub sky_samples: u32,
    /// The sun light's disk, degrees in [0, 90): default 0.26645, the sun's mean
    /// apparent radius (soft shadows); 0: a parallel light of one direction.
    pub sun_angular_radius_degrees: f64,
    /// The sun's limb darkening, [0, 1] (u of the linear law); default 0, 0.6 is the
    /// sun in the visible.
    pub sun_limb_darkening: f64,
}

impl Default for DaylightDesc {
    fn default() -> DaylightDesc {
        let mut d = sys::CorayDaylightDesc::default();
        // SAFETY: a valid, writable desc.
        unsafe { sys::coray_daylight_desc_init(&mut d) };
        DaylightDesc::from_raw(&d)
    }
}

impl DaylightDesc {
    /// The C struct.
    pub fn to_raw(&self) -> sys::CorayDaylightDesc {
        let mut d = sys::CorayDaylightDesc::default();
        // SAFETY: a valid, writable desc.
        unsafe { sys::coray_daylight_desc_init(&mut d) };
        d.year = self.year;
        d.month = self.month;
        d.day = self.day;
        d.hour = self.hour;
        d.minute = self.minute;
        d.second = self.second;
        d.timezone_hours = self.timezone_hours;
        d.latitude = self.latitude;
        d.longitude = self.longitude;
        d.elevation_m = self.elevation_m;
        d.pressure_mbar = self.pressure_mbar;
        d.temperature_c = self.temperature_c;
        d.turbidity = self.turbidity;
        d.ground_albedo = self.ground_albedo;
        d.up = self.up;
        d.north = self.north;
        d.sky_width = self.sky_width;
        d.sky_height = self.sky_height;
        d.sky_samples = self.sky_samples;
        d.sun_angular_radius_degrees = self.sun_angular_radius_degrees;
        d.sun_limb_darkening = self.sun_limb_darkening;
        d
    }

    fn from_raw(d: &sys::CorayDaylightDesc) -> DaylightDesc {
        DaylightDesc {
            year: d.year,
            month: d.month,
            day: d.day,
            hour: d.hour,
            minute: d.minute,
            second: d.second,
            timezone_hours: d.timezone_hours,
            latitude: d.latitude,
            longitude: d.longitude,
            elevation_m: d.elevation_m,
            pressure_mbar: d.pressure_mbar,
            temperature_c: d.temperature_c,
            turbidity: d.turbidity,
            ground_albedo: d.ground_albedo,
            up: d.up,
            north: d.north,
            sky_width: d.sky_width,
            sky_height: d.sky_height,
            sky_samples: d.sky_samples,
            sun_angular_radius_degrees: d.sun_angular_radius_degrees,
            sun_limb_darkening: d.sun_limb_darkening,
        }
    }
}

/// What a [`DaylightDesc`] gives (`CorayDaylightInfo`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DaylightInfo {
    /// Topocentric, refracted.
    pub zenith_degrees: f64,
    /// From north, eastward.
    pub azimuth_degrees: f64,
    /// Unit, scene axes.
    pub to_sun: [f32; 3],
    /// On a surface facing the sun; 0 at night.
    pub sun_illuminance_lux: f64,
    /// The sky's illuminance on a horizontal surface.
    pub sky_horizontal_lux: f64,
}

/// The sun position and illuminances of `desc`, no scene involved
/// (`coray_daylight_compute`; the sky is baked to integrate `sky_horizontal_lux`).
/// Thread-safe. Errors: [`Status::InvalidArgument`](crate::Status::InvalidArgument)
/// naming the bad field ("desc->month = 13 ...", "north = (0, 1, 0) is not
/// perpendicular to up = (0, 1, 0)").
pub fn daylight_compute(desc: &DaylightDesc) -> Result<DaylightInfo> {
    let raw_desc = desc.to_raw();
    let mut info = sys::CorayDaylightInfo {
        struct_size: std::mem::size_of::<sys::CorayDaylightInfo>() as u32,
        ..Default::default()
    };
    // SAFETY: a valid desc, a valid out struct with struct_size set.
    check(unsafe { sys::coray_daylight_compute(&raw_desc, &mut info) })?;
    Ok(DaylightInfo {
        zenith_degrees: info.zenith_degrees,
        azimuth_degrees: info.azimuth_degrees,
        to_sun: info.to_sun,
        sun_illuminance_lux: info.sun_illuminance_lux,
        sky_horizontal_lux: info.sky_horizontal_lux,
    })
}
