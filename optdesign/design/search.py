"""Deterministic multi-start IPOPT over (r0, r1, r3, d), judged by the exact model."""

from dataclasses import dataclass, field, replace

from .. import options
from ..errors import SolveFailed
from ..model import JUDGE_POINTS, Design, GeometryError, simulate
from ..problem.schema import VARIABLES, Problem
from ..solvers import OptiSolution, SolveResult, what_broke
from .box import box_message, box_misfits
from .boxed import boxed_search
from .candidates import design_from, nlp_string_length, starts
from .constraints import evaluate, judged_loaded, kinematic_twin
from .loaded import judged_points
from .nlp import DesignNLP, build
from .objectives import objective as get_objective
from .objectives import objective_value


def solve_from(problem: Problem, nlp: DesignNLP, start: dict) -> tuple[OptiSolution, Design | None]:
    nlp.start_from(start)
    sol = nlp.opti.run(max_iter=problem.solver.max_iter)
    x = {n: float(sol.value(nlp.x[n])) for n in VARIABLES}
    return sol, design_from(problem, x)


@dataclass
class Best:
    value: float  # the objective, exact model
    design: Design
    rows: list  # constraints.evaluate at design
    solution: OptiSolution


@dataclass
class MultiStart:
    """What the starts of one NLP gave: the best exact-feasible optimum (None: none), and the tally."""

    best: Best | None = None
    tried: int = 0
    iterations: int = 0
    time_s: float = 0.0
    statuses: list = field(default_factory=list)  # IPOPT's exit status of each start
    last_failed: OptiSolution | None = None  # the last start IPOPT did not solve


def multi_start(problem: Problem, nlp: DesignNLP, objective: str, points) -> MultiStart:
    """Solve ``nlp`` from each start in ``points`` (dicts r0, r1, r3, d); keep
    the best optimum the exact model judges feasible. An optimum the model
    cannot simulate (GeometryError: beyond its validity) or that breaks a
    constraint there is no optimum."""
    row = get_objective(objective)
    out = MultiStart()
    for start in points:
        sol, design = solve_from(problem, nlp, start)
        out.tried += 1
        out.iterations += sol.iterations
        out.time_s += sol.time_s
        out.statuses.append(sol.exit_status)
        if not sol.success or design is None:
            out.last_failed = sol
            continue
        try:
            k = simulate(design, JUDGE_POINTS)
            rows = evaluate(problem, design, objective, k)
        except (GeometryError, SolveFailed):  # beyond the model, or a loads judge that disagrees
            continue
        if any(r["violated"] for r in rows):
            continue
        value = objective_value(problem, objective, design, rows, k)
        if row.better(value, out.best and out.best.value):
            out.best = Best(value, design, rows, sol)
    return out


def loaded_multi_start(problem: Problem, nlp: DesignNLP, objective: str) -> tuple[MultiStart, str, dict, str]:
    """stroke.judged: loaded: the kinematic search over the problem's starts
    (the article's rules: cheap, it explores), then the loaded NLP from its
    optimum (start_near moves it to the loaded band); from the starts
    themselves only when that fails and the points' loaded strokes there fit
    in the band. (MultiStart, how it started, the start a diagnosis begins
    from, what a failure adds: the band the mechanism can hold)."""
    kin = kinematic_twin(problem)
    points = starts(problem)
    first = multi_start(kin, build(kin, objective, nlp_string_length(kin)), objective,
                        options.progress(points, f"{problem.name}: kinematic starts"))
    if first.best is None:
        return multi_start(problem, nlp, objective, options.progress(points, f"{problem.name}: loaded starts")), \
            "", points[0], ""
    start = {n: getattr(first.best.design, n) for n in VARIABLES}
    ms = multi_start(problem, nlp, objective, [start])
    ms.iterations += first.iterations
    ms.time_s += first.time_s
    if ms.best is not None:
        return ms, f" (from the kinematic optimum of {first.tried} starts)", start, ""
    held = boxed_search(problem, objective, start, multi_start)  # issue 27: the free NLP wandered off; held to a box it converges
    if held is not None:
        return held[0], f" (from the kinematic optimum of {first.tried} starts, {held[1]})", start, ""
    spread, note = holdable_band(problem, first.best.design)
    st = problem.stroke
    if st.tolerance_deg is None or spread < 2 * st.tolerance_deg:  # the band may be held elsewhere: every start
        more = multi_start(problem, nlp, objective, options.progress(points, f"{problem.name}: loaded starts"))
        more.tried, more.statuses = more.tried + ms.tried, ms.statuses + more.statuses
        more.iterations, more.time_s = more.iterations + ms.iterations, more.time_s + ms.time_s
        ms = more
    return ms, "", start, note


