"""Discrete design variables: each choice of the listed and catalogue
variables of ``bounds`` is a continuous search over the rest, ranked.

A choice fixes its variables (equal bounds: solvers.Opti makes each one
equality) in the problem as its file states it, sets a catalogue bearing's
bore radius with its r3, and then moves the radii to pitch (problem.pitch),
so the chosen entry's optimum is the search with those variables fixed.
"""

import itertools
import math
from dataclasses import dataclass

from .. import precision
from ..objectives_catalog import INFO as OBJECTIVE_ROWS
from ..problem.catalogue import Bearing, entries_of
from ..problem.pitch import as_read, at_pitch
from ..problem.schema import VARIABLES, Bound, Problem


@dataclass(frozen=True)
class Choice:
    label: str  # "681X", "r3=1.5", or both joined
    values: dict  # variable -> value as the file states it (a part radius) [mm]
    bearing: Bearing | None = None


def has_choices(problem: Problem) -> bool:
    b = as_read(problem).bounds
    return any(getattr(b, n).values is not None or getattr(b, n).catalogue is not None for n in VARIABLES)


def choices_of(problem: Problem) -> list[Choice]:
    """Every combination of the discrete variables' values, in the file's order."""
    b = as_read(problem).bounds
    axes = []
    for n in VARIABLES:
        bound = getattr(b, n)
        if bound.catalogue is not None:
            axes.append([(e.name, {n: e.r3}, e) for e in entries_of(bound)])
        elif bound.values is not None:
            axes.append([(f"{n}={v:g}", {n: v}, None) for v in bound.values])
    out = []
    for combo in itertools.product(*axes):
        bearing = next((e for _, _, e in combo if e is not None), None)
        out.append(Choice(" ".join(c[0] for c in combo), {k: v for c in combo for k, v in c[1].items()}, bearing))
    return out


def misfit(problem: Problem, choice: Choice) -> tuple[str, float, str] | None:
    """(rule, amount, unit) a choice breaks before any search: a value outside
    its interval, or a double-layer bearing taller than envelope.height."""
    read = as_read(problem)
    for n, v in choice.values.items():
        bound = getattr(read.bounds, n)
        if not bound.lower <= v <= bound.upper:
            return f"bounds.{n} [{bound.lower:g}, {bound.upper:g}]", max(bound.lower - v, v - bound.upper), "mm"
    h = read.envelope.height
    if choice.bearing is not None and h is not None and 2.0 * choice.bearing.width > h:
        return "envelope.height (2 x bearing width)", 2.0 * choice.bearing.width - h, "mm"
    return None


def variant(problem: Problem, choice: Choice, source: str = "<choice>") -> Problem:
    """The problem with the choice's variables fixed (and its bearing's bore), at pitch radii."""
    read = as_read(problem)
    bounds = read.bounds.model_copy(update={n: Bound(lower=v, upper=v, fixed=v) for n, v in choice.values.items()})
    update = {"bounds": bounds}
    if choice.bearing is not None:
        losses = read.loads.losses.model_copy(update={"bearing_bore_radius": choice.bearing.bore_radius})
        update["loads"] = read.loads.model_copy(update={"losses": losses})
    return at_pitch(read.model_copy(update=update), source)


@dataclass
class ChoiceRow:
    choice: Choice
    problem: Problem | None  # its variant (None: not searched)
    result: object | None  # its SolveResult (None: not searched)
    misfit: tuple | None = None  # (rule, amount, unit) that ruled it out before a search

    @property
    def feasible(self) -> bool:
        return self.result is not None and self.result.success

    def limit(self) -> tuple[str, float, str]:
        """(constraint, amount, unit): the worst broken one of an infeasible choice."""
        if self.misfit is not None:
            return self.misfit
        broken = self.result.violated() if self.result is not None else []
        if not broken:
            return "no optimum: " + (self.result.message if self.result is not None else ""), math.nan, ""
        worst = max(broken, key=lambda r: -r["margin"] / max(abs(r["bound"]), 1e-12) if r.get("bound") else -r["margin"])
        return f"{worst['name']} ({worst['equation']})", -worst["margin"], worst["unit"]


@dataclass
class Choices:
    objective: str
    rows: list  # ChoiceRow, ranked: feasible by objective, then infeasible by amount, then ruled out

    @property
    def best(self) -> ChoiceRow:
        return self.rows[0]


def ranked(objective: str, rows: list) -> Choices:
    """Feasible choices by objective, then the infeasible by the amount of
    their worst broken constraint, then those ruled out before a search.
    Figures within precision.TIE of the best of their run are a tie, and a
    tie goes to the smaller part (tie_break): never to the file's order."""
    info = OBJECTIVE_ROWS[objective]
    sign = -1.0 if info.sense == "max" else 1.0
    feasible = _with_ties([r for r in rows if r.feasible], lambda r: sign * r.result.objective["value"])
    searched = _with_ties([r for r in rows if not r.feasible and r.misfit is None], lambda r: _amount(r.limit()[1]))
    ruled_out = sorted((r for r in rows if r.misfit is not None), key=tie_break)
    return Choices(objective, feasible + searched + ruled_out)


def _with_ties(rows: list, figure) -> list:
    """``rows`` by ``figure`` (smaller first); a run whose figures the run's
    first does not beat by precision.TIE is one tie, ordered by tie_break."""
    out, run = [], []
    for r in sorted(rows, key=lambda r: (figure(r), tie_break(r))):
        if run and not _tied(figure(run[0]), figure(r)):
            out += sorted(run, key=tie_break)
            run = []
        run.append(r)
    return out + sorted(run, key=tie_break)


def _tied(first: float, later: float) -> bool:
    """Does ``first`` (sorted before ``later``) not beat it by precision.TIE? (inf: no figure; only inf ties it)"""
    return first == later if math.isinf(later) else not precision.beats(first, later)


def tie_break(row: ChoiceRow) -> tuple:
    """The smaller part first: a bearing's outer diameter, width, then bore;
    then the chosen values in VARIABLES' order; then the label."""
    c = row.choice
    size = () if c.bearing is None else (c.bearing.outer_diameter, c.bearing.width, c.bearing.bore)
    return size, tuple(c.values.get(n, 0.0) for n in VARIABLES), c.label


def _amount(a: float) -> float:
    return math.inf if math.isnan(a) else a


def part_values(row: ChoiceRow) -> dict:
    """The chosen variables [mm] as the file states them (part radii)."""
    return dict(row.choice.values)


def choice_records(table: Choices) -> list[dict]:
    """choices.csv's rows (and design.json's choices), ranked."""
    out = []
    for rank, r in enumerate(table.rows, 1):
        rec = {"rank": rank, "choice": r.choice.label, **{f"{n}_mm": v for n, v in part_values(r).items()}}
        if r.choice.bearing is not None:
            rec.update({"bore_radius_mm": r.choice.bearing.bore_radius, "width_mm": r.choice.bearing.width})
        if r.feasible:
            rec.update({"status": "optimum", "objective": r.result.objective["value"],
                        "unit": r.result.objective["unit"], "constraint": "", "amount": None, "amount_unit": "",
                        "active": " ".join(row["name"] for row in r.result.constraints if row.get("active"))})
        else:
            name, amount, unit = r.limit()
            rec.update({"status": "ruled out" if r.misfit is not None else "infeasible", "objective": None,
                        "unit": "", "constraint": name, "amount": None if math.isnan(amount) else amount,
                        "amount_unit": unit, "active": ""})
        out.append(rec)
    return out
