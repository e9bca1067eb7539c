"""SceneSource: what a cluster needs to load a scene on every worker: the scene file
and the files it names (shipped as bytes), or a path all workers can read."""
from __future__ import annotations

import hashlib
import json
import os
import posixpath
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Optional

from coray.errors import invalid_argument

# Keys of coray's JSON scene format whose string values name files (docs/scene_format.md).
_JSON_FILE_KEYS = ("file", "ies", "brdf", "merl_fit")
_SCENE_EXTENSIONS = (".json", ".gltf", ".glb", ".obj")


def _relative(name: str) -> str:
    """A normalized relative POSIX path inside the bundle (InvalidArgument otherwise)."""
    norm = posixpath.normpath(name.replace(os.sep, "/"))
    if norm.startswith("../") or norm == ".." or posixpath.isabs(norm):
        invalid_argument(f"scene file {name!r} lies outside the scene's folder: pass it in assets "
                         "by a name relative to the scene, or use SceneSource.shared_path")
    return norm


def _json_references(text: bytes) -> list[str]:
    """Relative file names a coray JSON scene names (textures, meshes, IES, BRDFs)."""
    try:
        data = json.loads(text)
    except ValueError:
        return []  # the loader on the worker reports the syntax error, with its position
    found: list[str] = []

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                if key in _JSON_FILE_KEYS and isinstance(value, str):
                    found.append(value)
                else:
                    walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(data)
    return [name for name in found if not os.path.isabs(name)]


def _gltf_references(text: bytes) -> list[str]:
    try:
        data = json.loads(text)
    except ValueError:
        return []
    uris = [item.get("uri") for kind in ("buffers", "images") for item in data.get(kind, [])
            if isinstance(item, dict)]
    return [u for u in uris if isinstance(u, str) and not u.startswith("data:") and "://" not in u]


def _obj_references(text: bytes) -> list[str]:
    names = []
    for line in text.decode("utf-8", "replace").splitlines():
        parts = line.strip().split(maxsplit=1)
        if len(parts) == 2 and parts[0] in ("mtllib", "map_Kd"):
            names.append(parts[1].strip())
    return names


def _references(name: str, data: bytes) -> list[str]:
    lower = name.lower()
    if lower.endswith(".json"):
        return _json_references(data)
    if lower.endswith(".gltf"):
        return _gltf_references(data)
    if lower.endswith(".obj") or lower.endswith(".mtl"):
        return _obj_references(data)
    return []


@dataclass(frozen=True)
class SceneSource:
    """A scene as a cluster receives it.

    Either ``files`` (relative name -> bytes: the scene file ``main`` and the files it
    names; each worker writes them into a private temporary folder once and loads
    the scene from there) or ``path`` (a file every worker can read, e.g. on a shared
    file system; only the path is shipped). Build one with :meth:`from_file`,
    :meth:`from_bytes` or :meth:`shared_path`.
    """

    main: str
    files: Mapping[str, bytes] = field(default_factory=dict)
    path: Optional[str] = None

    @classmethod
    def from_file(cls, path: Any, assets: Iterable[str] = ()) -> "SceneSource":
        """The scene file at path, with the files it names (for a coray JSON scene: every
        ``file``, ``ies``, ``brdf`` and ``merl_fit`` path; glTF: buffer and image URIs;
        OBJ: ``mtllib`` and its ``map_Kd`` textures), read now, plus ``assets``
        (names relative to the scene's folder: more files, or folders taken whole).
        A named file that is missing is left out: the worker's loader then reports it
        (an ``optional`` mesh is skipped, as in one process)."""
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        main = os.path.basename(path)
        if not os.path.isfile(path):
            from coray.errors import io_error
            raise io_error(f"{path}: no such scene file", path)
        files: dict[str, bytes] = {}
        pending = [main] + [_relative(a) for a in assets]
        while pending:
            name = _relative(pending.pop())
            full = os.path.join(folder, name)
            if name in files:
                continue
            if os.path.isdir(full):
                for root, _dirs, names in os.walk(full):
                    for n in names:
                        pending.append(os.path.relpath(os.path.join(root, n), folder))
                continue
            if not os.path.isfile(full):
                continue
            with open(full, "rb") as f:
                files[name] = f.read()
            base = posixpath.dirname(name)
            pending.extend(posixpath.join(base, ref) for ref in _references(name, files[name]))
        return cls(main=main, files=files)

    @classmethod
    def from_bytes(cls, data: bytes, name: str = "scene.json",
                   assets: Optional[Mapping[str, bytes]] = None) -> "SceneSource":
        """A scene file's bytes; name (its extension picks the loader) and assets
        (relative name -> bytes of the files it names) as they would lie beside it."""
        if not isinstance(data, (bytes, bytearray, memoryview)):
            invalid_argument(f"data = {type(data).__name__} is not bytes")
        if not name.lower().endswith(_SCENE_EXTENSIONS):
            invalid_argument(f"name = {name!r} has no scene file extension ({', '.join(_SCENE_EXTENSIONS)})")
        files = {_relative(name): bytes(data)}
        for key, value in (assets or {}).items():
            files[_relative(key)] = bytes(value)
        return cls(main=_relative(name), files=files)

    @classmethod
    def shared_path(cls, path: Any) -> "SceneSource":
        """A scene file that every worker reads at this absolute path itself (a shared
        file system); nothing but the path is shipped."""
        return cls(main=os.path.basename(os.fspath(path)), path=os.path.abspath(os.fspath(path)))

    @property
    def is_json(self) -> bool:
        return self.main.lower().endswith(".json")

    @property
    def nbytes(self) -> int:
        """Bytes shipped to each worker once."""
        return sum(len(v) for v in self.files.values()) if self.path is None else len(self.path)

    @property
    def digest(self) -> str:
        """A content hash naming the scene on the workers."""
        h = hashlib.sha256()
        h.update(self.main.encode())
        if self.path is not None:
            h.update(b"\0path\0" + self.path.encode())
        for name in sorted(self.files):
            h.update(b"\0" + name.encode() + b"\0")
            h.update(hashlib.sha256(self.files[name]).digest())
        return h.hexdigest()[:16]

    def main_bytes(self) -> bytes:
        """The scene file's own bytes (read from path for a shared path)."""
        if self.path is not None:
            with open(self.path, "rb") as f:
                return f.read()
        return self.files[self.main]
