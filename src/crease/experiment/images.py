"""Image sequences: TIFF stacks, folders of PNG/TIFF files, 8- and 16-bit greyscale.

A sequence is opened lazily (:func:`open_sequence`): frames are read one at a time, so a 200-frame
1024x1024 stack never sits in memory at once. Every failure raises :class:`crease.errors.ImageError`
with a one-line message naming the file and the frame, e.g.::

    frames/img_0007.png, frame 7: unsupported pixel type float32 (8- or 16-bit greyscale expected)

Frame order
-----------
A folder's frames are its ``.tif``, ``.tiff`` and ``.png`` files in *file-name order*, comparing runs of
digits as numbers (``img2.png`` before ``img10.png``; zero-padded names sort the same either way).
Hidden files (``.name``) are ignored. A multi-page TIFF contributes one frame per page; a stack that
declares more frames than it holds (tifffile's or ImageJ's description), or whose last page's data runs
past the end of the file, is refused (:class:`DamagedStackError`, naming the unreadable frames). A
sequence has one frame size (:func:`check_frame_sizes`, from the file headers).

Orientation
-----------
``down`` names the image direction that points *into the gel* (physically down): ``"down"`` (the gel
fills the bottom of the image, the default), ``"up"``, ``"left"`` or ``"right"``. :func:`orient` rotates
a frame so that the gel is below the air, with row index increasing downward; every later stage works on
oriented frames (column = horizontal coordinate, row = depth).
"""

from __future__ import annotations

import logging
import re
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from crease.errors import ImageError
from crease.params import Spec

IMAGE_SUFFIXES = (".tif", ".tiff", ".png")
DIRECTIONS = ("down", "up", "left", "right")
DOWN = Spec("image direction into the gel", choices=DIRECTIONS)
#: Rotations (number of counter-clockwise quarter turns, as np.rot90) that bring "down" to +row.
_ROT90 = {"down": 0, "up": 2, "left": 1, "right": 3}


def _natural_key(name: str) -> list:
    return [int(t) if t.isdigit() else t.lower() for t in re.split(r"(\d+)", name)]


SCALE_UM = Spec("image scale", unit="um/px", gt=0, le=1e6)


def check_scale(scale_um_per_px: float) -> float:
    """Validate a scale in micrometre per pixel and return it in metre per pixel.

    Raises
    ------
    ConfigError
        If the scale is not a number in ``SCALE_UM`` (``--scale must be a finite number in (0, 1e+06]
        um/px``).
    """
    SCALE_UM.check("--scale", scale_um_per_px)
    return float(scale_um_per_px) * 1e-6


def check_direction(down: str) -> str:
    """Validate the image direction of "down" (into the gel)."""
    return DOWN.check("--down", str(down).lower(), str)


def orient(img: np.ndarray, down: str) -> np.ndarray:
    """Rotate an image so that the given direction ``down`` becomes increasing row index."""
    k = _ROT90[check_direction(down)]
    return np.ascontiguousarray(np.rot90(img, k)) if k else img


def as_greyscale(arr: np.ndarray, where: str) -> np.ndarray:
    """Check the pixel type (8- or 16-bit unsigned) and reduce colour to grey (mean of R, G, B).

    Raises
    ------
    ImageError
        For any other pixel type (float, 32-bit, signed, 1-bit, ...) or a shape that is not an image.
    """
    arr = np.asarray(arr)
    if arr.dtype not in (np.uint8, np.uint16):
        raise ImageError(f"{where}: unsupported pixel type {arr.dtype} "
                         "(8- or 16-bit greyscale expected)")
    if arr.ndim == 3 and arr.shape[-1] in (3, 4):
        arr = np.round(arr[..., :3].astype(np.float32).mean(axis=-1)).astype(arr.dtype)
    elif arr.ndim == 3 and arr.shape[-1] in (1, 2):
        arr = arr[..., 0]  # grey (+ alpha)
    if arr.ndim != 2:
        raise ImageError(f"{where}: expected a 2-D greyscale image, got an array of shape {arr.shape}")
    if min(arr.shape) < 8:
        raise ImageError(f"{where}: image of {arr.shape[0]}x{arr.shape[1]} px is too small")
    return arr


@dataclass(frozen=True)
class FrameRef:
    """Where a frame comes from: ``file`` and, in a multi-page TIFF, the ``page``."""

    index: int  # frame number in the sequence, from 0
    file: Path
    page: int | None = None

    def describe(self) -> str:
        page = f" page {self.page}" if self.page is not None else ""
        return f"{self.file}{page}, frame {self.index}"


