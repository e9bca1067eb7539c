"""coray.Framebuffer: size and AOVs, zero-copy plane views (row stride, ownership,
writing through them), tone mapping, EXR and PNG files."""
from __future__ import annotations

import gc

import numpy as np
import pytest

import coray
from coray._ffi import ffi, lib


def mapped(fb, plane=lib.CORAY_PLANE_RGBA):
    data, stride = ffi.new("void **"), ffi.new("size_t *")
    assert lib.coray_framebuffer_map(fb.handle, plane, data, stride) == lib.CORAY_OK
    return int(ffi.cast("uintptr_t", data[0])), int(stride[0])


def test_size_and_aovs(device):
    fb = coray.Framebuffer(device, 33, 17)
    assert (fb.width, fb.height, fb.size, fb.shape) == (33, 17, (33, 17), (17, 33))
    assert fb.aovs == coray.Plane(0)
    named = coray.Framebuffer(device, 4, 4, aovs=["depth", "primitive_id"])
    assert named.aovs == coray.Plane.DEPTH | coray.Plane.PRIMITIVE_ID
    flags = coray.Framebuffer(device, 4, 4, aovs=coray.Plane.NORMAL | coray.Plane.ALBEDO)
    assert flags.aovs == coray.Plane.NORMAL | coray.Plane.ALBEDO
    assert coray.Framebuffer(device, 4, 4, aovs=coray.ALL_AOVS).aovs == coray.ALL_AOVS


@pytest.mark.parametrize("args, words", [
    ((0, 4), r"width = 0 is outside 1..65536"),
    ((4, 70000), r"height = 70000 is outside 1..65536"),
    ((4, 4, 0x40000000), r"aovs = 0x40000000 has unknown bits"),
    ((4, 4, ["depth", "motion"]), r"aovs entry 'motion' is not a plane"),
    ((-1, 4), r"width = -1 is outside 0..2\^32-1"),
    ((4.5, 4), r"width = 4.5 is not an int"),
])
def test_bad_framebuffers_are_named(device, args, words):
    with pytest.raises(coray.InvalidArgument, match=words):
        coray.Framebuffer(device, *args)


def test_rgba_is_a_zero_copy_view_honouring_the_row_stride(device):
    fb = coray.Framebuffer(device, 33, 5)
    view = fb.rgba
    address, stride = mapped(fb)
    assert view.shape == (5, 33, 4) and view.dtype == np.float32
    assert view.strides == (stride, 16, 4) and stride >= 33 * 16
    assert view.__array_interface__["data"][0] == address
    assert np.shares_memory(view, fb.rgba)
    assert view.base.framebuffer is fb


def test_writing_through_the_view_writes_the_framebuffer(device):
    fb = coray.Framebuffer(device, 3, 2)
    fb.rgba[...] = 0
    fb.rgba[1, 2] = (1.0, 0.0, 0.0, 1.0)
    address, stride = mapped(fb)
    pixel = ffi.cast("float *", address + 1 * stride + 2 * 16)
    assert [pixel[i] for i in range(4)] == [1, 0, 0, 1]
    codes = fb.tonemap(operator="clamp", encoding="linear")
    assert codes.shape == (2, 3, 4) and codes.dtype == np.uint8
    assert codes[1, 2].tolist() == [255, 0, 0, 255] and codes[0, 0].tolist() == [0, 0, 0, 0]


def test_views_keep_the_memory_alive(device):
    fb = coray.Framebuffer(device, 8, 8)
    view = fb.rgba
    depthless = fb
    del fb, depthless
    gc.collect()
    view[...] = 2.5  # still the framebuffer's memory: no crash, and it reads back
    assert float(view.sum()) == 2.5 * 8 * 8 * 4
    owner = view.base.framebuffer
    owner.release()  # the view's own reference keeps the memory valid
    view[0, 0, 0] = 7
    assert view[0, 0, 0] == 7
    del view, owner
    gc.collect()


