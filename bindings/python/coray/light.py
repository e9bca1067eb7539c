"""Light: point sources in photometric units (omni, spot, parallel, directed), area
lights, and goniometric lights measured on an IES photometric web."""
from __future__ import annotations

import dataclasses
import enum
import os
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Union

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray._values import enum_member, enum_or_int, file_data, path_bytes, scalar, uint32, vector
from coray.daylight import daylight_desc
from coray.device import Device
from coray.errors import check, invalid_argument


# Every CORAY_LIGHT_* enumerator the header has (OMNI, SPOT, PARALLEL, DIRECTED, LINEAR,
# DISK, RECTANGLE, GONIOMETRIC, and the types a newer header adds), so that the enum
# follows coray.h.
LightType = enum.IntEnum("LightType", {
    name[len("CORAY_LIGHT_"):]: getattr(lib, name) for name in sorted(dir(lib), key=lambda n: getattr(lib, n) if isinstance(getattr(lib, n), int) else 0)
    if name.startswith("CORAY_LIGHT_") and not name.endswith("_FORCE32") and isinstance(getattr(lib, name), int)
}, module=__name__)
LightType.__doc__ = """CorayLightType: OMNI (uniform point source: I = intensity in cd), SPOT (a
cone about direction with a smooth edge from inner_angle to outer_angle), PARALLEL (a
distant source along direction; intensity in lux), DIRECTED (a cosine lobe: I =
intensity * cos^exponent), LINEAR, DISK and RECTANGLE (area lights), GONIOMETRIC (a
luminaire measured on a photometric web: :meth:`Light.from_ies`; intensity multiplies
the file's candela), and any further type of the header the binding was built
against."""


def _c_defaults(light_type: int) -> Any:
    desc = ffi.new("CorayLightDesc *")
    lib.coray_light_desc_init(light_type, desc)
    return desc


_D = _c_defaults(lib.CORAY_LIGHT_OMNI)


