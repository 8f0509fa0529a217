"""(a) Solves and time to a 1e-8 boundary: the fast solver vs a fixed-step sweep + bisection.

Baseline: the plain method - eigenvalues at lambda = 0, h, 2h, ... (h = 25) until one is
complex (or the lowest is negative), then bisection on that test to 1e-8 relative.

    python bench/boundary_solves.py
"""

from __future__ import annotations

import numpy as np
from _machine import best_of, machine

from panelflutter.assembly import assemble
from panelflutter.eigen import eigenvalues, pencil
from panelflutter.flutter import COMPLEX_RTOL, flutter_boundary

RTOL = 1e-8
CASES = [(4, "ss", 0.0), (8, "ss", 0.0), (40, "ss", 0.0), (40, "cc", 0.0), (20, "cf", 0.0),
         (20, "ss", 5.0), (20, "fc", 0.0), (100, "cs", 0.0)]


def baseline(p, step=25.0, lambda_max=5000.0):
    solves = 0

    def unstable(x):
        nonlocal solves
        solves += 1
        w = eigenvalues(p, x)
        return w[0].real < 0 or bool(np.any(np.abs(w.imag) > COMPLEX_RTOL * np.abs(w)))

    lo = 0.0
    hi = step
    while not unstable(hi):
        lo, hi = hi, hi + step
        if hi > lambda_max:
            raise RuntimeError("stable")
    while hi - lo > RTOL * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
    return 0.5 * (lo + hi), solves


def main() -> None:
    print("machine:", machine())
    print(f"boundary to rtol = {RTOL:g}; reference: the scan+Brent path at rtol = 1e-13")
    print(f"{'case':>16} {'fast solves':>11} {'base solves':>11} {'ratio':>6} "
          f"{'fast ms':>8} {'base ms':>8} {'ratio':>6} {'fast err':>9} {'base err':>9}")
    worst = 0
    for n, bc, rx in CASES:
        p = pencil(assemble(n, bc), inplane=rx)
        ref = flutter_boundary(p, method="scan", rtol=1e-13, orientation=False).lambda_cr
        tf, fb = best_of(lambda p=p: flutter_boundary(p, rtol=RTOL, orientation=False))
        tb, (lb, nb) = best_of(lambda p=p: baseline(p))
        worst = max(worst, fb.solves)
        print(f"{f'N={n} {bc} Rx={rx:g}':>16} {fb.solves:>11d} {nb:>11d} {nb / fb.solves:>6.1f} "
              f"{1e3 * tf:>8.2f} {1e3 * tb:>8.2f} {tb / tf:>6.1f} "
              f"{abs(fb.lambda_cr - ref) / ref:>9.1e} {abs(lb - ref) / ref:>9.1e}")
    print(f"largest number of full solves of the fast path: {worst} (target <= 15)")
    p = pencil(assemble(8, "ss"))
    b = flutter_boundary(p, rtol=RTOL)
    print(f"with the orientation boundary as well (N=8 ss): {b.solves} solves")


if __name__ == "__main__":
    main()
