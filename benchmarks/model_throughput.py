"""Crank-angle evaluations per second of the closure model.

Prints the numeric path (optdesign.model.drive_loop on numpy arrays) against
two baselines run in the same process: a per-point Python loop, and a
hand-vectorised numpy closed form. The CasADi map of the same definition is
shown for reference.

Targets (issue 2): >= 1e6 evaluations/s on one core; within 10x of the
numpy closed form (ratio numpy / ours <= 10).
"""

import math
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from _args import parse

from optdesign.model import Design, drive_loop  # noqa: E402
from optdesign.model.symbolic import theta_function  # noqa: E402

DESIGN = Design(1.7, 1.2, 1.9, 10.15, 34.7)
N = 100_000


def per_point_loop(alphas, r0, r1, r3, d, L):
    out = []
    for a in alphas:
        x, y = r0 * math.cos(a) + d, r0 * math.sin(a)
        dist = math.hypot(x, y)
        g = math.atan2(y, x)
        pe, pc = g + math.acos((r1 - r3) / dist), g + math.acos((r1 + r3) / dist)
        free = math.sqrt(dist * dist - (r1 - r3) ** 2) + math.sqrt(dist * dist - (r1 + r3) ** 2)
        free += r3 * (math.pi + pe - pc)
        out.append(0.5 * (pe + pc) + (L - free) / (2 * r1))
    return out


def numpy_closed_form(a, r0, r1, r3, d, L):
    x, y = r0 * np.cos(a) + d, r0 * np.sin(a)
    dist2 = x * x + y * y
    dist = np.sqrt(dist2)
    g = np.arctan2(y, x)
    pe, pc = g + np.arccos((r1 - r3) / dist), g + np.arccos((r1 + r3) / dist)
    free = np.sqrt(dist2 - (r1 - r3) ** 2) + np.sqrt(dist2 - (r1 + r3) ** 2) + r3 * (np.pi + pe - pc)
    return 0.5 * (pe + pc) + (L - free) / (2 * r1)


def rate(fn, n, repeat=5):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return n / best


def main():
    alpha = np.linspace(0, 2 * np.pi, N, endpoint=False)
    p = DESIGN.as_vector()
    ours = lambda: drive_loop(alpha, "left", *p).theta  # noqa: E731
    closed = lambda: numpy_closed_form(alpha, *p)  # noqa: E731
    np.testing.assert_allclose(ours(), closed(), atol=1e-12)
    few = alpha[:5000]
    loop = lambda: per_point_loop(few, *p)  # noqa: E731
    np.testing.assert_allclose(loop(), ours()[:5000], atol=1e-12)
    mapped = theta_function("left").map(N)
    cas = lambda: mapped(alpha[None, :], p)  # noqa: E731

    r_ours, r_closed = rate(ours, N), rate(closed, N)
    r_loop, r_cas = rate(loop, few.size), rate(cas, N)
    print(f"model throughput, {N} crank angles, best of 5 (evaluations/s)")
    print(f"  optdesign numeric path   {r_ours:12.3e}   target >= 1.0e+06   {'met' if r_ours >= 1e6 else 'NOT MET'}")
    print(f"  numpy closed form        {r_closed:12.3e}")
    print(f"  per-point Python loop    {r_loop:12.3e}")
    print(f"  CasADi map (reference)   {r_cas:12.3e}")
    ratio = r_closed / r_ours
    print(f"  closed form / ours       {ratio:12.2f}x   target <= 10x       {'met' if ratio <= 10 else 'NOT MET'}")
    print(f"  ours / per-point loop    {r_ours / r_loop:12.1f}x")


if __name__ == "__main__":
    parse(__doc__)
    main()