@dataclass
class LightParams:
    """The parameters of a light (``CorayLightDesc``); the defaults are those of
    ``coray_light_desc_init()``: 100 cd, white, at the origin, direction -z, spot
    half-angles 0.3/0.5 rad, exponent 1, world up +y (``LightParams.defaults(type)``
    gives another type's: GONIOMETRIC has intensity 1, direction -y, edge_u +x).

    intensity is in candela along the brightest direction (for PARALLEL: lux on a
    surface facing the light). color is a relative tint normalized to luminance 1. A
    surface at distance r whose normal makes angle theta with the direction to the
    light receives E = I cos(theta) / r^2 lux. Angles are half-angles in radians,
    0 <= inner_angle <= outer_angle <= pi/2.

    Area lights (LINEAR, DISK, RECTANGLE): edge_u (a segment, or a rectangle's first
    edge), edge_v (its second edge), radius (a disk's), and samples (stratified points
    per shading point, 1..4096, each with its own shadow ray; default 16, the fastest
    count to a 0.5% error at one pixel sample for rectangles and segments a light's
    size away, and about 16 / samples_per_pixel with
    more pixel samples, which are stratified together with the light's). Points are
    chosen by solid angle near the light and by area far away (bounded weights, see
    coray.h). A Lambertian area source of luminance L and area A has intensity = L * A.

    Parallel lights with a disk: angular_radius (radians, [0, pi/2); 0, the default, a
    point) makes a PARALLEL light a disk of that half-angle about -direction (the sun:
    0.2666 deg = 0.004653 rad), sampled with samples directions per shading point
    (uniform in its solid angle, stratified): soft shadows whose penumbra is the disk's
    width. limb_darkening ([0, 1], default 0) is u of the linear law L(mu) = L0 (1 - u
    (1 - mu)) (0.6: the sun in the visible). A surface facing it still receives
    intensity lux.

    Goniometric lights (GONIOMETRIC, type C photometry): I(direction) = intensity (a
    multiplier, 1: as measured) x the web's candela, bilinear between its angles, times
    the lamp-tilt factor of a TILT=INCLUDE file. direction is where the luminaire's
    nadir (vertical angle 0) points, edge_u the direction of its horizontal angle 0
    (made perpendicular to direction), up the world's up, from which the lamp's tilt
    is measured for the tilt table.
    """

    type: LightType | int = LightType(_D.type)
    position: tuple[float, float, float] = tuple(_D.position)
    direction: tuple[float, float, float] = tuple(_D.direction)
    color: tuple[float, float, float] = tuple(_D.color)
    intensity: float = float(_D.intensity)
    inner_angle: float = float(_D.inner_angle)
    outer_angle: float = float(_D.outer_angle)
    exponent: float = float(_D.exponent)
    edge_u: tuple[float, float, float] = tuple(_D.edge_u)
    edge_v: tuple[float, float, float] = tuple(_D.edge_v)
    radius: float = float(_D.radius)
    samples: int = int(_D.samples)
    up: tuple[float, float, float] = tuple(_D.up)
    angular_radius: float = float(_D.angular_radius)
    limb_darkening: float = float(_D.limb_darkening)

    @classmethod
    def defaults(cls, light_type: LightType | str | int = LightType.OMNI) -> "LightParams":
        """coray_light_desc_init(type): the defaults of a light type."""
        value = enum_member(light_type, LightType, "type")
        return cls._from_c(_c_defaults(value))

    @classmethod
    def _from_c(cls, desc: Any) -> "LightParams":
        return cls(type=enum_or_int(desc.type, LightType), position=tuple(desc.position),
                   direction=tuple(desc.direction), color=tuple(desc.color),
                   intensity=desc.intensity, inner_angle=desc.inner_angle,
                   outer_angle=desc.outer_angle, exponent=desc.exponent,
                   edge_u=tuple(desc.edge_u), edge_v=tuple(desc.edge_v), radius=desc.radius,
                   samples=desc.samples, up=tuple(desc.up), angular_radius=desc.angular_radius,
                   limb_darkening=desc.limb_darkening)

    def _to_c(self) -> Any:
        desc = _c_defaults(enum_member(self.type, LightType, "type"))
        desc.position = list(vector(self.position, "position", broadcast=False))
        desc.direction = list(vector(self.direction, "direction", broadcast=False))
        desc.color = list(vector(self.color, "color"))
        desc.intensity = scalar(self.intensity, "intensity")
        desc.inner_angle = scalar(self.inner_angle, "inner_angle")
        desc.outer_angle = scalar(self.outer_angle, "outer_angle")
        desc.exponent = scalar(self.exponent, "exponent")
        desc.edge_u = list(vector(self.edge_u, "edge_u", broadcast=False))
        desc.edge_v = list(vector(self.edge_v, "edge_v", broadcast=False))
        desc.radius = scalar(self.radius, "radius")
        desc.samples = uint32(self.samples, "samples")
        desc.up = list(vector(self.up, "up", broadcast=False))
        desc.angular_radius = scalar(self.angular_radius, "angular_radius")
        desc.limb_darkening = scalar(self.limb_darkening, "limb_darkening")
        return desc


_FIELDS = tuple(f.name for f in dataclasses.fields(LightParams))


def _params_from_kwargs(owner: str, base: LightParams, fields: dict[str, Any]) -> LightParams:
    unknown = sorted(set(fields) - set(_FIELDS))
    if unknown:
        raise TypeError(f"{owner} got unexpected keyword argument(s) {', '.join(unknown)} "
                        f"(light fields: {', '.join(_FIELDS)})")
    return dataclasses.replace(base, **fields)