class ImageSequence:
    """A lazily read sequence of greyscale frames (``len``, indexing, iteration).

    Build one with :func:`open_sequence`. ``seq[i]`` returns the 2-D array of frame ``i`` (uint8 or
    uint16, not yet oriented); ``seq.ref(i)`` says where it came from.
    """

    def __init__(self, refs: list[FrameRef], source: Path):
        self.refs = refs
        self.source = source

    def __len__(self) -> int:
        return len(self.refs)

    def ref(self, i: int) -> FrameRef:
        return self.refs[i]

    def describe(self, i: int) -> str:
        return self.refs[i].describe()

    def __getitem__(self, i: int) -> np.ndarray:
        if not -len(self.refs) <= i < len(self.refs):
            raise IndexError(f"{self.source}: frame {i} is outside 0-{len(self.refs) - 1}")
        return read_frame(self.refs[i])

    def __iter__(self) -> Iterator[np.ndarray]:
        for i in range(len(self)):
            yield self[i]

    @property
    def files(self) -> list[str]:
        return [str(r.file) for r in self.refs]


class DamagedStackError(ImageError):
    """A TIFF stack declares more frames than it holds, or a frame's data runs past the end of the file."""


@contextmanager
def _quiet_tifffile():
    """tifffile logs a warning per broken page offset; the error raised here says it in one line."""
    logger = logging.getLogger("tifffile")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        logger.setLevel(level)


