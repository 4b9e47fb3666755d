"""The loads objectives against min_mismatch, on ye2023, in one process.

For each objective: the design search (the multi-start NLP and the exact
judgement of every converged start, design.search.search), its wall time and
how many of the starts converged; then the optimum's judged figure (the loads
stage's periodic solve at 360 nodes, checked by solve_ivp, not the NLP's own
value) beside the baseline's.

Targets (issue 14, item 6): min_peak_tension's search at most 5x min_mismatch's
in the same run, at least 7 of 8 starts converging, and a judged peak tension
below the baseline's.

`objectives.py loaded`: the loaded design search (issue 23) on ye2023-flight
against the same file's min_mismatch judged kinematic, in the same run
(target at most LOADED_RATIO_TARGET), and the judged loaded stroke at each point.
`objectives.py tradeoff`: the price of holding in flight, the judged peak
stuck/slack of the loaded optimum against the band's half-width (TRADEOFF_DEG),
beside the kinematic optimum's at the same band.
"""

import sys
import time
from pathlib import Path

from _args import parse

from optdesign.design.candidates import baseline_design
from optdesign.design.search import search
from optdesign.loads.params import load_model
from optdesign.loads.rollers import CircleRoller
from optdesign.loads.run import solve_loads
from optdesign.objectives_catalog import NAMES
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]
TIME_RATIO_TARGET = 5.0
LOADED_RATIO_TARGET = 10.0
TRADEOFF_DEG = (0.6, 0.8, 1.0, 1.5, 2.0, 3.0)  # the five points' strokes spread by 1.04 deg: 0.52 cannot be held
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


def loaded():
    from optdesign.design.loaded import judged_points
    from optdesign.pipeline.stages import with_settings

    problem = load_problem(ROOT / "problems" / "ye2023-flight.yaml")
    kinematic = with_settings(problem, stroke={"judged": "kinematic"})
    t0 = time.perf_counter()
    ref = search(kinematic, "min_mismatch")
    t_ref = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = search(problem)
    t = time.perf_counter() - t0
    print(f"ye2023-flight: min_mismatch judged kinematic {t_ref:.2f} s ({converged(ref)}/{ref.starts} converged); "
          f"judged loaded {t:.2f} s = {t / t_ref:.2f}x (target <= {LOADED_RATIO_TARGET:g}x), "
          f"{converged(r)}/{r.starts} converged")
    if r.success:
        d = r.design
        print(f"  optimum r0 {d.r0:.4f} r1 {d.r1:.4f} r3 {d.r3:.4f} d {d.d:.4f}, stuck/slack "
              f"{r.objective['value']:.2f} um (kinematic optimum {ref.objective['value']:.2f} um)")
        for p in judged_points(problem, d):
            print(f"  {p['name']}: loaded stroke {p['stroke']:.3f} deg (solve_ivp), kinematic "
                  f"{p['stroke_kinematic']:.3f}, mode {p['mode_hz']:.1f} Hz, near resonance {p['near_resonance']}")
    else:
        print(f"  no optimum: {r.message}")


def tradeoff():
    from optdesign.design.loaded import judged_points
    from optdesign.pipeline.stages import with_settings

    base = load_problem(ROOT / "problems" / "ye2023-flight.yaml")
    print("half-width deg | loaded optimum: peak stuck/slack um, judged loaded strokes deg | kinematic optimum um")
    for tol in TRADEOFF_DEG:
        problem = with_settings(base, stroke={"tolerance_deg": tol})
        r = search(problem)
        k = search(with_settings(problem, stroke={"judged": "kinematic"}))
        kin = f"{k.objective['value']:.2f}" if k.success else "none"
        if not r.success:
            print(f"{tol:g} | none: {r.message} | {kin}")
            continue
        s = [p["stroke"] for p in judged_points(problem, r.design)]
        print(f"{tol:g} | {r.objective['value']:.2f}, {min(s):.3f}-{max(s):.3f} | {kin}")


if __name__ == "__main__":
    chosen = parse(__doc__, names=(*NAMES, "tradeoff", "loaded"), what="objective").objective
    if chosen == ["tradeoff"]:
        tradeoff()
    elif chosen == ["loaded"]:
        loaded()
    elif {"tradeoff", "loaded"} & set(chosen):
        sys.exit("objectives.py: error: tradeoff and loaded each run alone")
    else:
        main(tuple(chosen) or ("min_peak_tension", "min_rms_current"))
