"""Daylight: the sun and a clear sky for a place and a time (``CorayDaylightDesc``,
``coray_daylight_compute``, ``coray_light_create_sun``, ``coray_scene_set_sky``)."""
from __future__ import annotations

import dataclasses
import operator
from dataclasses import dataclass
from typing import Any

from coray._ffi import ffi, lib
from coray._values import scalar, uint32, vector
from coray.errors import check, invalid_argument


def _c_defaults() -> Any:
    desc = ffi.new("CorayDaylightDesc *")
    lib.coray_daylight_desc_init(desc)
    return desc


_D = _c_defaults()


def _int32(value: Any, name: str) -> int:
    """An int32 from an integer (bools and floats are refused)."""
    if isinstance(value, bool):
        invalid_argument(f"{name} = {value!r} is not an integer")
    try:
        number = operator.index(value)
    except TypeError:
        invalid_argument(f"{name} = {value!r} is not an integer")
    if not -2**31 <= number < 2**31:
        invalid_argument(f"{name} = {number} is outside the 32-bit signed range")
    return number


@dataclass
class Daylight:
    """Where, when and how the scene is oriented (``CorayDaylightDesc``); the defaults
    are those of ``coray_daylight_desc_init()``: 2000-01-01 12:00 UTC at (0, 0), a
    standard atmosphere, turbidity 3, a black ground, up +y, north -z, a 256 x 128 sky
    sampled 64 times.

    Local time = UTC + timezone_hours (no daylight-saving lookup); latitude north
    positive, longitude east positive, degrees. year -2000..6000, month 1..12, day
    1..days of the month, hour 0..24, minute 0..59, second [0, 60), timezone_hours
    [-18, 18], pressure_mbar [0, 5000] (0: no refraction), turbidity 1.7..10,
    ground_albedo [0, 1], north perpendicular to up, sky_width 8..8192, sky_height
    4..4096, sky_samples 1..4096. The library checks the values (InvalidArgument
    naming the field).

    The sun light (:meth:`coray.Light.sun`) is a disk of sun_angular_radius_degrees
    ([0, 90); default 0.26645, the sun's mean apparent radius; 0: a parallel light of
    one direction, hard shadows) with limb darkening sun_limb_darkening ([0, 1],
    default 0; 0.6 is the sun in the visible).
    """

    year: int = int(_D.year)
    month: int = int(_D.month)
    day: int = int(_D.day)
    hour: int = int(_D.hour)
    minute: int = int(_D.minute)
    second: float = float(_D.second)
    timezone_hours: float = float(_D.timezone_hours)
    latitude: float = float(_D.latitude)
    longitude: float = float(_D.longitude)
    elevation_m: float = float(_D.elevation_m)
    pressure_mbar: float = float(_D.pressure_mbar)
    temperature_c: float = float(_D.temperature_c)
    turbidity: float = float(_D.turbidity)
    ground_albedo: float = float(_D.ground_albedo)
    up: tuple[float, float, float] = tuple(_D.up)
    north: tuple[float, float, float] = tuple(_D.north)
    sky_width: int = int(_D.sky_width)
    sky_height: int = int(_D.sky_height)
    sky_samples: int = int(_D.sky_samples)
    sun_angular_radius_degrees: float = float(_D.sun_angular_radius_degrees)
    sun_limb_darkening: float = float(_D.sun_limb_darkening)

    def replace(self, **fields: Any) -> "Daylight":
        """A copy with some fields changed."""
        return dataclasses.replace(self, **fields)

    def _to_c(self) -> Any:
        d = _c_defaults()
        for name in ("year", "month", "day", "hour", "minute"):
            setattr(d, name, _int32(getattr(self, name), name))
        for name in ("second", "timezone_hours", "latitude", "longitude", "elevation_m",
                     "pressure_mbar", "temperature_c", "turbidity", "ground_albedo",
                     "sun_angular_radius_degrees", "sun_limb_darkening"):
            setattr(d, name, scalar(getattr(self, name), name))
        d.up = list(vector(self.up, "up", broadcast=False))
        d.north = list(vector(self.north, "north", broadcast=False))
        d.sky_width = uint32(self.sky_width, "sky_width")
        d.sky_height = uint32(self.sky_height, "sky_height")
        d.sky_samples = uint32(self.sky_samples, "sky_samples")
        return d


@dataclass(frozen=True)
class DaylightInfo:
    """What a :class:`Daylight` gives (``CorayDaylightInfo``)."""

    zenith_degrees: float         #: topocentric, refracted
    azimuth_degrees: float        #: from north, eastward
    to_sun: tuple[float, float, float]  #: unit, scene axes
    sun_illuminance_lux: float    #: on a surface facing the sun; 0 at night
    sky_horizontal_lux: float     #: the sky's illuminance on a horizontal surface


def daylight_desc(daylight: Any, name: str = "daylight") -> Any:
    """The CorayDaylightDesc * of a :class:`Daylight` (InvalidArgument otherwise)."""
    if not isinstance(daylight, Daylight):
        invalid_argument(f"{name} = {daylight!r} is not a coray.Daylight")
    return daylight._to_c()


def daylight_compute(daylight: Daylight) -> DaylightInfo:
    """coray_daylight_compute(): the sun position and illuminances of daylight, no
    scene involved (the sky is baked to integrate sky_horizontal_lux). Thread-safe.

    Raises:
        InvalidArgument: a bad field, named ("desc->month = 13 ...", "north = (0, 1,
            0) is not perpendicular to up = (0, 1, 0)"); daylight not a Daylight.
    """
    desc = daylight_desc(daylight)
    info = ffi.new("CorayDaylightInfo *")
    info.struct_size = ffi.sizeof("CorayDaylightInfo")
    check(lib.coray_daylight_compute(desc, info))
    return DaylightInfo(float(info.zenith_degrees), float(info.azimuth_degrees),
                        tuple(float(v) for v in info.to_sun), float(info.sun_illuminance_lux),
                        float(info.sky_horizontal_lux))
