"""Synthetic experiments with known ground truth: shadowgraphs of a furrow, images of tracked particles.

Shadowgraph
-----------
The gel fills the region below its free surface ``y = h(x)`` (``y`` up, from the reference level, the
axis at ``x = 0``). An analytic furrow (:class:`FurrowShape`) follows the paper's cusp curve, eq. (3),
near its tip (lengths in units of ``ell``)::

    x = eps s + s^3 / (2^(3/2) a),   Y = s^2 / 2,   eps = (kappa ell)^(-1/2),

and joins the flat reference level far away: ``h = -d + d F(Y/d)`` with ``F(u) = u (1 + u^8)^(-1/8)``.
``F(u) = u - u^9/8 + ...``, so the tip curvature is exactly ``kappa``, the tip depth exactly ``d``, and
the profile is the cusp curve to better than 1e-3 relative where ``Y < d/2``. Any other half-profile (a
simulated ``surface_x``, ``surface_y``, for instance) can be rendered with :func:`render_shadowgraph`.

The image is rendered as the imaging chain makes it: the exact area fraction of gel in each pixel
(each pixel column split into ``supersample`` sub-columns, each integrated exactly in the vertical),
two grey levels (air bright, gel dark by default), a Gaussian blur of ``blur_px`` (the optics' point
spread), additive Gaussian noise with ``SNR = |I_air - I_gel| / sigma_noise``, and quantisation to 8 or
16 bit.

Particles
---------
:func:`crease_map` is an analytic crease of fold length ``L``: the fold solution of the paper, eq. (SP)
(``theta = 2 Theta``, ``r = R / sqrt 2``; incompressible) about the fold tip T, which folds the
reference surface onto the symmetry axis above T, followed by the shear ``x -> x +- w(y)`` with
``w = A (y - y_C)^(3/2)`` above ``C = T + L`` (area preserving) that opens the cusp above the contact.
Particles (Gaussian spots) are placed at random in the reference gel and moved by the map, or by any
displacement field given as a callable or as samples (:func:`field_from_samples`).

Every writer here saves the ground truth beside the images (``truth.json``; the shadowgraph's exact
edge curves also in ``truth.nc``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
from scipy import ndimage as ndi

from crease.errors import ConfigError
from crease.experiment.checks import check_output_folder
from crease.params import Spec

SQRT2 = math.sqrt(2.0)
FLATTEN_POWER = 8.0

#: The rendering parameters (the command line's options are declared by them); SIZE, FRAMES and SEED
#: are integers.
SIZE = Spec("image size (square)", unit="px", ge=32, le=8192)
FRAMES = Spec("number of frames", ge=1, le=10000)
BLUR = Spec("Gaussian blur sigma", unit="px", ge=0, le=20)
SNR = Spec("signal to noise ratio", gt=0, le=1e6)
SPACING = Spec("mean particle spacing", unit="px", ge=2, le=1000)
SEED = Spec("random seed", ge=0, le=2 ** 63 - 1)
FORMAT = Spec("image format", choices=("tiff-stack", "png", "tiff"))
BITS = Spec("bit depth", choices=(8, 16))


def _start_sequence(out, shape, n_frames: int, snr: float, seed: int):
    """Check what every synthetic sequence needs (frame size, count, SNR, seed, a writable output
    folder), then make the folder: ``(out, (rows, cols), rng)``."""
    for v in shape:
        SIZE.check("--size", v, int)
    FRAMES.check("--frames", n_frames, int)
    SNR.check("--snr", snr)
    SEED.check("--seed", seed, int)
    out = check_output_folder(out)
    out.mkdir(exist_ok=True)
    return out, (int(shape[0]), int(shape[1])), np.random.default_rng(seed)


# ----------------------------------------------------------------------------------------------------
# shadowgraph: profiles
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FurrowShape:
    """An analytic furrow: the cusp curve near the tip joined to a flat far field (SI units).

    Attributes
    ----------
    d : float
        Depth of the tip below the reference level [m] (the deflection, positive inward).
    kappa : float
        Tip curvature [1/m].
    a : float
        Opening parameter of the cusp curve, paper eq. (3), lengths in units of ``ell``.
    ell : float
        The length unit of ``a`` [m] (the inclusion gap).
    """

    d: float
    kappa: float
    a: float = 1.2
    ell: float = 2.4e-3

    def __post_init__(self):
        for name in ("d", "kappa", "a", "ell"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"FurrowShape.{name}: must be positive and finite, got {v}")

    @property
    def eps(self) -> float:
        """The cusp parameter ``eps = (kappa ell)^(-1/2)`` (lengths in ell)."""
        return (self.kappa * self.ell) ** -0.5

    def curve(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The half-profile at cusp parameters ``s >= 0`` (``s`` in ``ell^(1/2)``): ``(x, h)`` [m]."""
        s = np.asarray(s, dtype=float)
        x = self.ell * (self.eps * s + s ** 3 / (2.0 ** 1.5 * self.a))
        u = self.ell * 0.5 * s ** 2 / self.d
        F = u * (1.0 + u ** FLATTEN_POWER) ** (-1.0 / FLATTEN_POWER)
        return x, -self.d + self.d * F

    def dense(self, x_max: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
        """The half-profile sampled from the tip to ``x >= x_max`` with arc-length steps ``<= spacing``.

        Returns ``(x, h)`` [m], ``x`` increasing from 0.
        """
        # the curve is steep near the tip: choose s so that arc-length steps are uniform
        s_end = 1.0
        while self.curve(np.array([s_end]))[0][0] < x_max or self.ell * 0.5 * s_end ** 2 < 6 * self.d:
            s_end *= 1.5
        s = np.linspace(0.0, s_end, 4001)
        x, h = self.curve(s)
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(h)))])
        n = int(min(max(arc[-1] / spacing, 100), 2_000_000)) + 1
        s_u = np.interp(np.linspace(0.0, arc[-1], n), arc, s)
        return self.curve(s_u)


