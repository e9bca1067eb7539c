"""Material: how a surface reflects, refracts and emits (Phong, mirror, dielectric), and
tabulated materials whose BRDF is a measured or sampled table."""
from __future__ import annotations

import dataclasses
import enum
import os
from dataclasses import dataclass
from typing import Any, Optional, Union

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray._values import enum_member, enum_or_int, file_data, optional_handle, path_bytes, scalar, vector
from coray.device import Device
from coray.errors import check, invalid_argument
from coray.texture import Texture


class MaterialType(enum.IntEnum):
    """CorayMaterialType."""

    PHONG = lib.CORAY_MATERIAL_PHONG            #: energy-normalized Phong: diffuse/pi + a lobe
    MIRROR = lib.CORAY_MATERIAL_MIRROR          #: ideal mirror, reflectance = specular
    DIELECTRIC = lib.CORAY_MATERIAL_DIELECTRIC  #: glass: Fresnel reflection and refraction by ior
    #: a measured or sampled BRDF table: :meth:`Material.from_brdf`, :meth:`Material.from_brdf_data`
    TABULATED = lib.CORAY_MATERIAL_TABULATED


def _c_defaults() -> Any:
    desc = ffi.new("CorayMaterialDesc *")
    lib.coray_material_desc_init(desc)
    return desc


_D = _c_defaults()


@dataclass
class MaterialParams:
    """The parameters of a material (``CorayMaterialDesc``); the defaults are those
    of ``coray_material_desc_init()``: a diffuse grey of reflectance 0.8.

    Phong: f = diffuse / pi + specular * (exponent + 2) / (2 pi) * cos^exponent(alpha);
    diffuse + specular <= 1 per channel. Every type: emission in cd/m^2 (seen, lights
    nothing), opacity in [0, 1]. diffuse_texture multiplies diffuse by its RGB (and,
    with texture_alpha_is_opacity, opacity by its alpha) at uv * uv_scale + uv_offset.
    The C library checks the values and names the first bad field.

    Tabulated (TABULATED, made by :meth:`Material.from_brdf` or
    :meth:`Material.from_brdf_data`): f is the table (RGB, 1/sr, docs/brdf_format.md)
    in the local shading frame (normal = the shading normal, tangent = dp/du of the
    texture coordinates, else the first triangle edge), lit by the lights like Phong
    with no reflected rays; diffuse, specular and exponent do not apply, a
    diffuse_texture is refused; emission and opacity do apply.
    """

    type: MaterialType | int = MaterialType(_D.type)
    diffuse: tuple[float, float, float] = tuple(_D.diffuse)
    specular: tuple[float, float, float] = tuple(_D.specular)
    exponent: float = float(_D.exponent)
    ior: float = float(_D.ior)
    transmission: tuple[float, float, float] = tuple(_D.transmission)
    opacity: float = float(_D.opacity)
    emission: tuple[float, float, float] = tuple(_D.emission)
    diffuse_texture: Optional[Texture] = None
    texture_alpha_is_opacity: bool = bool(_D.texture_alpha_is_opacity)
    uv_scale: tuple[float, float] = tuple(_D.uv_scale)
    uv_offset: tuple[float, float] = tuple(_D.uv_offset)

    def normalized(self) -> "MaterialParams":
        """A copy with every field in its canonical Python form (tuples of floats, the
        type as a :class:`MaterialType`); raises InvalidArgument for a value of the
        wrong type, naming the field."""
        return dataclasses.replace(
            self,
            type=enum_or_int(enum_member(self.type, MaterialType, "type"), MaterialType),
            diffuse=vector(self.diffuse, "diffuse"),
            specular=vector(self.specular, "specular"),
            exponent=scalar(self.exponent, "exponent"),
            ior=scalar(self.ior, "ior"),
            transmission=vector(self.transmission, "transmission"),
            opacity=scalar(self.opacity, "opacity"),
            emission=vector(self.emission, "emission"),
            diffuse_texture=optional_handle(self.diffuse_texture, Texture, "diffuse_texture"),
            texture_alpha_is_opacity=_flag(self.texture_alpha_is_opacity, "texture_alpha_is_opacity"),
            uv_scale=vector(self.uv_scale, "uv_scale", 2),
            uv_offset=vector(self.uv_offset, "uv_offset", 2),
        )

    def _to_c(self) -> Any:
        p = self.normalized()
        desc = ffi.new("CorayMaterialDesc *")
        lib.coray_material_desc_init(desc)
        desc.type = enum_member(p.type, MaterialType, "type")
        desc.diffuse = list(p.diffuse)
        desc.specular = list(p.specular)
        desc.exponent = p.exponent
        desc.ior = p.ior
        desc.transmission = list(p.transmission)
        desc.opacity = p.opacity
        desc.emission = list(p.emission)
        desc.diffuse_texture = p.diffuse_texture.handle if p.diffuse_texture is not None else ffi.NULL
        desc.texture_alpha_is_opacity = p.texture_alpha_is_opacity
        desc.uv_scale = list(p.uv_scale)
        desc.uv_offset = list(p.uv_offset)
        return desc


