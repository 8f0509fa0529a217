"""Matplotlib figures of sweeps: eigenvalues and eigenvector angle vs lambda (Fig. 3)."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from panelflutter.eigen import Sweep  # noqa: E402


def eigenvalue_figure(sw: Sweep, n_modes: int = 2, title: str | None = None) -> Figure:
    """Real (solid) and imaginary (dashed) parts of the tracked Omega^2 vs lambda (Fig. 3a)."""
    fig, ax = plt.subplots(figsize=(5.5, 4.0), layout="constrained")
    for j in range(min(n_modes, sw.omega2.shape[1])):
        (line,) = ax.plot(sw.lambdas, sw.omega2[:, j].real, label=f"mode {j + 1}, Re")
        ax.plot(sw.lambdas, sw.omega2[:, j].imag, "--", color=line.get_color(),
                label=f"mode {j + 1}, Im")
    ax.set_xlabel(r"nondimensional pressure $\lambda$")
    ax.set_ylabel(r"$\Omega^2 = \omega^2 a^4 \rho h / D$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "Coalescence of eigenvalues")
    return fig


def angle_figure(
    curves: Sequence[tuple[str, Sweep]], title: str | None = None
) -> Figure:
    """Angle between the eigenvectors of modes 1 and 2 vs lambda, one curve per sweep (Fig. 3b)."""
    fig, ax = plt.subplots(figsize=(5.5, 4.0), layout="constrained")
    for label, sw in curves:
        ang = np.where(np.abs(sw.omega2[:, 0].imag) > 0, np.nan, sw.angle_deg)
        ax.plot(sw.lambdas, ang, label=label)
    ax.set_xlabel(r"nondimensional pressure $\lambda$")
    ax.set_ylabel("angle between modes 1 and 2 [deg]")
    ax.set_ylim(0, 92)
    ax.grid(True, alpha=0.3)
    if len(curves) > 1:
        ax.legend(fontsize=8)
    ax.set_title(title or "Eigenvector orientation")
    return fig


def save(fig: Figure, path: str) -> None:
    """Save a figure as PNG atomically and close it."""
    from panelflutter.io import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