def dip_profile(kind: str, *, tip_radius: float, depth: float, x_max: float,
                n: int = 20001) -> tuple[np.ndarray, np.ndarray]:
    """A smooth symmetric furrow that is not the similarity shape: a half-profile ``(x, h)`` [m] for
    :func:`render_shadowgraph`, with tip curvature exactly ``1/tip_radius`` and tip depth ``depth``.

    ``kind``: ``"gaussian"`` (``h = -D exp(-x^2 / (2 w^2))``, ``w^2 = R D``) or ``"sech"``
    (``h = -D sech^2(x / w)``, ``w^2 = 2 R D``). Sampled on ``n`` points from 0 to ``x_max``.
    """
    for name, v in (("tip_radius", tip_radius), ("depth", depth), ("x_max", x_max)):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(f"dip_profile: {name} must be positive and finite, got {v}")
    x = np.linspace(0.0, x_max, n)
    if kind == "gaussian":
        w = math.sqrt(tip_radius * depth)
        return x, -depth * np.exp(-np.minimum(0.5 * (x / w) ** 2, 600.0))
    if kind == "sech":
        w = math.sqrt(2.0 * tip_radius * depth)
        return x, -depth / np.cosh(np.minimum(x / w, 40.0)) ** 2
    raise ConfigError(f"dip_profile: kind must be 'gaussian' or 'sech', got {kind!r}")


def cusp_law_shapes(d: np.ndarray, *, k: float, d_c: float, a: float, ell: float) -> list[FurrowShape]:
    """Furrows on the paper's divergence law, eq. (1): ``kappa = k ell / (d_c - d)^2`` [SI]."""
    d = np.asarray(d, dtype=float)
    if np.any(d >= d_c):
        raise ConfigError(f"cusp_law_shapes: every d must be below d_c = {d_c:g} m")
    return [FurrowShape(float(di), float(k * ell / (d_c - di) ** 2), a, ell) for di in d]


