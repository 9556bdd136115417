"""Fluorescent particles in the gel: location and linking (trackpy), displacement field, fold length L.

Pipeline (:func:`track_particles`, then :func:`measure_fold` per frame)
-----------------------------------------------------------------------
1. **Locate** the particles of every oriented frame with ``trackpy.locate`` (sub-pixel centroids; the
   feature ``diameter`` is an odd number of pixels, about twice the spot's full width). The minimum
   integrated brightness ``minmass`` is set from the reference frame unless given: a quarter of the
   90th percentile of the feature masses.
2. **Link** the positions into trajectories with ``trackpy.link`` (``search_range`` px per frame,
   ``memory`` frames of absence). Each trajectory present in the reference frame (default the first,
   before deformation) gives the reference position ``P`` and the current position ``p`` of a material
   point: the displacement ``u = p - P`` (Lagrangian; :func:`displacement_grid` interpolates it on a
   grid of the reference configuration).
3. **Fold length.** The crease is located from the particles on either side of the fold. Near the fold
   tip T the deformation is the paper's exact fold solution, eq. (SP) (``crease.theory.fold_solution``:
   ``theta = 2 Theta, r = R/sqrt 2`` about the reference surface point O on the axis, which it maps to
   T). Above the end C of the self-contact the two walls separate as the cusp law ``x = +- w(y)``,
   ``w = A (y - y_C)^(3/2)`` (the paper's universal 3/2 exponent; allowing the opening to fall off
   linearly with the distance from the axis). The model

       p = T + fold(P - O) + (+-w(y), 0) (1 + beta |x - x_T|)

   is fitted by robust least squares to the particles within a few spacings of the axis above T and
   around T (side +- from the reference position relative to O): O, T, A, y_C, beta. ``L = y_C - y_T``.
   A frame whose particles near T do not follow the fold solution (rms residual above
   ``max_fold_rms_px``) has no fold: ``L = 0``; so has one whose surface near T only closes to a wedge:
   the fit near T is made in the incompressible family ``phi' = m phi``, ``r = rho / sqrt m``
   (``m = 2`` the fold solution), and ``m < 2 - wedge_tolerance`` means an open wedge (opening angle
   ``(2 - m) 180 deg``), no contact. The deflection at the axis is that of C,
   ``d = Y_O - y_C`` (the reference surface level minus the height of C).

Coordinates: pixel units internally with ``x`` = column, ``y`` = minus row (up); results in metres.
Accuracy on synthetic creases (:mod:`crease.experiment.synthetic`), see docs/experiment.md.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
from scipy import optimize

from crease.errors import ConfigError, ImageError
from crease.params import Config, Spec, param

#: The reference frame's index (the shadowgraph's ``--reference-frame`` is declared by it too).
FRAME_INDEX = Spec("undeformed reference frame", ge=0, le=10 ** 7)


@dataclass(frozen=True, kw_only=True)
class ParticleOptions(Config):
    """Parameters of particle location, linking and the fold measurement (pixel units)."""

    diameter: int = param(5, "trackpy feature diameter (odd)", unit="px", ge=3, le=101)
    minmass: float | None = param(None, "minimum integrated brightness (default: automatic)", ge=0, le=1e15)
    separation: float | None = param(3.0, "minimum separation of particles", unit="px", gt=0, le=1000)
    percentile: float = param(64.0, "trackpy's brightness percentile of a feature", ge=0, le=100, cli=False)
    search_range: float = param(5.0, "largest displacement between frames", unit="px", gt=0, le=200)
    memory: int = param(2, "frames a particle may vanish and still be linked", unit="frames", ge=0, le=1000)
    reference_frame: int = field(default=0, metadata={"spec": FRAME_INDEX})
    axis_col: float | None = param(None, "column of the symmetry axis (default: found)", unit="px", ge=0,
                                   le=1e6, option="--axis")
    fit_radius_px: float | None = param(None, "particles this close to T fit the fold solution", unit="px",
                                        gt=0, le=1000, cli=False)
    strip_px: float | None = param(None, "half-width of the strip along the axis used for C", unit="px", gt=0,
                                   le=1000, cli=False)
    max_fold_rms_px: float = param(1.0, "largest rms residual of the fold solution near T", unit="px", gt=0,
                                   le=1e3, cli=False)
    wedge_tolerance: float = param(0.03, "m < 2 - this at T: an open wedge, no contact", ge=0, le=1, cli=False)

    def __post_init__(self):
        self.validate()

    def check(self) -> None:
        if int(self.diameter) % 2 == 0:
            raise ConfigError(f"--diameter must be an odd number of pixels in [3, 101] (got {self.diameter})")


# ----------------------------------------------------------------------------------------------------
# location and linking
# ----------------------------------------------------------------------------------------------------


def locate(img: np.ndarray, opts: ParticleOptions, minmass: float) -> "Any":
    """trackpy features of one oriented frame (a DataFrame with ``x`` = column, ``y`` = row, ``mass``)."""
    import trackpy as tp

    tp.quiet()
    kw = {"minmass": minmass, "percentile": opts.percentile}
    if opts.separation is not None:
        kw["separation"] = opts.separation
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # trackpy's pandas deprecation warnings
        return tp.locate(np.asarray(img), int(opts.diameter), engine="python", **kw)


def auto_minmass(img: np.ndarray, opts: ParticleOptions) -> float:
    """Minimum feature mass: a quarter of the 90th percentile of the masses in ``img``."""
    f = locate(img, opts, 0.0)
    if len(f) == 0:
        return 0.0
    return float(0.25 * np.percentile(f["mass"].to_numpy(), 90))


def link(features, opts: ParticleOptions):
    """Link located features (DataFrame with a ``frame`` column) into trajectories (``particle``)."""
    import trackpy as tp

    tp.quiet()
    if len(features) == 0:
        return features.assign(particle=np.zeros(0, dtype=int))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return tp.link(features, opts.search_range, memory=opts.memory, adaptive_stop=0.5,
                       adaptive_step=0.9)


def pairs(tracks, frame: int, reference_frame: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(ids, P, p)``: particles present in both frames, reference and current ``(col, row)``."""
    ref = tracks[tracks["frame"] == reference_frame].set_index("particle")
    cur = tracks[tracks["frame"] == frame].set_index("particle")
    ids = np.intersect1d(ref.index.to_numpy(), cur.index.to_numpy())
    P = ref.loc[ids, ["x", "y"]].to_numpy(dtype=float)
    p = cur.loc[ids, ["x", "y"]].to_numpy(dtype=float)
    return ids, P, p