def test_aov_planes(device):
    fb = coray.Framebuffer(device, 5, 3, aovs=coray.ALL_AOVS)
    assert fb.depth.shape == (3, 5) and fb.depth.dtype == np.float32
    assert fb.normal.shape == (3, 5, 3) and fb.albedo.shape == (3, 5, 3)
    assert fb.primitive_id.shape == (3, 5) and fb.primitive_id.dtype == np.uint32
    _, stride = mapped(fb, lib.CORAY_PLANE_NORMAL)
    assert fb.normal.strides == (stride, 12, 4)
    plain = coray.Framebuffer(device, 5, 3)
    with pytest.raises(coray.InvalidArgument, match="has no depth plane"):
        plain.depth
    with pytest.raises(coray.InvalidArgument, match="not a CorayFramebufferPlane"):
        plain.plane(3)


def test_luminance(device):
    fb = coray.Framebuffer(device, 2, 1)
    fb.rgba[0, 0] = (1, 0, 0, 1)
    fb.rgba[0, 1] = (0, 1, 1, 1)
    assert np.allclose(fb.luminance(), [[0.2126, 0.7152 + 0.0722]], rtol=1e-6)


def test_tonemap_settings_and_output_buffers(device):
    fb = coray.Framebuffer(device, 4, 2)
    fb.rgba[...] = (0.25, 0.25, 0.25, 1)
    settings = coray.TonemapSettings(operator=coray.TonemapOperator.EXPOSURE, exposure_ev=2,
                                     encoding=coray.OutputEncoding.LINEAR)
    assert (fb.tonemap(settings)[..., :3] == 255).all()  # 0.25 * 2^2 = 1
    out = np.zeros((2, 4, 4), np.uint8)
    assert fb.tonemap(settings, out=out) is out and (out[..., 3] == 255).all()
    wide = np.zeros((2, 6, 4), np.uint8)
    fb.tonemap(settings, out=wide[:, :4])  # strided rows
    assert (wide[:, :4, 0] == 255).all() and (wide[:, 4:] == 0).all()
    with pytest.raises(coray.InvalidArgument, match="key"):
        fb.tonemap(key=0)
    with pytest.raises(coray.InvalidArgument, match="shape"):
        fb.tonemap(out=np.zeros((4, 2, 4), np.uint8))
    with pytest.raises(TypeError, match="brightness"):
        fb.tonemap(brightness=2)
    with pytest.raises(coray.InvalidArgument, match="operator = 'filmic'"):
        fb.tonemap(operator="filmic")
    with pytest.raises(coray.InvalidArgument, match="TonemapSettings"):
        fb.tonemap({"key": 0.2})


def test_write_exr_and_png(device, tmp_path):
    fb = coray.Framebuffer(device, 16, 8, aovs=["depth"])
    fb.rgba[...] = (1, 0.5, 0.25, 1)
    fb.depth[...] = 3
    fb.write_exr(tmp_path / "half.exr")
    fb.write_exr(str(tmp_path / "float.exr"), half=False, aovs=True)
    fb.write_png(tmp_path / "image.png")
    fb.write_png(tmp_path / "exposed.png", coray.TonemapSettings(operator="exposure"), exposure_ev=-1)
    assert (tmp_path / "half.exr").read_bytes()[:4] == b"\x76\x2f\x31\x01"
    assert (tmp_path / "float.exr").stat().st_size > (tmp_path / "half.exr").stat().st_size
    assert (tmp_path / "image.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    missing = tmp_path / "no" / "such" / "dir" / "image.png"
    with pytest.raises(coray.IOError_, match="no/such/dir") as caught:
        fb.write_png(missing)
    assert isinstance(caught.value, FileNotFoundError)  # as open(missing, "wb") would
    assert caught.value.filename == str(missing) and caught.value.status is coray.Status.ERROR_IO
    with pytest.raises(coray.IOError_, match="no/such/dir"):
        fb.write_exr(missing.with_suffix(".exr"))
    with pytest.raises(coray.InvalidArgument, match="path"):
        fb.write_exr(None)


def test_a_released_framebuffer_is_reported(device):
    fb = coray.Framebuffer(device, 2, 2)
    fb.release()
    for use in (lambda: fb.width, lambda: fb.rgba, lambda: fb.tonemap()):
        with pytest.raises(coray.InvalidArgument, match="not a live handle"):
            use()
