"""Images that are not what they claim: frames of different sizes, a truncated TIFF stack.

Both are refused with one line that names the odd or unreadable frames, before any run directory is
written (the CLI: ``error: ...``, exit 2, no summary.json).
"""

from __future__ import annotations

import numpy as np
import pytest
import tifffile
from typer.testing import CliRunner

from crease.cli import app
from crease.errors import ImageError
from crease.experiment import images
from crease.experiment.images import DamagedStackError, write_image, write_tiff_stack
from crease.experiment.synthetic import FurrowShape, render_shadowgraph

SCALE = 10e-6
runner = CliRunner()


def _frames(rng, shapes):
    out = []
    for shape in shapes:
        sh = FurrowShape(d=40 * SCALE, kappa=1 / (20 * SCALE), a=1.2, ell=200 * SCALE)
        out.append(render_shadowgraph(sh, shape, scale=SCALE, rng=rng)[0])
    return out


def _one_line(result):
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert result.exit_code == 2 and len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    return lines[0]


def test_mixed_frame_sizes_are_refused_naming_the_odd_frames(tmp_path, rng):
    folder = tmp_path / "frames"
    for i, img in enumerate(_frames(rng, [(160, 200)] * 3 + [(160, 240)] + [(160, 200)] * 2)):
        write_image(folder / f"f_{i:02d}.png", img)
    with pytest.raises(ImageError, match=r"frames of different sizes: 5 frames are 160x200 px, "
                                         r"frame 3 is 160x240 px"):
        images.check_frame_sizes(images.open_sequence(folder))
    line = _one_line(runner.invoke(app, ["analyze", "shadowgraph", str(folder), "--scale", "10",
                                         "--out", str(tmp_path / "run"), "--no-progress"]))
    assert "frame 3 is 160x240 px" in line
    assert not (tmp_path / "run" / "summary.json").exists()


def test_mixed_sizes_in_a_stack_are_refused_for_particles_too(tmp_path, rng):
    stack = tmp_path / "s.tif"
    with tifffile.TiffWriter(stack) as tw:  # pages of two sizes (tifffile writes them as two series)
        for img in _frames(rng, [(128, 128), (128, 128), (96, 128), (96, 128)]):
            tw.write(img)
    line = _one_line(runner.invoke(app, ["analyze", "particles", str(stack), "--scale", "10",
                                         "--out", str(tmp_path / "run"), "--no-progress"]))
    assert "frames 2, 3 are 96x128 px" in line


def _truncated_stack(tmp_path, rng, n=6, cut_in=3):
    path = tmp_path / "stack.tif"
    write_tiff_stack(path, _frames(rng, [(96, 128)] * n))
    with tifffile.TiffFile(path) as tf:
        start = tf.pages[cut_in].dataoffsets[0]
        length = tf.pages[cut_in].databytecounts[0]
    data = path.read_bytes()
    path.write_bytes(data[:start + length // 2])  # the file ends in the middle of frame cut_in
    return path


def test_truncated_tiff_stack_is_refused_naming_the_lost_frames(tmp_path, rng):
    path = _truncated_stack(tmp_path, rng)
    with pytest.raises(DamagedStackError, match=r"truncated or damaged TIFF stack: 6 frames declared, "
                                                r"frames 1-5 unreadable"):
        images.open_sequence(path)
    for command in ("shadowgraph", "particles"):
        result = runner.invoke(app, ["analyze", command, str(path), "--scale", "10", "--out",
                                     str(tmp_path / command), "--no-progress"])
        assert "frames 1-5 unreadable" in _one_line(result)
        assert not (tmp_path / command / "summary.json").exists()


def test_a_stack_cut_inside_its_data_is_refused(tmp_path, rng):
    """Pages whose IFDs come first (one IFD per page before its data): the cut page is named."""
    path = tmp_path / "ifd_first.tif"
    frames = _frames(rng, [(96, 128)] * 4)
    with tifffile.TiffWriter(path) as tw:
        for img in frames:
            tw.write(img, contiguous=False)
    with tifffile.TiffFile(path) as tf:
        end = tf.pages[3].dataoffsets[0] + tf.pages[3].databytecounts[0] // 2
    path.write_bytes(path.read_bytes()[:end])
    with pytest.raises(DamagedStackError, match=r"frame 3 unreadable"):
        images.open_sequence(path)


def test_a_whole_stack_still_opens(tmp_path, rng):
    path = tmp_path / "whole.tif"
    write_tiff_stack(path, _frames(rng, [(96, 128)] * 6))
    seq = images.open_sequence(path)
    assert len(seq) == 6 and images.check_frame_sizes(seq) == (96, 128)
    imagej = tmp_path / "imagej.tif"
    tifffile.imwrite(imagej, np.stack(_frames(rng, [(96, 128)] * 3)), imagej=True)
    assert len(images.open_sequence(imagej)) == 3