def typical_spacing(points: np.ndarray) -> float:
    """Median nearest-neighbour distance of a point set."""
    from scipy.spatial import cKDTree

    if len(points) < 3:
        return math.nan
    d, _ = cKDTree(points).query(points, k=2)
    return float(np.median(d[:, 1]))


def displacement_grid(P: np.ndarray, p: np.ndarray, cols: np.ndarray, rows: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The displacement ``u = p - P`` interpolated (piecewise linear) on a grid of the reference frame.

    Returns ``(u_col, u_row)`` of shape ``(len(rows), len(cols))`` in pixels, NaN outside the convex
    hull of the particles.
    """
    C, R = np.meshgrid(cols, rows)
    if len(P) < 3:
        nan = np.full(C.shape, np.nan)
        return nan, nan.copy()
    u = interpolate_linear(P, p - P, np.column_stack([C.ravel(), R.ravel()]))
    return u[:, 0].reshape(C.shape), u[:, 1].reshape(C.shape)


def interpolate_linear(points: np.ndarray, values: np.ndarray, query: np.ndarray) -> np.ndarray:
    """Piecewise-linear interpolation on the Delaunay triangulation of scattered 2-D ``points``.

    ``values`` has shape (n,) or (n, k); NaN outside the convex hull. (matplotlib's triangle finder:
    scipy's ``find_simplex`` walk was pathologically slow, seconds per hundred points, here.)
    """
    import matplotlib.tri as mtri

    values = np.asarray(values, dtype=float)
    vals = values.reshape(len(points), -1)
    tri = mtri.Triangulation(points[:, 0], points[:, 1])
    out = np.empty((len(query), vals.shape[1]))
    finder = tri.get_trifinder()
    for j in range(vals.shape[1]):
        f = mtri.LinearTriInterpolator(tri, vals[:, j], trifinder=finder)
        out[:, j] = np.ma.filled(f(query[:, 0], query[:, 1]).astype(float), np.nan)
    return out.reshape((len(query),) + values.shape[1:])


# ----------------------------------------------------------------------------------------------------
# the fold
# ----------------------------------------------------------------------------------------------------


def _fold(P: np.ndarray, O, T) -> np.ndarray:
    """Fold solution (SP) about O (reference) -> T (current), up-positive pixel coordinates."""
    from crease.theory.fold_solution import fold_map

    X = P[:, 0] - O[0]
    Y = np.minimum(P[:, 1] - O[1], 0.0)
    x, y = fold_map(X, Y)
    return np.column_stack([T[0] + x, T[1] + y])


def _wedge(P: np.ndarray, O, T, m: float) -> np.ndarray:
    """The incompressible family ``phi' = m phi``, ``r = rho / sqrt(m)`` (m = 2: the fold solution;
    m < 2: the surface near T closes only to a wedge of opening angle ``(2 - m) 180 deg``, no contact)."""
    X = P[:, 0] - O[0]
    Y = np.minimum(P[:, 1] - O[1], 0.0)
    rho = np.hypot(X, Y)
    phi = np.arctan2(X, -Y) * m
    r = rho / math.sqrt(m)
    return np.column_stack([T[0] + r * np.sin(phi), T[1] - r * np.cos(phi)])


def _crease(P: np.ndarray, O, T, A, yC, beta) -> np.ndarray:
    q = _fold(P, O, T)
    side = np.sign(P[:, 0] - O[0])
    w = A * np.clip(q[:, 1] - yC, 0.0, None) ** 1.5 * (1.0 + beta * np.abs(q[:, 0] - T[0]))
    q[:, 0] += side * w
    return q


@dataclass
class FoldMeasurement:
    """The fold of one frame, pixel units (``x`` = column, ``y`` = minus row, up)."""

    ok: bool
    reason: str = ""
    L_px: float = math.nan
    tip: tuple[float, float] = (math.nan, math.nan)  # T (current)
    origin: tuple[float, float] = (math.nan, math.nan)  # O (reference)
    y_C: float = math.nan
    opening: float = math.nan  # A, px^(-1/2)
    beta: float = math.nan
    fold_rms_px: float = math.nan
    crease_rms_px: float = math.nan
    n_tip: int = 0
    n_strip: int = 0
    folded: bool = False

    @property
    def d_px(self) -> float:
        """Depth of C below the reference surface level (the deflection at the axis)."""
        return self.origin[1] - self.y_C if self.folded else math.nan

    @property
    def tip_depth_px(self) -> float:
        return self.origin[1] - self.tip[1]


def estimate_axis(P: np.ndarray, p: np.ndarray) -> float:
    """Reference column of the symmetry axis: material moves toward it from both sides.

    The column ``c`` that minimises the number of particles with ``(X - c) u_x > 0`` among those that
    move by more than a third of the largest horizontal displacements.
    """
    ux = (p[:, 0] - P[:, 0])
    ux = ux - np.median(ux)
    thr = max(0.3, 0.3 * float(np.percentile(np.abs(ux), 95)))
    m = np.abs(ux) > thr
    if np.count_nonzero(m) < 4:
        return math.nan
    X, s = P[m, 0], np.sign(ux[m])
    order = np.argsort(X)
    X, s = X[order], s[order]
    # wrong if left of c and moving left (s<0), or right of c and moving right (s>0)
    left_wrong = np.concatenate([[0], np.cumsum(s < 0)])
    right_wrong = np.concatenate([np.cumsum((s > 0)[::-1])[::-1], [0]])
    cost = left_wrong + right_wrong
    best = np.flatnonzero(cost == cost.min())
    k = int(best[len(best) // 2])
    lo = X[k - 1] if k > 0 else X[0]
    hi = X[k] if k < len(X) else X[-1]
    return float(0.5 * (lo + hi))


def measure_fold(P_rc: np.ndarray, p_rc: np.ndarray, opts: ParticleOptions = ParticleOptions(), *,
                 guess: FoldMeasurement | None = None, spacing: float | None = None,
                 axis_col: float | None = None) -> FoldMeasurement:
    """Locate the fold T-C of one frame from reference and current particle positions ``(col, row)``.

    Parameters
    ----------
    P_rc, p_rc : ndarray (n, 2)
        Reference and current positions (column, row) of the same particles.
    guess : FoldMeasurement, optional
        The previous frame's result (starting point; the fit region follows it).
    spacing : float, optional
        Typical particle spacing in the reference frame (default: measured).
    axis_col : float, optional
        Column of the axis (default ``opts.axis_col``, else from the displacements).
    """
    P = np.column_stack([P_rc[:, 0], -P_rc[:, 1]])
    p = np.column_stack([p_rc[:, 0], -p_rc[:, 1]])
    n = len(P)
    if n < 10:
        return FoldMeasurement(ok=False, reason=f"only {n} tracked particles")
    sp = spacing if spacing is not None and math.isfinite(spacing) else typical_spacing(P)
    axis = axis_col if axis_col is not None else opts.axis_col
    if guess is not None and guess.folded and math.isfinite(guess.origin[0]):
        O0 = np.array(guess.origin, dtype=float)
        T0 = np.array(guess.tip, dtype=float)
        L0 = guess.L_px
    else:
        Xa = axis if axis is not None else estimate_axis(P, p)
        if not math.isfinite(Xa):
            return FoldMeasurement(ok=True, reason="no displacement toward an axis", L_px=0.0)
        near_axis = np.abs(P[:, 0] - Xa) < 15 * sp
        if np.count_nonzero(near_axis) < 10:
            return FoldMeasurement(ok=False, reason="too few particles near the axis")
        Ytop = float(np.percentile(P[near_axis, 1], 99.5))
        O0 = np.array([Xa, Ytop + 0.3 * sp])
        k = np.argsort(np.hypot(P[:, 0] - O0[0], P[:, 1] - O0[1]))[:4]
        T0 = np.median(p[k], axis=0)
        L0 = 4 * sp
    R_T = opts.fit_radius_px or max(3.0 * sp, 0.7 * L0 if math.isfinite(L0) else 0.0)
    R_T = max(R_T, 3.0 * sp)
    if guess is None or not guess.folded:
        # an open furrow: air right above the tip, gel below it -> no contact
        dist0 = np.hypot(p[:, 0] - T0[0], p[:, 1] - T0[1])
        up = np.count_nonzero((dist0 < R_T) & (p[:, 1] > T0[1] + 0.5 * sp))
        down_ = np.count_nonzero((dist0 < R_T) & (p[:, 1] < T0[1] - 0.5 * sp))
        if up < 0.25 * max(down_, 1):
            return FoldMeasurement(ok=True, reason="no fold (air above the tip: an open furrow)",
                                   L_px=0.0, tip=tuple(T0), origin=tuple(O0))

    # 1. the fold solution near T
    O, T = O0.copy(), T0.copy()
    rms, sel = math.inf, None
    for _ in range(3):
        sel = np.hypot(p[:, 0] - T[0], p[:, 1] - T[1]) < R_T
        if np.count_nonzero(sel) < 6:
            return FoldMeasurement(ok=False, reason=f"only {np.count_nonzero(sel)} particles within "
                                   f"{R_T:.0f} px of the fold tip", n_tip=int(np.count_nonzero(sel)))
        Ps, ps = P[sel], p[sel]

        def res_fold(q):
            return (_wedge(Ps, q[:2], q[2:4], q[4]) - ps).ravel()

        sol = optimize.least_squares(res_fold, np.concatenate([O, T, [2.0 - 1e-6]]), loss="soft_l1",
                                     f_scale=0.5, bounds=([-np.inf] * 4 + [1.0], [np.inf] * 4 + [2.0]))
        O, T, m = sol.x[:2], sol.x[2:4], float(sol.x[4])
        r = res_fold(sol.x)
        rms = float(np.sqrt(np.median(r ** 2)))
    n_tip = int(np.count_nonzero(sel))
    if not rms <= opts.max_fold_rms_px:
        return FoldMeasurement(ok=True, reason=f"no fold (fold-solution rms {rms:.2f} px)", L_px=0.0,
                               fold_rms_px=rms, n_tip=n_tip, tip=tuple(T), origin=tuple(O))
    if m < 2.0 - opts.wedge_tolerance:
        return FoldMeasurement(ok=True, reason=f"no contact (the surface closes to a wedge of "
                               f"{(2.0 - m) * 180:.1f} deg at T)", L_px=0.0, fold_rms_px=rms,
                               n_tip=n_tip, tip=tuple(T), origin=tuple(O))

    # 2. the end C of the contact: scan y_C with the opening linear, then refine everything
    ws = opts.strip_px or 2.5 * sp
    top = float(np.max(p[np.abs(p[:, 0] - T[0]) < ws, 1])) if np.any(np.abs(p[:, 0] - T[0]) < ws) else T[1]
    h_top = top - T[1]
    if h_top < 3 * sp:
        return FoldMeasurement(ok=False, reason="no particles above the fold tip", fold_rms_px=rms,
                               n_tip=n_tip, tip=tuple(T), origin=tuple(O))
    y_hi = T[1] + (min(h_top, max(2.5 * L0, L0 + 12 * sp)) if math.isfinite(L0) else h_top)
    yC, A, beta = T[1], 0.0, 0.0
    for _ in range(2):
        strip = (np.abs(p[:, 0] - T[0]) < ws) & (p[:, 1] > T[1] + 0.25 * sp) & (p[:, 1] < y_hi)
        if np.count_nonzero(strip) < 8:
            return FoldMeasurement(ok=False, reason="too few particles along the fold", fold_rms_px=rms,
                                   n_tip=n_tip, tip=tuple(T), origin=tuple(O))
        Pm, pm = P[strip], p[strip]
        q = _fold(Pm, O, T)
        side = np.sign(Pm[:, 0] - O[0])
        dx = pm[:, 0] - q[:, 0]
        aq = np.abs(q[:, 0] - T[0])
        # all candidates at once: dx = c1 b + c2 b |x| with b = +-(y - y_C)_+^(3/2), least squares
        # for (c1, c2) per candidate, the best candidate by the L1 misfit (robust to mislinks)
        yc = np.arange(T[1], max(y_hi - 2 * sp, T[1] + 0.25), 0.25)
        b = side[None, :] * np.clip(q[None, :, 1] - yc[:, None], 0.0, None) ** 1.5
        s11 = np.sum(b * b, axis=1)
        s12 = np.sum(b * b * aq, axis=1)
        s22 = np.sum(b * b * aq * aq, axis=1)
        r1 = b @ dx
        r2 = (b * aq) @ dx
        det = s11 * s22 - s12 ** 2
        good = det > 1e-12 * np.maximum(s11 * s22, 1e-300)
        det = np.where(good, det, 1.0)
        c1 = np.where(good, (s22 * r1 - s12 * r2) / det, 0.0)
        c2 = np.where(good, (s11 * r2 - s12 * r1) / det, 0.0)
        misfit = np.sum(np.abs(c1[:, None] * b + c2[:, None] * b * aq - dx), axis=1)
        misfit = np.where(good, misfit, np.inf)
        k = int(np.argmin(misfit))
        yC = float(yc[k]) if np.isfinite(misfit[k]) else float(T[1])
        A = float(c1[k])
        beta = float(c2[k] / c1[k]) if c1[k] != 0 else 0.0
        L_est = yC - T[1]
        y_new = T[1] + min(h_top, L_est + max(L_est, 12 * sp))
        if abs(y_new - y_hi) < sp:
            break
        y_hi = y_new
    use = (np.abs(p[:, 0] - T[0]) < ws) & (p[:, 1] > T[1] + 0.25 * sp) & (p[:, 1] < y_hi)
    use |= np.hypot(p[:, 0] - T[0], p[:, 1] - T[1]) < R_T
    Pu, pu = P[use], p[use]

    def res_crease(z):
        return (_crease(Pu, z[0:2], z[2:4], z[4], z[5], z[6]) - pu).ravel()

    z0 = np.concatenate([O, T, [max(A, 1e-4), yC, beta]])
    lo = [-np.inf] * 4 + [0.0, -np.inf, -1.0 / max(ws, 1.0)]
    hi = [np.inf] * 7
    z0[6] = float(np.clip(z0[6], lo[6] * 0.99, 1.0))
    try:
        sol = optimize.least_squares(res_crease, z0, loss="soft_l1", f_scale=0.3, bounds=(lo, hi))
        z = sol.x
    except ValueError:
        z = z0
    O, T = z[0:2], z[2:4]
    A, yC, beta = float(z[4]), float(z[5]), float(z[6])
    crms = float(np.sqrt(np.median(res_crease(z) ** 2)))
    L = max(yC - T[1], 0.0)
    if yC > y_hi - 2 * sp:
        return FoldMeasurement(ok=False, reason="the end C of the contact lies beyond the tracked "
                               "particles", fold_rms_px=rms, tip=tuple(T), origin=tuple(O), n_tip=n_tip)
    return FoldMeasurement(ok=True, L_px=float(L), tip=(float(T[0]), float(T[1])),
                           origin=(float(O[0]), float(O[1])), y_C=float(T[1] + L), opening=A, beta=beta,
                           fold_rms_px=rms, crease_rms_px=crms, n_tip=n_tip,
                           n_strip=int(np.count_nonzero(use)), folded=L > 0)


# ----------------------------------------------------------------------------------------------------
# a whole sequence
# ----------------------------------------------------------------------------------------------------


@dataclass
class ParticleResult:
    """Tracks and per-frame fold measurements of a particle sequence (pixel units)."""

    tracks: Any  # pandas DataFrame: frame, particle, x (col), y (row), mass, ...
    folds: list[FoldMeasurement | None]
    rejected: list[dict] = field(default_factory=list)
    shape: tuple[int, int] = (0, 0)
    spacing_px: float = math.nan
    minmass: float = math.nan
    n_frames: int = 0


def track_particles(seq, *, down: str = "down", opts: ParticleOptions = ParticleOptions(),
                    strict: bool = False, progress: Callable[[int], None] | None = None
                    ) -> ParticleResult:
    """Locate and link the particles of an image sequence and measure the fold in every frame.

    Frames that cannot be read are rejected (listed in ``rejected`` with the reason) unless ``strict``,
    in which case the :class:`ImageError` propagates. The reference frame must be readable.
    """
    import pandas as pd

    from crease.experiment.images import orient

    n = len(seq)
    if opts.reference_frame >= n:
        raise ConfigError(f"--reference-frame: {opts.reference_frame} is beyond the last frame {n - 1}")
    try:
        ref_img = orient(seq[opts.reference_frame], down)
    except ImageError as exc:
        raise ImageError(f"reference frame unusable: {exc}") from None
    minmass = opts.minmass if opts.minmass is not None else auto_minmass(ref_img, opts)
    feats, rejected = [], []
    shape = ref_img.shape
    for i in range(n):
        try:
            img = ref_img if i == opts.reference_frame else orient(seq[i], down)
            if img.shape != shape:
                raise ImageError(f"{seq.describe(i)}: frame size {img.shape[0]}x{img.shape[1]} differs "
                                 f"from the reference frame's {shape[0]}x{shape[1]}")
            f = locate(img, opts, minmass)
            if len(f) < 10:
                raise ImageError(f"{seq.describe(i)}: only {len(f)} particles found")
            f = f.assign(frame=i)
            feats.append(f)
        except ImageError as exc:
            if strict:
                raise
            rejected.append({"frame": i, "where": seq.describe(i), "reason": str(exc)})
        if progress is not None:
            progress(i)
    if not feats:
        raise ImageError(f"{seq.source}: no frame has particles")
    tracks = link(pd.concat(feats, ignore_index=True), opts)
    bad = {r["frame"] for r in rejected}
    ref_pts = tracks[tracks["frame"] == opts.reference_frame][["x", "y"]].to_numpy(float)
    spacing = typical_spacing(ref_pts)
    folds: list[FoldMeasurement | None] = []
    prev = None
    axis = opts.axis_col
    for i in range(n):
        if i in bad:
            folds.append(None)
            continue
        _, P, p = pairs(tracks, i, opts.reference_frame)
        m = measure_fold(P, p, opts, guess=prev, spacing=spacing, axis_col=axis)
        folds.append(m)
        if m.ok and m.folded:
            prev = m
            if axis is None:
                axis = m.origin[0]
    return ParticleResult(tracks=tracks, folds=folds, rejected=rejected, shape=shape,
                          spacing_px=spacing, minmass=minmass, n_frames=n)
