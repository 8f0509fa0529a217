"""Structure of the assembled matrices."""

import numpy as np
import pytest

from panelflutter.assembly import assemble, assemble_panel
from panelflutter.model import BoundaryConditions, Material, Panel

BCS = ["ss", "cc", "cs", "sc", "cf", "fc"]


@pytest.mark.parametrize("bc", BCS)
@pytest.mark.parametrize("n", [2, 3, 8])
def test_symmetry_and_definiteness(bc, n):
    s = assemble(n, bc)
    np.testing.assert_allclose(s.mass, s.mass.T, atol=0)
    np.testing.assert_allclose(s.stiffness, s.stiffness.T, rtol=1e-14, atol=1e-12)
    assert np.linalg.eigvalsh(s.mass).min() > 0
    assert np.linalg.eigvalsh(s.stiffness).min() > 0  # every listed bc suppresses rigid motion
    np.testing.assert_allclose(s.geometric, s.geometric.T, atol=1e-12)


@pytest.mark.parametrize("n", [1, 4, 9])
def test_aero_matrix_antisymmetric_when_ends_are_fixed(n):
    # Ka + Ka^T = integral of (N N')^T + N N' = [N N^T] at the ends, which vanishes when w = 0
    # at both ends; for a free end it leaves the w-w entry of that end only.
    s = assemble(n, "ss")
    np.testing.assert_allclose(s.aero + s.aero.T, 0, atol=1e-13)
    c = assemble(n, "cf")
    sym = c.aero + c.aero.T
    tip = c.joint_dof(n, rotation=False)
    expected = np.zeros_like(sym)
    expected[tip, tip] = 1.0  # N_w(tip)^2 at x = a
    np.testing.assert_allclose(sym, expected, atol=1e-13)


def test_constrained_dofs():
    s = assemble(4, "ss")
    assert s.free_dofs.tolist() == [1, 2, 3, 4, 5, 6, 7, 9]
    assert assemble(4, "cc").free_dofs.tolist() == [2, 3, 4, 5, 6, 7]
    assert assemble(4, "cf").free_dofs.tolist() == list(range(2, 10))
    assert s.rotation_dofs.tolist() == [0, 2, 4, 6, 7]
    assert s.joint_dof(0, rotation=False) is None


def test_physical_assembly_is_a_dof_scaling_of_the_nondimensional_one():
    # Independent route: K_phys = (D / a) S^-1 K S^-1 with S = diag(a, 1, a, 1, ...) mapping
    # nondimensional DOFs (w / a, theta) to physical ones; M_phys = rho h a^3 S^-1 M S^-1.
    panel = Panel(0.3, 0.002, Material(70e9, 0.3, 2700.0), BoundaryConditions("c", "s"))
    phys = assemble_panel(panel, 5)
    nd = assemble(5, "cs")
    a, d, mu = panel.length, panel.bending_rigidity, panel.mass_per_area
    s_inv = np.diag(np.where(nd.free_dofs % 2 == 0, 1 / a, 1.0))
    np.testing.assert_allclose(phys.stiffness, d / a * s_inv @ nd.stiffness @ s_inv, rtol=1e-12)
    np.testing.assert_allclose(phys.mass, mu * a**3 * s_inv @ nd.mass @ s_inv, rtol=1e-12)
    np.testing.assert_allclose(
        phys.aero_scale * phys.aero, d / a * s_inv @ nd.aero @ s_inv, rtol=1e-12, atol=1e-12
    )


def test_too_few_elements_for_the_bc():
    assert assemble(1, "ss").n_dofs == 2
    with pytest.raises(ValueError, match="n_elements = 1: a cc panel"):
        assemble(1, "cc")


@pytest.mark.parametrize("bad", [0, -1, 2.5, True, "4"])
def test_bad_element_count(bad):
    with pytest.raises(ValueError, match="n_elements"):
        assemble(bad, "ss")


@pytest.mark.parametrize("bad", ["xx", "s", "ff", "sf", "", 3])
def test_bad_bc(bad):
    with pytest.raises(ValueError, match="bc"):
        assemble(4, bad)
