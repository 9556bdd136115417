"""Shadowgraph frames -> the gel-air edge, the tip, the deflection ``d`` and the tip curvature ``kappa``.

Method (one oriented frame: gel below air, see :func:`crease.experiment.images.orient`)
---------------------------------------------------------------------------------------
1. **Levels.** The frame is smoothed with a Gaussian of ``smooth_px`` (default 1 px) to beat the noise
   down; Otsu's threshold splits the pixels into the two phases, whose medians are the grey levels of
   gel and air; the edge is their mid level. Which phase is the air is read off the top rows.
2. **Edge.** The edge is the mid-level iso-contour of the smoothed frame, traced by marching squares
   (``skimage.measure.find_contours``, linear interpolation between pixel centres: sub-pixel). A traced
   contour, unlike a column-by-column search, follows the steep walls of a sharp furrow as precisely as
   its flat far field. The edge is the longest contour that crosses the frame from the left to the right
   border; a frame without one is rejected (the reason names it).
3. **Blur.** The width ``sigma`` of the edge (optics + pixel + smoothing) is measured on the flat far
   field: an error function fitted to the column profiles across the edge in the outer tenth of the
   frame on each side.
4. **Tip and kappa, model-free.** Near its lowest point the edge is fitted, in orthogonal distance,
   with a general smooth tip ``x = x0 + sum_{j=1..5} c_j s^j``, ``y = y0 + s^2/2`` (tip curvature
   ``1/c_1^2``; :func:`fit_local_tip`). The mid-level contour of a blurred edge is displaced toward its
   centre of curvature by ``sigma^2 kappa(s) / 2`` (to first order: the blur is a heat flow of time
   ``sigma^2/2``, under which a level set moves by its curvature); the fitted model includes that
   displacement, so ``kappa`` and the tip are those of the true, unblurred edge. The window is chosen
   from the tip radius: ``local_window_radii`` (4) radii above the tip, at most
   ``local_depth_fraction`` (0.3) of the depth, widened while the curvature stays the same within its
   error. The result is :attr:`FrameResult.kappa` (NaN with ``kappa_reason`` if not determined).
5. **The similarity shape beside it.** The paper's cusp curve, eq. (3) (``x = x0 + eps s + s^3/(2^(3/2)
   A)``, ``y = y0 + s^2/2``, tip curvature ``1/eps^2``), four parameters, the same blur model, on the
   edge within ``window_radii`` tip radii (default 6, at least ``min_window_px`` = 8 px) above the tip
   and never more than half of the depth: :attr:`FrameResult.kappa_cusp`; the fitted opening ``A``
   converts to the paper's ``a`` (lengths in ``ell``) as ``a = A / sqrt(ell_px)`` (NaN with
   ``a_reason`` where the fit does not determine it).
6. **Deflection.** ``d`` is the depth of the tip (of the local fit; of the cusp fit where the local fit
   is not determined) below the reference level: either the far-field level of the same frame (a
   straight line fitted to the edge in the outer tenth of the frame on each side, evaluated at the tip
   column), or the edge of a reference frame (default the first frame) interpolated at the tip column.

Accuracy (measured with :mod:`crease.experiment.synthetic`, blur 1.5 px, SNR 20; see docs/experiment.md):
edge RMS about 0.05 px, ``d`` better than 0.1 px; ``kappa`` within 2 % on Gaussian and sech^2 dips of
tip radii 30-200 px (scatter about 1 %), where the cusp-shape fit is off by 2.5-8 %; on the cusp shape
``kappa_cusp`` is within about 1 % for tip radii of 10 px and more, ``kappa`` within a few per cent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import ndimage as ndi
from scipy import optimize, special

from crease.errors import ImageError
from crease.params import Config, param

C3 = 2.0 ** 1.5  # x = eps s + s^3 / (C3 A)
#: A frame whose lowest edge point lies less than this below the far field is flat (no furrow).
FLAT_DEPTH_PX = 2.0


@dataclass(frozen=True, kw_only=True)
class ShadowgraphOptions(Config):
    """Parameters of the shadowgraph analysis (pixel units unless said otherwise)."""

    smooth_px: float = param(1.0, "Gaussian smoothing before tracing the edge", unit="px", ge=0, le=20,
                             option="--smooth")
    window_radii: float = param(6.0, "window of the cusp-shape fit, in tip radii above the tip",
                                unit="tip radii", gt=0, le=1000, option="--window")
    min_window_px: float = param(8.0, "smallest window of the cusp-shape fit", unit="px", gt=0, cli=False)
    max_window_fraction: float = param(0.5, "largest window, a fraction of the tip's depth below the far "
                                       "field", gt=0, cli=False)
    far_field_fraction: float = param(0.1, "far field: this fraction of the frame width on each side", gt=0,
                                      lt=0.5, cli=False)
    blur_correction: bool = param(True, "first-order blur correction of kappa", cli=False)
    blur_px: float | None = param(None, "optical blur sigma (default: measured on the far field)", unit="px",
                                  ge=0, le=20, option="--blur")
    fit_tilt: bool = param(False, "also fit a tilt of the furrow axis", flag="--tilt/--no-tilt",
                           option="--tilt")
    min_contrast_snr: float = param(3.0, "smallest contrast of the edge, in noise sigmas", gt=0, cli=False)
    a0: float = param(1.0, "starting value of the opening a (lengths in ell)", gt=0, cli=False)
    # model-free tip fit: x = x0 + sum_{j<=degree} c_j s^j, y = y0 + s^2/2, in a window this many tip
    # radii above the tip and at most this fraction of its depth
    local_degree: int = param(5, "degree of the model-free tip fit", ge=1, le=9, cli=False)
    local_window_radii: float = param(4.0, "window of the model-free tip fit", unit="tip radii", gt=0,
                                      cli=False)
    local_depth_fraction: float = param(0.3, "largest window of the model-free tip fit, a fraction of the "
                                        "depth", gt=0, le=1, cli=False)

    def __post_init__(self):
        self.validate()


@dataclass
class Edge:
    """The traced gel-air edge of one frame (oriented pixel coordinates, left to right)."""

    rows: np.ndarray
    cols: np.ndarray
    gel_level: float
    air_level: float
    width_px: float  # sigma of the edge profile (blur), NaN if not measured


@dataclass
class TipFit:
    """Cusp-curve fit near the tip, pixel units (``y`` up = minus row)."""

    col: float
    row: float
    eps: float  # px^(1/2)
    A: float  # px^(1/2)
    tilt: float  # rad
    kappa_px: float  # 1/px
    kappa_err_px: float
    A_err: float
    residual_px: float  # rms orthogonal residual
    n_points: int
    window_px: float


@dataclass
class FrameResult:
    """Result for one frame; ``ok`` False means rejected, with ``reason``. SI units unless ``_px``."""

    index: int
    where: str
    ok: bool
    reason: str = ""
    d: float = math.nan
    kappa: float = math.nan  # model-free: the local fit at the tip (LocalTipFit); NaN if undetermined
    kappa_err: float = math.nan
    kappa_reason: str = ""  # why kappa is not determined
    kappa_cusp: float = math.nan  # the similarity (cusp-curve) shape fit near the tip (TipFit)
    kappa_cusp_err: float = math.nan
    kappa_cusp_reason: str = ""
    a: float = math.nan  # its opening; NaN if not determined (a_reason)
    a_err: float = math.nan
    a_reason: str = ""
    tip_col: float = math.nan
    tip_row: float = math.nan
    ref_row: float = math.nan
    edge_width_px: float = math.nan
    fit_residual_px: float = math.nan
    fit_points: int = 0
    window_px: float = math.nan
    local_window_px: float = math.nan
    local_points: int = 0
    profile_x: np.ndarray = field(default=None, repr=False)  # m, from the axis outward
    profile_y: np.ndarray = field(default=None, repr=False)  # m, from the reference level, up
    edge: Edge | None = field(default=None, repr=False)

    def record(self) -> dict[str, Any]:
        return {"frame": self.index, "where": self.where, "ok": self.ok, "reason": self.reason}


# ----------------------------------------------------------------------------------------------------
# edge
# ----------------------------------------------------------------------------------------------------


def _levels(sm: np.ndarray) -> tuple[float, float]:
    """Grey levels ``(gel, air)`` of a smoothed frame (gel below air)."""
    from skimage.filters import threshold_otsu

    sub = sm[::4, ::4]
    if float(sub.max()) == float(sub.min()):
        v = float(sub.flat[0])
        return v, v
    t = threshold_otsu(sub)
    lo = float(np.median(sub[sub <= t]))
    hi = float(np.median(sub[sub > t])) if np.any(sub > t) else lo
    nb = max(2, sm.shape[0] // 20)
    top = float(np.median(sm[:nb]))  # the top rows are air (the gel lies below its surface level)
    gel, air = (hi, lo) if abs(top - lo) < abs(top - hi) else (lo, hi)
    return gel, air


def _noise_sigma(img: np.ndarray) -> float:
    """Pixel noise of a raw frame (MAD of horizontal second differences)."""
    sub = img[::2, :].astype(np.float32)
    dd = sub[:, 2:] - 2 * sub[:, 1:-1] + sub[:, :-2]
    return float(1.4826 * np.median(np.abs(dd - np.median(dd))) / math.sqrt(6.0))


def find_edge(img: np.ndarray, opts: ShadowgraphOptions = ShadowgraphOptions(),
              where: str = "frame") -> Edge:
    """Trace the gel-air edge of an oriented frame (gel below air).

    Raises
    ------
    ImageError
        ``"{where}: no gel-air edge ..."`` if the frame has no contrast, or no contour crosses the frame
        from the left to the right border (the message says which).
    """
    from skimage.measure import find_contours

    raw = np.asarray(img, dtype=np.float32)
    sm = ndi.gaussian_filter(raw, opts.smooth_px, mode="nearest") if opts.smooth_px > 0 else raw
    H, W = sm.shape
    gel, air = _levels(sm)
    noise = _noise_sigma(raw)
    if not abs(air - gel) > opts.min_contrast_snr * max(noise, 1e-12) or air == gel:
        raise ImageError(f"{where}: no gel-air edge (no contrast: levels {gel:.4g} and {air:.4g}, "
                         f"noise {noise:.3g})")
    mid = 0.5 * (gel + air)
    contours = find_contours(sm, mid)
    best, span_best = None, (math.nan, math.nan)
    for c in contours:
        cmin, cmax = float(c[:, 1].min()), float(c[:, 1].max())
        if best is None or (cmax - cmin) > span_best[1] - span_best[0]:
            span_best = (cmin, cmax)
        if cmin <= 0.5 and cmax >= W - 1.5 and (best is None or len(c) > len(best)):
            best = c
    if best is None:
        if not contours:
            raise ImageError(f"{where}: no gel-air edge (no mid-level contour in the frame)")
        for c in sorted(contours, key=len, reverse=True)[:4]:
            ends = c[[0, -1], 0]
            if len(c) > 10 and (np.any(ends >= H - 1.5) or np.any(ends <= 0.5)):
                side = "bottom" if np.any(ends >= H - 1.5) else "top"
                raise ImageError(f"{where}: the gel-air edge leaves the frame through the {side} border "
                                 "(is the tip in view?)")
        raise ImageError(f"{where}: no gel-air edge across the frame (the widest contour spans columns "
                         f"{span_best[0]:.0f}-{span_best[1]:.0f} of 0-{W - 1}; is the gel below the "
                         "air, and the edge in view?)")
    if best[0, 1] > best[-1, 1]:
        best = best[::-1]
    rows, cols = best[:, 0].copy(), best[:, 1].copy()
    touches = (rows <= 0.5) | (rows >= H - 1.5)
    if np.any(touches[2:-2]):
        side = "bottom" if np.any(rows[2:-2] >= H - 1.5) else "top"
        raise ImageError(f"{where}: the gel-air edge leaves the frame through the {side} border")
    width = math.nan
    if opts.blur_px is None:
        width = _edge_width(sm, rows, cols, gel, air, opts.far_field_fraction)
    else:
        width = math.sqrt(opts.blur_px ** 2 + opts.smooth_px ** 2 + 1.0 / 12.0)
    return Edge(rows=rows, cols=cols, gel_level=gel, air_level=air, width_px=width)


def _edge_width(sm, rows, cols, gel, air, frac) -> float:
    """sigma [px] of the edge profile across the edge (erf fit, one sigma shared by many columns).

    Uses the contour vertices on integer columns where the edge is nearly horizontal (slope below
    0.3); the profile along a column is wider by ``1/cos(slope angle)``, which is divided out.
    """
    H, W = sm.shape
    slope = np.gradient(rows) / np.where(np.abs(np.gradient(cols)) > 1e-9, np.gradient(cols), np.nan)
    on_col = np.abs(cols - np.round(cols)) < 1e-6
    flat = on_col & (np.abs(slope) < 0.3)
    if np.count_nonzero(flat) < 10:
        return math.nan
    idx = np.flatnonzero(flat)
    if idx.size > 400:
        idx = idx[np.linspace(0, idx.size - 1, 400).astype(int)]
    cf, rf, cos = np.round(cols[idx]).astype(int), rows[idx], 1.0 / np.sqrt(1.0 + slope[idx] ** 2)
    offs = np.arange(-7, 8)
    rr = np.round(rf).astype(int)[:, None] + offs[None, :]
    ok = (rr.min(axis=1) >= 0) & (rr.max(axis=1) < H)
    cf, rf, rr, cos = cf[ok], rf[ok], rr[ok], cos[ok]
    if cf.size < 10:
        return math.nan
    prof = sm[rr, cf[:, None]]
    z = ((prof - air) / (gel - air)).ravel()  # 0 in air (above), 1 in gel (below)
    t = ((rr - rf[:, None]) * cos[:, None]).ravel()  # distance across the edge

    def res(p):
        return 0.5 * (1 + special.erf(t / (math.sqrt(2) * p[0]))) - z

    try:
        sol = optimize.least_squares(res, [1.5], bounds=([0.05], [20.0]))
    except Exception:  # pragma: no cover
        return math.nan
    return float(sol.x[0])


# ----------------------------------------------------------------------------------------------------
# cusp-curve fit near the tip
# ----------------------------------------------------------------------------------------------------


def _curve(s, eps, A):
    X = eps * s + s ** 3 / (C3 * A)
    Y = 0.5 * s ** 2
    X1 = eps + 3 * s ** 2 / (C3 * A)
    Y1 = s
    X2 = 6 * s / (C3 * A)
    return X, Y, X1, Y1, X2


def _poly_curve(coef):
    """The tip curve ``x = sum_j coef[j-1] s^j``, ``y = s^2 / 2``: a function of ``s`` returning it and
    its derivatives (as :func:`_curve`)."""
    from numpy.polynomial import polynomial as P

    c0 = np.concatenate([[0.0], coef])
    c1 = P.polyder(c0)
    c2 = P.polyder(c1)

    def curve(s):
        return P.polyval(s, c0), 0.5 * s ** 2, P.polyval(s, c1), s, P.polyval(s, c2)

    return curve


def _project(px, py, curve, s0):
    """Foot points ``s`` on the (tip-centred, unrotated) curve nearest to points (px, py);
    ``curve(s)`` returns ``X, Y, X', Y', X''`` (``Y = s^2/2``)."""
    s = s0.copy()
    for _ in range(8):
        X, Y, X1, Y1, X2 = curve(s)
        g = (X - px) * X1 + (Y - py) * Y1
        gp = X1 ** 2 + Y1 ** 2 + (X - px) * X2 + (Y - py) * 1.0
        gp = np.where(gp > 1e-12, gp, X1 ** 2 + Y1 ** 2)
        step = g / gp
        s = s - step
        if np.max(np.abs(step)) < 1e-10:
            break
    return s


def _initial_s(px, py, curve, eps):
    """Nearest foot point on a coarse grid of s (robust start for :func:`_project`)."""
    smax = math.sqrt(2 * max(float(np.max(py)), 1.0)) * 1.5 + 3 * eps
    grid = np.linspace(-smax, smax, 801)
    X, Y = curve(grid)[:2]
    d2 = (px[:, None] - X[None, :]) ** 2 + (py[:, None] - Y[None, :]) ** 2
    return grid[np.argmin(d2, axis=1)]


def _blurred_distance(qx, qy, s, curve, s2):
    """Signed normal distance of points from the curve's mid-level contour under a blur of variance
    ``2 s2``: the curve displaced toward its centre of curvature by ``s2 kappa(s)``."""
    X, Y, X1, Y1, X2 = curve(s)
    norm = np.hypot(X1, Y1)
    nx, ny = -Y1 / norm, X1 / norm  # left normal: toward the air at the tip
    dist = (qx - X) * nx + (qy - Y) * ny
    if s2 > 0:
        dist = dist - s2 * (X1 * 1.0 - Y1 * X2) / norm ** 3
    return dist


def fit_cusp_tip(rows: np.ndarray, cols: np.ndarray, *, sigma_px: float = 0.0,
                 fit_tilt: bool = False, guess: tuple[float, float, float, float] | None = None,
                 window_px: float = math.nan, A0: float | None = None) -> TipFit:
    """Fit the cusp curve, paper eq. (3), to edge points near a tip (orthogonal distance).

    Parameters
    ----------
    rows, cols : ndarray
        Edge points (oriented pixel coordinates; the tip is the lowest part, largest row).
    sigma_px : float
        Width of the edge blur; the mid-level contour is modelled as the cusp curve displaced toward its
        centre of curvature by ``sigma^2 kappa / 2`` (0: no blur correction).
    fit_tilt : bool
        Also fit a rotation of the curve about its tip.
    guess : (col, row, eps, A), optional
        Starting point (pixel units); by default from the lowest point and a parabola, and ``A0``.
    A0 : float, optional
        Starting opening ``A`` [px^(1/2)] (``a sqrt(ell_px)``; default from the width of the window).
        The fit keeps ``A`` within a factor ``e^7`` of its start: a window much smaller than the tip
        radius does not constrain it, and without a bound it runs off to the parabola limit.

    Returns
    -------
    TipFit
    """
    px_all = np.asarray(cols, dtype=float)
    py_all = -np.asarray(rows, dtype=float)
    if guess is None:
        i = int(np.argmax(rows))
        c0, r0 = float(cols[i]), float(rows[i])
        near = (r0 - rows) < 3.0
        if np.count_nonzero(near) >= 3:
            cc = np.polyfit(px_all[near] - c0, py_all[near] + r0, 2)
            R0 = 1.0 / max(2 * cc[0], 1e-3)
        else:
            R0 = 1.0
        eps0 = math.sqrt(max(R0, 0.05))
        if A0 is None:
            h = float(np.max(py_all) + r0)
            half = 0.5 * (float(np.max(px_all) - np.min(px_all)))
            lin = eps0 * math.sqrt(2 * h)
            A0 = h ** 1.5 / (half - lin) if half > 1.2 * lin else 10.0 * h ** 0.5
        guess = (c0, r0, eps0, A0)
    c0, r0, eps0, A0 = guess
    s2 = 0.5 * sigma_px ** 2
    state = {"s": None}

    def unpack(p):
        tilt = p[4] if fit_tilt else 0.0
        return p[0], p[1], math.exp(p[2]), math.exp(p[3]), tilt

    def residual(p):
        x0, y0, eps, A, tilt = unpack(p)
        ct, st = math.cos(tilt), math.sin(tilt)
        dx, dy = px_all - x0, py_all - y0
        qx, qy = ct * dx + st * dy, -st * dx + ct * dy  # into the curve's frame

        def curve(s):
            return _curve(s, eps, A)

        if state["s"] is None:
            state["s"] = _initial_s(qx, qy, curve, eps)
        state["s"] = _project(qx, qy, curve, state["s"])
        return _blurred_distance(qx, qy, state["s"], curve, s2)

    p0 = [c0, -r0, math.log(eps0), math.log(A0)] + ([0.0] if fit_tilt else [])
    lA = math.log(A0 if A0 is not None and A0 > 0 else guess[3])
    lo = [-np.inf, -np.inf, -np.inf, lA - 7.0] + ([-0.5] if fit_tilt else [])
    hi = [np.inf, np.inf, np.inf, lA + 7.0] + ([0.5] if fit_tilt else [])
    p0[3] = float(np.clip(p0[3], lo[3] + 1e-6, hi[3] - 1e-6))
    sol = optimize.least_squares(residual, p0, method="trf", loss="soft_l1", f_scale=0.3,
                                 bounds=(lo, hi),
                                 x_scale=[1.0, 1.0, 0.1, 0.1] + ([0.01] if fit_tilt else []))
    x0, y0, eps, A, tilt = unpack(sol.x)
    r = residual(sol.x)
    n, m = r.size, sol.x.size
    rms = float(np.sqrt(np.mean(r ** 2)))
    kerr, Aerr = math.nan, math.nan
    try:
        J = sol.jac
        cov = np.linalg.inv(J.T @ J) * (np.sum(r ** 2) / max(n - m, 1))
        kerr = 2.0 / eps ** 2 * math.sqrt(max(cov[2, 2], 0.0))  # d kappa = -2 kappa d log eps
        Aerr = A * math.sqrt(max(cov[3, 3], 0.0))
    except np.linalg.LinAlgError:
        pass
    return TipFit(col=float(x0), row=float(-y0), eps=float(eps), A=float(A), tilt=float(tilt),
                  kappa_px=float(1.0 / eps ** 2), kappa_err_px=float(kerr), A_err=float(Aerr),
                  residual_px=rms, n_points=int(n), window_px=float(window_px))


def _tip_segment(rows, cols, i_tip, height):
    """Indices of the contiguous edge points around ``i_tip`` within ``height`` px above the tip."""
    r_tip = rows[i_tip]
    inside = (r_tip - rows) <= height
    lo = i_tip
    while lo > 0 and inside[lo - 1]:
        lo -= 1
    hi = i_tip
    while hi < len(rows) - 1 and inside[hi + 1]:
        hi += 1
    return slice(lo, hi + 1)


def fit_tip(edge: Edge, opts: ShadowgraphOptions, *, depth_px: float, where: str,
            A0: float | None = None) -> TipFit:
    """Locate the tip and fit ``kappa`` on the window near it (iterating the window on the radius)."""
    rows, cols = edge.rows, edge.cols
    i_tip = int(np.argmax(rows))
    sigma = edge.width_px if (opts.blur_correction and math.isfinite(edge.width_px)) else 0.0
    max_h = opts.max_window_fraction * depth_px
    if not max_h >= 2.0:
        raise ImageError(f"{where}: no furrow (the tip lies only {depth_px:.2f} px below the far field)")
    # first guess of the radius: parabola through the lowest points
    window = min(max(opts.min_window_px, 3.0), max_h)
    fit = None
    for _ in range(4):
        seg = _tip_segment(rows, cols, i_tip, window)
        if seg.stop - seg.start < 8:
            raise ImageError(f"{where}: too few edge points near the tip ({seg.stop - seg.start})")
        guess = None if fit is None else (fit.col, fit.row, fit.eps, fit.A)
        fit = fit_cusp_tip(rows[seg], cols[seg], sigma_px=sigma, fit_tilt=opts.fit_tilt, guess=guess,
                           window_px=window, A0=A0)
        new = min(max(opts.window_radii / fit.kappa_px, opts.min_window_px), max_h)
        if abs(new - window) < 0.05 * window:
            window = new
            break
        window = new
    fit.window_px = window
    if not (math.isfinite(fit.kappa_px) and fit.kappa_px > 0):
        raise ImageError(f"{where}: the tip fit failed (kappa {fit.kappa_px})")
    W = float(np.max(cols))
    if fit.col < 2 or fit.col > W - 2:
        raise ImageError(f"{where}: the tip lies at the frame border (column {fit.col:.1f})")
    return fit


@dataclass
class LocalTipFit:
    """Model-free fit of the edge near its extremum, pixel units (``y`` up = minus row).

    The edge near the tip is the curve ``x = x0 + sum_j c_j s^j`` (``j = 1..degree``),
    ``y = y0 + s^2/2``: any smooth tip whose height grows monotonically away from it on both sides has
    this form (``s`` is the signed square root of twice the height above the tip), whatever its shape
    farther out; the curvature at the tip is ``1/c_1^2``. ``ok`` False: not determined, ``reason``.
    """

    ok: bool
    reason: str = ""
    col: float = math.nan
    row: float = math.nan
    kappa_px: float = math.nan
    kappa_err_px: float = math.nan
    residual_px: float = math.nan
    n_points: int = 0
    window_px: float = math.nan  # height of the window above the tip
    coef: tuple[float, ...] = ()  # c_2 .. c_degree (a warm start for the next fit)


def fit_local_curve(rows: np.ndarray, cols: np.ndarray, *, degree: int = 5, sigma_px: float = 0.0,
                    guess: tuple[float, float, float], coef: tuple[float, ...] = ()) -> LocalTipFit:
    """Fit ``x = x0 + sum_{j=1..degree} c_j s^j``, ``y = y0 + s^2/2`` to edge points (orthogonal
    distance, the blur displacement ``sigma^2 kappa(s)/2`` modelled as in :func:`fit_cusp_tip`).

    ``guess`` is ``(col, row, R)``: the tip and its radius [px]; ``coef`` optional starting values of
    ``c_2, c_3, ...`` (default 0). Returns a :class:`LocalTipFit` (not checked: see
    :func:`fit_local_tip`).
    """
    px_all = np.asarray(cols, dtype=float)
    py_all = -np.asarray(rows, dtype=float)
    c0, r0, R0 = guess
    s2 = 0.5 * sigma_px ** 2
    state = {"s": None}

    def unpack(p):
        return p[0], p[1], np.concatenate([[math.exp(p[2])], p[3:]])

    def residual(p):
        x0, y0, coef = unpack(p)
        qx, qy = px_all - x0, py_all - y0
        curve = _poly_curve(coef)
        if state["s"] is None:
            state["s"] = _initial_s(qx, qy, curve, coef[0])
        state["s"] = _project(qx, qy, curve, state["s"])
        return _blurred_distance(qx, qy, state["s"], curve, s2)

    start = (list(coef) + [0.0] * degree)[:degree - 1]
    p0 = np.array([c0, -r0, 0.5 * math.log(max(R0, 0.05))] + start)
    sol = optimize.least_squares(residual, p0, method="trf", x_scale="jac")
    x0, y0, coef = unpack(sol.x)
    r = residual(sol.x)
    n, m = r.size, sol.x.size
    kerr = math.nan
    try:
        cov = np.linalg.inv(sol.jac.T @ sol.jac) * (np.sum(r ** 2) / max(n - m, 1))
        kerr = 2.0 / coef[0] ** 2 * math.sqrt(max(cov[2, 2], 0.0))  # d kappa = -2 kappa d log c_1
    except np.linalg.LinAlgError:
        pass
    # the residuals of neighbouring edge points are correlated over about two edge widths: count
    # independent points, not contour vertices
    arc = float(np.sum(np.hypot(np.diff(px_all), np.diff(py_all))))
    n_indep = max(arc / max(2.0 * sigma_px, 1.0), m + 1.0)
    kerr *= math.sqrt(max(n / n_indep, 1.0))
    return LocalTipFit(ok=bool(sol.success), reason="" if sol.success else f"fit failed: {sol.message}",
                       col=float(x0), row=float(-y0), kappa_px=float(coef[0] ** -2.0),
                       kappa_err_px=float(kerr), residual_px=float(np.sqrt(np.mean(r ** 2))),
                       n_points=int(n), coef=tuple(float(c) for c in coef[1:]))


def _local_fit_capped(edge: Edge, opts: ShadowgraphOptions, max_h: float, sigma: float,
                      guess: tuple[float, float, float], coef: tuple[float, ...] = ()) -> LocalTipFit:
    """:func:`fit_local_curve` on the window of ``local_window_radii`` tip radii, at most ``max_h`` px
    high, the radius iterated from ``guess = (col, row, R)`` (and ``coef``, a warm start)."""
    rows, cols = edge.rows, edge.cols
    i_tip = int(np.argmax(rows))
    need = 4 * (opts.local_degree + 2)
    R = guess[2]
    fit = None
    for _ in range(6):
        window = min(opts.local_window_radii * R, max_h)
        seg = _tip_segment(rows, cols, i_tip, window)
        if seg.stop - seg.start < need:
            return LocalTipFit(ok=False, reason=f"local tip fit: only {seg.stop - seg.start} edge points "
                               f"within {window:.1f} px of the tip (need {need})", window_px=window)
        fit = fit_local_curve(rows[seg], cols[seg], degree=opts.local_degree, sigma_px=sigma,
                              guess=guess, coef=coef)
        fit.window_px = window
        if not (fit.ok and math.isfinite(fit.kappa_px) and fit.kappa_px > 0):
            return LocalTipFit(ok=False, reason=fit.reason or "local tip fit: no positive curvature",
                               n_points=fit.n_points, window_px=window)
        R = 1.0 / fit.kappa_px
        guess, coef = (fit.col, fit.row, R), fit.coef
        if abs(min(opts.local_window_radii * R, max_h) - window) < 0.02 * window:
            break
    if not (math.isfinite(fit.kappa_err_px) and fit.kappa_err_px < fit.kappa_px):
        return LocalTipFit(ok=False, reason=f"local tip fit: uncertainty {fit.kappa_err_px:.3g}/px not "
                           f"below the curvature {fit.kappa_px:.3g}/px", n_points=fit.n_points,
                           window_px=fit.window_px)
    return fit


def fit_local_tip(edge: Edge, opts: ShadowgraphOptions, *, depth_px: float,
                  radius_px: float | None = None) -> LocalTipFit:
    """The model-free tip curvature: :func:`fit_local_curve` on the edge near its lowest point.

    The window is the part of the edge within ``local_window_radii`` (4) tip radii above the tip (the
    radius is iterated, from ``radius_px`` or a parabola through the lowest 3 px), and at most a
    fraction of the depth
    of the tip below the far field: first ``local_depth_fraction``, then larger fractions (up to 2x,
    then 3x) as long as the curvature on the larger window agrees with every smaller window's within
    that one's standard error (a larger window is less noisy, but beyond some height the shape of
    the furrow, no longer that of its tip, sets the edge, and its curvature moves away). Not
    determined (``ok`` False, with the reason) if the window holds fewer than ``4 (degree + 2)`` edge
    points, the fit fails, or its standard error is not below the curvature.
    """
    rows, cols = edge.rows, edge.cols
    i_tip = int(np.argmax(rows))
    sigma = edge.width_px if (opts.blur_correction and math.isfinite(edge.width_px)) else 0.0
    R = radius_px if radius_px is not None and math.isfinite(radius_px) and radius_px > 0 else math.nan
    near = (rows[i_tip] - rows) < 3.0
    if not math.isfinite(R) and np.count_nonzero(near) >= 3:
        c2 = np.polyfit(cols[near] - cols[i_tip], rows[near], 2)[0]
        R = 1.0 / abs(2.0 * c2) if c2 != 0 else math.nan
    if not math.isfinite(R):
        return LocalTipFit(ok=False, reason="local tip fit: no parabola through the lowest edge points")
    guess = (float(cols[i_tip]), float(rows[i_tip]), R)
    coef: tuple[float, ...] = ()
    accepted: list[LocalTipFit] = []
    for factor in (1.0, 2.0, 3.0):
        max_h = min(factor * opts.local_depth_fraction, 1.0) * depth_px
        if accepted and max_h <= accepted[-1].window_px * 1.05:
            break  # the window is set by the tip radius, not by the depth
        fit = _local_fit_capped(edge, opts, max_h, sigma, guess, coef)
        if not accepted:
            if not fit.ok:
                return fit
        elif not (fit.ok and all(abs(fit.kappa_px - f.kappa_px) <= 0.5 * f.kappa_err_px for f in accepted)):
            break
        accepted.append(fit)
        guess, coef = (fit.col, fit.row, 1.0 / fit.kappa_px), fit.coef
    best = accepted[-1]
    # the cubic (the cusp curve's own degree) on the same window is less noisy; it is taken where it
    # agrees with the full degree within that one's standard error, which it keeps (the cubic's own
    # error does not include its bias)
    if opts.local_degree > 3:
        seg = _tip_segment(rows, cols, i_tip, best.window_px)
        low = fit_local_curve(rows[seg], cols[seg], degree=3, sigma_px=sigma,
                              guess=(best.col, best.row, 1.0 / best.kappa_px), coef=best.coef[:1])
        if low.ok and abs(low.kappa_px - best.kappa_px) <= best.kappa_err_px \
                and low.kappa_err_px < best.kappa_err_px:
            low.window_px = best.window_px
            low.kappa_err_px = best.kappa_err_px
            return low
    return best


# ----------------------------------------------------------------------------------------------------
# reference level, profile, one frame
# ----------------------------------------------------------------------------------------------------


def is_flat(edge: Edge, W: int, frac: float = 0.1, tol_px: float = 1.5) -> bool:
    """True if the edge deviates from its far-field line by less than ``tol_px`` everywhere."""
    line = far_field_line(edge, W, frac)
    return bool(np.max(np.abs(edge.rows - np.polyval(line, edge.cols))) < tol_px)


def far_field_line(edge: Edge, W: int, frac: float) -> np.ndarray:
    """``(slope, intercept)`` of ``row = slope col + intercept`` through the outer edge on both sides."""
    nf = max(3, int(frac * W))
    far = (edge.cols < nf) | (edge.cols > W - 1 - nf)
    if np.count_nonzero(edge.cols < nf) < 2 or np.count_nonzero(edge.cols > W - 1 - nf) < 2:
        return np.array([0.0, float(np.median(edge.rows[far]))])
    return np.polyfit(edge.cols[far], edge.rows[far], 1)


def edge_row_at(edge: Edge, col: float) -> float:
    """Row of the edge at column ``col`` (the edge is a graph of the column away from overhangs)."""
    order = np.argsort(edge.cols, kind="stable")
    return float(np.interp(col, edge.cols[order], edge.rows[order]))


def half_profile(edge: Edge, fit: "TipFit | LocalTipFit", ref_row: float, scale: float,
                 spacing_px: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The edge as a half-profile from the tip outward [m], both halves averaged at equal arc length.

    ``x`` is the distance from the axis (the fitted tip column), ``y`` the height above the reference
    level (the tip at about ``-d``). Nodes every ``spacing_px`` of arc length.
    """
    rows, cols = edge.rows, edge.cols
    i0 = int(np.argmin((cols - fit.col) ** 2 + (rows - fit.row) ** 2))
    out = []
    for part in (slice(i0, None), slice(i0, None, -1) if i0 > 0 else slice(0, 1)):
        r, c = rows[part], cols[part]
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(c)))])
        out.append((arc, np.abs(c - fit.col), ref_row - r))
    L = min(out[0][0][-1], out[1][0][-1])
    n = int(L / spacing_px) + 1
    s = np.arange(n) * spacing_px
    xs = [np.interp(s, a, x) for a, x, _ in out]
    ys = [np.interp(s, a, y) for a, _, y in out]
    x = 0.5 * (xs[0] + xs[1])
    y = 0.5 * (ys[0] + ys[1])
    return x * scale, y * scale


