"""IPOPT against brute-force grid search over (r0, r1, r3, d), same exact model.

For each shipped problem (objective min_mismatch): the multi-start IPOPT
search, and a brute-force grid at two resolutions: every grid design that
closes is evaluated with the exact model (stroke and peak stuck/slack, grid
extremes refined by Newton, vectorised over designs), and the smallest peak
among those that meet every constraint wins.

Targets (issue 3): IPOPT reaches a better objective, at least 100x faster
than the finer grid, in under 2 s per problem.
"""

import sys
import time
from pathlib import Path

import numpy as np
from _args import parse

from optdesign.design.constraints import Quantities, constraints_for
from optdesign.design.search import search
from optdesign.model.batch import strokes, stuck_slack_peaks
from optdesign.problem import load_problem
from optdesign.problem.schema import VARIABLES

ROOT = Path(__file__).resolve().parents[1]
RESOLUTIONS = (16, 32)


def grid_search(problem, n, chunk=40_000):
    """Brute force: the exact model (stroke and peak stuck/slack, both with
    Newton-refined extremes) at every grid point that closes, in chunks."""
    b = problem.bounds
    axes = [np.linspace(getattr(b, v).lower, getattr(b, v).upper, n) for v in VARIABLES]
    grid = np.array([a.ravel() for a in np.meshgrid(*axes, indexing="ij")])
    grid = grid[:, grid[0] + grid[2] + grid[1] < grid[3]]  # no loop closes otherwise
    cons = constraints_for(problem, "min_mismatch")
    best, best_x = np.inf, None
    for i in range(0, grid.shape[1], chunk):
        r0, r1, r3, d = grid[:, i : i + chunk]
        P = np.vstack([r0, r1, r3, d, 2 * d + 20])
        q = Quantities(r0, r1, r3, d, problem.design.L, np.degrees(strokes(P, 120)))
        peaks = 1e3 * stuck_slack_peaks(P, 120)
        ok = np.all([np.asarray(c.margin(q)) >= 0 for c in cons], axis=0)
        if ok.any():
            j = int(np.argmin(np.where(ok, peaks, np.inf)))
            if peaks[j] < best:
                best, best_x = float(peaks[j]), P[:4, j]
    return best, best_x


def timed(fn, *args):
    t0 = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - t0, out


def main():
    files = sorted((ROOT / "problems").glob("*.yaml"))
    print("design search, objective min_mismatch [um], IPOPT multi-start against grid search")
    print(f"{'problem':18s} {'method':14s} {'designs':>9s} {'time [s]':>9s} {'objective':>10s}")
    all_met = True
    for f in files:
        problem = load_problem(f)
        t_ip, r = timed(search, problem, "min_mismatch")
        ip = r.objective["value"] if r.success else np.inf
        print(f"{problem.name:18s} {'IPOPT':14s} {r.starts:>9d} {t_ip:9.3f} {ip:10.3f}")
        t_fine, best_fine = None, None
        for n in RESOLUTIONS:
            t_g, (val, _) = timed(grid_search, problem, n)
            print(f"{'':18s} {f'grid {n}^4':14s} {n ** 4:>9d} {t_g:9.3f} {val:10.3f}")
            t_fine, best_fine = t_g, val
        speedup = t_fine / t_ip
        better = ip < best_fine
        met = better and speedup >= 100 and t_ip < 2.0
        all_met &= met
        print(f"{'':18s} IPOPT better: {better}; {speedup:.0f}x faster than grid {RESOLUTIONS[-1]}^4 "
              f"(target >= 100x); {t_ip:.2f} s (target < 2 s): {'met' if met else 'NOT MET'}")
    print("all targets met" if all_met else "SOME TARGETS NOT MET")
    return 0


if __name__ == "__main__":
    parse(__doc__)
    sys.exit(main())
