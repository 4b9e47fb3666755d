"""The loaded figures of a design as the loads stage judges them (stroke.judged: loaded).

At every operating point (loads.params.operating_points): the loads stage's
periodic solve of the circle at its own nodes (loads.operating.nodes, refined
where its judge asks), judged by solve_ivp (loads.run.solve_loads; a judge
that disagrees is SolveFailed). What the constraints read (Quantities.loaded):
the loaded stroke, each half-stroke about the kinematic mid-stroke (the wing
is mounted level at the middle of its kinematic stroke), the crank frequency,
the stiffness and the wing's inertia. The NLP writes the same figures on its
own variables (loads/loaded_term.py); only these are reported."""

import numpy as np

from ..loads.model import string_wing_modes
from ..loads.params import load_model, operating_points
from ..loads.rollers import CircleRoller
from ..loads.run import solve_loads
from ..model import Design
from ..problem.schema import Problem

DEG = 180.0 / np.pi
_JUDGED: dict = {}  # (problem, design) -> the points' figures: starts that reach one optimum are judged once


def _point(name, r) -> dict:
    beta = r.judged.x[0]
    centre = 0.0  # beta's origin: the left roller's kinematic mid-stroke (model.kinematics' theta_left0)
    s = r.summary()
    return {"name": name, "stroke": DEG * float(np.ptp(beta)), "upper": DEG * float(beta.max() - centre),
            "lower": DEG * float(centre - beta.min()), "frequency": s["frequency_hz"], "k": r.model.k,
            "I_wing": r.model.I_wing, "K_keeper": r.model.keeper_stiffness, "mode_hz": s["mode_frequency_hz"],
            "mode_both_hz": _both_loops_mode(r),
            "near_resonance": s["near_resonance"],
            "stroke_kinematic": s["stroke_kinematic_deg"], "judge_beta_deg": r.judged.beta_error_deg,
            "nodes": int(r.periodic.alpha.size)}


def _both_loops_mode(r) -> float:
    """The lowest mode with both loops taut [Hz]: sqrt 2 above the one-loop mode
    on a rigid keeper; with a compliant one, the wings in phase, sqrt(K_s / I_w)."""
    arm = r.roller.lever_arm()
    K_p = r.model.keeper_stiffness if r.model.keeper else None
    return float(string_wing_modes(r.model.k * arm * arm, r.model.I_wing, K_p)[1])


def judged_points(problem: Problem, design: Design) -> tuple:
    """One dict per operating point (see the module's docstring); SolveFailed
    when the loads stage cannot solve or judge a point."""
    key = (id(problem), tuple(round(float(v), 9) for v in design.as_dict().values()))
    hit = _JUDGED.get(key)
    if hit is None or hit[0] is not problem:
        if len(_JUDGED) > 64:
            _JUDGED.clear()
        hit = _JUDGED[key] = (problem, roller_points(problem, CircleRoller(design)))
    return hit[1]


def roller_points(problem: Problem, roller, points=None) -> tuple:
    """judged_points' figures for any roller (loads.rollers: a circle or a cam) at ``points``
    ((name, LoadModel) pairs, default every operating point); each solve is the loads stage's, kept there."""
    return tuple(_point(name, solve_loads(problem, roller, m, f"loaded at {name}"))
                 for name, m in (operating_points(problem) if points is None else points))


def loaded_record(problem: Problem, design: Design, roller=None) -> list:
    """design.json's loaded stroke at each point (the judge's figures) [deg, Hz];
    ``roller``: a cam's (loads.rollers.CamRoller), default the design's circle."""
    return record_of(judged_points(problem, design) if roller is None else roller_points(problem, roller))


def record_of(points) -> list:
    """loaded_record's rows of points already judged (judged_points' or roller_points')."""
    return [{"point": p["name"], "stroke_loaded_deg": p["stroke"], "stroke_kinematic_deg": p["stroke_kinematic"],
             "half_strokes_deg": [p["upper"], p["lower"]], "crank_hz": p["frequency"],
             "mode_one_loop_hz": p["mode_hz"], "mode_both_loops_hz": p["mode_both_hz"],
             "near_resonance": p["near_resonance"], "judge": "solve_ivp", "judge_beta_max_diff_deg":
             p["judge_beta_deg"], "nodes": p["nodes"]}
            for p in points]


SENSITIVITY_STEP = 0.05  # central differences at +-5 % of each number
SENSITIVE = (("stiffness", "k"), ("wing_inertia", "I_wing"), ("drag_coefficient", "C_air"), ("pretension", "s0"))


