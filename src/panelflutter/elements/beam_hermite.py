"""Cubic Hermite wide-beam element (Olson 1967), DOFs (w1, theta1, w2, theta2).

All four matrices are the exact integrals of products of the cubic Hermite shape functions
N(x) over an element of length ``l``; ``tests/test_elements.py`` checks them against Gauss
quadrature of :func:`hermite_shape_functions`.
"""

from __future__ import annotations

import numpy as np


def hermite_shape_functions(xi: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Cubic Hermite shape functions and their x-derivatives at local coordinates ``xi`` in [0, 1].

    Returns ``(N, dN/dx)``, each of shape ``(len(xi), 4)``.

    Examples
    --------
    >>> N, _ = hermite_shape_functions(np.array([0.0, 1.0]), 2.0)
    >>> N.round(12).tolist()
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    """
    x = np.asarray(xi, dtype=float)
    l = length
    n = np.stack([1 - 3 * x**2 + 2 * x**3, l * (x - 2 * x**2 + x**3),
                  3 * x**2 - 2 * x**3, l * (x**3 - x**2)], axis=-1)
    dn = np.stack([(-6 * x + 6 * x**2) / l, 1 - 4 * x + 3 * x**2,
                   (6 * x - 6 * x**2) / l, 3 * x**2 - 2 * x], axis=-1)
    return n, dn


def hermite_curvatures(xi: np.ndarray, length: float) -> np.ndarray:
    """Second x-derivatives N'' of the cubic Hermite shape functions at ``xi``, shape (len(xi), 4).

    The curvature w'' = N'' u is linear over the element, so two Gauss points integrate the
    stiffness int D (N'' u)^2 exactly; :mod:`panelflutter.reduced` uses this factored form.
    """
    x = np.asarray(xi, dtype=float)
    l = length
    return np.stack([(12 * x - 6) / l**2, (6 * x - 4) / l,
                     (6 - 12 * x) / l**2, (6 * x - 2) / l], axis=-1)


def beam_element_stiffness(length: float, bending_rigidity: float) -> np.ndarray:
    """Bending stiffness, the integral of D N'' N''^T (Olson 1967)."""
    l = length
    return bending_rigidity / l**3 * np.array([
        [ 12,    6*l,  -12,    6*l],
        [6*l, 4*l**2, -6*l, 2*l**2],
        [-12,   -6*l,   12,   -6*l],
        [6*l, 2*l**2, -6*l, 4*l**2],
    ])  # fmt: skip


def beam_element_mass(length: float, mass_per_area: float) -> np.ndarray:
    """Consistent mass, the integral of rho h N N^T (Olson 1967)."""
    l = length
    return mass_per_area * l / 420 * np.array([
        [  156,   22*l,    54,  -13*l],
        [ 22*l, 4*l**2,  13*l, -3*l**2],
        [   54,   13*l,   156,  -22*l],
        [-13*l,-3*l**2, -22*l, 4*l**2],
    ])  # fmt: skip


def beam_element_aerodynamic(length: float) -> np.ndarray:
    """First-order piston-theory matrix, the integral of N N'^T (Eq. (5), Olson 1967).

    Entry (i, j) is the generalised force in DOF i from the slope of shape function j.  It is
    independent of the section; the global matrix is scaled by ``lambda D / a^3`` (Eq. (6)).
    """
    l = length
    return np.array([
        [-30,    6*l,  30,   -6*l],
        [-6*l,     0,  6*l,  -l**2],
        [-30,   -6*l,  30,    6*l],
        [6*l,   l**2, -6*l,      0],
    ]) / 60  # fmt: skip


def beam_element_geometric(length: float) -> np.ndarray:
    """Geometric (in-plane load) stiffness, the integral of N' N'^T."""
    l = length
    return np.array([
        [ 36,    3*l,  -36,    3*l],
        [3*l, 4*l**2, -3*l,  -l**2],
        [-36,   -3*l,   36,   -3*l],
        [3*l,  -l**2, -3*l, 4*l**2],
    ]) / (30 * l)  # fmt: skip
