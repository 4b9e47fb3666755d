"""Cam NLP derivatives by node pair (issue 25 item 6) against the whole graph's, in one process.

ye2023's baseline design, 360 nodes, 6 harmonics: the CPU-s to build nlpsol's
grad_f, jac_g and hess_lag (once per NLP shape) and the solve that follows,
first by node pair (cam.rows.CamRows.by_pairs, solvers.blocks), then with the
whole Lagrangian's Hessian made SX (the route before; by_pairs switched off).
Target: derivatives built in <= 0.2x the whole graph's CPU-s (the issue's
prototype: 0.12 s against 3.0-4.2 s), the same IPOPT iterations and the
NLP's peak z within 1e-9 relative.

Then the co-design NLP (72 nodes), warm-started at that design and its cam
(not the sequential route's robust geometry, to keep this quick): the CPU-s
of its solver's construction (a run of 0 iterations) and of its solve, by
pair and with the whole graph made SX (expand=True, as codesign.run). Target
(the issue's 2.3 -> 1.3 s): construction at most 0.6x the whole graph's, z
within the NLP's tolerance (1e-5 relative: the co-design ends anywhere
within it when its last digits move, docs/validation.md).

    .venv/bin/python benchmarks/cam_derivatives.py
"""

import sys
import time
from pathlib import Path
from unittest import mock

from _args import parse

from optdesign.cam import rows, transcription
from optdesign.cam.run import cam_spec
from optdesign.codesign import nlp as codesign_nlp
from optdesign.design.candidates import baseline_design
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.2
CODESIGN_TARGET = 0.6


def timed(design, spec):
    """(CPU-s building the derivatives, CPU-s solving, the solution)."""
    transcription._transcription.cache_clear()
    built = []
    real = transcription.Opti._expanded_derivatives

    def counted(self):
        t0 = time.process_time()
        out = real(self)
        built.append(time.process_time() - t0)
        return out

    with mock.patch.object(transcription.Opti, "_expanded_derivatives", counted):
        t0 = time.process_time()
        sol = transcription.synthesise(design, spec)
        total = time.process_time() - t0
    return built[0], total - built[0], sol


def codesign_timed(problem, design, profile):
    """(CPU-s of the solver's construction, CPU-s of the solve, iterations, nominal peak z [um])."""
    runs = []
    for max_iter in (0, 2000):
        nl = codesign_nlp.build(problem, design, profile)
        t0 = time.process_time()
        sol = nl.opti.run(max_iter=max_iter, tol=1e-5, expand=True, mu_strategy="adaptive")
        runs.append((time.process_time() - t0, sol))
    (build, _), (total, sol) = runs
    return build, total - build, sol.iterations, float(sol.value(nl.z))


def main():
    problem = load_problem(ROOT / "problems" / "ye2023.yaml")
    design = baseline_design(problem)
    spec = cam_spec(problem, design)
    by_pair = timed(design, spec)
    with mock.patch.object(rows.CamRows, "by_pairs", lambda self, offset, z: None):
        whole = timed(design, spec)
    print(f"cam NLP derivatives, ye2023 baseline, N = {spec.nodes}, K = {spec.harmonics} [CPU-s]")
    print(f"{'route':>12s} {'build':>7s} {'rest':>7s} {'iters':>6s} {'z [um]':>14s}")
    for name, (build, rest, sol) in (("node pairs", by_pair), ("whole graph", whole)):
        print(f"{name:>12s} {build:7.2f} {rest:7.2f} {sol.iterations:6d} {sol.peak_nlp_um:14.9f}")
    ratio = by_pair[0] / whole[0]
    dz = abs(by_pair[2].peak_nlp_um / whole[2].peak_nlp_um - 1)
    same = by_pair[2].iterations == whole[2].iterations
    ok = ratio <= TARGET and same and dz <= 1e-9
    print(f"build {ratio:.3f}x the whole graph's (target <= {TARGET}x), iterations "
          f"{'equal' if same else 'DIFFER'}, z within {dz:.1e} relative (target 1e-9): {'met' if ok else 'NOT MET'}")

    cd_pair = codesign_timed(problem, design, by_pair[2].profile)
    with mock.patch.object(rows.CamRows, "by_pairs", lambda self, offset, z: None):
        cd_whole = codesign_timed(problem, design, by_pair[2].profile)
    print(f"co-design NLP, N = {problem.robust.nodes} [CPU-s]")
    print(f"{'route':>12s} {'build':>7s} {'solve':>7s} {'iters':>6s} {'z [um]':>14s}")
    for name, (build, solve, iters, z) in (("node pairs", cd_pair), ("whole graph", cd_whole)):
        print(f"{name:>12s} {build:7.2f} {solve:7.2f} {iters:6d} {z:14.9f}")
    ratio = cd_pair[0] / cd_whole[0]
    dz = abs(cd_pair[3] / cd_whole[3] - 1)
    ok = ratio <= CODESIGN_TARGET and dz <= 1e-5
    print(f"construction {ratio:.3f}x the whole graph's (target <= {CODESIGN_TARGET}x), z within {dz:.1e} "
          f"relative (target 1e-5): {'met' if ok else 'NOT MET'}")
    return 0


if __name__ == "__main__":
    parse(__doc__)
    sys.exit(main())
