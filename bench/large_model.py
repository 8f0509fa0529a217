"""(c) The 2000-element boundary: reduced (sparse, in-vacuo modes) vs dense bisection.

Reduced: ``assemble_sparse`` + ``reduced_pencil(system, 48)`` (shift-invert Lanczos, Ritz on the
curvature form) + the fast boundary, all timed from the assembly on.  Dense baseline: the dense
pencil (Cholesky reduction) and the plain fixed-step sweep + bisection to 1e-8 of
``boundary_solves.py``.  At N = 2000 (4000 DOF) one dense solve takes tens of seconds here, so by
default the baseline's time is its measured cost per solve times the number of solves it needs
(counted on the reduced model, whose spectrum decides the same steps); ``--full-dense`` runs the
dense fast boundary for the agreement (about 10 dense solves).  At ``--check-n`` (default 300)
the dense bisection is run in full and compared.

    python bench/large_model.py [--n 2000] [--modes 48] [--full-dense]
"""

from __future__ import annotations

import argparse
import time

from _machine import machine
from boundary_solves import RTOL, baseline

from panelflutter.assembly import assemble, assemble_sparse
from panelflutter.eigen import eigenvalues, pencil
from panelflutter.flutter import flutter_boundary
from panelflutter.reduced import reduced_pencil


def reduced(n: int, modes: int):
    t = time.perf_counter()
    p = reduced_pencil(assemble_sparse(n, "ss"), modes)
    b = flutter_boundary(p, rtol=RTOL, orientation=False)
    return time.perf_counter() - t, b, p


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--modes", type=int, default=48)
    ap.add_argument("--check-n", type=int, default=300)
    ap.add_argument("--full-dense", action="store_true")
    args = ap.parse_args()
    print("machine:", machine())

    n = args.check_n
    t_red, b_red, _ = reduced(n, args.modes)
    t = time.perf_counter()
    p = pencil(assemble(n, "ss"))
    lam_d, solves_d = baseline(p)
    t_dense = time.perf_counter() - t
    print(f"N = {n} ({2 * n} DOF), measured in full:")
    print(f"  dense bisection   {t_dense:8.2f} s  {solves_d} solves  lambda_cr = {lam_d:.10f}")
    print(f"  reduced ({args.modes} modes) {t_red:8.3f} s  {b_red.solves} solves  "
          f"lambda_cr = {b_red.lambda_cr:.10f}")
    print(f"  ratio {t_dense / t_red:.0f}x, relative difference "
          f"{abs(b_red.lambda_cr - lam_d) / lam_d:.1e}")

    n = args.n
    t_red, b_red, p_red = reduced(n, args.modes)
    _, solves_needed = baseline(p_red)  # the steps the dense bisection takes
    t = time.perf_counter()
    p = pencil(assemble(n, "ss"))
    t_setup = time.perf_counter() - t
    t = time.perf_counter()
    eigenvalues(p, b_red.lambda_cr)
    t_solve = time.perf_counter() - t
    t_dense = t_setup + solves_needed * t_solve
    print(f"N = {n} ({2 * n} DOF):")
    print(f"  reduced ({args.modes} modes) {t_red:8.3f} s  {b_red.solves} solves  "
          f"lambda_cr = {b_red.lambda_cr:.10f}")
    print(f"  dense: setup {t_setup:.1f} s, one solve {t_solve:.1f} s; bisection needs "
          f"{solves_needed} solves -> {t_dense:.0f} s (extrapolated)")
    print(f"  ratio {t_dense / t_red:.0f}x")
    if args.full_dense:
        t = time.perf_counter()
        b = flutter_boundary(p, rtol=RTOL, orientation=False)
        print(f"  dense fast boundary {time.perf_counter() - t:.0f} s, {b.solves} solves, "
              f"lambda_cr = {b.lambda_cr:.10f}, relative difference from reduced "
              f"{abs(b.lambda_cr - b_red.lambda_cr) / b.lambda_cr:.1e}")


if __name__ == "__main__":
    main()