def holdable_band(problem: Problem, design) -> tuple[float, str]:
    """(spread of the points' judged loaded strokes at ``design`` [deg], the
    sentence a failure adds: the narrowest band the mechanism holds there)."""
    try:
        pts = judged_points(problem, design)
    except SolveFailed as exc:
        return 0.0, f"; the loads stage cannot judge the kinematic optimum: {exc}"
    s = [p["stroke"] for p in pts]
    spread = max(s) - min(s)
    if len(s) == 1:  # one point: no band to narrow; where its loaded stroke lies
        return 0.0, f"; at the kinematic optimum the loaded stroke is {s[0]:.3f} deg at {pts[0]['name']}"
    return spread, (f"; at the kinematic optimum the loaded strokes span {min(s):.3f}-{max(s):.3f} deg over "
                    f"loads.points: a band narrower than {spread:.3g} deg (stroke.tolerance_deg below "
                    f"{0.5 * spread:.3g}) is not held there")


def search(problem: Problem, objective: str | None = None) -> SolveResult:
    """Best exact-feasible optimum over the starts, or an honest failure."""
    objective = objective or problem.objective
    row = get_objective(objective, "search")
    misfits = box_misfits(problem)
    if misfits:  # no design in the bounds meets these: said before any NLP, with finite amounts
        return SolveResult(success=False, exit_status="Infeasible_Bounds", iterations=0, time_s=0.0,
                           objective={"name": objective, "value": None, "unit": row.unit}, design=None,
                           constraints=misfits, starts=0,
                           message=f"no feasible design: within the bounds every design breaks {box_message(misfits)}")
    nlp = build(problem, objective, nlp_string_length(problem))
    if judged_loaded(problem):
        ms, how, first, note = loaded_multi_start(problem, nlp, objective)
    else:
        ms, how, first, note = multi_start(problem, nlp, objective,
                                           options.progress(starts(problem), f"{problem.name}: starts")), "", None, ""
    if ms.best is None:
        out = diagnose(problem, objective, ms.statuses, ms.iterations, ms.time_s, ms.tried, ms.last_failed, first)
        out.message += note
        return out
    best, status = ms.best, ms.best.solution.exit_status
    return SolveResult(
        success=True,
        exit_status=status,
        iterations=ms.iterations,
        time_s=ms.time_s,
        objective={"name": objective, "value": best.value, "unit": row.unit},
        design=best.design,
        constraints=best.rows,
        starts=ms.tried,
        message=f"best of {ms.tried} starts{how}; {ms.statuses.count(status)} converged",
    )


def diagnose(problem, objective, statuses, iters, elapsed, tried, last_failed=None, start=None) -> SolveResult:
    """No start gave a feasible optimum: find the least-violating design (from
    ``start``, default the first start)."""
    nlp = build(problem, objective, nlp_string_length(problem), elastic=True)
    sol, design = solve_from(problem, nlp, start or starts(problem)[0])
    beyond, unjudged = None, None
    try:
        rows = evaluate(problem, design, objective) if design is not None else []
    except GeometryError as exc:  # the least-violating point lies beyond the model: the search failed, say why
        rows, beyond = [], str(exc)
    except SolveFailed as exc:  # stroke.judged: loaded: the loads stage cannot judge it
        rows, unjudged = [], str(exc)
    broken = [r for r in rows if r["violated"]]
    if beyond is not None:
        what = f"IPOPT found no optimum from any start, and the least-violating design is not a mechanism: {beyond}"
    elif unjudged is not None:
        what = f"IPOPT found no optimum from any start, and the loads stage cannot judge the least-violating design: {unjudged}"
    elif broken:
        what = "; ".join(violation_text(r) for r in broken)
        if judged_loaded(problem) and not sol.success:  # the elastic NLP's last iterate, not a least-violating design
            what = f"the least-violating search did not converge (IPOPT {sol.exit_status}); at its last iterate: {what}"
    else:
        what = "IPOPT found no optimum from any start (" + ", ".join(sorted(set(statuses))) + ")"
        what += what_broke(point_names(problem, last_failed.violations if last_failed else ()))
    return SolveResult(
        success=False,
        exit_status=statuses[0] if statuses else sol.exit_status,
        iterations=iters + sol.iterations,
        time_s=elapsed + sol.time_s,
        objective={"name": objective, "value": None, "unit": get_objective(objective).unit},
        design=design,
        constraints=rows,
        starts=tried,
        message=f"no feasible design: {what}",
    )


def violation_text(r: dict) -> str:
    """'collision (Eq. 10: ...) violated by 0.2229 mm at 10 Hz' of an evaluate row (a unit '-' left out)."""
    unit = "" if r["unit"] == "-" else f" {r['unit']}"
    return (f"{r['name']} ({r['equation']}: {r['text']}) violated by {-r['margin']:.4g}{unit}"
            + (f" at {r['point']}" if "point" in r else ""))


def point_names(problem: Problem, violations) -> list:
    """The NLP's violations with loaded_stroke's element (one per operating point) named by its point."""
    if not judged_loaded(problem):
        return list(violations)
    from ..loads.params import operating_points

    names = [name for name, _ in operating_points(problem)]
    return [replace(v, at=names[v.at]) if v.name == "loaded_stroke" and v.at is not None and v.at < len(names) else v
            for v in violations]
