"""(d) A 2000-design study, 1 vs 2 local workers.

Designs: 5 element counts x 4 boundary conditions x 100 in-plane loads (cheap, small N), each a
fast boundary with its orientation.  Both runs write their netCDF dataset and journal; the
timing includes the process pool's start-up.

    python bench/study_workers.py [--workers 2]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import xarray as xr
from _machine import machine

from panelflutter.studies import parse_study, run_study

STUDY = """
[grid]
elements = [4, 5, 6, 7, 8]
bc = ["ss", "cc", "cs", "sc"]
inplane = {start = -20.0, stop = 8.0, num = 100}
"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    print("machine:", machine())
    spec = parse_study(STUDY)
    times = {}
    with tempfile.TemporaryDirectory() as tmp:
        for w in (1, args.workers):
            out = Path(tmp) / f"w{w}.nc"
            t = time.perf_counter()
            run = run_study(spec, out, workers=w)
            times[w] = time.perf_counter() - t
            print(f"{run.total} designs, {w} worker(s): {times[w]:7.2f} s "
                  f"({run.total / times[w]:.0f} designs/s)")
        a = xr.open_dataset(Path(tmp) / "w1.nc", engine="h5netcdf").load()
        b = xr.open_dataset(Path(tmp) / f"w{args.workers}.nc", engine="h5netcdf").load()
        xr.testing.assert_identical(a, b)
    print(f"speed-up 1 -> {args.workers} workers: {times[1] / times[args.workers]:.2f}x "
          "(datasets identical)")


if __name__ == "__main__":
    main()
