"""The flutter boundary: coalescence of eigenvalues and eigenvector orientation.

Two detectors are implemented (section IV of the paper, Fig. 3):

* **coalescence** - two real eigenvalues Omega^2_i < Omega^2_{i+1} meet and become a complex
  pair (flutter); or the lowest eigenvalue crosses zero (divergence / buckling).  The boundary is
  the root of the *signed squared separation* s(lambda) = Re[(Omega^2_{i+1} - Omega^2_i)^2], which
  is positive before the coalescence, negative after and smooth through it (it is the
  discriminant of the local two-mode problem), so Brent's method converges fast and to near
  machine precision even though the eigenvalues themselves are ill-conditioned there;
* **orientation** - the angle theta between the two eigenvectors (Eqs. (7)-(8)) goes to zero at
  the boundary like sqrt(lambda_cr - lambda) (the two eigenvectors merge at a coalescence).  We
  locate theta = eps by Brent's method and add the remaining distance from the local law
  theta^2 ~ c (lambda_cr - lambda), so the orientation boundary can be compared with the
  coalescence one to high precision.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.optimize import brentq

from panelflutter.eigen import Pencil, angle_between, eigenvalues, solve, state_eigenvalues

#: Relative size of an imaginary part that makes an eigenvalue complex.
COMPLEX_RTOL = 1e-9


class NoInstabilityError(ValueError):
    """No flutter or divergence was found up to the sweep's limit."""


@dataclass(frozen=True)
class FlutterBoundary:
    """The first instability along lambda.

    Attributes
    ----------
    lambda_cr : critical nondimensional pressure (coalescence / zero crossing).
    omega_cr : Omega at the boundary (sqrt of the double eigenvalue; 0 for divergence).
    mode_pair : 1-based numbers (ascending Omega^2 just below the boundary) of the two modes
        that coalesce; for divergence both entries are the mode that crosses zero.
    kind : ``"flutter"`` or ``"divergence"``.
    lambda_orientation : where the eigenvector angle reaches zero (None for divergence).
    solves : number of full-model eigen-solves used.
    """

    lambda_cr: float
    omega_cr: float
    mode_pair: tuple[int, int]
    kind: Literal["flutter", "divergence"]
    lambda_orientation: float | None
    solves: int


def _state(omega2: np.ndarray) -> tuple[str, int]:
    """Classify one (sorted) spectrum: ('stable', -1), ('flutter', i) or ('divergence', 0)."""
    cplx = np.flatnonzero(np.abs(omega2.imag) > COMPLEX_RTOL * np.abs(omega2))
    if omega2[0].real < 0 and (cplx.size == 0 or cplx[0] > 0):
        return "divergence", 0
    if cplx.size:
        return "flutter", int(cplx[0])
    return "stable", -1


def _separation(p: Pencil, lam: float, i: int) -> float:
    w = eigenvalues(p, lam)
    d = w[i + 1] - w[i]
    return float((d * d).real)


def _angle_rad(p: Pencil, lam: float, i: int) -> float:
    """Angle between modes i, i+1 (0-based), 0 once the pair is complex."""
    sol = solve(p, lam)
    d = sol.omega2[i + 1] - sol.omega2[i]
    if (d * d).real <= 0:
        return 0.0
    return float(np.radians(angle_between(sol.vectors[:, i], sol.vectors[:, i + 1])))


