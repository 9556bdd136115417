"""Reading image sequences: formats, bit depths, order, orientation, and the errors for bad input."""

from __future__ import annotations

import numpy as np
import pytest
import tifffile

from crease.errors import ConfigError, ImageError
from crease.experiment import images


def _frames(rng, n=3, dtype=np.uint16, shape=(24, 32)):
    top = np.iinfo(dtype).max
    return [rng.integers(0, top, size=shape, dtype=dtype) for _ in range(n)]


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_tiff_stack_roundtrip(tmp_path, rng, dtype):
    frames = _frames(rng, 4, dtype)
    images.write_tiff_stack(tmp_path / "s.tif", frames)
    seq = images.open_sequence(tmp_path / "s.tif")
    assert len(seq) == 4
    for i, f in enumerate(frames):
        np.testing.assert_array_equal(seq[i], f)
        assert seq[i].dtype == dtype
    assert "frame 2" in seq.describe(2) and "s.tif" in seq.describe(2)


@pytest.mark.parametrize("suffix", [".png", ".tif"])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_folder_in_natural_file_name_order(tmp_path, rng, suffix, dtype):
    frames = _frames(rng, 12, dtype)
    for i, f in enumerate(frames):
        images.write_image(tmp_path / f"img{i}{suffix}", f)  # img10 must come after img9
    (tmp_path / "notes.txt").write_text("not an image")
    seq = images.open_sequence(tmp_path)
    assert len(seq) == 12
    assert [r.file.name for r in seq.refs][9:11] == [f"img9{suffix}", f"img10{suffix}"]
    for i in (0, 9, 11):
        np.testing.assert_array_equal(seq[i], frames[i])


def test_single_image_and_rgb_to_grey(tmp_path, rng):
    rgb = rng.integers(0, 255, size=(20, 30, 3), dtype=np.uint8)
    images.write_image(tmp_path / "c.png", rgb)
    seq = images.open_sequence(tmp_path / "c.png")
    assert len(seq) == 1
    grey = seq[0]
    assert grey.shape == (20, 30) and grey.dtype == np.uint8
    np.testing.assert_allclose(grey, rgb.mean(axis=-1), atol=0.51)


@pytest.mark.parametrize("down, probe", [("down", (0, 0)), ("up", (-1, -1)), ("left", (0, -1)),
                                         ("right", (-1, 0))])
def test_orientation_puts_the_gel_at_the_bottom(down, probe):
    img = np.zeros((10, 14), dtype=np.uint8)
    # the gel (value 9) fills the side of the image the direction `down` points to
    if down == "down":
        img[5:] = 9
    elif down == "up":
        img[:5] = 9
    elif down == "left":
        img[:, :7] = 9
    else:
        img[:, 7:] = 9
    o = images.orient(img, down)
    assert o[-1].min() == 9 and o[0].max() == 0
    assert o[0, 0] == 0 and probe is not None


def test_wrong_bit_depth_names_file_and_frame(tmp_path, rng):
    tifffile.imwrite(tmp_path / "f.tif", rng.random((3, 16, 16)).astype(np.float32), photometric="minisblack")
    seq = images.open_sequence(tmp_path / "f.tif")
    with pytest.raises(ImageError, match=r"f\.tif page 1, frame 1: unsupported pixel type float32"):
        seq[1]
    tifffile.imwrite(tmp_path / "i32.tif", rng.integers(0, 9, (16, 16)).astype(np.int32))
    with pytest.raises(ImageError, match=r"i32\.tif, frame 0: unsupported pixel type int32"):
        images.open_sequence(tmp_path / "i32.tif")[0]


def test_unreadable_and_missing_files(tmp_path):
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG not really")
    with pytest.raises(ImageError, match=r"broken\.png, frame 0: cannot read image"):
        images.open_sequence(bad)[0]
    with pytest.raises(ImageError, match="no such file"):
        images.open_sequence(tmp_path / "nothing.tif")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ImageError, match="holds no"):
        images.open_sequence(tmp_path / "empty")
    (tmp_path / "x.jpg").write_bytes(b"")
    with pytest.raises(ImageError, match="not a TIFF or PNG"):
        images.open_sequence(tmp_path / "x.jpg")
    (tmp_path / "broken.tif").write_bytes(b"II*\x00garbage")
    with pytest.raises(ImageError, match=r"broken\.tif, frame 0: cannot read TIFF"):
        images.open_sequence(tmp_path / "broken.tif")


@pytest.mark.parametrize("scale", [0, -1.0, float("nan"), float("inf"), "abc"])
def test_bad_scale(scale):
    with pytest.raises(ConfigError, match="--scale"):
        images.check_scale(scale)


def test_scale_in_metres_and_bad_direction():
    assert images.check_scale(10) == pytest.approx(1e-5)
    with pytest.raises(ConfigError, match="--down"):
        images.check_direction("sideways")
