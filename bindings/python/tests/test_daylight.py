"""coray.Daylight: the NREL SPA test vector through daylight_compute, the sun light,
the sky on a horizontal sensor, night, and argument errors."""
from __future__ import annotations

import dataclasses
import math

import pytest

import coray


def golden(**fields) -> coray.Daylight:
    """NREL SPA's test vector: 2003-10-17 12:30:30 at UTC-7, Golden, Colorado."""
    return coray.Daylight(year=2003, month=10, day=17, hour=12, minute=30, second=30,
                          timezone_hours=-7, latitude=39.742476, longitude=-105.1786,
                          elevation_m=1830.14, pressure_mbar=820, temperature_c=11).replace(**fields)


def test_the_defaults_are_the_libraries():
    d = coray.Daylight()
    assert (d.year, d.month, d.day, d.hour, d.minute, d.second) == (2000, 1, 1, 12, 0, 0.0)
    assert d.timezone_hours == 0 and d.latitude == 0 and d.longitude == 0
    assert d.turbidity == 3 and d.ground_albedo == 0
    assert d.up == (0.0, 1.0, 0.0) and d.north == (0.0, 0.0, -1.0)
    assert (d.sky_width, d.sky_height, d.sky_samples) == (256, 128, 64)


def test_the_spa_test_vector():
    info = coray.daylight_compute(golden())
    assert isinstance(info, coray.DaylightInfo)
    assert abs(info.zenith_degrees - 50.111622) < 1e-3
    assert abs(info.azimuth_degrees - 194.340241) < 1e-3
    z, a = math.radians(info.zenith_degrees), math.radians(info.azimuth_degrees)
    want = (math.sin(z) * math.sin(a), math.cos(z), -math.sin(z) * math.cos(a))  # Y up, north -Z
    assert all(abs(g - w) < 1e-5 for g, w in zip(info.to_sun, want))
    assert 60000 < info.sun_illuminance_lux < 120000
    assert 3000 < info.sky_horizontal_lux < 30000


def test_the_sun_light_and_the_sky():
    with coray.Device() as device:
        d = golden(sky_samples=2048)
        info = coray.daylight_compute(d)
        sun = coray.Light.sun(device, d)
        assert sun.type == coray.LightType.PARALLEL
        assert abs(sun.intensity - info.sun_illuminance_lux) <= 1e-3 * sun.intensity
        assert all(abs(s + t) < 1e-6 for s, t in zip(sun.direction, info.to_sun))
        scene = coray.Scene(device)
        scene.set_sky(d)
        scene.commit()
        sky = float(scene.illuminance([[0, 0, 0]], [[0, 1, 0]])[0])
        assert abs(sky - info.sky_horizontal_lux) <= 0.03 * info.sky_horizontal_lux
        scene.attach_light(sun)
        scene.commit()
        both = float(scene.illuminance([[0, 0, 0]], [[0, 1, 0]])[0])
        want = info.sun_illuminance_lux * math.cos(math.radians(info.zenith_degrees)) + sky
        assert abs(both - want) < 1e-3 * want


def test_night():
    with coray.Device() as device:
        night = golden(hour=2)
        assert coray.daylight_compute(night).sun_illuminance_lux == 0
        assert coray.Light.sun(device, night).intensity == 0
        scene = coray.Scene(device)
        scene.set_sky(night)
        scene.commit()
        assert float(scene.illuminance([[0, 0, 0]], [[0, 1, 0]])[0]) == 0


def test_errors():
    with pytest.raises(coray.InvalidArgument, match="month = 13"):
        coray.daylight_compute(golden(month=13))
    with pytest.raises(coray.InvalidArgument, match="not perpendicular"):
        coray.daylight_compute(golden(north=(0, 1, 0)))
    with pytest.raises(coray.InvalidArgument):
        coray.daylight_compute("noon")
    with pytest.raises(coray.InvalidArgument, match="year"):
        coray.daylight_compute(golden().replace(year=2003.5))
    with coray.Device() as device:
        with pytest.raises(coray.InvalidArgument, match="month = 13"):
            coray.Light.sun(device, golden(month=13))
        with pytest.raises(coray.InvalidArgument, match="not perpendicular"):
            coray.Scene(device).set_sky(golden(north=(0, 1, 0)))
    assert dataclasses.replace(golden(), month=11).month == 11


def test_the_sun_disk():
    """The sun's disk: its mean apparent radius by default, 0 on request, limb
    darkening, a parallel light's angular_radius, the soft edge of a shadow and the
    errors naming the value."""
    d = coray.Daylight()
    assert abs(d.sun_angular_radius_degrees - 0.26645) < 1e-4 and d.sun_limb_darkening == 0
    with coray.Device() as device:
        sun = coray.Light.sun(device, golden())
        assert abs(sun.angular_radius - math.radians(0.26645)) < 1e-7 and sun.samples == 16
        point = coray.Light.sun(device, golden(sun_angular_radius_degrees=0, sun_limb_darkening=0.6))
        assert point.angular_radius == 0 and abs(point.limb_darkening - 0.6) < 1e-7
        light = coray.Light.parallel(device, (0, 0, -1), 1000.0, angular_radius=0.01, samples=256)
        assert abs(light.angular_radius - 0.01) < 1e-9 and light.limb_darkening == 0
        light.limb_darkening = 0.6
        assert abs(light.params.limb_darkening - 0.6) < 1e-7
        # Behind a straight edge through the disk's centre half the sun is hidden.
        edge = coray.Geometry(device)
        edge.set_vertices([[-5, -5, 1], [0, -5, 1], [0, 5, 1], [-5, 5, 1]])
        edge.set_indices([[0, 1, 2], [0, 2, 3]])
        edge.commit()
        scene = coray.Scene(device)
        scene.attach(coray.Instance(device, edge))
        scene.attach_light(light)
        scene.commit()
        # (256 samples: the half-disk's fraction within 0.6 N^-0.75 = 9e-3.)
        lux = scene.illuminance([[0, float(y), 0] for y in range(-2, 3)], [[0, 0, 1]] * 5)
        assert all(abs(e - 500.0) < 9.0 for e in lux), lux
        for bad, message in ((-0.1, "angular_radius = -0.1 rad"), (math.pi / 2, "is outside \\[0, pi/2\\)"),
                             (math.nan, "angular_radius = nan")):
            with pytest.raises(coray.InvalidArgument, match=message):
                light.angular_radius = bad
        with pytest.raises(coray.InvalidArgument, match="limb_darkening = 1.5 is outside"):
            light.limb_darkening = 1.5
        with pytest.raises(coray.InvalidArgument, match="sun_angular_radius_degrees = 90 is outside"):
            coray.Light.sun(device, golden(sun_angular_radius_degrees=90))
