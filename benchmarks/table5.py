"""Table 5 of the article as a PREDICTION: RMS motor current, circle against cam, at 2 V and 2.5 V.

Voltage drive, the article's test load (8 cm carbon rod, 0.75 mm radius, on
each roller), the Table 2 design; the cam is the transcription cam the
toolkit designs for it. The motor, gear, string and losses are assumptions
(problems/ye2023.yaml, an 8 mm coreless class; each `# assumption` below with
its source or range). Two parameters are fitted on the CIRCLE's two currents
only (2 V: 223.9 mA, 2.5 V: 230.4 mA), each held inside its cited range:

- the loop stiffness k  # assumption: 10-100 N/mm, EA/L of a 0.2 mm line (1e4-1e5 N/m), frame compliance in series
- the motor's no-load current I0  # assumption: 50-110 mA for an 8 mm coreless motor with a gear head

and the CAM's two currents (158.7, 173.2 mA) are then predicted. Then the
spread of the four currents and the cam/circle ratio when each other assumed
number moves to the ends of its range (no refit): which assumptions move the
answer most. Every figure reported is the judge's (solve_ivp from the
periodic state), at the fit.

`--json`: the last line is one object {fit_on, fitted, predicted_mA
{circle_2V, circle_2.5V, cam_2V, cam_2.5V}, measured_mA, ...}.
"""

import json
from pathlib import Path

import numpy as np
from _args import OneLine
from scipy.optimize import least_squares

from optdesign.cam.run import cam_spec
from optdesign.cam.transcription import synthesise
from optdesign.loads.params import load_model
from optdesign.loads.periodic import robust_collocation
from optdesign.loads.rollers import CamRoller, CircleRoller
from optdesign.loads.run import solve_loads
from optdesign.problem import design_of, load_problem

ROOT = Path(__file__).resolve().parents[1]
MEASURED = {(2.0, "circle"): 223.9, (2.0, "cam"): 158.7, (2.5, "circle"): 230.4, (2.5, "cam"): 173.2}  # mA, Table 5
KEYS = {(2.0, "circle"): "circle_2V", (2.5, "circle"): "circle_2.5V", (2.0, "cam"): "cam_2V", (2.5, "cam"): "cam_2.5V"}
FIT = {  # name: (low, high) of its cited range: the fit stays inside
    "k": (10.0, 100.0),  # assumption [N/mm]: 0.2 mm line EA/L 1e4-1e5 N/m, frame compliance in series
    "motor.I0": (0.05, 0.11),  # assumption [A]: 8 mm coreless with gear head, 50-110 mA no-load
}
SPREAD_NODES = 180  # the spread's NLPs (the fit and the reported figures: 360)
RANGES = {  # the other assumptions (low, high): each moved alone, no refit
    "mu_a": (0.15, 0.3),  # assumption: plain pin friction, model notes section 9
    "motor.kt": (0.5, 0.9),  # assumption [mN m/A]: 8 mm coreless class
    "motor.R": (1.0, 3.0),  # assumption [ohm]: 8 mm coreless class
    "motor.N": (30.0, 60.0),  # assumption: gear ratio of a two-stage spur head
    "motor.eta": (0.6, 0.9),  # assumption: two spur stages
    "motor.eta_b": (0.5, 0.8),  # assumption: backward efficiency, 2 - 1/eta and below
    "mu_b": (0.0015, 0.005),  # assumption: deep-groove ball bearing (SKF: 0.0015), miniature shielded 0.005
    "r_axle": (0.3, 0.75),  # assumption [mm]: pin radius
    "s0": (0.005, 0.05),  # assumption [mm]: assembly pretension
    "loss_factor": (0.0, 0.15),  # assumption: hysteresis of a polymer/aramid line
    "C_air": (0.5, 2.0),  # factor on the rod's blade-element drag (C_D 1.0-1.2, end effects)
    "tau0": (0.0, 0.3),  # assumption [N mm]: gear train drag on the crank
}


def rms(p):
    dt = p.series("dt_dalpha")
    i = p.series("current")
    return 1e3 * float(np.sqrt(np.sum(i * i * dt) / np.sum(dt)))


def varied(m, name, value):
    if name.startswith("motor."):
        return m.with_motor(**{name[6:]: value})
    if name == "C_air":
        return m.with_(C_air=m.C_air * value)
    return m.with_(**{name: value})


