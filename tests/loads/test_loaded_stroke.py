"""stroke.judged: loaded (issue 23): the design NLP's loaded stroke against the
loads stage's judge, the string-wing modes by hand, operating points, the
plate wing and the constraint rows."""

import numpy as np
import pytest

from optdesign.design.constraints import constraints_for, modes
from optdesign.loads.loaded_term import LOADED_INSET_DEG, LOADED_NODES, trig_values
from optdesign.loads.model import loads_node_function, numeric_jet
from optdesign.loads.params import load_model, operating_points
from optdesign.loads.periodic import collocation
from optdesign.loads.rollers import CircleRoller
from optdesign.loads.run import solve_loads
from optdesign.model import Design
from optdesign.problem import load_problem
from tests.conftest import PROBLEMS, TABLE2

FLIGHT = PROBLEMS / "ye2023-flight.yaml"


@pytest.fixture(scope="module")
def flight():
    return load_problem(FLIGHT)


def test_collocation_stroke_against_the_judge(flight):
    """The NLP's loaded stroke (40 nodes, the trigonometric interpolant's
    extremes) is within the NLP's inset of the judge's (360 nodes, solve_ivp),
    at Table 2 and at the flight optimum's corner. Node values alone (no
    interpolant) miss it by about 0.2 deg."""
    fine = np.linspace(0.0, 2 * np.pi, 3600, endpoint=False)
    for dims in (TABLE2, dict(r0=1.117, r1=0.8, r3=2.633, d=11.7, L=35.73)):
        roller = CircleRoller(Design(**dims))
        for name, m in operating_points(flight)[::2]:
            p = collocation(roller, m, LOADED_NODES)
            assert p.success
            nlp = np.degrees(np.ptp(trig_values(p.x[0], fine)))
            judged = solve_loads(flight, roller, m)
            ivp = np.degrees(np.ptp(judged.judged.x[0]))
            assert judged.judged.beta_error_deg < 0.02  # the compliant keeper's wings: 0.011 at Table 2 (rigid: < 0.01)
            assert abs(nlp - ivp) < LOADED_INSET_DEG, (dims, name, nlp, ivp)
            assert ivp - np.degrees(roller.kinematic_stroke) > 3.0  # the loaded stroke is not the kinematic one


def test_mode_with_both_loops_taut_by_hand(flight):
    """Both loops taut (a pretension far above the mismatch): d^2 U / d beta^2 =
    2 k a^2 (each loop stretches by a per radian of beta, a = 2 r1), the
    inertia 2 I_w (both wings on the phase keeper): omega^2 = k a^2 / I_w. By
    hand at Table 2 with the flight file's plate: k = 85.5 N/mm, a = 2.4 mm,
    I_w = m l^2 / 3 = 200 mg (65 mm)^2 / 3 = 2.8167e-4 N mm s^2:
    omega = sqrt(85.5 * 5.76 / 2.8167e-4) = 1322.3 rad/s, 210.45 Hz; one
    loop taut, 1 / sqrt 2 of it, 148.81 Hz."""
    m = load_model(flight).lossless().with_(s0=0.5, keeper=False)  # a rigid keeper (test_phase_keeper.py: a compliant one)
    assert m.I_wing == pytest.approx(0.2e-3 * 65.0**2 / 3 * 1e-3, rel=1e-12)
    one, both = modes(m.k, m.I_wing, 1.2)
    assert both == pytest.approx(210.45, abs=0.01)
    assert one == pytest.approx(148.81, abs=0.01)
    assert m.mode_frequency(2.4) == pytest.approx(one, rel=1e-12)
    # the loads model's own stiffness at a state with both loops taut
    roller = CircleRoller(Design(**TABLE2))
    f = loads_node_function("frequency")
    jet = numeric_jet(roller)(np.array([0.7]))
    P = np.asarray(__import__("optdesign.loads.model", fromlist=["as_vector"]).as_vector(m), float)
    beta0 = 0.5 * ((roller.theta0["left"] - roller.taut(0.7, "left")[0]) +
                   (roller.taut(0.7, "right")[0] - roller.theta0["right"]))
    omega = 2 * np.pi * m.frequency
    acc = [float(np.asarray(f(np.array([beta0 + e, 0.0]), jet, P)[0])[1, 0]) * omega for e in (-1e-6, 1e-6)]
    s = np.asarray(f(np.array([beta0, 0.0]), jet, P)[1])
    assert s[7, 0] > 0.4 and s[8, 0] > 0.4  # both stretches [mm]: both loops taut
    w2 = -(acc[1] - acc[0]) / 2e-6
    assert np.sqrt(w2) / (2 * np.pi) == pytest.approx(both, rel=1e-4)


