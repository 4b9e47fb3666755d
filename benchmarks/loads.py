"""Loads: solve time of one periodic solution and of a frequency sweep, and
the judge's agreement, on ye2023's Table 2 design (circle roller).

Targets (issue 8): one periodic solution at 360 nodes < 2 s; a 20-point
frequency sweep < 20 s (NLP only; with its 20 judges it takes longer); collocation and solve_ivp agree to 0.1 deg of beta
and 1 % of peak tension. Times are wall clock on a shared machine: the NLP's
first solve includes building it (once per process), later ones reuse it.
"""

import time
from pathlib import Path

import numpy as np
from _args import parse

from optdesign.loads.params import load_model
from optdesign.loads.periodic import collocation, judge
from optdesign.loads.rollers import CircleRoller
from optdesign.loads.run import sweep_frequency
from optdesign.problem import design_of, load_problem

ROOT = Path(__file__).resolve().parents[1]


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main():
    problem = load_problem(ROOT / "problems" / "ye2023.yaml")
    roller = CircleRoller(design_of(problem))
    print("ye2023, Table 2, circle roller, 360 nodes")
    for drive in ("frequency", "voltage"):
        m = load_model(problem, drive)
        p, cold = timed(lambda m=m: collocation(roller, m, 360))
        p, warm = timed(lambda m=m: collocation(roller, m, 360))
        j, tj = timed(lambda m=m, p=p: judge(roller, m, p, 3))
        print(f"  {drive:9s} drive: periodic solve {cold:.2f} s first (build included), {warm:.2f} s after "
              f"(target < 2 s; {p.iterations} IPOPT iterations); judge (solve_ivp, 3 turns) {tj:.2f} s")
        print(f"             judge: beta within {j.beta_error_deg:.2g} deg (target 0.1), tension within "
              f"{100 * j.tension_error:.2g} % of peak (target 1 %); energy balance "
              f"{abs(j.work - j.dissipated - j.energy_change) / abs(j.work):.1e} relative")
    freqs = np.linspace(5.0, 24.0, 20)
    rs, ts = timed(lambda: sweep_frequency(problem, CircleRoller(design_of(problem)), freqs))
    print(f"  20-point frequency sweep 5-24 Hz (warm-started, each point judged; refined where the judge "
          f"disagrees): {ts:.2f} s; {sum(r.judged_ok for r in rs)}/20 within the judge's limits")
    for r in rs:
        j = r.judged
        print(f"    {r.model.frequency:5.2f} Hz  {r.periodic.alpha.size:5d} nodes  beta {j.beta_error_deg:.2g} deg  "
              f"tension {100 * j.tension_error:.2g} % of peak  {'ok' if r.judged_ok else 'BEYOND LIMITS'}")

if __name__ == "__main__":
    parse(__doc__)
    main()
