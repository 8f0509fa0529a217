"""Run the analyses of a :class:`~panelflutter.config.Case` and collect plain results.

Each analysis returns a dict of JSON-ready values with the same keys as the matching command's
``--json`` output (``panelflutter boundary``, ``panelflutter sweep``, ...), so a case file and the
command line give the same numbers.  Nothing here prints or writes files.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from panelflutter.aero import dynamic_pressure
from panelflutter.assembly import assemble
from panelflutter.config import BoundarySpec, Case, SweepSpec
from panelflutter.eigen import pencil, sweep
from panelflutter.flutter import NoInstabilityError, damped_flutter_boundary, flutter_boundary


def run_case(case: Case) -> dict[str, dict[str, Any]]:
    """Run every analysis of ``case`` in the order of :data:`panelflutter.config.ANALYSES`.

    A boundary search that finds no instability does not stop the run: its result has
    ``kind = "none"`` and a ``message``; the caller decides how to report it.
    """
    return {name: _RUNNERS[name](case, getattr(case, name)) for name in case.analyses}


def _boundary(case: Case, spec: BoundarySpec) -> dict[str, Any]:
    panel = case.panel
    p = pencil(assemble(panel.elements, panel.bc), inplane=panel.inplane)
    common = {"elements": panel.elements, "bc": panel.bc, "inplane": panel.inplane}
    try:
        b = flutter_boundary(p, lambda_max=spec.lambda_max)
    except NoInstabilityError as exc:
        return {"kind": "none", "lambda_cr": None, "message": str(exc),
                "lambda_max": spec.lambda_max, **common}
    out: dict[str, Any] = {
        "lambda_cr": b.lambda_cr,
        "omega_cr": b.omega_cr,
        "mode_pair": list(b.mode_pair),
        "kind": b.kind,
        "lambda_orientation": b.lambda_orientation,
        **common,
        "solves": b.solves,
        "method": b.method,
    }
    if spec.damping is not None:
        out |= {"damping": spec.damping,
                "lambda_cr_damped": damped_flutter_boundary(p, spec.damping,
                                                            lambda_max=spec.lambda_max)}
    out |= _physical(case, b.lambda_cr, b.omega_cr)
    return out


def _physical(case: Case, lambda_cr: float, omega_cr: float) -> dict[str, Any]:
    """SI values at the boundary and the margin of the operating point, where known."""
    out: dict[str, Any] = {}
    if case.panel.physical:
        panel = case.panel.to_panel()
        scale = panel.bending_rigidity / (panel.mass_per_area * panel.length**4)
        out["frequency_cr_hz"] = omega_cr * math.sqrt(scale) / (2 * math.pi)
        if case.flow is not None:
            out["dynamic_pressure_cr_pa"] = dynamic_pressure(lambda_cr, case.flow.mach, panel)
    lam = case.operating_lambda()
    if lam is not None:
        out["lambda"] = lam
        out["stable"] = bool(lam < lambda_cr)
        out["margin"] = lambda_cr / lam if lam > 0 else None
    return out


def _sweep(case: Case, spec: SweepSpec) -> dict[str, Any]:
    panel = case.panel
    system = assemble(panel.elements, panel.bc)
    lam = np.linspace(0.0, spec.lambda_max, spec.points)
    sw = sweep(pencil(system, inplane=panel.inplane), lam, inner_product=spec.inner_product)
    m = min(spec.modes, system.n_dofs)
    return {
        "lambda": lam,
        "omega2_real": sw.omega2[:, :m].real,
        "omega2_imag": sw.omega2[:, :m].imag,
        "angle_deg": sw.angle_deg,
        "inner_product": spec.inner_product,
        "elements": panel.elements,
        "bc": panel.bc,
    }


_RUNNERS: dict[str, Callable[[Case, Any], dict[str, Any]]] = {
    "boundary": _boundary,
    "sweep": _sweep,
}
