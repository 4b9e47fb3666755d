"""The design objectives as metadata: name, unit, sense, description, flags.

A leaf module (it imports only ``errors``), so the problem schema can check a
problem's `objective` against it without importing the design code. What an
objective does (its NLP term, its exact value, its refinement) lives in
design/objectives.py, which adds one behaviour row to each row here.

Adding an objective: a row here, and its behaviour in design/objectives.py
(a test checks that the two tables name the same objectives).
"""

from dataclasses import dataclass

from . import precision
from .errors import UserError

STAGES = ("search", "optimize", "cam")


@dataclass(frozen=True)
class ObjectiveInfo:
    name: str
    unit: str
    sense: str  # "min" or "max"
    description: str  # what the schema and the README say
    searched_as: str | None = None  # the objective the NLP searches first (then design/objectives' refine)
    stroke_is_minimum: bool = False  # the stroke target is a floor (no stroke_max)
    stages: tuple = STAGES  # the stages that accept it as the problem's objective

    def better(self, a: float, b: float | None) -> bool:
        """Is value ``a`` better than ``b`` (None: nothing yet) beyond precision.TIE?"""
        return b is None or precision.beats(a, b, self.sense)


CATALOG = (
    ObjectiveInfo("min_mismatch", "um", "min", "smallest peak stuck/slack at the required stroke"),
    ObjectiveInfo("max_margin", "-", "max", "largest smallest normalised sizing margin"),
    ObjectiveInfo("min_width", "mm", "min", "smallest 2 (r0 + r3)"),
    ObjectiveInfo("max_stroke", "deg", "max", "largest stroke (the target is a minimum)", stroke_is_minimum=True),
    ObjectiveInfo("min_peak_tension", "N", "min",
                  "smallest peak string tension of the circle at loads.operating's frequency (loads model in the NLP)"),
    ObjectiveInfo("min_rms_current", "mA", "min",
                  "smallest RMS motor current of the circle at loads.operating's frequency (loads model in the NLP)"),
    ObjectiveInfo("max_tolerance", "mm", "max", "largest manufacturing tolerance t", searched_as="max_margin",
                  stages=("optimize", "cam")),
)
INFO = {o.name: o for o in CATALOG}
NAMES = tuple(INFO)


def describe() -> str:
    """The schema's (and README's) text of the `objective` field."""
    return "; ".join(f"{o.name}: {o.description} [{o.unit}]" for o in CATALOG)


def info(name: str, stage: str | None = None) -> ObjectiveInfo:
    """The row of ``name``; a UserError when it is unknown or ``stage`` does not support it."""
    try:
        o = INFO[name]
    except KeyError:
        raise UserError(f"objective {name!r}: unknown; use one of {', '.join(NAMES)}") from None
    if stage is not None and stage not in o.stages:
        raise UserError(f"objective {name}: not supported by the {stage} stage (only {', '.join(o.stages)})")
    return o
