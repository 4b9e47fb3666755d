"""Monte Carlo yield: builds drawn within the tolerances, each judged by the exact model.

Vectorised over samples x crank angles (model/batch.stroke_and_peak), in
chunks that bound memory; seeded (numpy default_rng), so a seed gives the
same builds, and the first n builds of a larger sample are the n-sample
draw. A build that cannot close (check_closes' conditions) is a failed
build, not an error.
"""

from dataclasses import dataclass, field

import numpy as np

from .. import options
from ..model import JUDGE_POINTS, PARAMS, Design, assembly, simulate
from ..model.batch import pair_figures
from ..model.dimensions import closes_mask, valid_stroke_mask
from ..model.symbolic import peak_parts_gradient_function
from ..problem.schema import Problem
from .constraints import Quantities, margins_on
from .propagation import first_order, judged, line_sigma, sigmas

MC_POINTS = 180  # crank grid that locates the extremes; values are exact (see batch._vertex)
CHUNK = 1 << 16  # builds x crank angles per chunk: 0.5 MB working arrays stay in cache
# The normal quantiles, each by what it is: the one-sided 95th percentile lives
# with the assembly model (model/assembly.py), which every p95 goes through.
Z_TWO_SIDED_95 = 1.959963984540054  # P(|Z| <= z) = 0.95: the half-width of a 95 % interval (Wilson's)
PERCENTILES = (1, 50, 95, 99)


PART_ERRORS = ("r0", "r3", "r1_left", "d_left", "L_left", "r1_right", "d_right", "L_right")  # independent parts


