"""The loads stage: one design, one roller (circle or the transcription cam),
one operating point or a frequency sweep; every figure from the judge
(solve_ivp from the collocation's periodic state), never from the NLP.

The judge is enforced: beyond JUDGE_BETA_DEG of beta or JUDGE_TENSION of the
peak tension between the NLP and solve_ivp the stage raises SolveFailed
(exit 3; the stage writer writes failure.json). A motor whose stall torque
cannot turn the crank is named as such, not by IPOPT's status."""

from dataclasses import asdict, dataclass

import numpy as np

from .. import limits, options, precision
from ..errors import SolveFailed, UserError
from ..model import Design
from ..model.dimensions import FULL_TURN
from ..problem.schema import Problem
from .model import LOSSES, LoadModel
from .params import load_model
from .periodic import (
    LoadsJudgement,
    PeriodicState,
    integrate,
    judge,
    judge_turns,
    kinematic_beta,
    quasi_static,
    relaxation_turns,
    robust_collocation,
    warm_start,
)
from .rollers import CamRoller, CircleRoller

ROLLERS = ("circle", "cam")
JUDGE_TURNS = 3  # at most (periodic.judge_turns: 2 where the wing relaxes within a seventh of a turn)
JUDGE_BETA_DEG = 0.1  # largest |beta_ivp - beta_nlp| [deg]
JUDGE_TENSION = 0.01  # largest |T_ivp - T_nlp| / peak T_nlp
ATTRACTING = 0.02  # the wing's relaxation time 2 I_w / (c a^2) below this part of a turn: start from the ODE
ODE_START_TURNS = 2  # turns of the ODE from the kinematic start (the transient decays by e^-100 and more)
JUDGE_REFINE = 2  # node doublings tried where the judge disagrees (360 -> 720 -> 1440)
RESONANCE_BAND = 0.15  # a crank harmonic within 15 % of the mode is near resonance
HARMONICS = 4  # the crank harmonics that count


def check_roller(kind: str) -> None:
    """UserError unless ``kind`` is one of ROLLERS (a Study checks before it makes a cam for it)."""
    if kind not in ROLLERS:
        raise UserError(f"--roller {kind!r}: use {' or '.join(ROLLERS)}")


def make_roller(design: Design, kind: str, cam_outcome=None):
    """The circle, or the cam stage's transcription cam at its best assembly
    (``cam_outcome``: its cam.run.transcribe or run_cam result, past the stroke verdict: a pipeline Study's)."""
    check_roller(kind)
    if kind == "circle":
        return CircleRoller(design)
    o = cam_outcome
    return CamRoller(o.solution.profile, o.design, o.transcription.L)


@dataclass
class LoadsResult:
    problem: Problem
    which: str
    roller: object
    model: LoadModel
    periodic: PeriodicState
    judged: LoadsJudgement

    @property
    def judged_ok(self) -> bool:
        """The judge agrees with the NLP within JUDGE_BETA_DEG and JUDGE_TENSION,
        and the loaded wing stays within the model (beyond_model)."""
        return not (judge_failure(self.judged) or beyond_model(self.judged))

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which}, {self.roller.kind}, {self.model.drive} drive)"

    def kinematic_beta(self) -> np.ndarray:
        return kinematic_beta(self.roller, self.judged.alpha)

    def summary(self) -> dict:
        return summarise(self)


def rms_in_time(y, dt):
    return float(np.sqrt(np.sum(y * y * dt) / np.sum(dt)))


def resonance(mode_hz: float, crank_hz: float) -> list[int]:
    """The crank harmonics n = 1..HARMONICS with |n f - f_mode| <= RESONANCE_BAND f_mode."""
    return [n for n in range(1, HARMONICS + 1) if abs(n * crank_hz - mode_hz) <= RESONANCE_BAND * mode_hz]


def resonance_warning(s: dict) -> str:
    """The warning line of a summary near resonance ('' otherwise)."""
    if not s["near_resonance"]:
        return ""
    hs = ", ".join(f"{n} x {s['frequency_hz']:.3g} Hz" for n in s["near_resonance_harmonics"])
    return (f"warning: crank harmonic(s) {hs} within {100 * RESONANCE_BAND:.0f} % of the string-wing mode "
            f"{s['mode_frequency_hz']:.3g} Hz: tensions are amplified (peak {s['tension_peak_N']:.3g} N)")