# ----------------------------------------------------------------------------------------------------
# shadowgraph: rendering
# ----------------------------------------------------------------------------------------------------


def gel_fraction(x_half: np.ndarray, h_half: np.ndarray, shape: tuple[int, int], *, scale: float,
                 axis_col: float, ref_row: float, supersample: int = 32) -> np.ndarray:
    """Area fraction of gel in each pixel, for the mirror-symmetric surface ``y = h(|x|)``.

    ``x_half`` (increasing from 0) and ``h_half`` [m] give the half-profile; ``scale`` is metre per
    pixel; the axis lies at column ``axis_col`` and the reference level at row ``ref_row`` (pixel
    centres at integer coordinates). Beyond the last point the surface continues flat.
    """
    H, W = shape
    n = int(supersample)
    cols = (np.arange(W)[:, None] - 0.5 + (np.arange(n)[None, :] + 0.5) / n)  # (W, n) sub-columns
    xs = np.abs(cols - axis_col) * scale
    rs = ref_row - np.interp(xs, x_half, h_half) / scale  # surface row of each sub-column
    frac = np.empty((H, W), dtype=np.float64)
    lo = np.floor(rs.min(axis=1) - 0.5).astype(int)
    hi = np.ceil(rs.max(axis=1) + 0.5).astype(int)
    rows = np.arange(H)
    for c in range(W):
        r0, r1 = max(lo[c], 0), min(hi[c], H - 1)
        frac[:r0, c] = 0.0
        frac[r1 + 1:, c] = 1.0
        if r1 >= r0:
            band = rows[r0:r1 + 1, None] + 0.5 - rs[c][None, :]
            frac[r0:r1 + 1, c] = np.clip(band, 0.0, 1.0).mean(axis=1)
    return frac


def expose(frac: np.ndarray, *, blur_px: float = 1.5, snr: float = 20.0, levels=(0.25, 0.75),
           bit_depth: int = 16, rng: np.random.Generator | None = None,
           gel_level_index: int = 0) -> np.ndarray:
    """Turn a gel-fraction map into a camera image: grey levels, blur, noise, quantisation.

    ``levels`` are the fractions of full scale of (gel, air); ``snr = |I_air - I_gel| / sigma``
    (``inf`` for no noise; otherwise in :data:`SNR`); ``blur_px`` in :data:`BLUR`.
    """
    BITS.check("--bits", bit_depth, int)
    BLUR.check("blur_px", blur_px)
    if snr != math.inf:  # inf: no noise
        SNR.check("snr", snr)
    rng = rng if rng is not None else np.random.default_rng(0)
    full = 255.0 if bit_depth == 8 else 65535.0
    gel, air = levels
    img = (air + (gel - air) * frac) * full
    if blur_px > 0:
        img = ndi.gaussian_filter(img, blur_px, mode="nearest")
    if np.isfinite(snr) and snr > 0:
        img = img + rng.standard_normal(img.shape) * (abs(air - gel) * full / snr)
    img = np.clip(np.rint(img), 0, full)
    return img.astype(np.uint8 if bit_depth == 8 else np.uint16)


@dataclass
class ShadowgraphTruth:
    """Ground truth of one rendered shadowgraph (pixel coordinates of the oriented image)."""

    d: float  # m
    kappa: float  # 1/m
    a: float
    ell: float
    scale: float  # m/px
    axis_col: float
    ref_row: float
    tip_row: float
    tip_radius_px: float
    blur_px: float
    snr: float
    edge_cols: np.ndarray = field(repr=False, default=None)  # the exact edge, dense, both sides
    edge_rows: np.ndarray = field(repr=False, default=None)

    def to_dict(self) -> dict:
        out = asdict(self)
        out.pop("edge_cols")
        out.pop("edge_rows")
        return out


