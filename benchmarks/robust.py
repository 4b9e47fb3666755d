"""Monte Carlo yield and the robust design search (issue 7).

Targets, each printed beside its measured figure:
- Monte Carlo of 100 000 builds x 720 crank angles in under 5 s on one core,
  and at least 50x faster than calling `simulate` per build (on a subset, in
  the same run);
- the robust search, Monte Carlo judgement included, under 10 s per problem;
- ye2023 at its tolerances: a robust design with Monte Carlo yield >= 95 %
  whose peak stuck/slack is below Table 2's 269 um, and within 5 % of the best
  design a brute-force grid finds at the same yield, each grid point judged by
  Monte Carlo;
- the trade-off curve, printed.
`make optimize` on all problems (< 90 s) is timed by the shell: `time make optimize`.
"""

import sys
import time
from pathlib import Path

import numpy as np
from _args import parse

from optdesign.design.candidates import baseline_design
from optdesign.design.constraints import Quantities, constraints_for, margins_on
from optdesign.design.robust import RobustSearch, robust_search, tradeoff
from optdesign.design.search import search
from optdesign.design.yield_ import draw, judge_builds, monte_carlo
from optdesign.model import Design, simulate
from optdesign.model.batch import stroke_and_peak
from optdesign.model.dimensions import closes_mask
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]


def timed(fn, *args, **kw):
    """(CPU seconds of this process, result): the machine is shared, and
    CPU time is what one core spends; wall time is printed beside it."""
    t0, w0 = time.process_time(), time.perf_counter()
    out = fn(*args, **kw)
    timed.wall = time.perf_counter() - w0
    return time.process_time() - t0, out


def throughput(problem, design):
    n = 100_000
    P = draw(design, problem, n)
    t_mc, b = timed(judge_builds, problem, P, points=720)
    wall = timed.wall
    t_180, _ = timed(judge_builds, problem, P, points=180)
    sub = 200
    t_sim, _ = timed(lambda: [simulate(Design(*P[:, i]), 720) for i in range(sub)])
    t_def, _ = timed(lambda: [simulate(Design(*P[:, i])) for i in range(sub)])
    per_sim, per_def, per_mc = t_sim / sub, t_def / sub, t_mc / n
    ok = t_mc < 5.0 and per_sim / per_mc >= 50
    print(f"Monte Carlo {n} builds x 720 crank angles: {t_mc:.2f} s CPU ({wall:.2f} s wall) (target < 5 s); "
          f"at 180 (what the stages use) {t_180:.2f} s CPU")
    print(f"simulate per build on {sub} builds: {1e3 * per_sim:.2f} ms at 720 crank angles -> Monte Carlo "
          f"{per_sim / per_mc:.0f}x faster (target >= 50x); {1e3 * per_def:.2f} ms at its default 3600 -> "
          f"{per_def / per_mc:.0f}x: {'met' if ok else 'NOT MET'}")
    return ok


def grid_candidates(problem, n_r1=81, n_kr=33, n_r3=11, n_d=11):
    """A brute-force grid over (r1, k_r = r0/r1, r3, d): k_r is a grid axis
    because the stroke band (about 112.5 k_r deg) is a thin shell that an r0
    axis would straddle. r3 and d move the peak by < 7 um/mm, so they are
    coarse. Returns the nominal-feasible points (every constraint, the
    drawing's too) sorted by peak stuck/slack."""
    b = problem.bounds
    axes = [np.linspace(problem.manufacturing.r1_min, 1.6, n_r1), np.linspace(1.38, 1.46, n_kr),
            np.linspace(1.0, 3.0, n_r3), np.linspace(10.0, b.d.upper, n_d)]
    r1, kr, r3, d = (a.ravel() for a in np.meshgrid(*axes, indexing="ij"))
    P = np.vstack([kr * r1, r1, r3, d, np.full(r1.size, 40.0)])
    keep = closes_mask(P)
    P = P[:, keep]
    stroke, peak = np.full(P.shape[1], np.nan), np.full(P.shape[1], np.nan)
    for i in range(0, P.shape[1], 2000):
        s, k = stroke_and_peak(P[:, i : i + 2000], 120)
        stroke[i : i + 2000], peak[i : i + 2000] = np.degrees(s), 1e3 * k
    q = Quantities(*P, stroke_deg=stroke)
    m = margins_on(constraints_for(problem), q, np.ones(P.shape[1], bool))
    ok = np.all([v >= 0 for v in m.values()], axis=0)
    P, peak = P[:, ok], peak[ok]
    order = np.argsort(peak)
    return P[:, order], peak[order], r1.size


