"""setuptools entry: builds the cffi extension coray._coray_cffi from coray/_build_ffi.py.

The header and library are found through CORAY_INCLUDE_DIR / CORAY_LIBRARY_DIR
(defaults: the repository's include/c_api and build/release); see coray/_build_ffi.py.
"""
from setuptools import setup

setup(packages=["coray"], cffi_modules=["coray/_build_ffi.py:ffibuilder"])