def render_shadowgraph(profile, shape: tuple[int, int] = (512, 512), *, scale: float = 10e-6,
                       axis_col: float | None = None, ref_row: float | None = None,
                       blur_px: float = 1.5, snr: float = 20.0, bit_depth: int = 16,
                       levels=(0.25, 0.75), supersample: int = 32,
                       rng: np.random.Generator | None = None) -> tuple[np.ndarray, ShadowgraphTruth]:
    """Render one shadowgraph (gel below air) of a furrow.

    Parameters
    ----------
    profile : FurrowShape or (x, h)
        The analytic furrow, or a half-profile ``x >= 0`` (increasing), ``h`` [m] from the reference
        level (up positive; the tip at ``h = -d``), e.g. a simulation's ``surface_x, surface_y``.
    shape : (rows, cols)
    scale : float
        Metre per pixel.
    axis_col, ref_row : float, optional
        Column of the axis (default: the middle, offset by 0.3 px so that it does not fall on a pixel
        centre) and row of the reference level (default: 30 % from the top).
    blur_px, snr, bit_depth, levels, supersample, rng
        See :func:`expose` and :func:`gel_fraction`.

    Returns
    -------
    image : ndarray (uint8 or uint16)
    truth : ShadowgraphTruth
    """
    H, W = shape
    axis_col = (W - 1) / 2 + 0.3 if axis_col is None else float(axis_col)
    ref_row = 0.3 * H + 0.17 if ref_row is None else float(ref_row)
    x_max = (W + 2) * scale
    if isinstance(profile, FurrowShape):
        x, h = profile.dense(x_max, 0.02 * scale)
        d, kappa, a, ell = profile.d, profile.kappa, profile.a, profile.ell
    else:
        x, h = (np.asarray(v, dtype=float) for v in profile)
        keep = np.isfinite(x) & np.isfinite(h)
        x, h = x[keep], h[keep]
        if x.size < 2 or np.any(np.diff(x) <= 0) or x[0] < 0:
            raise ConfigError("render_shadowgraph: the half-profile x must start at >= 0 and increase")
        d = float(-h[0])
        # curvature at the tip from a parabola through the first points (for the record only)
        m = min(x.size, 5)
        c2 = np.polyfit(x[:m] ** 2, h[:m], 1)[0]
        kappa, a, ell = float(2 * c2), math.nan, math.nan
    frac = gel_fraction(x, h, shape, scale=scale, axis_col=axis_col, ref_row=ref_row,
                        supersample=supersample)
    img = expose(frac, blur_px=blur_px, snr=snr, levels=levels, bit_depth=bit_depth, rng=rng)
    inside = x <= x_max
    xe, he = x[inside], h[inside]
    edge_cols = np.concatenate([axis_col - xe[::-1] / scale, axis_col + xe[1:] / scale])
    edge_rows = np.concatenate([ref_row - he[::-1] / scale, ref_row - he[1:] / scale])
    truth = ShadowgraphTruth(d=d, kappa=kappa, a=a, ell=ell, scale=scale, axis_col=axis_col,
                             ref_row=ref_row, tip_row=ref_row + d / scale,
                             tip_radius_px=1.0 / (kappa * scale) if kappa > 0 else math.inf,
                             blur_px=blur_px, snr=snr, edge_cols=edge_cols, edge_rows=edge_rows)
    return img, truth


def edge_errors(points_rc: np.ndarray, truth: ShadowgraphTruth) -> np.ndarray:
    """Distance [px] of each measured edge point ``(row, col)`` from the exact edge curve."""
    from scipy.spatial import cKDTree

    curve = np.column_stack([truth.edge_rows, truth.edge_cols])
    tree = cKDTree(curve)
    dist, j = tree.query(np.asarray(points_rc, dtype=float))
    # refine: distance to the two segments adjacent to the nearest vertex
    best = dist.copy()
    for k in (-1, 0):
        j0 = np.clip(j + k, 0, len(curve) - 2)
        p0, p1 = curve[j0], curve[j0 + 1]
        seg = p1 - p0
        t = np.clip(np.einsum("ij,ij->i", points_rc - p0, seg) / np.einsum("ij,ij->i", seg, seg), 0, 1)
        proj = p0 + t[:, None] * seg
        best = np.minimum(best, np.hypot(*(points_rc - proj).T))
    return best


