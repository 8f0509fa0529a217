"""The paper's example: unit conversions, rows, the calibration and the qualitative findings."""

import math

import pytest

from panelflutter.paper import (
    ALUMINIUM_DENSITY,
    CALIBRATION_ROWS,
    DEFAULT_CALIBRATION,
    PAPER_MATERIAL,
    PAPER_PIEZO,
    PAPER_ROWS,
    PATCH_CALIBRATION,
    Calibration,
    PaperRow,
    calibrate,
    compute_row,
    fit_quality,
    inches,
    lbf_s2_per_in4,
    ordering_violations,
    psi,
)

UNCONTROLLED_4 = 342.347255  # tests/test_flutter.py (paper: 343)


def test_unit_conversions():
    assert inches(1.0) == 0.0254  # exact by definition
    assert psi(1.0) == pytest.approx(6894.757293168, rel=1e-12)  # 1 lbf / (0.0254 m)^2
    # 1 lbf s^2 / in^4 = 4.4482216152605 N s^2 / (4.16231426e-7 m^4) = 1.0686895e7 kg / m^3
    assert lbf_s2_per_in4(1.0) == pytest.approx(1.0686895e7, rel=1e-7)
    assert PAPER_MATERIAL.youngs_modulus == pytest.approx(68.94757e9, rel=1e-6)  # 10 Mpsi
    assert PAPER_MATERIAL.density == pytest.approx(267172.38, rel=1e-6)
    # the printed density is ~99x aluminium's (2700 kg/m^3 = 0.000253 lbf s^2/in^4)
    assert PAPER_MATERIAL.density / ALUMINIUM_DENSITY == pytest.approx(98.95, rel=1e-3)
    assert ALUMINIUM_DENSITY / lbf_s2_per_in4(1.0) == pytest.approx(2.526e-4, rel=1e-3)
    assert PAPER_PIEZO.max_voltage == pytest.approx(250.0)


def test_rows_cover_the_tables_and_withhold_table_7():
    assert len([r for r in PAPER_ROWS if r.table == 1 and r.layout == "all"]) == 7
    assert len([r for r in PAPER_ROWS if r.table == 3 and r.layout == "interior"]) == 6
    assert len([r for r in PAPER_ROWS if r.table == 5 and r.layout == "ends"]) == 5
    t7 = [r for r in PAPER_ROWS if r.table == 7]
    assert len(t7) == 24 and {r.elements for r in t7} == {4, 6, 8}
    # 6- and 8-element flutter speeds are withheld: never used, never fitted
    assert all(r.lambda_paper is None for r in t7 if r.elements > 4 and r.layout != "uncontrolled")
    # the 4-element column of Table 7 is Table 1 (its caption is misprinted)
    t1 = {(r.design_pressure, r.q): r.lambda_paper for r in PAPER_ROWS
          if r.table == 1 and r.layout == "all"}
    assert {(r.design_pressure, r.q): r.lambda_paper for r in t7
            if r.elements == 4 and r.layout == "all"} == t1
    assert len(CALIBRATION_ROWS) == 18 and all(r.table in (1, 3, 5) for r in CALIBRATION_ROWS)


def lam(layout, a_c, q, calibration=DEFAULT_CALIBRATION, n=4):
    r = compute_row(PaperRow(0, layout, n, a_c, q, None), calibration, full=False,
                    lambda_max=2000.0, step=10.0, rtol=1e-8)
    assert r.lambda_cr is not None, r.kind
    return r.lambda_cr


@pytest.mark.parametrize("calibration", [DEFAULT_CALIBRATION, PATCH_CALIBRATION],
                         ids=["joint", "patch"])
def test_ac0_lowers_the_boundary_as_q_grows(calibration):
    # Tables 1 and 3: with A_c = 0 the boundary falls as q grows and stays below 343
    for layout, qs in (("all", (0.01, 0.1, 1.0)), ("interior", (0.001, 0.01, 0.1))):
        vals = [lam(layout, 0.0, q, calibration) for q in qs]
        assert vals == sorted(vals, reverse=True)
        assert vals[0] < UNCONTROLLED_4


@pytest.mark.parametrize("a_c", [300.0, 400.0])
def test_ac_above_flutter_raises_the_boundary_with_q_up_to_a_limit(a_c):
    for layout in ("all", "interior", "ends"):
        vals = [lam(layout, a_c, q) for q in (1e-6, 1e-5, 1e-4)]
        assert vals == sorted(vals) and vals[0] > UNCONTROLLED_4
        # the limit: far past the best q the controller collapses the boundary
        assert lam(layout, a_c, 1.0) < vals[-1]


def test_all_beats_interior_and_ends_only_raise():
    for a_c, q in ((300.0, 1e-5), (300.0, 1e-4), (400.0, 1e-5), (400.0, 1e-4)):
        assert lam("all", a_c, q) > lam("interior", a_c, q)
    # Table 5 (A_c = 200 ... 400): the end elements only raise the boundary
    for a_c, q in ((200.0, 1e-4), (200.0, 1e-3), (300.0, 1e-3), (400.0, 1e-6), (400.0, 1e-5)):
        assert lam("ends", a_c, q) > UNCONTROLLED_4


def test_default_calibration_fits_the_four_element_tables():
    results = [compute_row(r, DEFAULT_CALIBRATION, full=False) for r in CALIBRATION_ROWS]
    q = fit_quality(results)
    assert q.rows == 18 and q.failed == 0
    assert q.median_abs_deviation <= 0.15  # done-when of issue 3 (we get ~5%)
    assert ordering_violations(results) == []


def test_calibrate_picks_the_best_grid_point():
    good, bad = DEFAULT_CALIBRATION, 100 * DEFAULT_CALIBRATION.r
    fit = calibrate([good.length], [good.thickness], [bad, good.r], good.actuator_model,
                    refine=False)
    assert fit.calibration == good and fit.grid_points == 2 and fit.evaluations == 2
    assert fit.quality.median_abs_deviation < 0.1
    with pytest.raises(ValueError, match="non-empty"):
        calibrate([], [good.thickness], [good.r])


def test_uncontrolled_rows_and_deviation():
    rows = [r for r in PAPER_ROWS if r.layout == "uncontrolled" and r.table == 7]
    vals = {r.elements: compute_row(r).lambda_cr for r in rows}
    assert vals[4] == pytest.approx(UNCONTROLLED_4, rel=1e-8)
    assert vals[6] == pytest.approx(343.125, abs=1e-3) and vals[8] == pytest.approx(343.280,
                                                                                     abs=1e-3)
    r = compute_row(rows[0])
    assert r.deviation == pytest.approx(UNCONTROLLED_4 / 343.0 - 1, rel=1e-6)


def test_calibration_fields():
    c = Calibration(inches(10.0), inches(0.04), 0.1, "joint")
    d = c.as_dict()
    assert d["length_in"] == pytest.approx(10.0) and d["thickness_in"] == pytest.approx(0.04)
    assert c.panel().bending_rigidity == pytest.approx(
        PAPER_MATERIAL.youngs_modulus * inches(0.04) ** 3 / (12 * 0.91))
    assert math.isclose(DEFAULT_CALIBRATION.panel().length, DEFAULT_CALIBRATION.length)
