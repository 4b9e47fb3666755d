"""A loaded search's box round its start (issue 27): the loaded NLP, free in
every variable, wanders along the directions its objective is flat in (min_width
is blind to d and r1) to where its collocation no longer closes, and fails. Held
to a box round the kinematic optimum it converges; a box side still active at its
optimum is moved there and the box solved again, a bounded number of rounds."""

from ..problem.schema import VARIABLES, Problem
from .candidates import nlp_string_length
from .nlp import build

BOX = 0.05  # half-width of the box, of each variable's bound range
ROUNDS = 4  # boxes solved at most, each from the last one's optimum


def boxed(problem: Problem, start: dict, frac: float = BOX) -> Problem:
    """``problem`` with each variable's bounds cut to start +- frac of its range (never widened)."""
    b = problem.bounds
    cut = {}
    for n in VARIABLES:
        bn = getattr(b, n)
        w = frac * (bn.upper - bn.lower)
        cut[n] = bn.model_copy(update={"lower": max(bn.lower, start[n] - w), "upper": min(bn.upper, start[n] + w)})
    return problem.model_copy(update={"bounds": b.model_copy(update=cut)})


def box_edges(problem: Problem, box: Problem, design, tol: float = 1e-6) -> list[str]:
    """The variables at a side of ``box`` that lies inside ``problem``'s own bounds."""
    out = []
    for n in VARIABLES:
        own, cut, v = getattr(problem.bounds, n), getattr(box.bounds, n), getattr(design, n)
        if (cut.lower > own.lower and v - cut.lower < tol) or (cut.upper < own.upper and cut.upper - v < tol):
            out.append(n)
    return out


def boxed_search(problem: Problem, objective: str, start: dict, multi_start):
    """The loaded NLP held to boxes round ``start``, moved with its optimum while a
    side is active: (search.MultiStart of them all, how it ended), or None when
    a box's NLP fails. ``multi_start``: search's, passed in (search imports this)."""
    tally = None
    for k in range(1, ROUNDS + 1):
        box = boxed(problem, start)
        ms = multi_start(box, build(box, objective, nlp_string_length(box)), objective, [start])
        if ms.best is None:  # the last box that converged stands
            return None if tally is None else (tally, f"held to a box of +-{BOX:g} of each range, "
                                               f"{k - 1} round(s): the next box did not converge")
        if tally is not None:
            ms.iterations, ms.time_s, ms.statuses = (ms.iterations + tally.iterations, ms.time_s + tally.time_s,
                                                     tally.statuses + ms.statuses)
        tally = ms
        edges = box_edges(problem, box, ms.best.design)
        if not edges:
            return tally, f"held to a box of +-{BOX:g} of each range, {k} round(s)"
        start = {n: getattr(ms.best.design, n) for n in VARIABLES}
    return tally, (f"held to a box of +-{BOX:g} of each range, {ROUNDS} rounds: "
                   f"still at its side in {', '.join(edges)}, a better design may lie beyond")
