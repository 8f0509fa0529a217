"""Property-based tests (hypothesis; the "ci" profile in conftest.py is derandomised).

Over random valid panels, element counts and boundary conditions: the matrices' symmetry and
definiteness, the boundary's independence of the physical scale, continuous tracking, finite
angles and ordered modes right at the coalescence, and inputs left untouched.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from panelflutter.assembly import assemble, assemble_panel
from panelflutter.eigen import angle_between, pencil, solve, sweep
from panelflutter.flutter import NoInstabilityError, flutter_boundary
from panelflutter.model import BoundaryConditions, Material, Panel

BCS = ("ss", "cc", "cs", "sc", "cf", "fc")

materials = st.builds(
    Material,
    youngs_modulus=st.floats(1e9, 4e11),
    poisson_ratio=st.floats(-0.9, 0.49),
    density=st.floats(500.0, 3e5),
)
panels = st.builds(
    Panel,
    length=st.floats(0.01, 10.0),
    thickness=st.floats(1e-4, 0.05),
    material=materials,
    bc=st.sampled_from(BCS).map(BoundaryConditions.parse),
)
elements = st.integers(2, 10)


@given(panels, elements)
def test_matrices_symmetric_and_mass_positive_definite(panel, n):
    s = assemble_panel(panel, n)
    for name in ("mass", "stiffness", "geometric"):
        a = getattr(s, name)
        assert np.allclose(a, a.T, rtol=0, atol=1e-13 * np.abs(a).max()), name
    assert np.all(np.linalg.eigvalsh(s.mass) > 0)
    # K is positive semi-definite (a free end allows no rigid motion with a clamp at the other)
    k = s.stiffness
    assert np.linalg.eigvalsh(k).min() > -1e-10 * np.abs(k).max()
    # the piston-theory matrix int N N'^T: antisymmetric up to the end terms N N^T |_0^l
    ka = s.aero + s.aero.T
    assert np.count_nonzero(np.abs(ka) > 1e-12 * np.abs(s.aero).max()) <= 2


@given(panels, elements)
def test_boundary_independent_of_physical_scale(panel, n):
    nondim = flutter_boundary(pencil(assemble(n, panel.bc)), orientation=False)
    physical = flutter_boundary(pencil(assemble_panel(panel, n)), orientation=False)
    assert physical.kind == nondim.kind and physical.mode_pair == nondim.mode_pair
    assert physical.lambda_cr == pytest.approx(nondim.lambda_cr, rel=1e-8)
    assert physical.omega_cr == pytest.approx(nondim.omega_cr, rel=1e-6, abs=1e-6)


@given(st.sampled_from(BCS), elements)
def test_no_instability_below_the_boundary_says_so(bc, n):
    p = pencil(assemble(n, bc))
    b = flutter_boundary(p, orientation=False)
    if b.lambda_cr > 1.0:
        with pytest.raises(NoInstabilityError, match="no flutter or divergence"):
            flutter_boundary(p, lambda_max=0.9 * b.lambda_cr, orientation=False)


@given(st.sampled_from(BCS), elements, st.integers(8, 40))
def test_tracking_is_continuous_and_ordered_below_the_boundary(bc, n, points):
    p = pencil(assemble(n, bc))
    b = flutter_boundary(p, orientation=False)
    if b.kind != "flutter":
        return
    i, j = (m - 1 for m in b.mode_pair)
    lam = np.linspace(0.0, 0.98 * b.lambda_cr, points)
    sw = sweep(p, lam, modes=b.mode_pair)
    w = sw.omega2
    # below the boundary the coalescing pair stays real and in order (no swapped modes) ...
    assert np.all(np.abs(w[:, [i, j]].imag) <= 1e-9 * np.abs(w[:, [i, j]]))
    assert np.all(w[:, i].real < w[:, j].real)
    # ... and the tracking is continuous: a 4x finer sweep follows the same modes
    fine = sweep(p, np.linspace(0.0, lam[-1], 4 * points - 3), modes=b.mode_pair)
    assert np.allclose(fine.omega2[::4], w, rtol=1e-9, atol=1e-9 * np.abs(w).max())
    # the angle is finite, in [0, 90] and falls towards the boundary
    assert np.all(np.isfinite(sw.angle_deg)) and np.all((sw.angle_deg >= 0) & (sw.angle_deg <= 90))
    assert sw.angle_deg[-1] < sw.angle_deg[0]


@given(st.sampled_from(("ss", "cc", "cs", "cf")), elements)
def test_near_coalescence_angles_finite_and_modes_ordered(bc, n):
    p = pencil(assemble(n, bc))
    b = flutter_boundary(p, orientation=False)
    i, j = (m - 1 for m in b.mode_pair)
    eps = np.array([1e-3, 1e-5, 1e-7, 1e-9, 1e-11])
    angles = []
    for lam in b.lambda_cr * (1 - eps):
        sol = solve(p, lam)
        w = sol.omega2
        assert np.all(np.isfinite(w)) and np.all(np.isfinite(sol.vectors))
        assert w[i].real <= w[j].real
        ang = float(angle_between(sol.vectors[:, i], sol.vectors[:, j]))
        assert np.isfinite(ang) and 0.0 <= ang <= 90.0
        angles.append(ang)
    # theta ~ sqrt(lambda_cr - lambda): falls with the distance until rounding (~1e-8 rad)
    assert angles[0] > angles[1] > angles[2]
    assert max(angles[2:]) < angles[1]
    # at and just past the boundary: still finite, never NaN
    for lam in b.lambda_cr * (1 + np.array([0.0, 1e-12, 1e-6])):
        sw = sweep(p, [0.5 * b.lambda_cr, lam], modes=b.mode_pair)
        assert np.all(np.isfinite(sw.angle_deg)) and np.all(np.isfinite(sw.omega2))


@given(panels, elements)
def test_inputs_never_mutated(panel, n):
    s = assemble_panel(panel, n)
    before = {k: getattr(s, k).copy() for k in ("mass", "stiffness", "aero", "geometric")}
    lam = np.linspace(0.0, 200.0, 7)
    lam0 = lam.copy()
    rng = np.random.default_rng(0)
    dk = rng.standard_normal(s.stiffness.shape) * 1e-3 * np.abs(s.stiffness).max()
    dk = dk + dk.T
    dk0 = dk.copy()
    p = pencil(s, stiffness_change=dk)
    pens = {k: getattr(p, k).copy() for k in ("mass", "base", "aero", "chol")}
    sweep(p, lam)
    solve(p, 100.0)
    v = np.ones(s.n_dofs)
    v0 = v.copy()
    s.full_vector(v)
    angle_between(v, v[::-1].copy())
    assert np.array_equal(v, v0)
    assert np.array_equal(lam, lam0) and np.array_equal(dk, dk0)
    for k, a in before.items():
        assert np.array_equal(getattr(s, k), a), k
    for k, a in pens.items():
        assert np.array_equal(getattr(p, k), a), k


@st.composite
def layouts(draw):
    n = draw(st.integers(2, 6))
    bc = draw(st.sampled_from(("ss", "cc", "cs", "cf")))
    elements = draw(st.lists(st.integers(1, n), min_size=1, max_size=n, unique=True))
    model = draw(st.sampled_from(("joint", "patch")))
    return n, bc, tuple(sorted(elements)), model


@given(layouts(), st.floats(0.0, 300.0), st.floats(1e-3, 1.0), st.floats(1e-2, 1.0))
def test_lqr_over_random_layouts(spec, a_c, q, r):
    from panelflutter.control import ActuatorLayout, design_lqr, input_matrix

    n, bc, elements, model = spec
    system = assemble(n, bc)
    layout = ActuatorLayout(elements, model)
    try:
        bu = input_matrix(system, layout)
    except ValueError as exc:  # every actuated rotation constrained (e.g. a clamped end element)
        assert "no input remains" in str(exc)
        return
    # moments act on rotation rows only
    assert not np.any(bu[np.setdiff1d(np.arange(system.n_dofs), system.rotation_dofs)])
    k0 = system.stiffness.copy()
    try:
        d = design_lqr(system, layout, a_c, q, r, weight_units="system")
    except ValueError as exc:  # must say which modes and what to do
        assert "mode" in str(exc)
        return
    assert np.array_equal(system.stiffness, k0)  # input not mutated
    assert d.residual < 1e-6
    dk = d.stiffness_change
    if model == "joint":  # the paper's remark after Eq. (15): Delta K only in the rotation rows
        rows = np.setdiff1d(np.arange(system.n_dofs), system.rotation_dofs)
        assert not np.any(dk[rows])
    # the closed loop of the design model is stable, except excluded (unreachable) modes
    if not d.excluded_modes:
        assert np.max(d.closed_loop_eigenvalues.real) < 0
    # and the controlled pencil is a valid pencil: finite spectrum at A_c
    assert np.all(np.isfinite(solve(pencil(system, stiffness_change=dk), a_c).omega2))