def energy_split(j: LoadsJudgement) -> dict:
    """Energy per turn [mJ]: the crank's work, each loss, the stored energy's
    change and the balance residual work - losses - change (relative to the work)."""
    losses = {name: j.losses[name] for name in LOSSES}
    residual = j.work - sum(losses.values()) - j.energy_change
    return {"crank_work": j.work, **losses, "stored_change": j.energy_change,
            "balance_residual_rel": abs(residual) / max(abs(j.work), 1e-12),
            "gear": j.losses["gear"], "note": "gear: on the motor side of the crank, not in the balance"}


def summarise(r: LoadsResult) -> dict:
    j, m = r.judged, r.model
    dt = j.series("dt_dalpha") * (2 * np.pi / j.alpha.size)  # time weight of each node
    period = float(np.sum(dt))
    T = np.vstack([j.series("T_left"), j.series("T_right")])
    tau = j.series("tau_crank")
    slack = (j.series("s_left") < 0) | (j.series("s_right") < 0)
    motor = asdict(m.motor)
    mode = m.mode_frequency(r.roller.lever_arm())
    near = resonance(mode, 1.0 / period)
    bearing = j.series("bearing_load")
    axles = np.vstack([j.series("axle_load_left"), j.series("axle_load_right")])
    current = j.series("current")
    return {
        "tension_peak_N": float(T.max()),
        "tension_min_N": float(T.min()),
        "tension_rms_N": rms_in_time(np.sqrt(0.5 * (T[0] ** 2 + T[1] ** 2)), dt),
        "bearing_load_mean_N": float(np.sum(bearing * dt) / period),
        "bearing_load_peak_N": float(bearing.max()),
        "axle_load_mean_N": float(np.sum(axles.mean(axis=0) * dt) / period),
        "crank_torque_peak_Nmm": float(np.max(np.abs(tau))),
        "crank_torque_rms_Nmm": rms_in_time(tau, dt),
        "current_rms_mA": 1e3 * rms_in_time(current, dt),
        "current_min_mA": 1e3 * float(current.min()),
        "current_peak_mA": 1e3 * float(current.max()),
        "power_mean_mW": j.work / period,
        "frequency_hz": 1.0 / period,
        "mode_frequency_hz": mode,
        "near_resonance": bool(near),
        "near_resonance_harmonics": near,
        "stroke_loaded_deg": float(np.degrees(np.ptp(j.x[0]))),
        "stroke_kinematic_deg": float(np.degrees(r.roller.kinematic_stroke)),
        "slack_fraction": float(np.sum(dt * slack) / period),
        "dissipated_per_turn_mJ": j.dissipated,
        "crank_work_per_turn_mJ": j.work,
        "energy_per_turn_mJ": energy_split(j),
        "judge": {"method": "solve_ivp from the collocation's state at alpha = 0",
                  "turns": j.turns, "beta_max_diff_deg": j.beta_error_deg,
                  "tension_max_diff_of_peak": j.tension_error,
                  "limits": {"beta_deg": JUDGE_BETA_DEG, "tension_of_peak": JUDGE_TENSION},
                  "energy_balance_rel": abs(j.work - j.dissipated - j.energy_change) / max(abs(j.work), 1e-12)},
        "nlp": {"nodes": int(r.periodic.alpha.size), "success": r.periodic.success,
                "exit_status": r.periodic.exit_status, "iterations": r.periodic.iterations},
        "parameters": {
            "roller": r.roller.kind, "design": r.which, "drive": m.drive,
            "frequency_set_hz": m.frequency if m.drive == "frequency" else None,
            "voltage_V": m.voltage if m.drive == "voltage" else None,
            "hysteresis_reference_hz": m.frequency,
            "stiffness_N_per_mm": m.k, "pretension_um": 1e3 * m.s0, "smoothing_um": 1e3 * m.width,
            "loss_factor": m.loss_factor, "damping_N_s_per_mm": m.damping,
            "wing_inertia_kg_m2": 1e-3 * m.I_wing, "wing_drag_N_m_s2": 1e-3 * m.C_air,
            "lever_arm_mm": r.roller.lever_arm(),
            "bearing_friction": m.mu_b, "bearing_bore_radius_mm": m.r_bore,
            "axle_friction": m.mu_a, "axle_radius_mm": m.r_axle, "race_friction": m.mu_s,
            "friction_smoothing_rad_s": m.omega0, "drag_torque_Nmm": m.tau0,
            "motor": {"kt_mNm_per_A": motor["kt"], "resistance_ohm": motor["R"],
                      "no_load_current_mA": 1e3 * motor["I0"], "rotor_inertia_Nmm_s2": motor["Jm"],
                      "viscous_Nmm_s": motor["b"], "gear_ratio": motor["N"], "efficiency": motor["eta"],
                      "backward_efficiency": motor["eta_b"], "regenerative": bool(motor["regen"])},
            **m.extra,
        },
    }