def analyse_frame(img: np.ndarray, *, scale: float, ell: float, index: int = 0, where: str = "frame",
                  opts: ShadowgraphOptions = ShadowgraphOptions(),
                  reference: Edge | None = None, keep_edge: bool = False) -> FrameResult:
    """Analyse one oriented frame; raise :class:`ImageError` if it must be rejected.

    Parameters
    ----------
    img : ndarray
        Oriented frame (gel below air).
    scale : float
        Metre per pixel.
    ell : float
        Length unit [m] for the opening parameter ``a``.
    reference : Edge, optional
        The edge of the reference frame (reference level from a frame); None: the far field.
    """
    H, W = img.shape
    edge = find_edge(img, opts, where)
    line = far_field_line(edge, W, opts.far_field_fraction)
    i_tip = int(np.argmax(edge.rows))
    depth = edge.rows[i_tip] - float(np.polyval(line, edge.cols[i_tip]))
    if depth < FLAT_DEPTH_PX:
        # a flat surface (before deformation): d from the lowest point, no tip curvature
        col = float(edge.cols[i_tip])
        ref_row = float(np.polyval(line, col)) if reference is None else edge_row_at(reference, col)
        return FrameResult(index=index, where=where, ok=True, d=(edge.rows[i_tip] - ref_row) * scale,
                           reason=f"flat: no furrow (the lowest point lies {depth:.2f} px below the "
                           "far field); kappa undefined", kappa_reason="flat frame: no tip",
                           tip_col=col, tip_row=float(edge.rows[i_tip]),
                           ref_row=ref_row, edge_width_px=edge.width_px,
                           edge=edge if keep_edge else None)
    A0 = opts.a0 * math.sqrt(ell / scale)
    fit = fit_tip(edge, opts, depth_px=depth, where=where, A0=A0)
    local = fit_local_tip(edge, opts, depth_px=depth, radius_px=1.0 / fit.kappa_px)
    tip_col, tip_row = (local.col, local.row) if local.ok else (fit.col, fit.row)
    if reference is None:
        ref_row = float(np.polyval(line, tip_col))
    else:
        ref_row = edge_row_at(reference, tip_col)
    d = (tip_row - ref_row) * scale
    ell_px = ell / scale
    a, a_err = fit.A / math.sqrt(ell_px), fit.A_err / math.sqrt(ell_px)
    a_reason = ""
    if abs(math.log(fit.A / A0)) > 7.0 - 1e-3:
        a_reason = "cusp opening at the bound of its fit (the window does not constrain it)"
    elif not (math.isfinite(a_err) and 0 < a_err < a):
        a_reason = f"cusp opening not determined (a = {a:.3g} +- {a_err:.3g})"
    if a_reason:
        a, a_err = math.nan, math.nan
    kappa_cusp, kappa_cusp_err = fit.kappa_px / scale, fit.kappa_err_px / scale
    cusp_reason = ""
    if not (math.isfinite(kappa_cusp_err) and kappa_cusp_err < kappa_cusp):
        cusp_reason = "cusp-shape fit: its uncertainty is not below the curvature"
        kappa_cusp, kappa_cusp_err = math.nan, math.nan
    px, py = half_profile(edge, local if local.ok else fit, ref_row, scale)
    return FrameResult(index=index, where=where, ok=True, d=d,
                       kappa=local.kappa_px / scale if local.ok else math.nan,
                       kappa_err=local.kappa_err_px / scale if local.ok else math.nan,
                       kappa_reason=local.reason, kappa_cusp=kappa_cusp,
                       kappa_cusp_err=kappa_cusp_err, kappa_cusp_reason=cusp_reason, a=a,
                       a_err=a_err, a_reason=a_reason,
                       tip_col=tip_col, tip_row=tip_row, ref_row=ref_row,
                       edge_width_px=edge.width_px, fit_residual_px=fit.residual_px,
                       fit_points=fit.n_points, window_px=fit.window_px,
                       local_window_px=local.window_px, local_points=local.n_points,
                       profile_x=px, profile_y=py, edge=edge if keep_edge else None)