def loaded_sensitivity(problem: Problem, design: Design, point: int = 0, fields=None) -> dict:
    """d(loaded stroke) / d(ln x) [deg] at operating point ``point`` for the
    string stiffness, the wing's inertia, its drag coefficient (C_air is
    proportional to it) and the pretension: central differences of
    +-SENSITIVITY_STEP, each stroke the loads stage's own, judged by solve_ivp,
    its collocation warm-started from the point's own periodic state.
    ``fields``: the SENSITIVE keys to differentiate (default all of them)."""
    name, m = operating_points(problem)[point]
    roller, h = CircleRoller(design), SENSITIVITY_STEP
    x0 = solve_loads(problem, roller, m, f"loaded at {name}").periodic.x  # the record's solve, kept
    out = {"point": name, "unit": "deg per unit relative change (d stroke / d ln x)", "relative_step": h,
           "judge": "solve_ivp"}
    for key, field in SENSITIVE:
        if fields is not None and key not in fields:
            continue
        v = getattr(m, field)
        s = [DEG * float(np.ptp(solve_loads(problem, roller, m.with_(**{field: v * (1 + e)}), x0=x0).judged.x[0]))
             for e in (h, -h)]
        out[key] = (s[0] - s[1]) / (2 * h)
    return out


FLIGHT_SWEEP_HZ = tuple(float(f) for f in np.arange(2.0, 25.5, 1.0))  # the report's page: 2-25 Hz
FLIGHT_BEND_DEG = 0.5  # a coarse point the line through its neighbours misses by more: the gaps between filled


def stroke_against_frequency(problem: Problem, designs: dict) -> dict:
    """The report's page: the judged loaded stroke of each named design over
    FLIGHT_SWEEP_HZ at the file's loads model (flight_sweep: the loads stage's
    own solves, each judged; a point whose judge disagrees is kept and marked),
    with its kinematic stroke and one-loop mode."""
    from ..loads.rollers import CircleRoller

    out = {}
    for label, design in designs.items():
        rs = flight_sweep(problem, CircleRoller(design), label)
        s = [r.summary() for r in rs]
        out[label] = {"frequency_hz": [x["frequency_hz"] for x in s], "stroke_loaded_deg": [x["stroke_loaded_deg"] for x in s],
                      "judged_ok": [r.judged_ok for r in rs], "stroke_kinematic_deg": s[0]["stroke_kinematic_deg"],
                      "mode_hz": s[0]["mode_frequency_hz"]}
    return out


def flight_sweep(problem: Problem, roller, label: str, grid=FLIGHT_SWEEP_HZ) -> list:
    """The sweep's points, in frequency order: every other frequency of ``grid``
    (and its last) first, from the highest down; then, between two of them, the
    grid's frequencies wherever the stroke bends (the line through a point's two
    neighbours misses it by more than FLIGHT_BEND_DEG: a step near a resonance)
    or the judge's verdict changes. Where the stroke is straight to that, the
    skipped points would lie on the drawn line, so the page's curve is the full
    grid's. Each point is warm-started from a solved neighbour at the nodes that
    neighbour's judge needed (flight_point): downwards, as the string's damping
    sharpens the tensions at a lower frequency, it needs as many or more."""
    grid = sorted(float(f) for f in grid)
    coarse = sorted(set(grid[::2]) | {grid[-1]})
    done: dict = {}
    for f in reversed(coarse):  # each from the point above it
        done[f] = flight_point(problem, roller, f, label, done.get(min((g for g in done if g > f), default=None)))
    stroke = {f: float(np.degrees(np.ptp(r.judged.x[0]))) for f, r in done.items()}
    fill = set()
    for a, b, c in zip(coarse, coarse[1:], coarse[2:]):
        line = stroke[a] + (stroke[c] - stroke[a]) * (b - a) / (c - a)
        if abs(stroke[b] - line) > FLIGHT_BEND_DEG:
            fill |= {f for f in grid if a < f < c}
    for a, b in zip(coarse, coarse[1:]):
        if done[a].judged_ok != done[b].judged_ok:
            fill |= {f for f in grid if a < f < b}
    for f in sorted(fill - done.keys()):
        near = max((g for g in done if g < f), default=min(done))  # the solved point below, warm-starting it
        done[f] = flight_point(problem, roller, f, label, done[near])
    return [done[f] for f in sorted(done)]


