"""Lead-time benchmark: prediction error of lambda_cr vs data range and vs noise, both methods.

    python bench/bench_predict.py [--seeds 50] [--png bench-predict]

Table 1: noise-free model data (8 points from top / 8 to top), error vs --upto for N = 4 ... 40
elements (simply supported) and for a controlled panel (a stand-in LQR Delta K, moments at the
joints, scipy's CARE, designed at lambda_c; the control module's design is not on main yet).
Table 2: 5 sensors, 12 points up to 80 % of the boundary, median |error| and the coverage of the
90 % interval over the seeds, vs mode-shape noise (frequency noise = noise / 10).
The baseline is the discriminant (flutter-margin) method; "ratio" = angle error / baseline error.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg as sla

from panelflutter import assemble, flutter_boundary
from panelflutter.eigen import pencil
from panelflutter.predict import data_lambdas, measure, predict, sample

UPTO = (0.3, 0.5, 0.7, 0.8, 0.9, 0.95)
NOISE = (0.0, 0.005, 0.01, 0.02, 0.05)


def stand_in_lqr(system, lam_design, q, r=1.0):
    n = system.n_dofs
    bu = np.eye(n)[:, system.rotation_dofs]
    minv = np.linalg.inv(system.mass)
    f = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-minv @ system.aeroelastic_stiffness(lam_design), np.zeros((n, n))]])
    b = np.vstack([np.zeros_like(bu), minv @ bu])
    p = sla.solve_continuous_are(f, b, q * np.eye(2 * n), r * np.eye(bu.shape[1]))
    return bu @ ((b.T @ p) / r)[:, :n]  # Delta K = -Bu G1 with G = -R^-1 B^T P


def error(p, lam_cr, upto, method, law="even"):
    try:
        pred = predict(sample(p, data_lambdas(upto * lam_cr, 8, 0.0)), method, law=law)
    except ValueError:
        return np.nan
    return pred.lambda_cr / lam_cr - 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--png", default=None, help="write <prefix>-upto.png and <prefix>-noise.png")
    args = ap.parse_args()
    t0 = time.perf_counter()
    cases = []
    for n in (4, 10, 20, 40):
        cases.append((f"ss N={n}", pencil(assemble(n, "ss")), "even"))
    s4 = assemble(4, "ss")
    for lam_c, q in ((0.0, 1.0), (300.0, 0.01), (400.0, 0.01)):
        dk = stand_in_lqr(s4, lam_c, q)
        cases.append((f"ctl N=4 A_c={lam_c:g} q={q:g}", pencil(s4, stiffness_change=dk), "general"))
    print("Table 1: noise-free, relative error of lambda_cr [%] vs data up to a fraction of it")
    head = f"{'case':28s} {'method':12s} " + " ".join(f"{u:>8.2f}" for u in UPTO)
    print(head)
    curves = {}
    for name, p, law in cases:
        lam_cr = flutter_boundary(p, orientation=False).lambda_cr
        rows = {"angle": [error(p, lam_cr, u, "angle") for u in UPTO],
                "discriminant": [error(p, lam_cr, u, "discriminant") for u in UPTO]}
        if law != "even":
            rows["angle/general"] = [error(p, lam_cr, u, "angle", law) for u in UPTO]
            rows["angle/auto"] = [error(p, lam_cr, u, "angle", "auto") for u in UPTO]
        for method, errs in rows.items():
            print(f"{name:28s} {method:12s} " + " ".join(f"{100 * e:+8.3f}" for e in errs))
            curves[f"{name}, {method}"] = np.array(errs)
    print()
    print(f"Table 2: N = 8 ss, 5 sensors, 12 points up to 80 %, {args.seeds} seeds")
    print(f"{'noise':>6s} {'angle med%':>11s} {'cover':>6s} {'discr med%':>11s} {'cover':>6s} "
          f"{'ratio':>6s}")
    s8 = assemble(8, "ss")
    p8 = pencil(s8)
    lam_cr = flutter_boundary(p8, orientation=False).lambda_cr
    lam = data_lambdas(0.8 * lam_cr, 12, 0.0)
    noise_curves: dict[str, list[float]] = {"angle": [], "discriminant": []}
    for sigma in NOISE:
        res = {}
        for method in ("angle", "discriminant"):
            errs, cover = [], []
            for seed in range(args.seeds):
                d = measure(p8, s8, lam, sensors=5, noise=sigma, rng=np.random.default_rng(seed))
                try:
                    pr = predict(d, method)  # type: ignore[arg-type]
                except ValueError:
                    errs.append(np.inf)
                    cover.append(False)
                    continue
                errs.append(abs(pr.lambda_cr / lam_cr - 1))
                cover.append(pr.interval[0] <= lam_cr <= pr.interval[1])
            res[method] = (float(np.median(errs)), float(np.mean(cover)))
            noise_curves[method].append(res[method][0])
        (ea, ca), (ed, cd) = res["angle"], res["discriminant"]
        ratio = ea / ed if ed > 0 else np.nan
        print(f"{100 * sigma:5.1f}% {100 * ea:11.3f} {ca:6.2f} {100 * ed:11.3f} {cd:6.2f} "
              f"{ratio:6.2f}")
    print(f"\n(total {time.perf_counter() - t0:.1f} s)")
    if args.png:
        from panelflutter.report.figures import save
        from panelflutter.report.response import error_figure

        keep = {k: v for k, v in curves.items() if "N=4" in k or "N=40" in k}
        save(error_figure(np.array(UPTO), keep, "data up to (fraction of lambda_cr)",
                          "Noise-free prediction error"), f"{args.png}-upto.png")
        save(error_figure(100 * np.array(NOISE),
                          {k: np.array(v) for k, v in noise_curves.items()},
                          "mode-shape noise [%]", "Median error, 5 sensors, data to 80 %"),
             f"{args.png}-noise.png")


if __name__ == "__main__":
    main()