class Light(Handle):
    """A light (``coray_light_create``), attached to scenes with
    :meth:`coray.Scene.attach_light`.

    Args:
        device: the owning device.
        params: a :class:`LightParams`; without it, the defaults of ``type``.
        type: :class:`LightType` or "omni", "spot", "parallel", "directed", "linear",
            "disk", "rectangle"; without params the other fields start from that
            type's defaults (default omni). A goniometric light needs its photometry:
            make it with :meth:`from_ies` or :meth:`from_ies_data`.
        **fields: any other :class:`LightParams` field, overriding.

    Raises:
        InvalidArgument: a bad value, naming the field ("inner_angle = 0.3 rad (...)
            is outside [0, outer_angle = 0.2 rad (...)]", "direction = (0, 0, 0) must
            be non-zero"); a value of the wrong type; type GONIOMETRIC ("a goniometric
            light needs its photometry ...").
        TypeError: an unknown keyword.

    Shortcuts: :meth:`omni`, :meth:`spot`, :meth:`parallel`, :meth:`directed`,
    :meth:`linear`, :meth:`disk`, :meth:`rectangle`, :meth:`from_ies`,
    :meth:`from_ies_data`. Each field is a property (coray_light_get /
    coray_light_set); scenes see a change at their next commit. :attr:`flux` is the
    luminous flux in lumen.
    """

    _C_TYPE = "CorayLight"

    def __init__(self, device: Device, params: Optional[LightParams] = None, *,
                 type: LightType | str | int | None = None, **fields: Any) -> None:  # noqa: A002
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        if params is not None and not isinstance(params, LightParams):
            invalid_argument(f"params = {params!r} is not a coray.LightParams")
        if params is None:
            base = LightParams.defaults(LightType.OMNI if type is None else type)
        else:
            base = params if type is None else dataclasses.replace(params, type=type)
        wanted = _params_from_kwargs("Light()", base, fields)
        out = ffi.new("CorayLight *")
        check(lib.coray_light_create(device.handle, wanted._to_c(), out))
        self._adopt(out[0])
        self.device: Device = device

    @classmethod
    def _adopt_raw(cls, device: Device, raw: Any) -> "Light":
        """A Light owning the reference coray_scene_get_light() returned."""
        light = cls.__new__(cls)
        Handle.__init__(light)
        light._adopt(raw)
        light.device = device
        return light

    @staticmethod
    def _ies_desc(owner: str, device: Any, params: Optional[LightParams],
                  fields: dict[str, Any]) -> Any:
        """Checks the device and params of the IES constructors; returns their
        CorayLightDesc * (NULL, the library's goniometric defaults, when neither params
        nor fields are given)."""
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        if params is not None and not isinstance(params, LightParams):
            invalid_argument(f"params = {params!r} is not a coray.LightParams")
        if params is None and not fields:
            return ffi.NULL  # coray_light_desc_init(CORAY_LIGHT_GONIOMETRIC) in the library
        base = params if params is not None else LightParams.defaults(LightType.GONIOMETRIC)
        return _params_from_kwargs(owner, base, fields)._to_c()

    @classmethod
    def _adopted(cls, device: Device, raw: Any) -> "Light":
        """A Light owning the one reference a CONSTRUCTOR returned in raw."""
        light = cls.__new__(cls)
        Handle.__init__(light)
        light._adopt(raw)
        light.device = device
        return light

    @classmethod
    def from_ies(cls, device: Device, path: Union[str, bytes, os.PathLike],
                 params: Optional[LightParams] = None, **fields: Any) -> "Light":
        """coray_light_create_from_ies(): a goniometric light from an IES LM-63 file
        (LM-63-1986 to 2019, photometric type C; TILT=NONE, INCLUDE or a tilt file
        beside it).

        Args:
            device: the owning device.
            path: a str, bytes or os.PathLike.
            params: position, orientation (direction: the nadir; edge_u: horizontal
                angle 0; up: the world's up for the lamp tilt) and multiplier
                (intensity); its type must be GONIOMETRIC. Without it, the defaults of
                ``LightParams.defaults("goniometric")``.
            **fields: any :class:`LightParams` field, overriding.

        The light keeps the photometry for its lifetime: assigning its fields (or
        :attr:`params`) moves, re-aims and scales it, and it may even change its type
        and come back.

        Raises:
            IOError: the file cannot be read (the message names the path).
            ParseError: not a readable IES file ("<path>:<line>: <problem>", e.g.
                photometric type A or B).
            InvalidArgument: a type other than GONIOMETRIC ("desc->type = 1: an IES
                file makes a goniometric light (type 7)"), a bad field named, a bad
                path or device.
            TypeError: an unknown keyword.
        """
        desc = cls._ies_desc("Light.from_ies()", device, params, fields)
        raw_path = path_bytes(path)
        out = ffi.new("CorayLight *")
        check(lib.coray_light_create_from_ies(device.handle, raw_path, desc, out), filename=path)
        return cls._adopted(device, out[0])

    @classmethod
    def from_ies_data(cls, device: Device, data: Union[bytes, bytearray, memoryview, str],
                      name: Optional[str] = None, params: Optional[LightParams] = None,
                      **fields: Any) -> "Light":
        """coray_light_create_from_ies_data(): as :meth:`from_ies` from the file's
        contents in memory (bytes as read from the file, or a str, encoded as UTF-8;
        copied). name (default "ies data") prefixes parse messages. A TILT=<file>
        reference is refused: there is no folder to read it from.

        Raises:
            ParseError: not a readable IES file ("<name>:<line>: <problem>").
            InvalidArgument: a type other than GONIOMETRIC, a bad field named, data
                that is not bytes or str, a name that is not a str.
            TypeError: an unknown keyword.
        """
        raw, raw_name = file_data(data, name)
        desc = cls._ies_desc("Light.from_ies_data()", device, params, fields)
        out = ffi.new("CorayLight *")
        # bytes pass as a pointer to their own buffer (no copy here; the library copies).
        check(lib.coray_light_create_from_ies_data(device.handle, raw, len(raw),
                                                   raw_name if raw_name is not None else ffi.NULL,
                                                   desc, out))
        return cls._adopted(device, out[0])

    @classmethod
    def sun(cls, device: Device, daylight: Any) -> "Light":
        """coray_light_create_sun(): the sun of a :class:`coray.Daylight` as a parallel
        light (direction = -to_sun, intensity = sun_illuminance_lux lux, white) with the
        sun's disk: angular_radius from daylight.sun_angular_radius_degrees (by default
        the sun's mean apparent radius, 0.26645 deg: soft shadows; 0: one direction,
        hard shadows), limb_darkening from daylight.sun_limb_darkening, 16 samples. At
        night its intensity is 0. Attach it like any light.

        Raises:
            InvalidArgument: a bad daylight field, named (as
                :func:`coray.daylight_compute`); a bad device or daylight.
        """
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        desc = daylight_desc(daylight)
        out = ffi.new("CorayLight *")
        check(lib.coray_light_create_sun(device.handle, desc, out))
        return cls._adopted(device, out[0])

    @classmethod
    def omni(cls, device: Device, position: Sequence[float], intensity: float = 100.0,
             **fields: Any) -> "Light":
        """A uniform point source of intensity cd at position."""
        return cls(device, type=LightType.OMNI, position=position, intensity=intensity, **fields)

    @classmethod
    def spot(cls, device: Device, position: Sequence[float], direction: Sequence[float],
             intensity: float = 100.0, inner_angle: Optional[float] = None,
             outer_angle: Optional[float] = None, **fields: Any) -> "Light":
        """A spot at position along direction: full intensity (cd) inside inner_angle,
        a smooth edge to zero at outer_angle (half-angles in radians; defaults 0.3/0.5)."""
        if inner_angle is not None:
            fields["inner_angle"] = inner_angle
        if outer_angle is not None:
            fields["outer_angle"] = outer_angle
        return cls(device, type=LightType.SPOT, position=position, direction=direction,
                   intensity=intensity, **fields)

    @classmethod
    def parallel(cls, device: Device, direction: Sequence[float], illuminance: float = 100.0,
                 **fields: Any) -> "Light":
        """A distant source (the sun) whose light travels along direction, giving
        illuminance lux on a surface facing it; angular_radius=r (radians) makes it a
        disk of that half-angle (soft shadows, samples directions per shading point)."""
        return cls(device, type=LightType.PARALLEL, direction=direction, intensity=illuminance,
                   **fields)

    @classmethod
    def directed(cls, device: Device, position: Sequence[float], direction: Sequence[float],
                 intensity: float = 100.0, exponent: float = 1.0, **fields: Any) -> "Light":
        """A cosine lobe at position about direction: I = intensity * cos^exponent."""
        return cls(device, type=LightType.DIRECTED, position=position, direction=direction,
                   intensity=intensity, exponent=exponent, **fields)

    @classmethod
    def linear(cls, device: Device, start: Sequence[float], edge: Sequence[float],
               intensity: float = 100.0, **fields: Any) -> "Light":
        """A line of isotropic elements from start to start + edge; intensity is the
        candela of the whole segment."""
        return cls(device, type="linear", position=start, edge_u=edge, intensity=intensity, **fields)

    @classmethod
    def disk(cls, device: Device, position: Sequence[float], direction: Sequence[float],
             radius: float, intensity: float = 100.0, **fields: Any) -> "Light":
        """A one-sided Lambertian disk of radius at position facing direction; intensity
        is the candela along its normal."""
        return cls(device, type="disk", position=position, direction=direction, radius=radius,
                   intensity=intensity, **fields)

    @classmethod
    def rectangle(cls, device: Device, corner: Sequence[float], edge_u: Sequence[float],
                  edge_v: Sequence[float], intensity: float = 100.0, **fields: Any) -> "Light":
        """A one-sided Lambertian parallelogram (corner, edges edge_u and edge_v) facing
        edge_u x edge_v; intensity is the candela along its normal."""
        return cls(device, type="rectangle", position=corner, edge_u=edge_u, edge_v=edge_v,
                   intensity=intensity, **fields)

    @property
    def flux(self) -> float:
        """coray_light_get_flux(): the total luminous flux in lumen as the current
        parameters give it: omni and linear 4 pi I; spot 2 pi I ((1 - cos inner) +
        (cos inner - cos outer) / 2); directed 2 pi I / (exponent + 1); disk and
        rectangle pi I; goniometric the exact integral of the bilinear web times the
        multiplier and the lamp-tilt factor. Read-only.

        Raises:
            InvalidOperation: a parallel light (its flux is not finite).
            InvalidArgument: a released light.
        """
        out = ffi.new("double *")
        check(lib.coray_light_get_flux(self._ptr, out))
        return float(out[0])

    @property
    def params(self) -> LightParams:
        """coray_light_get(): the current parameters; assigning replaces them all
        (coray_light_set(); on error nothing changes). A goniometric light keeps its
        photometry; a light made without one cannot become goniometric
        (InvalidArgument)."""
        desc = ffi.new("CorayLightDesc *")
        desc.struct_size = ffi.sizeof("CorayLightDesc")
        check(lib.coray_light_get(self._ptr, desc))
        return LightParams._from_c(desc)

    @params.setter
    def params(self, params: LightParams) -> None:
        if not isinstance(params, LightParams):
            invalid_argument(f"params = {params!r} is not a coray.LightParams")
        check(lib.coray_light_set(self._ptr, params._to_c()))

    def update(self, **fields: Any) -> None:
        """Change several fields in one coray_light_set() (all or none)."""
        self.params = _params_from_kwargs("Light.update()", self.params, fields)


def _field_property(name: str) -> property:
    def get(self: Light) -> Any:
        return getattr(self.params, name)

    def set_(self: Light, value: Any) -> None:
        self.update(**{name: value})

    return property(get, set_, doc=f"The light's ``{name}`` (see :class:`LightParams`).")


for _name in _FIELDS:
    setattr(Light, _name, _field_property(_name))
