"""``panelflutter simulate``: time response of the panel, growth rate vs the eigenvalues.

Controlled simulations (LQR feedback from the control module) are not offered on the command
line yet: the control module (issue 3) is not on main; :func:`panelflutter.simulate.simulate`
already takes a feedback (Bu, G) or a Delta K.
"""

from __future__ import annotations

import click
import numpy as np

from panelflutter.assembly import assemble
from panelflutter.cli.options import FiniteFloat, bc_option, echo_json, elements_option, json_option
from panelflutter.io import atomic_path
from panelflutter.simulate import eigen_growth_rate, simulate


@click.command("simulate")
@elements_option()
@bc_option
@click.option("--lambda", "lam", type=FiniteFloat(0.0), default=None,
              help="Fixed nondimensional pressure.")
@click.option("--ramp", type=(FiniteFloat(0.0), FiniteFloat(0.0)), default=None,
              help="Ramp lambda linearly from START to END over the duration.")
@click.option("--duration", type=FiniteFloat(0.0, strict=True), default=10.0, show_default=True,
              help="Simulated nondimensional time tau = t sqrt(D / (rho h a^4)).")
@click.option("--steps", type=click.IntRange(min=1), default=4000, show_default=True)
@click.option("--damping", type=FiniteFloat(0.0), default=0.5, show_default=True,
              help="Aerodynamic damping g_a of Eq. (5).")
@click.option("--x", "x_pos", type=FiniteFloat(0.0), default=0.75, show_default=True,
              help="Position x / a of the plotted deflection.")
@click.option("--png", default=None, help="Write the response plot to this PNG file.")
@click.option("--frames", default=None,
              help="Write t, x and the deflected shapes (animation frames) to this .npz file.")
@json_option
def simulate_command(
    elements: int, bc: str, lam: float | None, ramp: tuple[float, float] | None,
    duration: float, steps: int, damping: float, x_pos: float, png: str | None,
    frames: str | None, as_json: bool,
) -> None:
    """Simulate Eq. (3) with damping from an initial disturbance (at --lambda or on a --ramp)."""
    if (lam is None) == (ramp is None):
        raise click.UsageError("give exactly one of --lambda and --ramp")
    if not x_pos <= 1:
        raise click.BadParameter(f"{x_pos!r}: expected a position in [0, 1]", param_hint="--x")
    system = assemble(elements, bc)
    resp = simulate(system, lam=lam, ramp=ramp, duration=duration, steps=steps, damping=damping)
    lam_end = float(resp.lambdas[-1])
    measured = resp.growth_rate() if lam is not None else None
    predicted = eigen_growth_rate(system, lam_end, damping=damping)
    if png:
        from panelflutter.report.figures import save
        from panelflutter.report.response import response_figure

        save(response_figure(resp, x_pos, "tau"), png)
    if frames:
        with atomic_path(frames) as tmp, open(tmp, "wb") as fh:
            np.savez(fh, t=resp.t, x=resp.x, shapes=resp.shapes, lambdas=resp.lambdas)
    if as_json:
        echo_json({
            "growth_rate_measured": measured,
            "growth_rate_eigenvalues": predicted,
            "lambda_end": lam_end,
            "peak_deflection": float(np.max(np.abs(resp.deflection(x_pos)))),
            "time_unit": "tau",
            "damping": damping,
            "elements": elements,
            "bc": bc,
        })
    else:
        rate = "n/a (ramp)" if measured is None else f"{measured:.6g}"
        click.echo(f"growth rate measured {rate}, eigenvalues {predicted:.6g} per tau "
                   f"at lambda = {lam_end:.6g}")