def main(argv=None):
    ap = OneLine(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    ap.add_argument("--no-spread", action="store_true", help="skip the spread over the other assumptions (minutes)")
    args = ap.parse_args(argv)
    problem = load_problem(ROOT / "problems" / "ye2023.yaml")
    d = design_of(problem)
    s = synthesise(d, cam_spec(problem, d))
    rollers = {"circle": CircleRoller(d), "cam": CamRoller(s.profile, s.design, d.L)}
    base = load_model(problem, "voltage")
    last = {}  # warm starts: the latest converged state of each (voltage, roller)

    def currents(m, volts=(2.0, 2.5), which=("circle", "cam"), nodes=360):
        out = {}
        for v in volts:
            for r in which:
                key = (v, r, nodes)
                p = robust_collocation(rollers[r], m.with_(voltage=v), nodes, x0=last.get(key))
                if not p.success and key in last:  # from the kinematic start instead
                    p = robust_collocation(rollers[r], m.with_(voltage=v), nodes)
                out[(v, r)] = rms(p) if p.success else np.nan
                if p.success:
                    last[key] = p.x
        return out

    names = list(FIT)
    lo, hi = np.array([FIT[n][0] for n in names]), np.array([FIT[n][1] for n in names])

    def model_at(q):
        m = base
        for n, v in zip(names, q):
            m = varied(m, n, float(v))
        return m

    def residual(u):  # u in [0, 1] per parameter: the fit's scale
        c = currents(model_at(lo + u * (hi - lo)), which=("circle",))
        return [(c[(v, "circle")] - MEASURED[(v, "circle")]) / MEASURED[(v, "circle")] for v in (2.0, 2.5)]

    u0 = np.array([(base.k - lo[0]) / (hi[0] - lo[0]), (base.motor.I0 - lo[1]) / (hi[1] - lo[1])])
    fit = least_squares(residual, np.clip(u0, 0.01, 0.99), bounds=(0.0, 1.0), diff_step=1e-2, xtol=1e-6, ftol=1e-6)
    q = lo + fit.x * (hi - lo)
    m = model_at(q)
    fitted = dict(zip(names, (float(x) for x in q)))
    at_bound = [n for n, u in zip(names, fit.x) if u < 1e-3 or u > 1 - 1e-3]
    print("fit on the circle's two currents: " + ", ".join(f"{n} = {v:.4g}" for n, v in fitted.items())
          + f" (residuals {100 * fit.fun[0]:+.2f} %, {100 * fit.fun[1]:+.2f} %; at a bound of its range: {at_bound or 'none'})")
    print(f"{'V':>4} {'roller':>7} {'model mA':>9} {'measured':>9} {'error':>7} {'Hz':>6} {'judge beta':>11} {'judge T':>8}")
    judged = {}
    for v in (2.0, 2.5):
        for r in rollers:
            res = solve_loads(problem, rollers[r], m.with_(voltage=v), x0=last.get((v, r, 360))).summary()
            judged[(v, r)] = res["current_rms_mA"]
            tag = "fitted" if r == "circle" else "PREDICTED"
            err = 100 * (res["current_rms_mA"] / MEASURED[(v, r)] - 1)
            print(f"{v:4.1f} {r:>7} {res['current_rms_mA']:9.1f} {MEASURED[(v, r)]:9.1f} {err:+6.1f}% {res['frequency_hz']:6.2f} "
                  f"{res['judge']['beta_max_diff_deg']:9.2g} deg {100 * res['judge']['tension_max_diff_of_peak']:6.2g} %  {tag}")
    ratio = {v: judged[(v, "cam")] / judged[(v, "circle")] for v in (2.0, 2.5)}
    for v in (2.0, 2.5):
        print(f"cam/circle at {v} V: model {ratio[v]:.3f}, measured {MEASURED[(v, 'cam')] / MEASURED[(v, 'circle')]:.3f}")
    step = {r: 100 * (judged[(2.5, r)] / judged[(2.0, r)] - 1) for r in rollers}
    print(f"2 V -> 2.5 V step: circle {step['circle']:+.1f} % (measured +2.9 %), cam {step['cam']:+.1f} % (measured +9.1 %)")
    print(f"spread, each other assumption alone at the ends of its range (fit held; NLP figures, {SPREAD_NODES} nodes):")
    spread = {}
    for name, (a, b) in ({} if args.no_spread else RANGES).items():
        rows = [currents(varied(m, name, value), nodes=SPREAD_NODES) for value in (a, b)]
        spread[name] = {"low": a, "high": b,
                        "cam_2V_mA": [rows[0][(2.0, "cam")], rows[1][(2.0, "cam")]],
                        "ratio_2V": [rows[i][(2.0, "cam")] / rows[i][(2.0, "circle")] for i in (0, 1)],
                        "circle_step_pct": [100 * (rows[i][(2.5, "circle")] / rows[i][(2.0, "circle")] - 1) for i in (0, 1)]}
        sp = spread[name]
        print(f"  {name:12s} {a:g} .. {b:g}: cam 2 V {sp['cam_2V_mA'][0]:.0f} .. {sp['cam_2V_mA'][1]:.0f} mA, "
              f"ratio {sp['ratio_2V'][0]:.3f} .. {sp['ratio_2V'][1]:.3f}, circle step "
              f"{sp['circle_step_pct'][0]:+.1f} .. {sp['circle_step_pct'][1]:+.1f} %")
    order = sorted(spread, key=lambda n: -np.nan_to_num(abs(spread[n]["ratio_2V"][1] - spread[n]["ratio_2V"][0])))
    print(f"  the cam/circle ratio moves most with: {', '.join(order[:4])}")
    if args.json:
        print(json.dumps({
            "fit_on": ["circle_2V", "circle_2.5V"], "fitted": fitted, "fitted_at_range_bound": at_bound,
            "predicted_mA": {KEYS[k]: judged[k] for k in KEYS}, "measured_mA": {KEYS[k]: MEASURED[k] for k in KEYS},
            "ratio_2V": {"model": ratio[2.0], "measured": MEASURED[(2.0, "cam")] / MEASURED[(2.0, "circle")]},
            "step_pct": {"circle": step["circle"], "cam": step["cam"], "measured_circle": 2.9, "measured_cam": 9.1},
            "most_influential_on_ratio": order[:4], "spread": spread,
        }))


if __name__ == "__main__":
    main()
