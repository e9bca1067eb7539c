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
