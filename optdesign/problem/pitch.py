"""Part radii to pitch radii: the one place where a problem's radii become the model's.

A problem file gives the radii of the parts a workshop makes (a roller r1, a
bearing's outer radius r3). A line of diameter t wraps them at its centre
line, the pitch radii r1 + t/2 and r3 + t/2 (a pin of r3 = 0 too: t/2); r0,
d and the string length L (measured along its centre line) do not change.
at_pitch gives the same problem with every radius the model reads at its
pitch: the baseline, the bounds, the smallest radii that can be made, the
cam's discs and smallest radius of curvature (the part outline lies t/2
inside the pitch curve, so its radius of curvature is t/2 smaller). The
closure, the cam, the loads, the tolerances and the Monte Carlo then all
run at pitch radii and know nothing of t. At t = 0 it is the problem itself.
"""

from ..errors import UserError
from .schema import Problem

PITCH = ("r1", "r3")  # the radii a line wraps at; r0, d, L are not radii it wraps


def at_pitch(problem: Problem, source: str = "<problem>") -> Problem:
    """``problem`` with its radii at the string's centre line (see the module doc)."""
    t = problem.string.diameter
    if t == 0:
        return problem
    check_line_fits(problem, source)
    moved = _shifted(problem, 0.5 * t)
    moved._as_read = problem
    return moved


def _shifted(problem: Problem, h: float) -> Problem:
    """``problem`` with every radius a line wraps moved out by h (in by -h)."""
    d, b, m, c = problem.design, problem.bounds, problem.manufacturing, problem.cam
    return problem.model_copy(update={
        "design": d.model_copy(update={n: getattr(d, n) + h for n in PITCH}),
        "bounds": b.model_copy(update={n: _moved(getattr(b, n), h) for n in PITCH}),
        "manufacturing": m.model_copy(update={
            "r1_min": m.r1_min + h, "r3_min": m.r3_min + h,
            "min_radius_of_curvature": m.min_radius_of_curvature + h}),
        "cam": c.model_copy(update={n: getattr(c, n) + h for n in ("min_radius", "max_radius")
                                    if getattr(c, n) is not None}),
    })


def _moved(bound, h):
    """A bound of a radius, its interval and values, moved out by h (a catalogue moves where it is read)."""
    return bound.model_copy(update={
        "lower": bound.lower + h, "upper": bound.upper + h,
        "fixed": None if bound.fixed is None else bound.fixed + h,
        "values": None if bound.values is None else [v + h for v in bound.values]})


def as_read(problem: Problem) -> Problem:
    """The problem as its file states it (part radii), before at_pitch. The
    file's own copy where the problem is still the one at_pitch made; where
    it was changed since (pydantic's model_copy keeps the private copy), its
    radii moved back in by t/2, so the change is not lost."""
    read = problem._as_read
    if read is None:
        return problem
    if at_pitch(read).model_dump() == problem.model_dump():
        return read
    back = _shifted(problem, -0.5 * read.string.diameter)
    back._as_read = None
    return back


def check_line_fits(problem: Problem, source: str) -> None:
    """A line thicker than its roller cannot wind on it: one line naming both."""
    t = problem.string.diameter
    rollers = [("design.r1", problem.design.r1)]
    if "bounds" in problem.model_fields_set and "r1" in problem.bounds.model_fields_set:
        b = problem.bounds.r1
        rollers.append(("bounds.r1.fixed" if b.fixed is not None else "bounds.r1.lower", b.lower))
        rollers += [("bounds.r1.values", v) for v in b.values or ()]
    for field, r1 in rollers:
        if t >= 2.0 * r1:
            raise UserError(f"{source}: string.diameter: a {t:g} mm line is thicker than the roller of {field} = "
                            f"{r1:g} mm (diameter {2 * r1:g} mm, by {t - 2 * r1:.4g} mm)")


def pitch_radius(name: str, value: float, problem: Problem) -> float:
    """A part radius given outside the file (a sweep's values) to the model's
    pitch radius [mm]; a negative part, or a roller the line is too thick
    for, is one line naming the value (as the file's radii are)."""
    if name not in PITCH:
        return value
    t = problem.string.diameter
    if value < 0:
        raise UserError(f"sweep {name} = {value:g} mm: a part radius cannot be negative")
    if name == "r1" and t > 0 and t >= 2.0 * value:
        raise UserError(f"sweep r1 = {value:g} mm: a {t:g} mm line (string.diameter) is thicker "
                        f"than that roller (diameter {2 * value:g} mm, by {t - 2 * value:.4g} mm)")
    return value + 0.5 * t


def part_radius(name: str, value: float, problem: Problem) -> float:
    """A model (pitch) radius back to the part's radius [mm]."""
    return value - 0.5 * problem.string.diameter if name in PITCH else value
