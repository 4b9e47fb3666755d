"""The loads objectives against min_mismatch, on ye2023, in one process.

For each objective: the design search (the multi-start NLP and the exact
judgement of every converged start, design.search.search), its wall time and
how many of the starts converged; then the optimum's judged figure (the loads
stage's periodic solve at 360 nodes, checked by solve_ivp, not the NLP's own
value) beside the baseline's.

Targets (issue 14, item 6): min_peak_tension's search at most 5x min_mismatch's
in the same run, at least 7 of 8 starts converging, and a judged peak tension
below the baseline's.
"""

import sys
import time
from pathlib import Path

from optdesign.design.candidates import baseline_design
from optdesign.design.search import search
from optdesign.loads.params import load_model
from optdesign.loads.rollers import CircleRoller
from optdesign.loads.run import solve_loads
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]
TIME_RATIO_TARGET = 5.0
CONVERGED_TARGET = 7


def judged(problem, design) -> dict:
    r = solve_loads(problem, CircleRoller(design), load_model(problem, "frequency"))
    return r.summary()


def converged(result) -> int:
    """Starts that converged, from the search's message ('...; N converged')."""
    return int(result.message.rsplit(";", 1)[-1].split()[0]) if result.success else 0


def main(objectives=("min_peak_tension", "min_rms_current")):
    problem = load_problem(ROOT / "problems" / "ye2023.yaml")
    t0 = time.perf_counter()
    ref = search(problem, "min_mismatch")
    t_ref = time.perf_counter() - t0
    base = judged(problem, baseline_design(problem))
    print(f"ye2023: min_mismatch search {t_ref:.2f} s, {converged(ref)}/{ref.starts} starts converged")
    print(f"  baseline (judged): peak tension {base['tension_peak_N']:.3f} N, RMS current {base['current_rms_mA']:.1f} mA")
    for name in objectives:
        t0 = time.perf_counter()
        r = search(problem, name)
        t = time.perf_counter() - t0
        print(f"{name}: search {t:.2f} s = {t / t_ref:.2f}x min_mismatch (target <= {TIME_RATIO_TARGET:g}x); "
              f"{converged(r)}/{r.starts} starts converged (target >= {CONVERGED_TARGET})")
        if not r.success:
            print(f"  no optimum: {r.message}")
            continue
        j = judged(problem, r.design)
        d = r.design
        print(f"  optimum r0 {d.r0:.4f} r1 {d.r1:.4f} r3 {d.r3:.4f} d {d.d:.4f}: judged peak tension "
              f"{j['tension_peak_N']:.3f} N = {j['tension_peak_N'] / base['tension_peak_N']:.3f}x baseline "
              f"(target < 1), RMS current {j['current_rms_mA']:.1f} mA = "
              f"{j['current_rms_mA'] / base['current_rms_mA']:.3f}x baseline")


if __name__ == "__main__":
    main(tuple(sys.argv[1:]) or ("min_peak_tension", "min_rms_current"))