# ----------------------------------------------------------------------------------------------------
# shadowgraph: sequences on disk
# ----------------------------------------------------------------------------------------------------



def _write_frames(out: Path, stack_name: str, frames, fmt: str) -> Path:
    """Write a frame sequence as one TIFF stack ``out/stack_name`` or as ``out/frames/frame_NNNNN``."""
    from crease.experiment.images import write_image, write_tiff_stack

    FORMAT.check("--format", fmt, str)
    if fmt == "tiff-stack":
        target = out / stack_name
        write_tiff_stack(target, frames)
    else:
        target = out / "frames"
        ext = ".png" if fmt == "png" else ".tif"
        for i, img in enumerate(frames):
            write_image(target / f"frame_{i:05d}{ext}", img)
    return target

def write_shadowgraph_sequence(out: Path | str, shapes: Sequence[FurrowShape | None], *,
                               shape: tuple[int, int] = (512, 512), scale: float = 10e-6,
                               blur_px: float = 1.5, snr: float = 20.0, bit_depth: int = 16,
                               fmt: str = "tiff-stack", seed: int = 0, axis_col: float | None = None,
                               ref_row: float | None = None, progress: Callable | None = None) -> Path:
    """Render a sequence of furrows and write it with its ground truth.

    A ``None`` in ``shapes`` is a flat surface (a reference frame before deformation).
    ``fmt``: ``"tiff-stack"`` (``out/shadowgraph.tif``), ``"png"`` or ``"tiff"`` (one file per frame,
    ``out/frame_00000.png``, ...). The ground truth goes to ``out/truth.json`` (per frame ``d`` [m],
    ``kappa`` [1/m], tip radius [px], tip position, and the rendering parameters) and ``out/truth.nc``
    (the exact edge of every frame, pixel coordinates). Returns the path to analyse (the stack or the
    folder).
    """
    import xarray as xr

    from crease.io import write_dataset_atomic, write_json_atomic

    BLUR.check("--blur", blur_px)
    out, shape, rng = _start_sequence(out, shape, len(shapes), snr, seed)
    truths: list[ShadowgraphTruth] = []

    def frames():
        for i, sh in enumerate(shapes):
            if sh is None:  # a flat surface: the reference frame before deformation
                sh = (np.array([0.0, 10.0 * shape[1] * scale]), np.zeros(2))
            img, t = render_shadowgraph(sh, shape, scale=scale, blur_px=blur_px, snr=snr,
                                        bit_depth=bit_depth, rng=rng, axis_col=axis_col,
                                        ref_row=ref_row)
            truths.append(t)
            if progress is not None:
                progress(i)
            yield img

    target = _write_frames(out, "shadowgraph.tif", frames(), fmt)

    # keep the file small: the edge at ~0.25 px spacing is plenty for distances (segments refine it)
    stride = max(1, int(round(0.25 / 0.02)))
    cols = [t.edge_cols[::stride] for t in truths]
    rows = [t.edge_rows[::stride] for t in truths]
    n_edge = max(c.size for c in cols)

    def pad(v):
        o = np.full(n_edge, np.nan)
        o[:v.size] = v
        return o

    ds = xr.Dataset(
        {"edge_col": (("frame", "point"), np.stack([pad(c) for c in cols])),
         "edge_row": (("frame", "point"), np.stack([pad(r) for r in rows])),
         "d": ("frame", np.array([t.d for t in truths]), {"units": "m"}),
         "kappa": ("frame", np.array([t.kappa for t in truths]), {"units": "1/m"})},
        attrs={"scale": scale, "description": "exact gel-air edge of each synthetic frame (px)"})
    write_dataset_atomic(out / "truth.nc", ds)
    write_json_atomic(out / "truth.json", {
        "kind": "synthetic shadowgraph", "images": str(target.name), "n_frames": len(truths),
        "shape": list(shape), "scale_m_per_px": scale, "scale_um_per_px": scale * 1e6,
        "blur_px": blur_px, "snr": snr, "bit_depth": bit_depth, "seed": seed,
        "snr_definition": "|I_air - I_gel| / sigma_noise",
        "frames": [t.to_dict() for t in truths]})
    return target


