"""Piezo layer pairs: moment per volt against a hand calculation, voltages, the field limit."""

import math

import numpy as np
import pytest

from panelflutter.piezo import PiezoLayer, max_amplitude, moment_per_volt, voltages

# the paper's layers (section IV): 0.0005 m, 66 GPa, nu 0.31, 7800 kg/m^3, d31 -190e-12 m/V,
# h31 -1.622e9 N/C, E_max 5e5 V/m
LAYER = PiezoLayer(5e-4, 66e9, 0.31, 7800.0, -190e-12, -1.622e9, 5e5)


def test_moment_per_volt_hand_calculation():
    # by hand, panel t = 1 mm: strain per volt d31 / t_p = 3.8e-7 1/V; stress per volt at zero
    # axial and spanwise strain E_p / (1 - nu_p) * 3.8e-7 = 66e9 / 0.69 * 3.8e-7 = 36347.83 Pa/V;
    # force per width in one layer 36347.83 * 5e-4 = 18.1739 N/m/V; lever arm t + t_p = 1.5 mm:
    # moment 18.1739 * 1.5e-3 = 0.0272609 N m / m per volt
    assert moment_per_volt(LAYER, 1e-3) == pytest.approx(0.0272609, rel=1e-5)
    # linear in the lever arm, independent of t_p otherwise
    thin = PiezoLayer(1e-4, 66e9, 0.31, 7800.0, -190e-12, -1.622e9, 5e5)
    assert moment_per_volt(thin, 1.4e-3) == pytest.approx(moment_per_volt(LAYER, 1e-3))


def test_voltages_and_limit():
    mv = moment_per_volt(LAYER, 1e-3)
    v = voltages(np.array([2 * mv, -mv, 1j * mv]), LAYER, 1e-3)
    np.testing.assert_allclose(v, [2.0, -1.0, 1j])
    assert LAYER.max_voltage == pytest.approx(250.0)  # 5e5 V/m * 5e-4 m
    # 2 V per unit amplitude at worst -> 125 units of amplitude reach 250 V
    assert max_amplitude(v, LAYER) == pytest.approx(125.0)
    assert max_amplitude(np.zeros(3), LAYER) == math.inf


def test_layer_validation():
    with pytest.raises(ValueError, match="thickness"):
        PiezoLayer(0.0, 66e9, 0.31, 7800.0, -190e-12, -1.622e9, 5e5)
    with pytest.raises(ValueError, match="d31"):
        PiezoLayer(5e-4, 66e9, 0.31, 7800.0, 0.0, -1.622e9, 5e5)
    with pytest.raises(ValueError, match="panel_thickness"):
        moment_per_volt(LAYER, -1.0)
