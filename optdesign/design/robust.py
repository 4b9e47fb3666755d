"""The robust design search: constraints held with a back-off k sigma_g in
the one NLP, k raised until the Monte Carlo yield meets the target.

Risk allocation: a back-off that costs the objective next to nothing (the
envelope limits, when r3 and d barely move the peak) is held at K_FREE, so
the yield's failure budget goes to the constraints that cost; which ones
are free is found once, by raising each active back-off by 1 and re-solving.

Only the Monte Carlo yield counts as success, never the NLP's word. Each
round starts from the previous round's design (the first from the nominal
optimum), and the baseline; intermediate rounds are judged on a quarter of
the samples, the verdict on all of them.
"""

from dataclasses import dataclass, field
from statistics import NormalDist

from ..model import JUDGE_POINTS, Design, simulate
from ..problem.schema import VARIABLES, Problem
from .candidates import baseline_design, nlp_string_length
from .constraints import evaluate
from .nlp import build
from .objectives import objective as get_objective
from .propagation import first_order
from .search import multi_start
from .yield_ import YieldResult, monte_carlo, peak_first_order  # noqa: F401 (peak_first_order: the robust objective)

MAX_ROUNDS = 12  # back-off rounds per target
MIN_STEP = 0.1  # smallest rise of k while no design meets the target
K_TOL = 0.02  # bracket on k at which the smallest passing k is taken
OBJ_TOL = 0.01  # ... or at which the bracket's two objectives differ by this fraction
K_MAX = 8.0
K_FREE = 4.0  # back-off of a constraint whose back-off costs (next to) nothing
FREE_COST = 0.005  # relative objective change per unit of k below which a back-off is free


def probit(y: float, n: int) -> float:
    """Normal quantile of a yield, kept finite at 0 and 1 (half a build)."""
    return NormalDist().inv_cdf(min(max(y, 0.5 / n), 1.0 - 0.5 / n))


@dataclass
class Point:
    """One robust optimum at back-off k, judged by Monte Carlo."""

    k: float
    design: Design
    objective: float  # exact model, the problem's objective
    mc: YieldResult

    peak_um: float  # nominal peak stuck/slack, exact model

    def row(self) -> dict:
        lo, hi = self.mc.interval
        name, y = self.mc.limiting()
        return {"k": self.k, **self.design.as_dict(), "objective": self.objective,
                "stuck_slack_peak_um": self.peak_um, "yield": self.mc.value, "yield_lo": lo,
                "yield_hi": hi, "samples": self.mc.samples, "limiting": name, "limiting_yield": y}


@dataclass
class Robust:
    success: bool
    target: float
    message: str
    point: Point | None  # the robust design and its verdict on every sample (None: none found)
    history: list = field(default_factory=list)  # every Point tried, by k (quick samples)
    iterations: int = 0