def draw_parts(design: Design, problem: Problem, n: int, seed: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(left, right): two (5, n) arrays [r0, r1, r3, d, L] of n builds. Under
    ``parts: shared`` one error per dimension serves both sides (today's
    draw, bit for bit, and right is left); under ``independent`` the bearing
    (r0, r3) is one part and each roller (r1, d) and string (L) its own, drawn
    as the columns PART_ERRORS."""
    tol = problem.tolerances
    rng = np.random.default_rng(tol.seed if seed is None else seed)
    x0 = np.asarray(design.as_vector(), dtype=float)[:, None]
    t = np.array([getattr(tol, k) for k in PARAMS], dtype=float)
    if tol.parts == "shared":
        P = x0 + _errors(rng, tol.distribution, t, n).T
        return _line_error(rng, problem, P, P)
    t8 = np.array([t[0], t[2], t[1], t[3], t[4], t[1], t[3], t[4]])
    e = _errors(rng, tol.distribution, t8, n).T
    left = x0 + np.vstack([e[0], e[2], e[1], e[3], e[4]])
    right = x0 + np.vstack([e[0], e[5], e[1], e[6], e[7]])
    return _line_error(rng, problem, left, right)


def _line_error(rng, problem, left, right):
    """One spool's diameter error (string.tolerance) moves every pitch radius
    (r1, r3) by half of it; drawn after the parts, so a zero tolerance leaves
    the draw as it was."""
    t = problem.string.tolerance
    if t == 0:
        return left, right
    half = 0.5 * _errors(rng, problem.tolerances.distribution, np.array([t]), left.shape[1])[:, 0]
    moved = [P + np.outer([0, 1, 1, 0, 0], half) for P in (left, right)]
    return moved[0], (moved[0] if right is left else moved[1])


def _errors(rng, distribution, t, n):
    if distribution == "uniform":
        return rng.uniform(-1.0, 1.0, size=(n, t.size)) * t
    return rng.standard_normal(size=(n, t.size)) * (t / 3.0)


def draw(design: Design, problem: Problem, n: int, seed: int | None = None) -> np.ndarray:
    """(5, n) left-side builds [r0, r1, r3, d, L] (draw_parts' left)."""
    return draw_parts(design, problem, n, seed)[0]


def part_errors(PL: np.ndarray, PR: np.ndarray, design: Design) -> dict:
    """Each part's error per build [mm], by PART_ERRORS name (r0, r3 once)."""
    x0 = dict(zip(PARAMS, design.as_vector()))
    out = {"r0": PL[0] - x0["r0"], "r3": PL[2] - x0["r3"]}
    for side, P in (("left", PL), ("right", PR)):
        for i, n in ((1, "r1"), (3, "d"), (4, "L")):
            out[f"{n}_{side}"] = P[i] - x0[n]
    return out


def wilson(k: int, n: int, z: float = Z_TWO_SIDED_95) -> tuple[float, float]:
    """Wilson score interval of a proportion k / n."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    den = 1.0 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return float(max(0.0, mid - half)), float(min(1.0, mid + half))


@dataclass
class Builds:
    """Per-build figures: NaN where the build does not close. ``P`` is the
    left side's part (and the bearing), ``PR`` the right side's; stroke_deg
    is the left wing's, stroke_right_deg the right wing's."""

    P: np.ndarray  # (5, n) dimensions, left roller
    closes: np.ndarray  # bool (n,): both loops close
    stroke_deg: np.ndarray
    peak_um: np.ndarray
    margins: dict  # constraint name -> margin (n,), >= 0 met: the worse of the two sides
    PR: np.ndarray | None = None  # (5, n) right roller (None: = P)
    stroke_right_deg: np.ndarray | None = None

    @property
    def passed(self) -> np.ndarray:
        ok = self.closes.copy()
        for m in self.margins.values():
            ok &= np.nan_to_num(m, nan=-1.0) >= 0
        return ok


def judge_builds(problem: Problem, P: np.ndarray, objective=None, points=MC_POINTS,
                 PR: np.ndarray | None = None, centre: float | None = None, bar: str | None = None,
                 phase_error: np.ndarray | None = None) -> Builds:
    """Both wings' strokes, the peak stuck/slack and every judged margin of
    each build (always the exact stroke, also when the search used Eq. 14).
    The left roller from P, the right from PR (default P: twins); each sizing
    rule on both sides (a build passes when both do). ``centre``: the pair
    sum S of a fixed assembly (tolerances.assembly.phase = fixed); None:
    adjusted. ``phase_error``: each build's error of its phase [rad]
    (model.assembly; None: none). ``bar``: the description of a progress bar over the chunks (None: none)."""
    P = np.asarray(P, dtype=float)
    PR = P if PR is None else np.asarray(PR, dtype=float)
    n = P.shape[1]
    closes = closes_mask(P) & closes_mask(PR)
    stroke, stroke_r, peak = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    idx = np.flatnonzero(closes)
    step = max(1, CHUNK // points)
    chunks = range(0, idx.size, step)
    for i in chunks if bar is None else options.progress(chunks, bar):
        j = idx[i : i + step]
        PL_j = P[:, j]
        f = pair_figures(PL_j, PL_j if PR is P else PR[:, j], points)
        c = centre
        if phase_error is not None or centre is not None:  # the one assembly model (model.assembly)
            err = 0.0 if phase_error is None else phase_error[j]
            c = assembly.centres("adjusted" if centre is None else "fixed", 0.5 * (f.s_hi + f.s_lo), centre, err)
        stroke[j], stroke_r[j], peak[j] = np.degrees(f.stroke_left), np.degrees(f.stroke_right), 1e3 * f.peak(c)
    closes &= valid_stroke_mask(stroke, stroke_r)  # beyond a full turn the closure model does not hold
    margins = both_sides(judged(problem, objective), P, PR, stroke, stroke_r, closes)
    return Builds(P, closes, stroke, peak, margins, PR, stroke_r)


ACROSS = ("span", "flapping_span")  # rules on both rollers together: 2 (d + r1) reads dL + r1L + dR + r1R


def both_sides(cons, P, PR, stroke, stroke_r, closes) -> dict:
    """Each rule's margin for a build of two parts: a rule on one roller
    (its width, collision, stroke, wingtip) is the worse of the two sides';
    a rule across the mechanism (ACROSS) takes the two sides' mean d and r1."""
    margins = margins_on(cons, Quantities(*P, stroke_deg=stroke), closes)
    if PR is P:
        return margins
    right = margins_on(cons, Quantities(*PR, stroke_deg=stroke_r), closes)
    mean = margins_on([c for c in cons if c.name in ACROSS],
                      Quantities(*(0.5 * (P + PR)), stroke_deg=0.5 * (stroke + stroke_r)), closes)
    return {k: mean[k] if k in mean else np.fmin(v, right[k]) for k, v in margins.items()}


def assembly_centre(problem: Problem, design: Design, points=MC_POINTS) -> float | None:
    """The pair sum S at which a fixed assembly holds the strings: the nominal
    build's best one (None under tolerances.assembly.phase = adjusted)."""
    if problem.tolerances.assembly.phase == "adjusted":
        return None
    x = np.asarray(design.as_vector(), dtype=float)[:, None]
    f = pair_figures(x, x, points)
    return float(0.5 * (f.s_hi[0] + f.s_lo[0]))


@dataclass
class YieldResult:
    design: Design
    builds: Builds
    samples: int
    passed: int

    @property
    def value(self) -> float:
        return self.passed / self.samples

    @property
    def interval(self) -> tuple[float, float]:
        return wilson(self.passed, self.samples)

    def constraint_yields(self) -> dict:
        """Each judged constraint on its own (a build that does not close fails all)."""
        b = self.builds
        out = {"closes": float(b.closes.mean())}
        for name, m in b.margins.items():
            out[name] = float(np.mean(np.nan_to_num(m, nan=-1.0) >= 0))
        return out

    def limiting(self) -> tuple[str, float]:
        """The constraint with the lowest yield on its own, and that yield."""
        name, y = min(self.constraint_yields().items(), key=lambda kv: kv[1])
        return name, y

    def percentiles(self) -> dict:
        b = self.builds
        figures = {"stroke_deg": b.stroke_deg, "stuck_slack_peak_um": b.peak_um}
        if b.stroke_right_deg is not None and b.PR is not b.P:
            figures["stroke_right_deg"] = b.stroke_right_deg
        if "wingtip_clearance" in b.margins:
            figures["wingtip_clearance_margin_deg"] = b.margins["wingtip_clearance"]
        out = {}
        for key, v in figures.items():
            v = v[np.isfinite(v)]
            out[key] = {f"p{q}": float(np.percentile(v, q)) if v.size else None for q in PERCENTILES}
        return out

    def summary(self) -> dict:
        lo, hi = self.interval
        name, y = self.limiting()
        return {"yield": self.value, "interval_95": [lo, hi], "samples": self.samples,
                "limiting": {"name": name, "yield": y}}


def monte_carlo(problem: Problem, design: Design, samples: int | None = None, seed: int | None = None,
                objective=None, points=MC_POINTS, bar: str | None = None) -> YieldResult:
    """Yield of ``design`` under the problem's tolerances (``bar``: as judge_builds')."""
    n = samples or problem.tolerances.samples
    PL, PR = draw_parts(design, problem, n, seed)
    builds = judge_builds(problem, PL, objective, points, PR=PR,
                          centre=assembly_centre(problem, design, points), bar=bar,
                          phase_error=_phase_errors(problem, n, seed))
    return YieldResult(design, builds, n, int(builds.passed.sum()))


def _phase_errors(problem: Problem, n: int, seed: int | None):
    """Each build's phase error (model.assembly), None without one."""
    tol = problem.tolerances
    if tol.assembly.precision_deg <= 0:
        return None
    return assembly.phase_errors(tol.assembly, n, tol.seed if seed is None else seed)


def regression_shares(builds: Builds, values: np.ndarray, design: Design) -> dict:
    """Monte Carlo check of the first-order variance shares: least-squares
    slopes of ``values`` on the errors, each slope^2 var(error) over var(values)."""
    ok = np.isfinite(values)
    E = (builds.P[:, ok] - np.asarray(design.as_vector())[:, None]).T
    y = values[ok] - values[ok].mean()
    E = E - E.mean(axis=0)
    slope, *_ = np.linalg.lstsq(E, y, rcond=None)
    var = float(np.var(y))
    terms = slope**2 * np.var(E, axis=0)
    return {
        "sigma": float(np.sqrt(var)),
        "gradient_per_mm": dict(zip(PARAMS, map(float, slope))),
        "share": dict(zip(PARAMS, (float(t / var) if var > 0 else 0.0 for t in terms))),
    }


def peak_first_order(problem: Problem, design: Design, kinematics=None) -> dict:
    """First-order p95 of the built peak stuck/slack [um]: nominal + z95 sigma,
    sigma from the exact CasADi gradient of the peak with respect to every
    part's error (model.symbolic.peak_parts_gradient_function, at the nominal
    extremes of S: envelope theorem), under the problem's tolerances.parts,
    for each build's best phase plus its phase error within +-precision_deg
    (model.assembly.p95: the circle's peak grows by 2 r1 |e|). Under
    assembly.phase = fixed it is still the adjusted figure (``phase_modelled``
    says so): the first order does not model the builds' off-centre phase."""
    k = kinematics or simulate(design, JUDGE_POINTS)
    p = design.as_vector()
    a_hi, a_lo = k.pair_sum_extremes
    peak, g = peak_parts_gradient_function()(p, p, a_hi, a_lo)
    g = 1e3 * np.asarray(g).ravel()
    gl, gr = g[:5], g[5:]
    s = dict(zip(PARAMS, sigmas(problem.tolerances)))
    if problem.tolerances.parts == "shared":
        grad = dict(zip(PARAMS, gl + gr))
        sig = s
    else:
        grad = {"r0": gl[0] + gr[0], "r3": gl[2] + gr[2]}
        for side, gs in (("left", gl), ("right", gr)):
            grad.update({f"r1_{side}": gs[1], f"d_{side}": gs[3], f"L_{side}": gs[4]})
        sig = {n: s[n.split("_")[0]] for n in PART_ERRORS}
    if problem.string.tolerance > 0:  # one spool: the line moves r1 (both sides) and r3 by half its error
        grad["string"] = 0.5 * (sum(v for n, v in grad.items() if n.split("_")[0] == "r1") + grad["r3"])
        sig = {**sig, "string": line_sigma(problem)}
    terms = {n: float((grad[n] * sig[n]) ** 2) for n in grad}
    sigma = float(np.sqrt(sum(terms.values())))
    nominal = 1e3 * float(peak)
    total = sum(terms.values())
    how = problem.tolerances.assembly
    swing = 1e3 * 2.0 * design.r1 * np.radians(how.precision_deg) if how.precision_deg > 0 else 0
    return {"nominal_um": nominal, "sigma_um": sigma, "p95_um": float(assembly.p95(nominal, sigma, swing)),
            "phase_swing_um": float(swing), "phase_modelled": "adjusted",
            "gradient_um_per_mm": {n: float(v) for n, v in grad.items()},
            "share": {n: (t / total if total > 0 else 0.0) for n, t in terms.items()}}


@dataclass
class YieldStudy:
    """The `yield` stage: a design's Monte Carlo yield, with the first-order
    variance shares (exact CasADi gradients) and their Monte Carlo check."""

    which: str
    mc: YieldResult
    first_order: dict
    mc_shares: dict  # regression_shares of the stroke and the peak

    def influential(self, count: int = 2) -> list[str]:
        """The dimensions with the largest first-order share of the limiting
        constraint's variance (of the stroke when every build passes or none closes)."""
        name, y = self.mc.limiting()
        fo = self.first_order
        shares = fo["constraints"][name]["share"] if name in fo["constraints"] and y < 1 else fo["stroke"]["share"]
        return sorted(shares, key=lambda n: -shares[n])[:count]


def yield_study(problem: Problem, design: Design, which: str, samples=None) -> YieldStudy:
    mc = monte_carlo(problem, design, samples, bar=problem.name)  # the one Monte Carlo that shows a bar
    b = mc.builds
    shares = {"stroke": regression_shares(b, b.stroke_deg, design),
              "stuck_slack_peak": regression_shares(b, b.peak_um, design)}
    fo = first_order(problem, design)
    if problem.tolerances.parts == "independent":  # the peak's sigma under independent parts, by part error
        pk = peak_first_order(problem, design)
        fo["stuck_slack_peak"] = {"sigma": pk["sigma_um"], "unit": "um", "gradient_per_mm": pk["gradient_um_per_mm"],
                                  "share": pk["share"]}
    return YieldStudy(which, mc, fo, shares)


# --- cams: every build judged by the forward simulator ---------------------------

CAM_POINTS = 360  # crank angles per cam build


def draw_form_errors(problem: Problem, order: int, n: int, seed: int | None = None) -> tuple:
    """(a, b) form errors (order + 1, n) of one side's n profiles: random
    harmonics 2..cam_form_harmonics whose largest normal deviation is uniform
    in [0, cam_form]; zero without a form tolerance."""
    tol = problem.tolerances
    a, b = np.zeros((order + 1, n)), np.zeros((order + 1, n))
    if tol.cam_form <= 0:
        return a, b
    rng = np.random.default_rng([tol.seed if seed is None else seed, 13])
    K = tol.cam_form_harmonics
    ca_, cb = rng.uniform(-1, 1, size=(2, K - 1, n))
    phi = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    k = np.arange(2, K + 1)
    dev = np.cos(np.outer(phi, k)) @ ca_ + np.sin(np.outer(phi, k)) @ cb  # (720, n)
    scale = tol.cam_form * rng.uniform(0, 1, size=n) / np.max(np.abs(dev), axis=0)
    a[2 : K + 1], b[2 : K + 1] = ca_ * scale, cb * scale
    return a, b


@dataclass
class CamYield(YieldResult):
    """The cam Monte Carlo: per-build figures from the forward simulator
    (design.L: the cam's best assembly; builds: both sides' strokes and margins)."""

    coefficients: tuple = ()  # (A_left, B_left, A_right, B_right): every build's profile
    sweep: dict = field(default_factory=dict)  # precision_deg P -> every build's peak [um] at that P

    def precision_sweep(self) -> list:
        """p95 of the peak [um] and the yield at each swept P: the same builds, the same phase
        errors scaled to each P (the yield does not change with P: no judged rule reads the phase)."""
        return [{"precision_deg": P, "yield": self.value,
                 "p95_um": float(np.nanpercentile(v, 95)) if np.isfinite(v).any() else None}
                for P, v in self.sweep.items()]

    def stuck_slack_um(self, nominal_um: float) -> dict:
        v = self.builds.peak_um[np.isfinite(self.builds.peak_um)]
        return {"nominal": float(nominal_um), **{f"p{q}": float(np.percentile(v, q)) for q in (50, 95, 99)}}

    def summary(self) -> dict:
        b = self.builds
        return {**super().summary(), "closes": float(b.closes.mean()),
                "stroke_left_deg": _pcts(b.stroke_deg), "stroke_right_deg": _pcts(b.stroke_right_deg)}


def _pcts(v):
    v = v[np.isfinite(v)]
    return {f"p{q}": float(np.percentile(v, q)) for q in PERCENTILES} if v.size else {}


def cam_monte_carlo(problem: Problem, profile, design: Design, samples: int | None = None, seed: int | None = None,
                    objective=None, points: int = CAM_POINTS, phase: float | None = None,
                    precisions: tuple = ()) -> CamYield:
    """Yield of a cam roller pair under the problem's tolerances, every build
    judged by the forward simulator (cam.simulate.simulate_cam_builds): each
    side's profile is ``profile`` offset by its roller's r1 error (a uniform
    offset of the profile) plus its own form error, on its own d and string L;
    the bearing's r0, r3 shared. ``design.L`` is the nominal string length
    (the cam's best assembly). The assembly (model.assembly): each build's
    best phase, or under tolerances.assembly.phase = fixed the nominal
    build's pair sum (``phase``, default the nominal build's), plus each
    build's phase error within +-precision_deg. ``precisions``: other P
    whose peaks the same builds also give (CamYield.sweep)."""
    from ..cam.simulate import simulate_cam_builds

    n = samples or problem.tolerances.samples
    PL, PR = draw_parts(design, problem, n, seed)
    K = max(profile.order, problem.tolerances.cam_form_harmonics if problem.tolerances.cam_form > 0 else 0)
    a0 = np.zeros(K + 1)
    b0 = np.zeros(K + 1)
    a0[: profile.order + 1] = np.asarray(profile.a, float)
    b0[: profile.order + 1] = np.asarray(profile.b, float)
    sides = []
    for i, P in enumerate((PL, PR)):
        fa, fb = draw_form_errors(problem, K, n, (problem.tolerances.seed if seed is None else seed) + i)
        A = a0[:, None] + fa
        A[0] += P[1] - design.r1
        sides.append((A, b0[:, None] + fb, P[3], P[4]))
    if phase is None and problem.tolerances.assembly.phase == "fixed":
        phase = _nominal_phase(profile, design, points)
    s0 = problem.tolerances.seed if seed is None else seed
    sweep = [assembly.phase_errors(problem.tolerances.assembly, n, s0, P) for P in precisions]
    cb = simulate_cam_builds(sides[0], sides[1], PL[0], PL[2], points, phase,
                             phase_error=_phase_errors(problem, n, seed), sweep=np.array(sweep) if sweep else None)
    stroke, stroke_r = np.degrees(cb.stroke_left), np.degrees(cb.stroke_right)
    closes = cb.closes & closes_mask(PL) & closes_mask(PR) & valid_stroke_mask(stroke, stroke_r)
    margins = both_sides(judged(problem, objective), PL, PR, stroke, stroke_r, closes)
    builds = Builds(PL, closes, stroke, 1e3 * cb.peak, margins, PR, stroke_r)
    swept = {P: 1e3 * cb.peak_sweep[i] for i, P in enumerate(precisions)}
    return CamYield(design, builds, n, int(builds.passed.sum()), (sides[0][0], sides[0][1], sides[1][0], sides[1][1]),
                    swept)


def _nominal_phase(profile, design, points):
    from ..cam.simulate import simulate_cam

    return simulate_cam(profile, design, points).phase