def flight_point(problem: Problem, roller, f: float, label: str, near=None):
    """loads.run.sweep_point at f [Hz] from ``near``, its collocation started at the
    nodes ``near`` was judged at (at least loads.operating.nodes): the refinements
    its judge refused at a neighbour (ye2023-flight at 2-5 Hz: 360 and 720 nodes,
    each solved and judged) are not solved again. Started finer at a point whose
    orbit attracts (loads.run.attracted_start), the ODE's start is the better one
    (ye2023-flight's circle at 2 Hz, 1440 nodes: 1.6 CPU-s against 2.8 from 4 Hz)."""
    from ..loads.periodic import relaxation_turns
    from ..loads.run import ATTRACTING, sweep_point

    nodes = None if near is None else near.periodic.alpha.size
    finer = nodes is not None and nodes > problem.loads.operating.nodes
    if finer and relaxation_turns(load_model(problem, "frequency", f)) < ATTRACTING:
        near = None  # solve_loads starts from the ODE's orbit
    return sweep_point(problem, roller, f, label, near, nodes)


CAM_ROUNDS = 3  # re-targets of the cam's kinematic stroke (the loaded one is its kinematic one plus a near-constant part)


def probe_point(problem: Problem) -> tuple:
    """The (name, LoadModel) a cam's re-target reads first: the file's operating point
    (loads.operating) when it is one of the points, else the first point."""
    points = operating_points(problem)
    own = load_model(problem)
    return next((pt for pt in points if pt[1] == own), points[0])


def band_miss(problem: Problem, record: list) -> tuple:
    """(the worst point of a loaded record, by how much [deg] its loaded stroke
    misses the stroke band; <= 0 inside it)."""
    st = problem.stroke
    lo, hi = st.target_deg - (st.tolerance_deg or 0.0), st.target_deg + (st.tolerance_deg or np.inf)
    worst = max(record, key=lambda p: max(lo - p["stroke_loaded_deg"], p["stroke_loaded_deg"] - hi))
    return worst, max(lo - worst["stroke_loaded_deg"], worst["stroke_loaded_deg"] - hi)


def cam_in_band(problem: Problem, design: Design, spec):
    """The cam stage's transcription under stroke.judged: loaded
    (cam.run.transcribe), its loaded stroke judged at every point with the
    cam roller (the loads stage, solve_ivp), and its kinematic stroke target moved
    by what centres the loaded strokes in the band, up to CAM_ROUNDS times. A
    round first judges one point (probe_point): if it misses the band's centre
    by more than a tenth of the band (after the offset of the points' centre
    from it, once a round has judged them), the target moves by that miss
    without the other points (their strokes lie within a fraction of a degree
    of it); otherwise every point is judged and the target moves by their
    centre's miss.
    The outcome's ``loaded`` holds the last round's judgement at every point;
    SolveFailed names the point when the band is still missed."""
    from dataclasses import replace

    from ..cam.run import transcribe
    from ..errors import SolveFailed
    from ..loads.rollers import CamRoller

    st = problem.stroke
    lo, hi = st.target_deg - (st.tolerance_deg or 0.0), st.target_deg + (st.tolerance_deg or np.inf)
    near = 0.1 * (hi - lo)
    probe, bias = probe_point(problem), 0.0  # bias: the points' centre less the probe's stroke, when judged
    o = transcribe(problem, design, spec)
    for round_ in range(CAM_ROUNDS + 1):
        roller = CamRoller(o.solution.profile, o.design, o.transcription.L)
        last = round_ == CAM_ROUNDS
        at_probe = roller_points(problem, roller, [probe])[0]["stroke"]
        centre = at_probe + bias
        if last or abs(centre - st.target_deg) <= near:
            pts = roller_points(problem, roller)  # the probe's solve is kept: four more here
            s = [p["stroke"] for p in pts]
            centre = 0.5 * (max(s) + min(s))
            bias = centre - at_probe
            if last or abs(centre - st.target_deg) <= near:
                break
        o = transcribe(problem, design, replace(spec, stroke=o.transcription.stroke_left
                                             + np.radians(st.target_deg - centre)))
    o.loaded = record_of(pts)  # the last round's judgement is of this cam
    worst, miss = band_miss(problem, o.loaded)
    if miss > 0:
        raise SolveFailed(f"{problem.name}: the cam's loaded stroke {worst['stroke_loaded_deg']:.3f} deg misses the band "
                          f"[{lo:g}, {hi:g}] deg by {miss:.3g} deg at {worst['point']} (loaded_stroke; relax with "
                          "stroke.tolerance_deg or loads.points)")
    return o