# ----------------------------------------------------------------------------------------------------
# particles: an analytic crease and its displacement field
# ----------------------------------------------------------------------------------------------------


def _taper(rho: np.ndarray, rho1: float, rho2: float) -> np.ndarray:
    z = np.clip((rho - rho1) / (rho2 - rho1), 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(np.pi * z))


@dataclass(frozen=True)
class CreaseField:
    """An analytic crease, pixel units, reference origin O = the surface point on the axis.

    Reference coordinates ``(X, Y)``: ``X`` from the axis, ``Y`` up from the reference surface (the gel
    is ``Y < 0``). Within ``rho1`` of O the map is the fold solution of the paper, eq. (SP), at
    ``t = 1`` (``phi' = (1 + t) phi``, ``r^2 = rho^2 / (1 + t)``: incompressible for every ``t``, the
    reference surface folds onto the axis at ``t = 1``); it is tapered to the identity at ``rho2``. The
    fold tip T (the image of O) is moved down by ``depth t``; above ``C = T + L`` the shear
    ``x -> x +- opening (y - y_C)^(3/2)`` opens the cusp. At ``t = 1`` the self-contact T-C has length
    ``L`` exactly; for ``t < 1`` the surface is an open wedge (no contact, ``L = 0``).
    """

    L: float
    opening: float = 0.06  # px^(-1/2): wall x = opening (y - y_C)^(3/2)
    depth: float = 60.0
    rho1: float = 90.0
    rho2: float = 200.0
    t: float = 1.0
    opening_decay: float = math.inf  # px: the opening decays as exp(-|x|/decay) away from the axis

    @property
    def fold_length(self) -> float:
        return float(self.L) if self.t >= 1.0 else 0.0

    def _r(self, rho: np.ndarray) -> np.ndarray:
        grid = np.linspace(0.0, max(float(np.max(rho)), self.rho2) * 1.001 + 1.0, 4001)
        m = 1.0 + self.t * _taper(grid, self.rho1, self.rho2)
        f = 2 * grid / m
        r2 = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(grid))])
        return np.sqrt(np.interp(rho, grid, r2))

    def __call__(self, X: np.ndarray, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Current position ``(x, y)`` of reference points ``(X, Y)`` (px, axis at 0, up positive)."""
        X = np.asarray(X, dtype=float)
        Y = np.minimum(np.asarray(Y, dtype=float), 0.0)
        rho = np.hypot(X, Y)
        phi = np.arctan2(X, -Y)
        g = _taper(rho, self.rho1, self.rho2)
        phi1 = phi * (1.0 + self.t * g)
        r = self._r(rho)
        x = r * np.sin(phi1)
        y = -r * np.cos(phi1)
        open_ = self.opening * np.clip(y - self.L, 0.0, None) ** 1.5 * g
        if math.isfinite(self.opening_decay):
            open_ = open_ * np.exp(-np.abs(x) / self.opening_decay)
        x = x + np.sign(X) * open_
        y = y - self.depth * self.t * g
        return x, y

    @property
    def tip(self) -> tuple[float, float]:
        """Current position of the fold tip T (px, relative to O)."""
        return 0.0, -self.depth * self.t


def field_from_samples(X: np.ndarray, Y: np.ndarray, ux: np.ndarray, uy: np.ndarray) -> Callable:
    """A displacement field given at scattered reference points (a simulation's nodes), as a map.

    Returns ``f(X, Y) -> (x, y)`` by piecewise-linear interpolation of the displacement (NaN outside the
    sampled region). Any units, the same for all arguments.
    """
    from crease.experiment.particles import interpolate_linear

    pts = np.column_stack([np.ravel(X), np.ravel(Y)]).astype(float)
    vals = np.column_stack([np.ravel(ux), np.ravel(uy)]).astype(float)

    def f(Xq, Yq):
        u = interpolate_linear(pts, vals, np.column_stack([np.ravel(Xq), np.ravel(Yq)]))
        return np.ravel(Xq) + u[:, 0], np.ravel(Yq) + u[:, 1]

    return f


def seed_particles(n_rows: int, n_cols: int, *, spacing: float, rng: np.random.Generator,
                   x_range: tuple[float, float], y_range: tuple[float, float],
                   jitter: float = 0.35) -> tuple[np.ndarray, np.ndarray]:
    """Reference positions: a jittered triangular lattice of ``spacing`` filling the given ranges."""
    dy = spacing * math.sqrt(3) / 2
    ys = np.arange(y_range[0], y_range[1], dy)
    X, Y = [], []
    for j, y in enumerate(ys):
        xs = np.arange(x_range[0] + (0.5 * spacing if j % 2 else 0.0), x_range[1], spacing)
        X.append(xs)
        Y.append(np.full(xs.size, y))
    X, Y = np.concatenate(X), np.concatenate(Y)
    X = X + rng.uniform(-jitter, jitter, X.size) * spacing
    Y = Y + rng.uniform(-jitter, jitter, Y.size) * spacing
    return X, Y


def render_particles(rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int], *,
                     sigma_px: float = 1.1, amplitude: np.ndarray | float = 1.0, background: float = 0.05,
                     snr: float = 20.0, blur_px: float = 0.0, bit_depth: int = 16,
                     rng: np.random.Generator | None = None) -> np.ndarray:
    """A fluorescence image of Gaussian spots (``snr`` = spot peak / noise sigma)."""
    rng = rng if rng is not None else np.random.default_rng(0)
    H, W = shape
    sig = math.hypot(sigma_px, blur_px)
    half = int(math.ceil(4 * sig))
    off = np.arange(-half, half + 1)
    inside = (rows > -half) & (rows < H + half) & (cols > -half) & (cols < W + half)
    rows, cols = rows[inside], cols[inside]
    amp = np.broadcast_to(np.asarray(amplitude, dtype=float), inside.shape)[inside]
    r0, c0 = np.round(rows).astype(int), np.round(cols).astype(int)
    rr = r0[:, None, None] + off[None, :, None]
    cc = c0[:, None, None] + off[None, None, :]
    val = amp[:, None, None] * np.exp(-((rr - rows[:, None, None]) ** 2 + (cc - cols[:, None, None]) ** 2)
                                      / (2 * sig ** 2))
    ok = (rr >= 0) & (rr < H) & (cc >= 0) & (cc < W)
    img = np.zeros(shape)
    np.add.at(img, (np.broadcast_to(rr, val.shape)[ok], np.broadcast_to(cc, val.shape)[ok]), val[ok])
    full = 255.0 if bit_depth == 8 else 65535.0
    peak = 0.6 * full
    img = (background + img) * peak
    if np.isfinite(snr) and snr > 0:
        img = img + rng.standard_normal(shape) * (peak / snr)
    img = np.clip(np.rint(img), 0, full)
    return img.astype(np.uint8 if bit_depth == 8 else np.uint16)


def crease_sequence(L_values: Sequence[float], *, n_ramp: int = 40, **kwargs) -> list[CreaseField]:
    """A deformation history: ``n_ramp`` frames folding the surface (``t`` from 0 to 1, no contact yet),
    then one frame per fold length in ``L_values`` (px). Small steps, so that particles can be linked."""
    L_values = [float(v) for v in L_values]
    if not L_values:
        raise ConfigError("crease_sequence: give at least one fold length")
    ramp = [CreaseField(L=L_values[0], t=float(t), **kwargs)
            for t in np.linspace(0.0, 1.0, n_ramp, endpoint=False)] if n_ramp > 0 else []
    return ramp + [CreaseField(L=L, t=1.0, **kwargs) for L in L_values]


def write_particle_sequence(out: Path | str, fields: Sequence[Callable], *,
                            shape: tuple[int, int] = (256, 256), scale: float = 10e-6,
                            spacing: float = 7.0, sigma_px: float = 1.1, snr: float = 20.0,
                            bit_depth: int = 16, fmt: str = "tiff-stack", seed: int = 0,
                            origin: tuple[float, float] | None = None,
                            progress: Callable | None = None) -> Path:
    """Render particle images of a deformation history and write them with the ground truth.

    ``fields`` are maps ``(X, Y) -> (x, y)`` in pixels about the reference surface point O on the axis
    (up positive), e.g. :class:`CreaseField` or :func:`field_from_samples`; frame ``i`` shows the
    particles moved by ``fields[i]``. O lies at image ``origin = (row, col)`` (default: 40 % of the
    height, the middle column + 0.3). Writes ``particles.tif`` (or ``frames/``), ``truth.json`` (per
    frame the fold length ``L`` [px and m] where the field knows it, T and C in image coordinates) and
    ``truth.nc`` (every particle's image position in every frame). Returns the path to analyse.
    """
    import xarray as xr

    from crease.io import write_dataset_atomic, write_json_atomic

    SPACING.check("--spacing", spacing)
    out, (H, W), rng = _start_sequence(out, shape, len(fields), snr, seed)
    row0, col0 = origin if origin is not None else (0.4 * H + 0.21, (W - 1) / 2 + 0.3)
    X, Y = seed_particles(0, 0, spacing=spacing, rng=rng, x_range=(-1.5 * W, 1.5 * W),
                          y_range=(-1.5 * H - row0, -0.05 * spacing))
    amp = rng.uniform(0.7, 1.0, X.size)
    rows_all, cols_all, frames_truth = [], [], []
    for f in fields:
        x, y = f(X, Y)
        rows_all.append(row0 - np.asarray(y))
        cols_all.append(col0 + np.asarray(x))
        entry: dict = {}
        if isinstance(f, CreaseField):
            tx, ty = f.tip
            entry = {"L_px": f.fold_length, "L": f.fold_length * scale, "t": f.t,
                     "tip_row": row0 - ty, "tip_col": col0 + tx,
                     "C_row": row0 - (ty + f.fold_length), "d_C_px": -(ty + f.fold_length)
                     if f.t >= 1 else math.nan}
        frames_truth.append(entry)

    def frames():
        for i, (r, c) in enumerate(zip(rows_all, cols_all)):
            if progress is not None:
                progress(i)
            yield render_particles(r, c, shape, sigma_px=sigma_px, amplitude=amp, snr=snr,
                                   bit_depth=bit_depth, rng=rng)

    target = _write_frames(out, "particles.tif", frames(), fmt)
    visible = np.zeros(X.size, dtype=bool)
    for r, c in zip(rows_all, cols_all):
        visible |= (r > -2) & (r < H + 1) & (c > -2) & (c < W + 1)
    ds = xr.Dataset({"row": (("frame", "particle"), np.stack(rows_all)[:, visible]),
                     "col": (("frame", "particle"), np.stack(cols_all)[:, visible]),
                     "X": ("particle", X[visible]), "Y": ("particle", Y[visible])},
                    attrs={"origin_row": row0, "origin_col": col0, "scale": scale})
    write_dataset_atomic(out / "truth.nc", ds)
    write_json_atomic(out / "truth.json", {
        "kind": "synthetic particles", "images": target.name, "n_frames": len(fields),
        "shape": list(shape), "scale_m_per_px": scale, "scale_um_per_px": scale * 1e6,
        "spacing_px": spacing, "sigma_px": sigma_px, "snr": snr, "snr_definition":
        "spot peak / sigma_noise", "bit_depth": bit_depth, "seed": seed,
        "origin_row": row0, "origin_col": col0, "frames": frames_truth})
    return target
