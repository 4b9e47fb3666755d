"""The loads stage: one design, one roller (circle or the transcription cam),
one operating point or a frequency sweep; every figure from the judge
(solve_ivp from the collocation's periodic state), never from the NLP."""

from dataclasses import asdict, dataclass

import numpy as np

from ..errors import SolveFailed, UserError
from ..model import Design
from ..problem.schema import Problem
from .model import LoadModel
from .params import load_model
from .periodic import LoadsJudgement, PeriodicState, judge, kinematic_beta, robust_collocation
from .rollers import CamRoller, CircleRoller

ROLLERS = ("circle", "cam")
JUDGE_TURNS = 3


def make_roller(problem: Problem, design: Design, kind: str, verbose=False, where="", cam_outcome=None):
    """The circle, or the transcription cam that `optdesign cam` designs for
    ``design`` (``cam_outcome``: the cam stage's run_cam result, if at hand)."""
    if kind == "circle":
        return CircleRoller(design)
    if kind != "cam":
        raise UserError(f"--roller {kind!r}: use circle or cam")
    if cam_outcome is not None:
        o = cam_outcome
        return CamRoller(o.solution.profile, o.design, o.transcription.L)
    # The cam stage's transcription and its best assembly, without its march.
    from ..cam.run import cam_spec
    from ..cam.simulate import best_length
    from ..cam.transcription import synthesise

    sol = synthesise(design, cam_spec(problem, design, where=where), verbose, problem.solver.max_iter * 5)
    if not sol.success:
        raise SolveFailed(f"{problem.name}: the cam transcription did not converge (IPOPT {sol.exit_status})")
    return CamRoller(sol.profile, sol.design, best_length(sol.profile, sol.design))


@dataclass
class LoadsResult:
    problem: Problem
    which: str
    roller: object
    model: LoadModel
    periodic: PeriodicState
    judged: LoadsJudgement

    @property
    def title(self) -> str:
        return f"{self.problem.name} ({self.which}, {self.roller.kind}, {self.model.drive} drive)"

    def kinematic_beta(self) -> np.ndarray:
        return kinematic_beta(self.roller, self.judged.alpha)

    def summary(self) -> dict:
        return summarise(self)


def rms_in_time(y, dt):
    return float(np.sqrt(np.sum(y * y * dt) / np.sum(dt)))


def summarise(r: LoadsResult) -> dict:
    j, m = r.judged, r.model
    dt = j.series("dt_dalpha") * (2 * np.pi / j.alpha.size)  # time weight of each node
    period = float(np.sum(dt))
    T = np.vstack([j.series("T_left"), j.series("T_right")])
    tau = j.series("tau_crank")
    slack = (j.series("s_left") < 0) | (j.series("s_right") < 0)
    motor = asdict(m.motor)
    return {
        "tension_peak_N": float(T.max()),
        "tension_rms_N": rms_in_time(np.sqrt(0.5 * (T[0] ** 2 + T[1] ** 2)), dt),
        "crank_torque_peak_Nmm": float(np.max(np.abs(tau))),
        "crank_torque_rms_Nmm": rms_in_time(tau, dt),
        "current_rms_mA": 1e3 * rms_in_time(j.series("current"), dt),
        "power_mean_mW": j.work / period,
        "frequency_hz": 1.0 / period,
        "stroke_loaded_deg": float(np.degrees(np.ptp(j.x[0]))),
        "stroke_kinematic_deg": float(np.degrees(r.roller.kinematic_stroke)),
        "slack_fraction": float(np.sum(dt * slack) / period),
        "dissipated_per_turn_mJ": j.dissipated,
        "crank_work_per_turn_mJ": j.work,
        "judge": {"method": "solve_ivp from the collocation's state at alpha = 0",
                  "turns": j.turns, "beta_max_diff_deg": j.beta_error_deg,
                  "tension_max_diff_of_peak": j.tension_error,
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
            "friction_lever_mm": m.lam, "friction_smoothing_rad_s": m.omega0, "drag_torque_Nmm": m.tau0,
            "motor": {"kt_mNm_per_A": motor["kt"], "resistance_ohm": motor["R"],
                      "no_load_current_mA": 1e3 * motor["I0"], "rotor_inertia_Nmm_s2": motor["Jm"],
                      "viscous_Nmm_s": motor["b"], "gear_ratio": motor["N"], "efficiency": motor["eta"]},
            **m.extra,
        },
    }


def solve_loads(problem: Problem, roller, model: LoadModel, which="baseline", nodes=None, x0=None,
                verbose=False) -> LoadsResult:
    """Collocation, then its judge; a failed solve or a judge that disagrees is SolveFailed."""
    nodes = nodes or problem.loads.operating.nodes
    if nodes % 2 or nodes < 16:
        raise UserError(f"loads.operating.nodes: must be even and >= 16, got {nodes}")
    p = robust_collocation(roller, model, nodes, x0=x0, verbose=verbose)
    if not p.success:
        raise SolveFailed(f"{problem.name}: the periodic loads NLP did not converge (IPOPT {p.exit_status})")
    try:
        j = judge(roller, model, p, JUDGE_TURNS)
    except RuntimeError as exc:
        raise SolveFailed(f"{problem.name}: the judge's integration failed: {exc}") from None
    return LoadsResult(problem, which, roller, model, p, j)


def loads(problem: Problem, design: Design, which="baseline", roller="circle", frequency=None,
          voltage=None, verbose=False, where="", cam_outcome=None) -> LoadsResult:
    if frequency is not None and voltage is not None:
        raise UserError("--frequency and --voltage: give one")
    drive = "frequency" if frequency is not None else ("voltage" if voltage is not None else None)
    m = load_model(problem, drive, frequency, voltage)
    rol = make_roller(problem, design, roller, verbose, where, cam_outcome)
    return solve_loads(problem, rol, m, which, verbose=verbose)


def sweep_frequency(problem: Problem, design: Design, freqs, which="baseline", roller="circle",
                    progress=iter, verbose=False, where="") -> list[LoadsResult]:
    """One periodic solution per frequency, each warm-started from the last."""
    rol = make_roller(problem, design, roller, verbose, where)
    out, x0, prev = [], None, None
    for f in progress(list(freqs)):
        m = load_model(problem, "frequency", float(f))
        if x0 is not None:
            x0 = x0.copy()
            x0[1] *= f / prev
        r = solve_loads(problem, rol, m, which, x0=x0, verbose=verbose)
        x0, prev = r.periodic.x, f
        out.append(r)
    return out
