"""coray.Texture: from NumPy arrays and image files, size, wrap modes, errors."""
from __future__ import annotations

import gc
from pathlib import Path

import numpy as np
import pytest

import coray

REPO = Path(__file__).resolve().parents[3]
TILES = REPO / "scenes" / "textures" / "floor_tiles.png"


def test_from_array_gives_its_size_and_mip_levels(device):
    texture = coray.Texture.from_array(device, np.full((8, 16, 4), 0.5, np.float32))
    assert texture.size == (16, 8)
    assert (texture.width, texture.height) == (16, 8)
    assert texture.levels == 5  # 16x8, 8x4, 4x2, 2x1, 1x1


def test_from_array_takes_rgb_other_number_types_and_strided_rows(device):
    rgb = coray.Texture.from_array(device, np.ones((4, 4, 3)))  # float64, alpha added
    assert rgb.size == (4, 4)
    wide = np.zeros((4, 10, 4), np.float32)
    strided = coray.Texture.from_array(device, wide[:, 2:6])  # rows 160 bytes apart
    assert strided.size == (4, 4)
    transposed = coray.Texture.from_array(device, np.zeros((6, 3, 4), np.float32).transpose(1, 0, 2))
    assert transposed.size == (6, 3)
    nested = coray.Texture.from_array(device, [[[0, 0, 0, 1]] * 2] * 3)
    assert nested.size == (2, 3)


@pytest.mark.parametrize("array, words", [
    (np.zeros((4, 4), np.float32), "shape"),
    (np.zeros((4, 4, 2), np.float32), "shape"),
    (np.zeros((2, 2, 4), dtype="U1"), "dtype"),
    (np.zeros((0, 4, 4), np.float32), "both must be at least 1"),
    ("pixels", "is a path"),
])
def test_from_array_rejects_bad_arrays(device, array, words):
    with pytest.raises(coray.InvalidArgument, match=words):
        coray.Texture.from_array(device, array)


def test_a_non_finite_texel_is_named(device):
    texels = np.zeros((3, 4, 4), np.float32)
    texels[2, 1, 2] = np.nan
    with pytest.raises(coray.InvalidArgument, match=r"x = 1, y = 2\) channel 2 \(B\)"):
        coray.Texture.from_array(device, texels)


def test_from_file_reads_a_png(device):
    texture = coray.Texture.from_file(device, TILES)
    assert texture.size == (256, 256)
    assert texture.levels == 9
    linear = coray.Texture.from_file(device, str(TILES), encoding="linear")
    assert linear.size == (256, 256)


def test_from_file_errors(device, tmp_path):
    with pytest.raises(coray.IOError_, match="no_such.png") as caught:
        coray.Texture.from_file(device, tmp_path / "no_such.png")
    assert isinstance(caught.value, FileNotFoundError)
    assert caught.value.filename == str(tmp_path / "no_such.png")
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"this is not an image at all")
    with pytest.raises(coray.ParseError):
        coray.Texture.from_file(device, garbage)
    with pytest.raises(coray.InvalidArgument, match="encoding = 'rgb'"):
        coray.Texture.from_file(device, TILES, encoding="rgb")
    with pytest.raises(coray.InvalidArgument, match="is not a CorayTextureEncoding"):
        coray.Texture.from_file(device, TILES, encoding=7)
    with pytest.raises(coray.InvalidArgument, match="path"):
        coray.Texture.from_file(device, 42)
    with pytest.raises(coray.InvalidArgument, match="coray.Device"):
        coray.Texture.from_file("device", TILES)


def test_the_constructor_takes_a_path_or_an_array(device):
    assert coray.Texture(device, TILES).size == (256, 256)
    assert coray.Texture(device, str(TILES), "linear").levels == 9
    assert coray.Texture(device, np.zeros((3, 5, 4), np.float32)).size == (5, 3)
    with pytest.raises(coray.InvalidArgument, match="shape"):
        coray.Texture(device, 42)


def test_wrap_modes(device):
    texture = coray.Texture.from_array(device, np.zeros((2, 2, 4), np.float32))
    assert texture.wrap == (coray.TextureWrap.REPEAT, coray.TextureWrap.REPEAT)
    texture.set_wrap("clamp")
    assert texture.wrap == (coray.TextureWrap.CLAMP, coray.TextureWrap.CLAMP)
    texture.wrap = (coray.TextureWrap.REPEAT, "clamp")
    assert texture.wrap == (coray.TextureWrap.REPEAT, coray.TextureWrap.CLAMP)
    with pytest.raises(coray.InvalidArgument, match="wrap_v = 5 is not a CorayTextureWrap"):
        texture.set_wrap(coray.TextureWrap.REPEAT, 5)
    assert texture.wrap == (coray.TextureWrap.REPEAT, coray.TextureWrap.CLAMP)  # unchanged
    with pytest.raises(coray.InvalidArgument, match="wrap_u = 'mirror'"):
        texture.set_wrap("mirror")


def test_a_released_texture_is_reported(device):
    texture = coray.Texture.from_array(device, np.zeros((2, 2, 4), np.float32))
    texture.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        texture.size
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        coray.Material(device, diffuse_texture=texture)


def test_a_material_keeps_its_texture(device):
    texture = coray.Texture.from_array(device, np.zeros((2, 2, 4), np.float32))
    material = coray.Material(device, diffuse_texture=texture)
    del texture
    gc.collect()
    kept = material.diffuse_texture
    assert isinstance(kept, coray.Texture) and kept.size == (2, 2)


def test_context_manager_releases(device):
    with coray.Texture.from_array(device, np.zeros((1, 1, 4), np.float32)) as texture:
        assert texture.levels == 1
    assert texture.released