class RobustSearch:
    """The back-off NLP, built once; robust optima by k, each judged by a
    quick Monte Carlo and kept, so several targets share the work."""

    def __init__(self, problem: Problem, nominal: Design):
        self.problem, self.nominal = problem, nominal
        row = get_objective(problem.objective, "optimize")
        self.objective = row.searched_as or row.name  # the robust NLP optimises what the search does
        self.nlp = build(problem, self.objective, nlp_string_length(problem), robust=True)
        self.quick = max(1000, problem.tolerances.samples // 4)
        self.points: dict[float, Point | None] = {}  # None: no design holds that back-off
        self.iterations = 0
        self.names = self.nlp.backed_off
        self.free = self._free_backoffs(max(0.0, probit(problem.tolerances.target_yield, self.quick)))

    def _free_backoffs(self, k: float) -> tuple:
        """Active back-offs at uniform k whose rise by 1 moves the objective by
        less than FREE_COST of it."""
        base = self._solve([k] * len(self.names), [self.nominal])
        if base is None:
            return ()
        design, value = base
        sigma = first_order(self.problem, design, objective=self.objective)["sigma"]
        rows = {r["name"]: r["margin"] for r in evaluate(self.problem, design, self.objective)}
        free = []
        for i, n in enumerate(self.names):
            if rows[n] - k * sigma[n] > 1e-6 * max(1.0, abs(rows[n])):
                continue  # not active: its back-off costs nothing now, but may later
            vec = [k + (j == i) for j in range(len(self.names))]
            found = self._solve(vec, [design])
            if found is not None and abs(found[1] - value) <= FREE_COST * max(abs(value), 1e-9):
                free.append(n)
        return tuple(free)

    def vector(self, k: float) -> list:
        """Each backed-off constraint's k: K_FREE for the free ones."""
        return [max(K_FREE, k) if n in self.free else k for n in self.names]

    def at(self, k: float) -> Point | None:
        """Robust optimum at back-off k (from the nearest k solved, and the
        baseline), judged by Monte Carlo on the quick sample."""
        k = round(float(k), 6)
        if k in self.points:
            return self.points[k]
        done = [q for q in self.points.values() if q is not None]
        near = min(done, key=lambda q: abs(q.k - k)).design if done else self.nominal
        vec = self.vector(k)
        found = self._solve(vec, [near]) or self._solve(vec, [baseline_design(self.problem)])
        point = None
        if found is not None:
            design, value = found
            peak = 1e3 * simulate(design, JUDGE_POINTS).stuck_slack_peak
            point = Point(k, design, value, monte_carlo(self.problem, design, self.quick), peak)
        self.points[k] = point
        return point

    def _solve(self, ks: list, starts: list[Design]):
        """Best exact-feasible optimum at back-offs ``ks`` over ``starts``, or None."""
        self.nlp.opti.set_value(self.nlp.backoff, ks)
        points = [{n: getattr(s, n) for n in VARIABLES} for s in starts]
        found = multi_start(self.problem, self.nlp, self.objective, points)
        self.iterations += found.iterations
        return (found.best.design, found.best.value) if found.best else None

    def smallest_k(self, target: float, obj_tol: float = OBJ_TOL) -> tuple[Point | None, float]:
        """The robust optimum of smallest k whose quick yield meets ``target``:
        k rises by the probit gap until one does, then the bracket closes by
        regula falsi on probit(yield) (Illinois: a kept end's weight halves;
        steps kept inside the middle half, as the yield can be flat in k
        where raising one side of a band lowers the other), until it is
        K_TOL wide, its two objectives are OBJ_TOL apart (the passing one is
        then that close to the best along k), or the passing yield is within
        one standard error of the target. Returns (point or None, k reached)."""
        z = lambda q: probit(q.mc.value, q.mc.samples) - probit(target, self.quick)  # noqa: E731
        k, last, scale = max(0.0, probit(target, self.quick)), None, {"lo": 1.0, "hi": 1.0}
        for _ in range(MAX_ROUNDS):
            # a point solved already at or below k that meets the target keeps the bracket whatever at(k) gives
            # (the trade-off's targets, after a lower one met them): no solve there
            if not self._met_by(target, k) and self.at(k) is None and not self._passing(target):
                return None, k
            lo, hi = self._bracket(target)
            if hi is None:
                k = lo.k + max(MIN_STEP, -z(lo))
                if k > K_MAX:
                    return None, k
                continue
            se = (target * (1 - target) / hi.mc.samples) ** 0.5
            close = lo is not None and abs(hi.objective - lo.objective) <= obj_tol * abs(hi.objective)
            if lo is None or hi.k - lo.k <= K_TOL or hi.mc.value - target <= se or close:
                return hi, hi.k
            if last is not None:  # Illinois: an end kept twice running counts half
                for side, now, before in (("lo", lo.k, last[0]), ("hi", hi.k, last[1])):
                    scale[side] = scale[side] * 0.5 if now == before else 1.0
            last = (lo.k, hi.k)
            zl, zh = z(lo) * scale["lo"], z(hi) * scale["hi"]
            w = hi.k - lo.k
            k = lo.k - zl * w / (zh - zl) if zh != zl else lo.k + 0.5 * w
            k = min(max(k, lo.k + 0.25 * w), hi.k - 0.25 * w)
        lo, hi = self._bracket(target)
        return hi, (hi.k if hi else k)

    def _met_by(self, target, k) -> bool:
        """A point solved at back-off k or below meets ``target``: at(k) would change neither end of _bracket
        (the smallest passing k is at or below k, the failing ones below it stay)."""
        return any(q.k <= k for q in self._passing(target))

    def _passing(self, target):
        return [q for q in self.points.values() if q is not None and q.mc.value >= target]

    def _bracket(self, target):
        """(largest failing k below the smallest passing k, smallest passing k)."""
        passing = self._passing(target)
        hi = min(passing, key=lambda q: q.k) if passing else None
        failing = [q for q in self.points.values() if q is not None and q.mc.value < target
                   and (hi is None or q.k < hi.k)]
        lo = max(failing, key=lambda q: q.k) if failing else None
        return lo, hi

    def history(self) -> list[Point]:
        return sorted((q for q in self.points.values() if q is not None), key=lambda q: q.k)


def robust_search(problem: Problem, nominal: Design, target: float | None = None,
                  searcher: RobustSearch | None = None) -> Robust:
    """The robust design at ``target`` (default tolerances.yield): the smallest
    back-off whose optimum's Monte Carlo yield, on every sample, meets it."""
    tol = problem.tolerances
    target = tol.target_yield if target is None else target
    rs = searcher or RobustSearch(problem, nominal)
    for _ in range(MAX_ROUNDS):
        point, k = rs.smallest_k(target)
        if point is None:
            return Robust(False, target, _why_not(rs, target, k), None, rs.history(), rs.iterations)
        mc = monte_carlo(problem, point.design, tol.samples)  # the verdict, on every sample
        if mc.value >= target:
            final = Point(point.k, point.design, point.objective, mc, point.peak_um)
            lo, hi = mc.interval
            msg = (f"Monte Carlo yield {100 * mc.value:.2f} % [{100 * lo:.2f}, {100 * hi:.2f}] of "
                   f"{mc.samples} builds >= target {100 * target:g} % at back-off k = {point.k:.3g}")
            return Robust(True, target, msg, final, rs.history(), rs.iterations)
        point.mc = mc  # the full sample says no: that k fails, search on above it
    return Robust(False, target, _why_not(rs, target, k), None, rs.history(), rs.iterations)


def _why_not(rs: RobustSearch, target: float, k: float) -> str:
    """Name the constraint that limits the yield, and by how much."""
    done = rs.history()
    best = max(done, key=lambda q: q.mc.value) if done else None
    mc = best.mc if best else monte_carlo(rs.problem, rs.nominal, rs.quick)
    name, alone = mc.limiting()
    lo, hi = mc.interval
    where = f"the best robust design (k = {best.k:.3g})" if best else "the nominal optimum"
    return (f"no design reaches yield {100 * target:g} %: {name} limits it; {where} has Monte Carlo yield "
            f"{100 * mc.value:.2f} % [{100 * lo:.2f}, {100 * hi:.2f}] ({name} alone {100 * alone:.2f} %), "
            f"{100 * (target - mc.value):.2f} points short; at back-off k = {k:.3g} no design meets every "
            "backed-off constraint")


def tradeoff(rs: RobustSearch, yields=None) -> list[tuple[float, Point | None]]:
    """(target, robust optimum of smallest k that meets it on the quick
    sample, or None) for each target yield (default: the problem's
    tolerances.tradeoff_yields): objective against yield. No
    objective tolerance here: where the objective is flat in k, each point
    still lands near its own target yield."""
    yields = rs.problem.tolerances.tradeoff_yields if yields is None else yields
    return [(y, rs.smallest_k(y, obj_tol=0.0)[0]) for y in yields]


@dataclass
class Robustness:
    """The robust stage's outcome: the robust design, the trade-off, and the
    baseline's and nominal optimum's yields at the same tolerances."""

    search: Robust
    tradeoff: list  # (target, Point or None)
    baseline: YieldResult
    nominal: YieldResult
    free: dict  # constraint -> the fixed k of a free back-off


def robustness(problem: Problem, nominal: Design) -> Robustness:
    rs = RobustSearch(problem, nominal)
    found = robust_search(problem, nominal, searcher=rs)
    curve = tradeoff(rs)
    return Robustness(found, curve, monte_carlo(problem, baseline_design(problem)),
                      monte_carlo(problem, nominal), {n: K_FREE for n in rs.free})