def test_points_default_to_operating():
    """No loads.points: loads.operating alone, the model load_model() gives."""
    p = load_problem(PROBLEMS / "ye2023.yaml")
    (name, m), = operating_points(p)
    assert name == "10 Hz" and m == load_model(p)


def test_points_and_plate(flight):
    pts = operating_points(flight)
    assert [n for n, _ in pts] == ["9.5 Hz", "10 Hz", "10.5 Hz", "10 Hz, 0.8 k", "10 Hz, 1.25 k"]
    assert [m.frequency for _, m in pts] == [9.5, 10.0, 10.5, 10.0, 10.0]
    assert [m.k for _, m in pts] == [85.5, 85.5, 85.5, 68.4, 106.875]
    assert pts[0][1].motor.I0 == pytest.approx(0.0953)
    m = pts[0][1]
    # the plate: rho C_D c l^4 / 8 = 1.2 * 3.4 * 0.025 * 0.065^4 / 8 [N m s^2], in N mm s^2
    assert m.C_air == pytest.approx(1e3 * 1.2 * 3.4 * 0.025 * 0.065**4 / 8, rel=1e-12)
    rod = load_model(flight, wing="rod")
    assert rod.I_wing != m.I_wing and rod.C_air != m.C_air


def test_loaded_rows(flight):
    """Under loaded: the band on the loaded stroke, the modes, the wingtip rule
    on the loaded half-strokes; no kinematic stroke row. Each new row names
    what relaxes it."""
    names = [c.name for c in constraints_for(flight, view="loaded")]
    assert "stroke_min" not in names and "stroke_max" not in names
    assert {"loaded_stroke", "mode_separation", "wingtip_clearance"} <= set(names)
    rows = {c.name: c for c in constraints_for(flight, view="loaded")}
    assert rows["wingtip_clearance"].loaded
    for n in ("loaded_stroke", "mode_separation", "wingtip_clearance"):
        assert rows[n].relaxed_by and rows[n].equation
    kin = [c.name for c in constraints_for(flight, view="kinematic")]
    assert "stroke_min" in kin and "loaded_stroke" not in kin
    assert "stroke_min" not in [c.name for c in constraints_for(flight)]


def test_the_judge_names_the_point(flight):
    """Table 2 in flight: the loads stage (360 nodes, solve_ivp) puts its loaded
    stroke 6 deg above the band at every point (the keeper's compliance adds a degree); the row says by how much, and
    where it is worst. Its modes are far from the crank's harmonics."""
    from optdesign.design.constraints import evaluate
    from optdesign.design.loaded import judged_points

    d = Design(**TABLE2)
    rows = {r["name"]: r for r in evaluate(flight, d)}
    pts = judged_points(flight, d)
    worst = max(pts, key=lambda p: p["stroke"])
    r = rows["loaded_stroke"]
    assert r["violated"] and r["point"] == worst["name"]
    assert r["value"] == worst["stroke"] and r["bound"] == 161.0
    assert r["margin"] == pytest.approx(161.0 - worst["stroke"], abs=1e-12)
    assert 166.5 < worst["stroke"] < 167.5  # kinematic 159.3; 165-166 with a rigid keeper and one bearing
    assert all(p["judge_beta_deg"] < 0.02 and not p["near_resonance"] for p in pts)  # two wings: 0.011 (rigid < 0.01)
    assert not rows["mode_separation"]["violated"] and not rows["wingtip_clearance"]["violated"]
    assert "stroke_min" not in rows


OPTIMUM = dict(r0=1.251292, r1=0.9, r3=2.498708, d=11.6,
               L=35.328673)  # the flight optimum (results/ye2023-flight/design.json)


def test_sensitivity_to_k_against_the_files_own_points(flight):
    """d stroke / d ln k at 10 Hz (+-5 %, the loads stage's judged strokes)
    against the secant through the file's 0.8 k and 1.25 k points at 10 Hz
    (other solves): within 15 %. A softer string overshoots more (< 0)."""
    from optdesign.design.loaded import loaded_sensitivity, roller_points

    d = Design(**OPTIMUM)
    s = loaded_sensitivity(flight, d, point=1, fields=("stiffness", "wing_inertia", "pretension"))  # what is read
    assert s["point"] == "10 Hz"
    ks = [(n, m) for n, m in operating_points(flight) if n.startswith("10 Hz, ")]  # the two the secant reads
    pts = {p["name"]: p["stroke"] for p in roller_points(flight, CircleRoller(d), ks)}
    secant = (pts["10 Hz, 1.25 k"] - pts["10 Hz, 0.8 k"]) / np.log(1.25 / 0.8)
    assert s["stiffness"] < 0 and s["stiffness"] == pytest.approx(secant, rel=0.15)
    assert s["wing_inertia"] > 0 and s["pretension"] < 0  # more inertia swings further; pretension takes up play


