"""Element matrices against Gauss quadrature of the Hermite shape functions."""

import numpy as np
import pytest
from numpy.polynomial import Polynomial as P

from panelflutter.elements import (
    beam_element_aerodynamic,
    beam_element_geometric,
    beam_element_mass,
    beam_element_stiffness,
    hermite_shape_functions,
)


def _hermite_polys(l):
    """The four cubic Hermite shape functions as polynomials in x on [0, l] (independent form)."""
    x = P([0, 1 / l])  # xi = x / l
    return [1 - 3 * x**2 + 2 * x**3, l * (x - 2 * x**2 + x**3), 3 * x**2 - 2 * x**3,
            l * (x**3 - x**2)]


def _gram(f, g, l):
    xg, wg = np.polynomial.legendre.leggauss(6)  # exact for degree <= 11
    x = 0.5 * l * (xg + 1)
    return np.array([[0.5 * l * np.sum(wg * fi(x) * gj(x)) for gj in g] for fi in f])


@pytest.mark.parametrize("l", [0.25, 1.0, 3.0])
def test_matrices_match_quadrature(l):
    n = _hermite_polys(l)
    dn = [p.deriv() for p in n]
    d2n = [p.deriv(2) for p in n]
    d, rho_h = 2.5, 0.7
    np.testing.assert_allclose(beam_element_stiffness(l, d), d * _gram(d2n, d2n, l), atol=1e-12)
    np.testing.assert_allclose(beam_element_mass(l, rho_h), rho_h * _gram(n, n, l), atol=1e-12)
    np.testing.assert_allclose(beam_element_aerodynamic(l), _gram(n, dn, l), atol=1e-12)
    np.testing.assert_allclose(beam_element_geometric(l), _gram(dn, dn, l), atol=1e-12)


def test_shape_functions_match_polynomials():
    l = 0.8
    xi = np.linspace(0, 1, 7)
    n, dn = hermite_shape_functions(xi, l)
    polys = _hermite_polys(l)
    np.testing.assert_allclose(n, np.stack([p(xi * l) for p in polys], -1), atol=1e-14)
    np.testing.assert_allclose(dn, np.stack([p.deriv()(xi * l) for p in polys], -1), atol=1e-13)


def test_rigid_body_modes_carry_no_strain_energy():
    # translation w = 1 and rotation w = x - l/2 have zero curvature
    l = 0.6
    k = beam_element_stiffness(l, 1.0)
    np.testing.assert_allclose(k @ [1, 0, 1, 0], 0, atol=1e-12)
    np.testing.assert_allclose(k @ [-l / 2, 1, l / 2, 1], 0, atol=1e-12)
