"""Model validation and the piston-theory conversions."""

import math

import pytest

from panelflutter.aero import damping_parameter, dynamic_pressure, pressure_parameter
from panelflutter.model import BoundaryConditions, Flow, Material, Panel

AL = Material(70e9, 0.33, 2700.0)


def test_bending_rigidity_and_mass():
    p = Panel(0.5, 0.002, AL)
    assert p.bending_rigidity == pytest.approx(70e9 * 0.002**3 / (12 * (1 - 0.33**2)))
    assert p.mass_per_area == pytest.approx(5.4)


def test_lambda_and_dynamic_pressure_round_trip():
    p = Panel(0.5, 0.002, AL)
    q, mach = 35e3, 2.2
    lam = pressure_parameter(q, mach, p)
    # Eq. (6) with a the panel length, evaluated by hand
    assert lam == pytest.approx(2 * q * 0.5**3 / (p.bending_rigidity * math.sqrt(2.2**2 - 1)))
    assert dynamic_pressure(lam, mach, p) == pytest.approx(q, rel=1e-14)


def test_damping_parameter_by_hand():
    p = Panel(0.5, 0.002, AL)
    f = Flow(mach=2.0, dynamic_pressure=40e3, velocity=600.0)
    beta = math.sqrt(3.0)
    expected = 2 * 40e3 * (4 - 2) / (beta * 3) / 600.0 * 0.5**2 / math.sqrt(
        p.bending_rigidity * p.mass_per_area)
    assert damping_parameter(f, p) == pytest.approx(expected, rel=1e-14)
    # at M = sqrt(2) the first-order damping term of Eq. (5) vanishes
    assert damping_parameter(Flow(math.sqrt(2.0), 40e3, 600.0), p) == pytest.approx(0, abs=1e-15)


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: Material(-1.0, 0.3, 1.0), "youngs_modulus"),
        (lambda: Material(1.0, 0.5, 1.0), "poisson_ratio"),
        (lambda: Material(1.0, -1.0, 1.0), "poisson_ratio"),
        (lambda: Material(1.0, 0.3, float("nan")), "density"),
        (lambda: Panel(0.0, 0.01, AL), "length"),
        (lambda: Panel(1.0, -0.01, AL), "thickness"),
        (lambda: Panel(1.0, float("inf"), AL), "thickness"),
        (lambda: Flow(1.0, 1.0, 1.0), "mach"),
        (lambda: Flow(2.0, 0.0, 1.0), "dynamic_pressure"),
        (lambda: BoundaryConditions("s", "f"), "bc"),
        (lambda: pressure_parameter(1.0, 0.9, Panel(1.0, 0.01, AL)), "mach"),
    ],
)
def test_invalid_inputs_name_the_field(make, field):
    with pytest.raises(ValueError, match=field):
        make()
