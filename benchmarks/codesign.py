"""The robust co-design of geometry and cam (issue 13).

Targets, each printed beside its measured figure:
- the cam Monte Carlo: 2 000 cam builds x 360 crank angles in under 20 s;
- ye2023, independent parts at +-0.005 mm, judged by a cam Monte Carlo of
  robust.samples (2 000) builds with the forward simulator:
  yield >= 95 % on both strokes and every sizing rule; p95 stuck/slack
  <= 0.8 x the sequential route's and <= 60 um;
- `codesign` under 30 s per problem;
- what nano-hummingbird and sjtu2022 reach (no target).

Run: PYTHONPATH=$PWD .venv/bin/python benchmarks/codesign.py [problem ...]
(the sequential route's robust geometry is found by the design and robust
searches unless results/<name>/design.json holds one).
"""

import json
import time
from pathlib import Path

import numpy as np
from _args import parse

from optdesign.design.yield_ import cam_monte_carlo
from optdesign.geometry.support import FourierSupport
from optdesign.model import PARAMS, Design
from optdesign.pipeline import Study
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]


def row(name, value, target, ok):
    print(f"  {name:<48} {value:<28} target {target:<22} {'met' if ok else 'NOT MET'}")


def robust_geometry(name):
    f = ROOT / "results" / name / "design.json"
    try:
        d = json.loads(f.read_text())["robust"]["design"]
        return Design(**{k: d[k] for k in PARAMS})
    except (OSError, KeyError, TypeError):
        return None


def cam_mc_speed():
    pr = load_problem(ROOT / "problems" / "ye2023.yaml")
    a = np.array([1.2, -0.03, 0.012, 0.05, -0.01, -0.0015, -0.001])
    b = np.array([0.0, 0.013, 0.06, -0.022, -0.0055, -0.01, 0.0027])
    cam_monte_carlo(pr, FourierSupport(a, b), Design(1.7, 1.2, 1.9, 10.15, 34.7), 20)  # warm
    t, c = time.perf_counter(), time.process_time()
    cam_monte_carlo(pr, FourierSupport(a, b), Design(1.7, 1.2, 1.9, 10.15, 34.7), 2000, points=360)
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    print("cam Monte Carlo")
    row("2 000 builds x 360 crank angles", f"{dt:.1f} s (CPU {cpu:.1f} s)", "< 20 s", dt < 20)
    return dt, cpu


def one(name, reference):
    pr = load_problem(ROOT / "problems" / f"{name}.yaml")
    t, cpu = time.perf_counter(), time.process_time()
    known = robust_geometry(name)
    r = Study(pr, designs={"robust": known} if known else None).codesign()
    dt, cpu = time.perf_counter() - t, time.process_time() - cpu
    c, s = r.codesign, r.sequential
    print(f"{name}: NLP {r.nlp['exit_status']} in {r.nlp['iterations']} iterations, {r.nlp['time_s']:.1f} s; "
          f"fell back to sequential: {r.fell_back}; timings {', '.join(f'{k} {v:.1f}' for k, v in r.timings.items())}")
    for route in (r.article, s, c):
        if route is None:
            continue
        st = route.mc.stuck_slack_um(route.nominal_um)
        lo, hi = route.mc.interval
        print(f"  {route.name:<10} yield {100 * route.mc.value:6.2f} % [{100 * lo:.1f}, {100 * hi:.1f}]  "
              f"stuck/slack nominal {st['nominal']:6.1f}  p50 {st['p50']:6.1f}  p95 {st['p95']:6.1f}  p99 {st['p99']:6.1f} um"
              f"  limiting {route.mc.summary()['limiting']}  design {route.design.as_dict()}")
    if name == "ye2023":
        row("yield (both strokes, every rule)", f"{100 * c.mc.value:.2f} %", ">= 95 %", c.mc.value >= 0.95)
        row("p95 / sequential p95", f"{c.p95():.1f} / {s.p95():.1f} = {c.p95() / s.p95():.2f}", "<= 0.8",
            c.p95() <= 0.8 * s.p95())
        row("p95 stuck/slack", f"{c.p95():.1f} um", "<= 60 um", c.p95() <= 60)
    row("codesign time", f"{dt:.1f} s (CPU {cpu:.1f} s)", "< 30 s", dt < 30)
    # against the cam Monte Carlo timed in this process: a figure the machine's load cancels from
    print(f"  codesign CPU / the reference Monte Carlo's CPU (same process): {cpu / reference[1]:.1f}")


if __name__ == "__main__":
    chosen = parse(__doc__, names=sorted(p.stem for p in (ROOT / "problems").glob("*.yaml")), what="problem").problem
    reference = cam_mc_speed()
    for name in chosen or ["ye2023", "nano-hummingbird", "sjtu2022"]:
        try:
            one(name, reference)
        except Exception as exc:  # report and go on to the next problem
            print(f"{name}: FAILED: {type(exc).__name__}: {exc}")