def stall_torque(m: LoadModel) -> float:
    """The crank torque the motor gives at standstill, V / R of current [N mm]."""
    mo = m.motor
    return mo.N * mo.eta * mo.kt * (m.voltage / mo.R - mo.I0)


def check_stall(problem: Problem, roller, m: LoadModel, failed: bool = False):
    """SolveFailed naming the stall when the motor at m.voltage cannot turn the
    crank: its stall torque at or below zero (V / R below the no-load current),
    or, after a failed solve, below the quasi-static peak crank torque."""
    if m.drive != "voltage":
        return
    stall = stall_torque(m)
    if stall <= 0:
        raise SolveFailed(f"{problem.name}: the motor cannot turn the crank at {m.voltage:g} V (stall): "
                          f"V/R = {1e3 * m.voltage / m.motor.R:.3g} mA is below its no-load current "
                          f"{1e3 * m.motor.I0:.3g} mA (loads.motor)")
    if failed:
        _, _, tau = quasi_static(roller, m, np.linspace(0, 2 * np.pi, 180, endpoint=False))
        need = float(np.max(tau)) + m.tau0
        if stall < need:
            raise SolveFailed(f"{problem.name}: the motor cannot turn the crank at {m.voltage:g} V (stall): "
                              f"stall torque {stall:.3g} N mm at the crank, below the peak {need:.3g} N mm it needs")


def judge_failure(j: LoadsJudgement) -> str:
    """What of the judge is beyond its stated limits ('' when it agrees)."""
    if j.beta_error_deg > JUDGE_BETA_DEG:
        return f"{j.beta_error_deg:.3g} deg of beta (limit {JUDGE_BETA_DEG:g} deg)"
    if j.tension_error > JUDGE_TENSION:
        return f"{100 * j.tension_error:.3g} % of peak tension (limit {100 * JUDGE_TENSION:g} %)"
    return ""


def beyond_model(j: LoadsJudgement) -> str:
    """'' or why the judged turn is beyond the closure model: a loaded wing
    stroke of a full turn or more (the string would wrap onto itself, as for a
    kinematic stroke that large; near the string-wing mode the swing grows so)."""
    stroke = float(np.ptp(j.x[0]))
    if stroke >= FULL_TURN:
        return f"a loaded stroke of {np.degrees(stroke):.1f} deg, a full turn or more, beyond the closure model"
    # a voltage drive's crank speed is an output: 24 V ran ye2023 at 117.5 Hz with exit 0 (issue 27 item 10)
    hz, band = judged_frequency(j), limits.LOADS_FREQUENCY
    if not band.lower * (1 - precision.TIE) <= hz <= band.upper * (1 + precision.TIE):  # a set 100 Hz judged 100.0000..1
        return (f"a crank frequency of {hz:.4g} Hz, beyond the {band.lower:g} to {band.upper:g} Hz the loads "
                "model is stated for")
    return ""


def judged_frequency(j: LoadsJudgement) -> float:
    """The judged turn's crank frequency [Hz]."""
    return 1.0 / float(np.sum(j.series("dt_dalpha")) * (2 * np.pi / j.alpha.size))


