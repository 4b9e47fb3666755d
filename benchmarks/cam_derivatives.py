"""Cam NLP derivatives by node pair (issue 25 item 6) against the whole graph's, in one process.

ye2023's baseline design, 360 nodes, 6 harmonics: the CPU-s to build nlpsol's
grad_f, jac_g and hess_lag (once per NLP shape) and the solve that follows,
first by node pair (cam.rows.CamRows.by_pairs, solvers.blocks), then with the
whole Lagrangian's Hessian made SX (the route before; by_pairs switched off).
Target: derivatives built in <= 0.2x the whole graph's CPU-s (the issue's
prototype: 0.12 s against 3.0-4.2 s), the same IPOPT iterations and the
NLP's peak z within 1e-9 relative.

    .venv/bin/python benchmarks/cam_derivatives.py
"""

import sys
import time
from pathlib import Path
from unittest import mock

from optdesign.cam import rows, transcription
from optdesign.cam.run import cam_spec
from optdesign.design.candidates import baseline_design
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.2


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
    return 0


if __name__ == "__main__":
    sys.exit(main())