def _declared_frames(tf, n_pages: int) -> int:
    """The number of frames a TIFF's own metadata declares (tifffile's shaped or ImageJ description);
    the number of pages found if it declares none."""
    page = tf.pages[0]
    per_page = int(np.prod(page.shape)) if page.shape else 1
    if tf.is_shaped and tf.shaped_metadata and "shape" in tf.shaped_metadata[0]:
        total = int(np.prod(tf.shaped_metadata[0]["shape"]))
        return max(n_pages, total // max(per_page, 1))
    if tf.is_imagej and tf.imagej_metadata and "images" in tf.imagej_metadata:
        return max(n_pages, int(tf.imagej_metadata["images"]))
    return n_pages


def _frame_list(frames: list[int]) -> str:
    """``1, 2, 5`` or ``1-5`` (a run), at most a few named."""
    if len(frames) > 2 and frames == list(range(frames[0], frames[-1] + 1)):
        return f"{frames[0]}-{frames[-1]}"
    return ", ".join(str(f) for f in frames[:8]) + (", ..." if len(frames) > 8 else "")


def _tiff_pages(path: Path) -> int:
    """Number of frames of a TIFF file, checked against what the file declares and holds.

    Raises
    ------
    ImageError
        The file cannot be opened as a TIFF.
    DamagedStackError
        A truncated or damaged stack: it declares more frames than it has pages, or a page's data runs
        past the end of the file (the message names the unreadable frames).
    """
    import tifffile

    size = path.stat().st_size
    try:
        with _quiet_tifffile(), tifffile.TiffFile(path) as tf:
            n = len(tf.pages)
            declared = _declared_frames(tf, n) if n else 0
            cut = [i for i, page in enumerate(tf.pages)
                   if any(o + c > size for o, c in zip(page.dataoffsets, page.databytecounts))]
    except Exception as exc:  # tifffile raises many types for broken files
        raise ImageError(f"{path}, frame 0: cannot read TIFF ({type(exc).__name__}: {exc})") from None
    if n == 0:
        raise ImageError(f"{path}, frame 0: cannot read TIFF (no readable image page)")
    bad = sorted(set(cut) | set(range(n, declared)))
    if bad:
        raise DamagedStackError(f"{path}: truncated or damaged TIFF stack: {declared} frames declared, "
                                f"frame{'s' if len(bad) > 1 else ''} {_frame_list(bad)} unreadable "
                                f"(the file ends at byte {size})")
    return n


def read_frame(ref: FrameRef) -> np.ndarray:
    """Read one frame, checked by :func:`as_greyscale`.

    Raises
    ------
    ImageError
        If the file cannot be read or decoded, or its pixel type is not 8/16-bit.
    """
    where = ref.describe()
    suffix = ref.file.suffix.lower()
    try:
        if suffix in (".tif", ".tiff"):
            import tifffile

            with _quiet_tifffile(), tifffile.TiffFile(ref.file) as tf:
                arr = tf.pages[ref.page or 0].asarray()
        else:
            import imageio.v3 as iio

            arr = iio.imread(ref.file, plugin="pillow")
    except ImageError:
        raise
    except Exception as exc:
        msg = str(exc).splitlines()[0] if str(exc) else ""
        raise ImageError(f"{where}: cannot read image ({type(exc).__name__}: {msg})") from None
    return as_greyscale(arr, where)


def open_sequence(path: Path | str) -> ImageSequence:
    """Open a TIFF stack, a single image, or a folder of PNG/TIFF images as a frame sequence.

    Raises
    ------
    ImageError
        If ``path`` does not exist, is not an image, or a folder holds no image files, or a TIFF file
        cannot be opened (the message names the file); :class:`DamagedStackError` if a TIFF stack is
        truncated or damaged (it names the unreadable frames: no stack is analysed as fewer frames).
    """
    p = Path(path)
    if not p.exists():
        raise ImageError(f"{p}: no such file or folder")
    if p.is_dir():
        files = sorted((f for f in p.iterdir() if f.is_file() and not f.name.startswith(".")
                        and f.suffix.lower() in IMAGE_SUFFIXES), key=lambda f: _natural_key(f.name))
        if not files:
            raise ImageError(f"{p}: folder holds no {'/'.join(IMAGE_SUFFIXES)} images")
        refs = []
        for f in files:
            if f.suffix.lower() in (".tif", ".tiff"):
                try:
                    n = _tiff_pages(f)
                except DamagedStackError:
                    raise
                except ImageError:
                    n = 1  # an unreadable file is one (bad) frame; reading it reports the error
                for page in range(n):
                    refs.append(FrameRef(len(refs), f, page if n > 1 else None))
            else:
                refs.append(FrameRef(len(refs), f))
        return ImageSequence(refs, p)
    suffix = p.suffix.lower()
    if suffix not in IMAGE_SUFFIXES:
        raise ImageError(f"{p}, frame 0: not a TIFF or PNG file (suffix '{p.suffix}')")
    if suffix in (".tif", ".tiff"):
        n = _tiff_pages(p)
        return ImageSequence([FrameRef(i, p, i if n > 1 else None) for i in range(n)], p)
    return ImageSequence([FrameRef(0, p)], p)


def frame_size(ref: FrameRef) -> tuple[int, int]:
    """``(rows, columns)`` of a frame from its file's header, without decoding the pixels."""
    where = ref.describe()
    try:
        if ref.file.suffix.lower() in (".tif", ".tiff"):
            import tifffile

            with _quiet_tifffile(), tifffile.TiffFile(ref.file) as tf:
                page = tf.pages[ref.page or 0]
                return int(page.imagelength), int(page.imagewidth)
        from PIL import Image

        with Image.open(ref.file) as im:
            return int(im.size[1]), int(im.size[0])
    except Exception as exc:
        msg = str(exc).splitlines()[0] if str(exc) else ""
        raise ImageError(f"{where}: cannot read image ({type(exc).__name__}: {msg})") from None


def check_frame_sizes(seq: ImageSequence) -> tuple[int, int]:
    """The one frame size of a sequence (from the headers); unreadable frames are left to the reading.

    Raises
    ------
    ImageError
        If the frames have different sizes: the message gives the size of most frames and names the
        others (one line).
    """
    sizes: dict[int, tuple[int, int]] = {}
    for ref in seq.refs:
        try:
            sizes[ref.index] = frame_size(ref)
        except ImageError:
            continue
    if not sizes:
        return (0, 0)
    values = list(sizes.values())
    common = max(set(values), key=values.count)
    odd = [i for i, v in sizes.items() if v != common]
    if odd:
        shown = sorted({sizes[i] for i in odd})[:3]
        raise ImageError(f"{seq.source}: frames of different sizes: {len(values) - len(odd)} frames are "
                         f"{common[0]}x{common[1]} px, frame{'s' if len(odd) > 1 else ''} "
                         f"{_frame_list(odd)} {'are' if len(odd) > 1 else 'is'} "
                         f"{', '.join(f'{r}x{c}' for r, c in shown)} px (one size per sequence: "
                         "leave the odd frames out)")
    return common


def write_tiff_stack(path: Path | str, frames, *, compression: str | None = None) -> None:
    """Write frames (an iterable of 2-D uint8/uint16 arrays) as a multi-page TIFF, atomically."""
    import tifffile

    from crease.io import _atomic_write

    def write(tmp: Path) -> None:
        with tifffile.TiffWriter(tmp) as tw:
            for f in frames:
                tw.write(np.asarray(f), compression=compression, contiguous=compression is None)

    _atomic_write(Path(path), write)


def write_image(path: Path | str, frame: np.ndarray) -> None:
    """Write one 2-D frame as PNG or TIFF (by suffix), atomically."""
    from crease.io import _atomic_write

    p = Path(path)
    arr = np.asarray(frame)
    if p.suffix.lower() in (".tif", ".tiff"):
        import tifffile

        _atomic_write(p, lambda tmp: tifffile.imwrite(tmp, arr))
    else:
        import imageio.v3 as iio

        _atomic_write(p, lambda tmp: iio.imwrite(tmp, arr, extension=".png"))
