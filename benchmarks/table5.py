"""Table 5 of the article: RMS motor current, circle against cam, at 2 V and 2.5 V.

Voltage drive, the article's test load (8 cm carbon rod, 0.75 mm radius, on
each roller), the Table 2 design; the cam is the transcription cam the
toolkit designs for it. The motor, gear, string and losses are assumptions
(problems/ye2023.yaml, an 8 mm coreless class). Two parameters, the string
stiffness k and the friction lever lambda, are fitted to the two 2 V
currents (circle 223.9, cam 158.7 mA); the two 2.5 V currents (230.4, 173.2
mA) are then predictions. Then the spread of those predictions when each
other assumed number moves to the ends of a plausible range (no refit).
Every figure is the judge's (solve_ivp from the periodic state) at the fit.
"""

from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from optdesign.cam.run import cam_spec
from optdesign.cam.transcription import synthesise
from optdesign.loads.params import load_model
from optdesign.loads.periodic import robust_collocation
from optdesign.loads.rollers import CamRoller, CircleRoller
from optdesign.loads.run import solve_loads
from optdesign.problem import design_of, load_problem

ROOT = Path(__file__).resolve().parents[1]
MEASURED = {(2.0, "circle"): 223.9, (2.0, "cam"): 158.7, (2.5, "circle"): 230.4, (2.5, "cam"): 173.2}  # mA
RANGES = {  # plausible ranges of the other assumptions (low, high)
    "motor.kt": (0.5, 0.9), "motor.R": (1.0, 3.0), "motor.I0": (0.05, 0.11), "motor.N": (30.0, 60.0),
    "motor.eta": (0.6, 0.9), "s0": (0.005, 0.05), "loss_factor": (0.0, 0.15), "C_air": (0.5, 2.0),
}


def rms(p):
    dt = p.series("dt_dalpha")
    i = p.series("current")
    return 1e3 * float(np.sqrt(np.sum(i * i * dt) / np.sum(dt)))


def varied(m, name, value):
    if name.startswith("motor."):
        from dataclasses import replace

        return m.with_(motor=replace(m.motor, **{name[6:]: value}))
    if name == "C_air":
        return m.with_(C_air=m.C_air * value)
    return m.with_(**{name: value})


def main():
    problem = load_problem(ROOT / "problems" / "ye2023.yaml")
    d = design_of(problem)
    s = synthesise(d, cam_spec(problem, d))
    rollers = {"circle": CircleRoller(d), "cam": CamRoller(s.profile, s.design, d.L)}
    base = load_model(problem, "voltage")

    last = {}  # warm starts: the latest converged state of each (voltage, roller)

    def currents(m, volts):
        out = {}
        for v in volts:
            for r in rollers:
                p = robust_collocation(rollers[r], m.with_(voltage=v), x0=last.get((v, r)))
                if not p.success:  # from the kinematic start instead
                    p = robust_collocation(rollers[r], m.with_(voltage=v))
                out[(v, r)] = rms(p) if p.success else np.nan
                if p.success and (v, r) not in last:
                    last[(v, r)] = p.x
        return out

    def residual(q):
        m = base.with_(k=float(np.exp(q[0])), lam=float(q[1]))
        c = currents(m, (2.0,))
        return [(c[key] - MEASURED[key]) / MEASURED[key] for key in ((2.0, "circle"), (2.0, "cam"))]

    fit = least_squares(residual, [np.log(base.k), base.lam], bounds=([np.log(1.0), 0.0], [np.log(500.0), 2.0]),
                        diff_step=1e-2, xtol=1e-8, ftol=1e-8)
    m = base.with_(k=float(np.exp(fit.x[0])), lam=float(fit.x[1]))
    print(f"fit on the two 2 V currents: k = {m.k:.4g} N/mm, lambda = {m.lam:.4g} mm "
          f"(residuals {100 * fit.fun[0]:+.2f} %, {100 * fit.fun[1]:+.2f} %; at a bound: {bool(fit.active_mask.any())})")
    print(f"{'V':>4} {'roller':>7} {'model mA':>9} {'measured':>9} {'Hz':>6} {'judge beta':>11} {'judge T':>8}")
    judged = {}
    for v in (2.0, 2.5):
        for r in rollers:
            res = solve_loads(problem, rollers[r], m.with_(voltage=v), x0=last.get((v, r))).summary()
            judged[(v, r)] = res["current_rms_mA"]
            tag = "fitted" if v == 2.0 else "PREDICTED"
            print(f"{v:4.1f} {r:>7} {res['current_rms_mA']:9.1f} {MEASURED[(v, r)]:9.1f} {res['frequency_hz']:6.2f} "
                  f"{res['judge']['beta_max_diff_deg']:9.2g} deg {100 * res['judge']['tension_max_diff_of_peak']:6.2g} %  {tag}")
    for v in (2.0, 2.5):
        print(f"cam/circle at {v} V: model {judged[(v, 'cam')] / judged[(v, 'circle')]:.3f}, "
              f"measured {MEASURED[(v, 'cam')] / MEASURED[(v, 'circle')]:.3f}")
    print("spread of the 2.5 V predictions, each other assumption at the ends of its range (k, lambda held):")
    lo = {"circle": [], "cam": [], "ratio": []}
    failed = 0
    for name, (a, b) in RANGES.items():
        row = []
        for value in (a, b):
            c = currents(varied(m, name, value), (2.5,))
            row.append((c[(2.5, "circle")], c[(2.5, "cam")]))
            failed += int(np.isnan(c[(2.5, "circle")]) or np.isnan(c[(2.5, "cam")]))
            lo["circle"].append(c[(2.5, "circle")])
            lo["cam"].append(c[(2.5, "cam")])
            lo["ratio"].append(c[(2.5, "cam")] / c[(2.5, "circle")])
        print(f"  {name:12s} {a:g} .. {b:g}: circle {row[0][0]:.0f} .. {row[1][0]:.0f} mA, "
              f"cam {row[0][1]:.0f} .. {row[1][1]:.0f} mA")
    lo = {k: np.array(v) for k, v in lo.items()}
    print(f"  overall: circle {np.nanmin(lo['circle']):.0f}-{np.nanmax(lo['circle']):.0f} mA (measured 230.4), "
          f"cam {np.nanmin(lo['cam']):.0f}-{np.nanmax(lo['cam']):.0f} mA (173.2), "
          f"ratio {np.nanmin(lo['ratio']):.3f}-{np.nanmax(lo['ratio']):.3f} (0.752); {failed} of "
          f"{2 * len(RANGES)} variations did not converge (nan)")


if __name__ == "__main__":
    main()