def check_judge(problem: Problem, j: LoadsJudgement, nodes: int | None = None):
    """SolveFailed when the judge disagrees with the NLP beyond the stated
    limits, or the judged turn is beyond the model."""
    if why := judge_failure(j):
        raise SolveFailed(f"{problem.name}: the loads judge (solve_ivp) differs from the periodic NLP by "
                          f"{why}{f' at {nodes} nodes' if nodes else ''}")
    if (why := beyond_model(j)) and "crank frequency" in why:
        raise SolveFailed(f"{problem.name}: the judged turn has {why} (a lower voltage)")
    if why:
        raise SolveFailed(f"{problem.name}: the judged turn has {why} (a swing grows so near the string-wing "
                          "mode, or at a kinematic stroke near a full turn; a lower frequency, a stiffer "
                          "string or a smaller r0 / r1)")


def resample(x, nodes: int) -> np.ndarray:
    """PeriodicState rows ``x`` (n x N on a uniform turn from alpha = 0) on ``nodes``
    nodes: band-limited (Fourier) interpolation, the warm start of a finer
    collocation or of a sweep's next point at its own node count."""
    x = np.atleast_2d(np.asarray(x, float))
    N = x.shape[1]
    if N == nodes:
        return x
    F = np.fft.rfft(x, axis=1)
    k = min(F.shape[1], nodes // 2 + 1)
    G = np.zeros((x.shape[0], nodes // 2 + 1), complex)
    G[:, :k] = F[:, :k]
    if N % 2 == 0 and k == N // 2 + 1 and nodes > N:
        G[:, k - 1] *= 0.5  # the Nyquist term of the coarse grid splits into +- that frequency
    return np.fft.irfft(G, nodes, axis=1) * (nodes / N)


def attracted_start(roller, m: LoadModel, nodes: int):
    """At a low frequency the string's damping (c = loss_factor k / omega) relaxes the wing
    within a small part of a turn: the periodic orbit attracts strongly, the ODE reaches it
    in ODE_START_TURNS turns, and the collocation converges from there in a few iterations
    (ye2023 0.5 Hz: 5 instead of 200 failing ones from the kinematic start). None elsewhere."""
    if m.drive != "frequency" or relaxation_turns(m) >= ATTRACTING:
        return None
    alpha = np.linspace(0.0, 2 * np.pi, nodes, endpoint=False)
    start = warm_start(roller, m, alpha)[:, 0]
    try:
        res, _ = integrate(roller, m, start, ODE_START_TURNS, alpha, rtol=1e-6, atol=1e-9)
    except RuntimeError:
        return None
    return res.y[: start.size]


SOLVED_KEPT = 256  # judged solves kept per process (one is ~0.1-0.5 MB)
_SOLVED: dict = {}  # _solved_key -> (PeriodicState, LoadsJudgement)


def _solved_key(roller, model: LoadModel, nodes: int):
    """(roller's numbers, load model, starting nodes, the stage's functions), or None when the
    roller has no numbers; a test's stand-in judge, collocation or verdict keys entries of its own."""
    key = getattr(roller, "key", None)
    numbers = key() if key is not None and model is not None else None
    return None if numbers is None else (numbers, model, nodes, judge, robust_collocation, judge_turns, judge_failure)


def solve_loads(problem: Problem, roller, model: LoadModel, which="baseline", nodes=None, x0=None,
                enforce=True, finest=None) -> LoadsResult:
    """Collocation, then its judge; a failed solve is SolveFailed. Where the judge
    disagrees (near the string-wing mode the O(h^4) transcription's error grows
    over the judge's turns), the collocation is solved again at twice the nodes,
    up to JUDGE_REFINE times (each within limits.LOADS_NODES), warm-started from
    the coarser solution; a judge that still disagrees is SolveFailed, or, with
    ``enforce=False`` (a sweep that reports every point), the result with
    ``judged_ok`` false. Each (roller, load model, nodes) is solved and judged
    once per process: the cam, loads, design and co-design stages ask for the
    same points (a warm start ``x0`` only speeds a solve that is not kept yet).
    ``finest``: the most nodes a refinement reaches (default ``nodes`` times 2^JUDGE_REFINE)."""
    nodes = nodes or problem.loads.operating.nodes
    limits.LOADS_NODES.check(nodes, "loads.operating.nodes")
    finest = min(finest or nodes * 2**JUDGE_REFINE, limits.LOADS_NODES.upper)
    key = _solved_key(roller, model, nodes)
    key = None if key is None else (*key, finest)
    solved = None if key is None else _SOLVED.get(key)
    if solved is None:
        solved = _solve(problem, roller, model, nodes, x0, finest)
        if key is not None:
            while len(_SOLVED) >= SOLVED_KEPT:
                _SOLVED.pop(next(iter(_SOLVED)))  # the oldest
            _SOLVED[key] = solved
    p, j = solved
    if enforce:
        check_judge(problem, j, p.alpha.size)
    return LoadsResult(problem, which, roller, model, p, j)


def _solve(problem: Problem, roller, model: LoadModel, nodes: int, x0=None, finest=None) -> tuple:
    """solve_loads' (PeriodicState, LoadsJudgement), its judge not yet enforced."""
    check_stall(problem, roller, model)
    if x0 is None:
        x0 = attracted_start(roller, model, nodes)
    p, j = None, None
    for level in range(JUDGE_REFINE + 1):
        finer = robust_collocation(roller, model, nodes, x0=None if x0 is None else resample(x0, nodes))
        if not finer.success:
            if p is not None:  # the refined NLP failed: the coarser, judged answer stands
                break
            check_stall(problem, roller, model, failed=True)
            raise SolveFailed(f"{problem.name}: the periodic loads NLP did not converge (IPOPT {finer.exit_status})")
        try:
            p, j = finer, judge(roller, model, finer, judge_turns(roller, model, JUDGE_TURNS))
        except RuntimeError as exc:
            raise SolveFailed(f"{problem.name}: the judge's integration failed: {exc}") from None
        if not judge_failure(j) or level == JUDGE_REFINE or 2 * nodes > (finest or limits.LOADS_NODES.upper):
            break
        x0, nodes = p.x, 2 * nodes
    return p, j


def loads(problem: Problem, roller, which="baseline", frequency=None, voltage=None) -> LoadsResult:
    """One operating point on ``roller`` (make_roller's)."""
    if frequency is not None and voltage is not None:
        raise UserError("--frequency and --voltage: give one")
    drive = "frequency" if frequency is not None else ("voltage" if voltage is not None else None)
    m = load_model(problem, drive, frequency, voltage)
    return solve_loads(problem, roller, m, which)


def sweep_frequency(problem: Problem, rol, freqs, which="baseline") -> list[LoadsResult]:
    """One periodic solution per frequency, each warm-started from the last.
    Every point is kept: one whose judge still disagrees after refinement has
    ``judged_ok`` false (the writer marks it; the command then exits 3)."""
    out, last = [], None
    for f in options.progress(list(freqs), f"{problem.name}: loads"):
        last = sweep_point(problem, rol, float(f), which, last)
        out.append(last)
    return out


def sweep_point(problem: Problem, rol, f: float, which="baseline", near: LoadsResult | None = None,
                nodes: int | None = None) -> LoadsResult:
    """One sweep point at f [Hz], kept whatever its judge says (enforce=False), warm-started
    from ``near`` (a solved point of the same roller: its states, the speeds scaled by the frequency),
    its collocation started at ``nodes`` (at least loads.operating.nodes; default those) and refined
    no finer than from loads.operating.nodes: the same nodes as a sweep started there."""
    x0 = None
    if near is not None:
        x0 = near.periodic.x.copy()
        x0[1] *= f / near.model.frequency
    least = problem.loads.operating.nodes
    return solve_loads(problem, rol, load_model(problem, "frequency", f), which, nodes=max(nodes or 0, least), x0=x0,
                       enforce=False, finest=least * 2**JUDGE_REFINE)


def unjudged(results: list[LoadsResult]) -> str:
    """The sweep's points whose judge disagrees ('' when none), for one line."""
    bad = [r for r in results if not r.judged_ok]
    if not bad:
        return ""
    pts = "; ".join(f"{r.model.frequency:.4g} Hz: {judge_failure(r.judged) or beyond_model(r.judged)}"
                    for r in bad[:6])
    return (f"{results[0].problem.name}: the loads judge (solve_ivp) differs from the periodic NLP, or the loaded "
            f"stroke is beyond the model, at {len(bad)} of {len(results)} sweep frequencies, after refining to "
            f"{max(r.periodic.alpha.size for r in bad)} nodes ({pts}{'; ...' if len(bad) > 6 else ''})")
