"""Cam synthesis: transcription solve time against N, and march vs transcription.

ye2023 at the article's Table 2 design, true bearing radius. Solve time is
IPOPT's wall time (building the NLP included) at N = 180 ... 2880 crank nodes,
with the exponent of a least-squares fit time ~ N^p. Then the article's
march and the transcription at equal N, each judged by the forward
simulator (3600 crank angles, best assembly).

Targets (issue 4): p <= 1.3; under 5 s at N = 360; the transcription's peak
at most 20% of the circle's at equal stroke (within 0.5 deg).
"""

import sys
import time
from pathlib import Path

import numpy as np
from _args import parse

from optdesign.cam.run import cam_spec, march_cam
from optdesign.cam.simulate import simulate_cam
from optdesign.cam.transcription import synthesise
from optdesign.design.candidates import baseline_design
from optdesign.geometry.support import FourierSupport
from optdesign.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]
NODES = (180, 360, 720, 1440, 2880)


def main():
    problem = load_problem(ROOT / "problems" / "ye2023.yaml")
    design = baseline_design(problem)
    circle = simulate_cam(FourierSupport.circle(design.r1), design)
    print(f"cam synthesis, ye2023 Table 2 design (r3 = {design.r3} mm); circle peak "
          f"{1e3 * circle.stuck_slack_peak:.1f} um, stroke {np.degrees(circle.stroke_left):.2f} deg")
    print(f"{'N':>6s} {'transcription [s]':>18s} {'iters':>6s} {'peak [um]':>10s} {'stroke [deg]':>13s}"
          f" {'march [s]':>10s} {'march peak':>11s} {'march stroke':>13s}")
    times = []
    for n in NODES:
        spec = cam_spec(problem, design, nodes=n)
        t0 = time.perf_counter()
        sol = synthesise(design, spec, max_iter=3000)
        t_tr = time.perf_counter() - t0
        times.append(t_tr)
        cam = simulate_cam(sol.profile, design, assemble=True)
        t0 = time.perf_counter()
        march, _ = march_cam(design, n, spec)
        t_m = time.perf_counter() - t0
        mk = simulate_cam(march, design, assemble=True)
        print(f"{n:6d} {t_tr:18.2f} {sol.iterations:6d} {1e3 * cam.stuck_slack_peak:10.2f} "
              f"{np.degrees(cam.stroke_left):13.3f} {t_m:10.2f} {1e3 * mk.stuck_slack_peak:11.2f} "
              f"{np.degrees(mk.stroke_left):13.3f}")
        if n == 360:
            ratio = cam.stuck_slack_peak / circle.stuck_slack_peak
            dstroke = abs(np.degrees(cam.stroke_left - circle.stroke_left))
            at360 = (t_tr, ratio, dstroke)
    p = np.polyfit(np.log(NODES), np.log(times), 1)[0]
    t360, ratio, dstroke = at360
    print(f"fitted exponent p = {p:.2f} (target <= 1.3): {'met' if p <= 1.3 else 'NOT MET'}")
    print(f"N = 360: {t360:.2f} s (target < 5 s): {'met' if t360 < 5 else 'NOT MET'}")
    print(f"N = 360: peak {100 * ratio:.1f}% of the circle's, stroke within {dstroke:.3f} deg "
          f"(target <= 20% within 0.5 deg): {'met' if ratio <= 0.2 and dstroke <= 0.5 else 'NOT MET'}")
    return 0


if __name__ == "__main__":
    parse(__doc__)
    sys.exit(main())
