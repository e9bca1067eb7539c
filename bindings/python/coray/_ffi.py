"""The low-level cffi module: ``ffi`` and ``lib`` of coray._coray_cffi, nothing else."""
from coray._coray_cffi import ffi, lib  # noqa: F401
