"""The dimensions of one drive train (r0, r1, r3, d, L) and the checks that it can close.

(`optdesign.design` is the design *search*; this module only holds dimensions.)
"""

import math
from dataclasses import asdict, dataclass, replace

from .closure import drive_loop

PARAMS = ("r0", "r1", "r3", "d", "L")


class GeometryError(ValueError):
    """A design under which no drive-string loop can close."""


class ModelValidityError(GeometryError):
    """A design the closure model cannot describe, although its loop closes."""


FULL_TURN = 2.0 * math.pi  # a stroke this large winds the string onto itself on the roller


@dataclass(frozen=True)
class Design:
    r0: float
    r1: float
    r3: float
    d: float
    L: float

    def __post_init__(self):
        for name in PARAMS:
            object.__setattr__(self, name, float(getattr(self, name)))
        check_closes(self)

    def as_dict(self) -> dict:
        return asdict(self)

    def as_vector(self) -> list:
        return [getattr(self, n) for n in PARAMS]

    def with_(self, **changes) -> "Design":
        return replace(self, **changes)


def closes_mask(P):
    """check_closes' conditions on the columns [r0, r1, r3, d, L] of a (5, N)
    array at once: True where a loop closes (for Monte Carlo builds)."""
    import numpy as np

    r0, r1, r3, d, L = np.asarray(P, dtype=float)
    ok = np.all(np.isfinite(P), axis=0) & (r0 > 0) & (r1 > 0) & (d > 0) & (L > 0) & (r3 >= 0)
    ok &= r0 + r3 + r1 < d
    with np.errstate(invalid="ignore"):
        spare = drive_loop(0.0, "left", r0, r1, r3, d, L).spare
    return ok & (spare >= 0)


def check_closes(design: Design) -> None:
    """Raise GeometryError naming the first condition under which no loop closes."""
    for name in PARAMS:
        v = getattr(design, name)
        if not math.isfinite(v):
            raise GeometryError(f"{name} must be finite, got {v}")
    for name in ("r0", "r1", "d", "L"):
        if getattr(design, name) <= 0:
            raise GeometryError(f"{name} must be > 0 mm, got {getattr(design, name):g}")
    if design.r3 < 0:
        raise GeometryError(f"r3 must be >= 0 mm, got {design.r3:g}")
    r0, r1, r3, d = design.r0, design.r1, design.r3, design.d
    reach_sum = r0 + r3 + r1
    if reach_sum >= d:
        raise GeometryError(
            f"roller and bearing circles touch or overlap: r0 + r3 + r1 = "
            f"{reach_sum:g} mm >= d = {d:g} mm (by {reach_sum - d:.4g} mm)"
        )
    # The spare string is smallest with the bearing farthest: crank angle 0.
    spare = drive_loop(0.0, "left", **design.as_dict()).spare
    if spare < 0:
        raise GeometryError(
            f"string too short to reach the bearing: L = {design.L:g} mm is "
            f"{-spare:.4g} mm short at crank angle 0 deg"
        )


def valid_stroke_mask(*strokes_deg):
    """check_valid_stroke's condition on arrays of strokes [deg] at once (each
    wing of Monte Carlo builds): True where every one is less than a full
    turn; NaN (a build that was not simulated) is not."""
    import numpy as np

    full = math.degrees(FULL_TURN)
    return np.logical_and.reduce([np.nan_to_num(np.asarray(s, float), nan=np.inf) < full for s in strokes_deg])


def check_valid_stroke(design: Design, stroke: float) -> None:
    """Where the closure model stops being valid: the roller turns a full turn
    or more per crank turn, so the string it winds up would wrap onto itself
    (the model takes one layer of string on the roller)."""
    if not stroke < FULL_TURN:
        raise ModelValidityError(
            f"stroke {math.degrees(stroke):.6g} deg is a full turn or more: the string would wrap onto "
            f"itself on the roller, beyond the closure model (r0 / r1 = {design.r0 / design.r1:.4g}; "
            f"the stroke grows about 112 deg per unit of it)"
        )