def test_bad_loaded_input_is_one_line(flight):
    """A plate wing without its mass, and a point with both drives: each one
    UserError line naming the field."""
    import yaml

    from optdesign.errors import UserError
    from optdesign.problem import parse_problem

    data = yaml.safe_load(FLIGHT.read_text())
    del data["wing"]["mass_mg"]
    with pytest.raises(UserError, match=r"wing\.mass_mg: a plate wing load"):
        parse_problem(data, "f.yaml")
    data = yaml.safe_load(FLIGHT.read_text())
    data["loads"]["points"] = [{"frequency_hz": 10.0, "voltage": 2.0}]
    with pytest.raises(UserError, match="points.*frequency_hz or voltage, not both"):
        parse_problem(data, "f.yaml")


def test_a_voltage_point_in_the_design_nlp(flight):
    """A loads.points entry with a voltage under stroke.judged: loaded: the crank
    speed is a third state of the NLP's periodic collocation and the period an
    unknown. At Table 2 (its start: the loads stage's own 40-node state there)
    the collocation closes, and the NLP's loaded stroke and crank frequency are
    the loads stage's at 2 V (360 nodes, solve_ivp: 165.4 deg at 8.94 Hz), within
    the NLP's inset and 0.5 %."""
    from optdesign.design.candidates import nlp_string_length
    from optdesign.design.loaded import judged_points
    from optdesign.design.nlp import build
    from optdesign.loads.loaded_term import inset_deg
    from optdesign.pipeline.stages import with_settings

    volt = with_settings(flight, loads={"points": [{"frequency_hz": 10.0}, {"voltage": 2.0}]})
    nlp = build(volt, volt.objective, nlp_string_length(volt))
    start = {n: TABLE2[n] for n in ("r0", "r1", "r3", "d")}
    for var, guess in nlp.starters:
        nlp.opti.start_at(var, np.asarray(guess(start), float))
    at = nlp.opti.initial()

    def value(name):
        return np.asarray(nlp.opti.debug.value(next(c for c in nlp.opti.named if c.name == name).expr, at)).ravel()

    assert np.max(np.abs(value("loaded_collocation_1"))) < 1e-6
    st = volt.stroke
    stroke = value("loaded_stroke")[1] + st.target_deg - st.tolerance_deg + inset_deg(volt, "in")
    judged = judged_points(volt, Design(**TABLE2))[1]
    assert judged["name"] == "2 V" and judged["judge_beta_deg"] < 0.01
    assert abs(stroke - judged["stroke"]) < LOADED_INSET_DEG, (stroke, judged["stroke"])
    # |n f / f_mode - 1| - separation, by point, mode and harmonic: the 2 V point's first harmonic, one loop taut
    per_point = len(modes(judged["k"], judged["I_wing"], TABLE2["r1"], judged.get("K_keeper")))  # 4 with a keeper
    sep = value("mode_separation")[per_point * st.harmonics] + st.separation
    f_mode = modes(judged["k"], judged["I_wing"], TABLE2["r1"], judged.get("K_keeper"))[0]
    assert (1.0 - sep) * f_mode == pytest.approx(judged["frequency"], rel=5e-3)


@pytest.mark.slow
def test_the_cam_stage_holds_the_loaded_band(flight):
    """The optimum's transcription cam at the circle's kinematic stroke is 0.9 deg
    short of the band in flight (the cam removes most of the play); re-targeted,
    its loaded stroke (cam roller, loads stage, solve_ivp) is in the band at
    every point, and the summary says so."""
    from optdesign.cam.run import cam_spec
    from optdesign.design.loaded import cam_in_band

    d = Design(**OPTIMUM)
    o = cam_in_band(flight, d, cam_spec(flight, d))
    assert [p["point"] for p in o.loaded] == [n for n, _ in operating_points(flight)]
    for p in o.loaded:
        assert 159.0 <= p["stroke_loaded_deg"] <= 161.0 and not p["near_resonance"]
    assert np.degrees(o.transcription.stroke_left) > np.degrees(o.circle.stroke_left) + 2.0