def _flag(value: Any, name: str) -> Any:
    """A bool stays a bool; an int is passed through (the library accepts 0 and 1)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int) and 0 <= value <= 0xFFFFFFFF:
        return value
    invalid_argument(f"{name} = {value!r} is not a bool")


_FIELDS = tuple(f.name for f in dataclasses.fields(MaterialParams))


def _params_from_kwargs(owner: str, base: MaterialParams, fields: dict[str, Any]) -> MaterialParams:
    unknown = sorted(set(fields) - set(_FIELDS))
    if unknown:
        raise TypeError(f"{owner} got unexpected keyword argument(s) {', '.join(unknown)} "
                        f"(material fields: {', '.join(_FIELDS)})")
    return dataclasses.replace(base, **fields)


class Material(Handle):
    """A material (``coray_material_create``).

    Args:
        device: the owning device.
        params: a :class:`MaterialParams` (default: the C defaults).
        **fields: any :class:`MaterialParams` field, overriding params: ``type``
            (:class:`MaterialType`, "phong", "mirror", "dielectric"; a tabulated
            material needs its table: make it with :meth:`from_brdf` or
            :meth:`from_brdf_data`), ``diffuse``
            (one number or three), ``specular``, ``exponent``, ``ior``,
            ``transmission``, ``opacity``, ``emission``, ``diffuse_texture`` (a
            :class:`Texture` or None), ``texture_alpha_is_opacity``, ``uv_scale``,
            ``uv_offset``.

    Raises:
        InvalidArgument: a bad value, naming the field ("diffuse[1] + specular[1] =
            1.3 > 1: the material would create energy"); a value of the wrong type;
            type TABULATED ("a tabulated material needs its BRDF table ...").
        TypeError: an unknown keyword.

    Each field is also a property: reading calls coray_material_get(), assigning
    replaces that one field (coray_material_set()); :attr:`params` reads or replaces
    all at once and :meth:`update` changes several. Scenes see a change at their next
    commit. A tabulated material keeps its table whatever is assigned (it may even
    become another type and come back); a material made without a table cannot
    become tabulated.
    """

    _C_TYPE = "CorayMaterial"

    def __init__(self, device: Device, params: Optional[MaterialParams] = None, **fields: Any) -> None:
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        if params is not None and not isinstance(params, MaterialParams):
            invalid_argument(f"params = {params!r} is not a coray.MaterialParams")
        wanted = _params_from_kwargs("Material()", params or MaterialParams(), fields)
        desc = wanted._to_c()
        out = ffi.new("CorayMaterial *")
        check(lib.coray_material_create(device.handle, desc, out))
        self._adopt(out[0])
        self.device: Device = device
        self._texture: Optional[Texture] = wanted.diffuse_texture

    @staticmethod
    def _brdf_desc(owner: str, device: Any, params: Optional[MaterialParams],
                   fields: dict[str, Any]) -> Any:
        """Checks the device and params of the BRDF constructors; returns their
        CorayMaterialDesc * (NULL, the library's tabulated defaults, when neither params
        nor fields are given)."""
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        if params is not None and not isinstance(params, MaterialParams):
            invalid_argument(f"params = {params!r} is not a coray.MaterialParams")
        if params is None and not fields:
            return ffi.NULL  # coray_material_desc_init() with type TABULATED in the library
        base = params if params is not None else MaterialParams(type=MaterialType.TABULATED)
        return _params_from_kwargs(owner, base, fields)._to_c()

    @classmethod
    def _adopted(cls, device: Device, raw: Any) -> "Material":
        """A Material owning the one reference a CONSTRUCTOR returned in raw (tabulated:
        never with a texture)."""
        material = cls.__new__(cls)
        Handle.__init__(material)
        material._adopt(raw)
        material.device = device
        material._texture = None
        return material

    @classmethod
    def from_brdf(cls, device: Device, path: Union[str, bytes, os.PathLike],
                  params: Optional[MaterialParams] = None, **fields: Any) -> "Material":
        """coray_material_create_from_brdf(): a tabulated material from a BRDF table
        file: coray's binary or text table (docs/brdf_format.md) or a Mitsuba measured
        tensor file (.pbsdf: its unpolarized part, resampled and renormalized to albedo
        <= 1), told apart by their first bytes.

        Args:
            device: the owning device.
            path: a str, bytes or os.PathLike.
            params: emission and opacity (the other fields do not apply); its type must
                be TABULATED. Without it, the defaults with type TABULATED.
            **fields: any :class:`MaterialParams` field, overriding (over the defaults
                with type TABULATED when params is not given).

        The material keeps the table for its lifetime: assigning its fields (or
        :attr:`params`) changes the rest, and it may even become another type and come
        back.

        Raises:
            IOError: the file cannot be read (the message names the path).
            ParseError: not a readable table ("<path>: byte 24: ...",
                "<path>:7:12: ..."), or a coray table whose directional albedo exceeds
                1 + 1e-3 ("... reflects more energy than it receives ...").
            InvalidArgument: a type other than TABULATED ("desc->type = 0: a BRDF
                table makes a tabulated material (type 3)"), a diffuse_texture ("a
                tabulated material takes no texture"), a bad field named, a bad path or
                device.
            TypeError: an unknown keyword.
        """
        desc = cls._brdf_desc("Material.from_brdf()", device, params, fields)
        raw_path = path_bytes(path)
        out = ffi.new("CorayMaterial *")
        check(lib.coray_material_create_from_brdf(device.handle, raw_path, desc, out), filename=path)
        return cls._adopted(device, out[0])

    @classmethod
    def from_brdf_data(cls, device: Device, data: Union[bytes, bytearray, memoryview, str],
                       name: Optional[str] = None, params: Optional[MaterialParams] = None,
                       **fields: Any) -> "Material":
        """coray_material_create_from_brdf_data(): as :meth:`from_brdf` from the file's
        contents in memory (bytes as read from the file, or a str, the text form,
        encoded as UTF-8; copied). name (default "brdf data") stands for the file in
        messages.

        Raises:
            ParseError: not a readable table ("<name>: ..."), or one that would create
                energy.
            InvalidArgument: a type other than TABULATED, a diffuse_texture, a bad field
                named, data that is not bytes or str, a name that is not a str.
            TypeError: an unknown keyword.
        """
        raw, raw_name = file_data(data, name)
        desc = cls._brdf_desc("Material.from_brdf_data()", device, params, fields)
        out = ffi.new("CorayMaterial *")
        # bytes pass as a pointer to their own buffer (no copy here; the library copies).
        check(lib.coray_material_create_from_brdf_data(device.handle, raw, len(raw),
                                                       raw_name if raw_name is not None else ffi.NULL,
                                                       desc, out))
        return cls._adopted(device, out[0])

    @property
    def params(self) -> MaterialParams:
        """coray_material_get(): the current parameters; assigning replaces them all
        (coray_material_set(); on error nothing changes)."""
        desc = ffi.new("CorayMaterialDesc *")
        desc.struct_size = ffi.sizeof("CorayMaterialDesc")
        check(lib.coray_material_get(self._ptr, desc))
        texture = None
        if desc.diffuse_texture != ffi.NULL:
            same = self._texture is not None and not self._texture.released and \
                self._texture.handle == desc.diffuse_texture
            texture = self._texture if same else Texture._from_borrowed(self.device, desc.diffuse_texture)
        return MaterialParams(
            type=enum_or_int(desc.type, MaterialType), diffuse=tuple(desc.diffuse),
            specular=tuple(desc.specular), exponent=desc.exponent, ior=desc.ior,
            transmission=tuple(desc.transmission), opacity=desc.opacity,
            emission=tuple(desc.emission), diffuse_texture=texture,
            texture_alpha_is_opacity=bool(desc.texture_alpha_is_opacity),
            uv_scale=tuple(desc.uv_scale), uv_offset=tuple(desc.uv_offset))

    @params.setter
    def params(self, params: MaterialParams) -> None:
        if not isinstance(params, MaterialParams):
            invalid_argument(f"params = {params!r} is not a coray.MaterialParams")
        check(lib.coray_material_set(self._ptr, params._to_c()))
        self._texture = params.diffuse_texture

    def update(self, **fields: Any) -> None:
        """Change several fields in one coray_material_set() (all or none)."""
        self.params = _params_from_kwargs("Material.update()", self.params, fields)


def _field_property(name: str) -> property:
    def get(self: Material) -> Any:
        return getattr(self.params, name)

    def set_(self: Material, value: Any) -> None:
        self.update(**{name: value})

    return property(get, set_, doc=f"The material's ``{name}`` (see :class:`MaterialParams`).")


for _name in _FIELDS:
    setattr(Material, _name, _field_property(_name))