def _yields(problem, C, E):
    """Monte Carlo yield of each column of C on the common errors E."""
    builds = (C[:, :, None] + E[:, None, :]).reshape(5, -1)
    return judge_builds(problem, builds).passed.reshape(C.shape[1], E.shape[1]).mean(axis=1)


def grid_best(problem, target, screen=200, samples=2000, batch=200):
    """The smallest-peak grid point whose Monte Carlo yield meets ``target``:
    candidates in peak order are screened on 200 common builds (those more
    than 6 points short drop out), then judged on 2000 builds, and the first
    that passes is confirmed on the problem's full sample."""
    t0 = time.process_time()
    P, peak, size = grid_candidates(problem)
    x0 = np.asarray(baseline_design(problem).as_vector())[:, None]
    E_screen = draw(baseline_design(problem), problem, screen, seed=1) - x0
    E = draw(baseline_design(problem), problem, samples, seed=2) - x0
    judged_count = 0
    for i in range(0, P.shape[1], batch):
        C = P[:, i : i + batch]
        judged_count += C.shape[1]
        for j in np.flatnonzero(_yields(problem, C, E_screen) >= target - 0.06):
            if _yields(problem, C[:, j : j + 1], E)[0] < target:
                continue
            design = Design(*C[:, j])
            full = monte_carlo(problem, design)
            if full.value >= target:
                return design, float(peak[i + j]), full, size, P.shape[1], judged_count, time.process_time() - t0
    return None, np.inf, None, size, P.shape[1], judged_count, time.process_time() - t0


def main():
    met = True
    ye = load_problem(ROOT / "problems" / "ye2023.yaml")
    print("robust design: Monte Carlo yield on the exact model")
    for f in sorted((ROOT / "problems").glob("*.yaml")):
        problem = load_problem(f)
        t_nom, nominal = timed(search, problem)
        t_rob, r = timed(robust_search, problem, nominal.design)
        w_rob = timed.wall
        ok = r.success and t_rob < 10.0
        met &= ok
        got = (f"yield {100 * r.point.mc.value:.2f} % [{100 * r.point.mc.interval[0]:.2f}, "
               f"{100 * r.point.mc.interval[1]:.2f}], peak {r.point.peak_um:.1f} um, k = {r.point.k:.3f}"
               if r.success else r.message)
        print(f"{problem.name:18s} nominal search {t_nom:.2f} s; robust search {t_rob:.2f} s CPU, {w_rob:.2f} s wall (target < 10 s) "
              f"-> {got}: {'met' if ok else 'NOT MET'}")
        if problem.name == "ye2023":
            ye_nominal, ye_robust = nominal.design, r
    met &= throughput(ye, ye_robust.point.design)

    table2 = 1e3 * simulate(baseline_design(ye)).stuck_slack_peak
    target = ye.tolerances.target_yield
    design, best, full, size, feasible, count, t_grid = grid_best(ye, target)
    p = ye_robust.point
    within = p.peak_um <= 1.05 * best
    ok = p.mc.value >= target and p.peak_um < table2 and within
    met &= ok
    print(f"ye2023 robust: yield {100 * p.mc.value:.2f} % (target >= {100 * target:g} %), peak {p.peak_um:.1f} um "
          f"(Table 2: {table2:.1f} um)")
    if design is not None:
        print(f"brute-force grid {size} points, {feasible} nominal-feasible, {count} judged by Monte Carlo in "
              f"{t_grid:.1f} s CPU: best at yield >= {100 * target:g} %: peak {best:.1f} um at yield "
              f"{100 * full.value:.2f} % (r0 {design.r0:.4f}, r1 {design.r1:.4f}, r3 {design.r3:.3f}, d {design.d:.3f})")
    print(f"robust {p.peak_um:.1f} um against grid {best:.1f} um: {100 * (p.peak_um / best - 1):+.1f} % "
          f"(target <= +5 %): {'met' if ok else 'NOT MET'}")

    rs = RobustSearch(ye, ye_nominal)
    print("ye2023 trade-off: target yield, k, Monte Carlo yield [95 %], peak stuck/slack, limited by")
    for y, q in tradeoff(rs):
        if q is None:
            print(f"  {100 * y:6.2f} %: no design")
            continue
        lo, hi = q.mc.interval
        print(f"  {100 * y:6.2f} %: k {q.k:.3f}, {100 * q.mc.value:6.2f} % [{100 * lo:.2f}, {100 * hi:.2f}], "
              f"{q.peak_um:6.1f} um, r1 {q.design.r1:.3f}, {q.mc.limiting()[0]}")
    print("all targets met" if met else "SOME TARGETS NOT MET")
    return 0


if __name__ == "__main__":
    parse(__doc__)
    sys.exit(main())