def flutter_boundary(
    p: Pencil,
    *,
    lambda_max: float = 5000.0,
    step: float | None = None,
    rtol: float = 1e-12,
    orientation: bool = True,
) -> FlutterBoundary:
    """Locate the first instability of the pencil along lambda >= 0.

    A coarse scan brackets the first unstable lambda, Brent's method then finds the root of the
    signed squared separation (flutter) or of the lowest eigenvalue (divergence).

    Parameters
    ----------
    p : the pencil (see :func:`panelflutter.eigen.pencil`).
    lambda_max : the scan's upper limit.
    step : the scan step (default ``lambda_max / 200``).
    rtol : relative tolerance of the root.
    orientation : also locate the orientation boundary (the angle reaching zero).

    Raises
    ------
    NoInstabilityError
        If the panel is stable up to ``lambda_max``.
    """
    if not (np.isfinite(lambda_max) and lambda_max > 0):
        raise ValueError(f"lambda_max = {lambda_max!r}: expected a positive finite number")
    h = lambda_max / 200 if step is None else step
    if not (np.isfinite(h) and 0 < h <= lambda_max):
        raise ValueError(f"step = {step!r}: expected a positive number <= lambda_max")
    grid = np.append(np.arange(0.0, lambda_max, h), lambda_max)
    solves = 0
    prev = None
    for lam in grid:
        solves += 1
        kind, i = _state(eigenvalues(p, lam))
        if kind != "stable":
            break
        prev = lam
    else:
        raise NoInstabilityError(
            f"no flutter or divergence found for 0 <= lambda <= {lambda_max:g}"
        )
    if prev is None:
        w0 = eigenvalues(p, 0.0)
        return FlutterBoundary(0.0, float(np.sqrt(max(w0[max(i, 0)].real, 0.0))),
                               (i + 1, i + 2) if kind == "flutter" else (1, 1),
                               kind, None, solves)  # type: ignore[arg-type]
    lo, hi = float(prev), float(lam)
    count = [0]

    if kind == "divergence":
        def g(x: float) -> float:
            count[0] += 1
            return float(eigenvalues(p, x)[0].real)
    else:
        def g(x: float) -> float:
            count[0] += 1
            return _separation(p, x, i)

    xtol = rtol * max(abs(hi), 1.0)
    lam_cr = float(brentq(g, lo, hi, xtol=xtol, rtol=max(rtol, 4 * np.finfo(float).eps)))
    solves += count[0]
    if kind == "divergence":
        return FlutterBoundary(lam_cr, 0.0, (1, 1), "divergence", None, solves + 0)
    w = eigenvalues(p, lam_cr)
    solves += 1
    omega_cr = float(np.sqrt(max(0.5 * (w[i] + w[i + 1]).real, 0.0)))
    lam_or = None
    if orientation:
        lam_or, n_or = _orientation_boundary(p, i, lo, hi)
        solves += n_or
    return FlutterBoundary(lam_cr, omega_cr, (i + 1, i + 2), "flutter", lam_or, solves)


def _orientation_boundary(
    p: Pencil, i: int, lo: float, hi: float, rtol: float = 1e-12
) -> tuple[float, int]:
    """Where the angle of modes i, i+1 reaches zero, by secant steps on theta^2(lambda).

    theta^2 is smooth and nearly linear in lambda below the boundary (theta ~ sqrt of the
    distance), so secant steps converge fast; a step that lands past the boundary (complex pair,
    no angle) is pulled back by bisection towards the last point with an angle.
    """
    count = 0

    def theta2(x: float) -> float:
        nonlocal count
        count += 1
        return _angle_rad(p, x, i) ** 2

    x0, f0 = lo, theta2(lo)
    if f0 == 0:
        return lo, count
    ub = hi
    x1 = 0.5 * (lo + hi)
    f1 = theta2(x1)
    while f1 == 0:
        ub, x1 = x1, 0.5 * (x0 + x1)
        f1 = theta2(x1)
    for _ in range(100):
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0) if f1 != f0 else 0.5 * (x1 + ub)
        x2 = min(max(x2, x1), ub)
        f2 = theta2(x2)
        while f2 == 0:
            ub, x2 = x2, 0.5 * (x1 + x2)
            if ub - x1 <= rtol * max(abs(x1), 1.0):
                return 0.5 * (x1 + ub), count
            f2 = theta2(x2)
        if abs(x2 - x1) <= rtol * max(abs(x2), 1.0):
            return x2, count
        x0, f0, x1, f1 = x1, f1, x2, f2
    return x1, count  # pragma: no cover - secant on a smooth decreasing function converges


def damped_flutter_boundary(
    p: Pencil,
    damping: float,
    *,
    lambda_max: float = 5000.0,
    step: float | None = None,
    rtol: float = 1e-12,
) -> float:
    """The lambda at which the largest growth rate Re(s) of the damped system crosses zero.

    With the aerodynamic damping of Eq. (5) (``damping`` = g_a > 0) the eigenvalues no longer
    coalesce exactly; flutter is the first lambda with a growing mode.  For g_a -> 0 this tends
    to the coalescence boundary (tested).
    """
    if not (np.isfinite(lambda_max) and lambda_max > 0):
        raise ValueError(f"lambda_max = {lambda_max!r}: expected a positive finite number")
    if damping == 0:
        return flutter_boundary(p, lambda_max=lambda_max, step=step, orientation=False).lambda_cr
    h = lambda_max / 200 if step is None else step

    # with g_a > 0 every stable mode decays at exactly g_a / 2 (the damping matrix is g_a M), so
    # no rounding tolerance is needed to tell a growing mode
    def growth(x: float) -> float:
        return float(state_eigenvalues(p, x, damping)[0].real)

    prev = None
    for lam in np.append(np.arange(0.0, lambda_max, h), lambda_max):
        if growth(lam) > 0:
            break
        prev = lam
    else:
        raise NoInstabilityError(f"no growing mode found for 0 <= lambda <= {lambda_max:g}")
    if prev is None:
        return 0.0
    return float(brentq(growth, prev, lam, xtol=rtol * max(lam, 1.0)))
