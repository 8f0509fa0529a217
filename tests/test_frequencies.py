"""In-vacuo natural frequencies against the Euler-Bernoulli closed forms, and their convergence."""

import numpy as np
import pytest

from panelflutter.assembly import assemble
from panelflutter.eigen import pencil, solve

# Clamped-clamped roots of cos(b) cosh(b) = 1 (Blevins, Formulas for Natural Frequency and Mode
# Shape, 1979, Table 8-1): Omega_n = b_n^2.
CC_ROOTS = [4.730040744862704, 7.853204624095838, 10.995607838001671]
# Clamped-pinned roots of tan(b) = tanh(b) (Blevins Table 8-1).
CS_ROOTS = [3.926602312047919, 7.068582745628732, 10.210176122813031]
# Clamped-free roots of cos(b) cosh(b) = -1 (Blevins Table 8-1).
CF_ROOTS = [1.875104068711961, 4.694091132974175, 7.854757438237613]


def _omega(bc, n):
    return np.sqrt(solve(pencil(assemble(n, bc)), 0.0).omega2.real)


@pytest.mark.parametrize(
    ("bc", "exact"),
    [("ss", [(k * np.pi) ** 2 for k in (1, 2, 3)]),
     ("cc", [b**2 for b in CC_ROOTS]),
     ("cs", [b**2 for b in CS_ROOTS]),
     ("sc", [b**2 for b in CS_ROOTS]),
     ("cf", [b**2 for b in CF_ROOTS])],
)
def test_frequencies_match_closed_form(bc, exact):
    np.testing.assert_allclose(_omega(bc, 40)[:3], exact, rtol=5e-6)  # mode 3 at N = 40: 2e-6


@pytest.mark.parametrize("bc", ["ss", "cc"])
def test_frequency_error_converges_at_rate_four(bc):
    # Cubic Hermite elements with consistent mass: eigenvalue error O(h^(2(p + 1 - m))) = O(h^4)
    # for p = 3, m = 2 (Strang & Fix, An Analysis of the Finite Element Method, 1973, ch. 6).
    exact = np.pi**2 if bc == "ss" else CC_ROOTS[0] ** 2
    ns = np.array([4, 8, 16, 32])
    err = [(_omega(bc, n)[0] ** 2 - exact**2) / exact**2 for n in ns]
    assert all(e > 0 for e in err)  # Rayleigh-Ritz bounds eigenvalues from above
    slope = np.polyfit(np.log(1.0 / ns), np.log(err), 1)[0]
    assert 3.8 < slope < 4.2
