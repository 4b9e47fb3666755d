"""The precision every written number is rounded to (docs/outputs.md, "Precision").

A number's quantity is read from its name: the unit after the last ``_`` of a
CSV column or JSON key (``stroke_deg``, ``x_mm``), the design's lengths by
their bare names (``r0`` ... ``L``, ``d_right``), or, for a record's ``value``,
``bound``, ``margin`` and ``sigma``, the record's own ``unit`` field. A key's
unit holds for what it contains (``stuck_slack_um: {p95: ...}``); a rate
(``..._per_mm``) is a unit of its own. A stated unit is rounded to DECIMALS;
any other number to SIGNIFICANT digits. So noise in a result's last digits
(another machine's libraries, a solver start moved by 1e-12) reaches a file
only where it straddles a rounding boundary. Every file writer (CSV and JSON in
output.py, DXF and SVG in report/cam_report.py) formats through this module.
"""

import math

import numpy as np

DECIMALS = {  # unit: decimals it is written with
    "mm": 6, "deg": 6, "um": 4,
    "N": 6, "Nmm": 6, "mJ": 6, "mW": 4, "mA": 4, "V": 6, "s": 9, "hz": 6, "Hz": 6,
    "-": 9,  # margins and residuals that are fractions
}
SIGNIFICANT = 8  # any other number
SOLVED = 9  # decimals (mm) a solver's design is taken at, before anything uses it
LENGTHS = ("r0", "r1", "r3", "d", "L", "support_function", "cam_form")  # bare names in mm
FRACTIONS = ("normalised_margin", "balance_residual_rel", "energy_balance_rel")
RECORD = ("value", "bound", "margin", "sigma")  # these take their record's ``unit``
RATE = "rate"  # a unit of its own (..._per_mm): significant digits


def unit_of(name: str) -> str | None:
    """The unit a name states, RATE, or None (it inherits its container's)."""
    if name in FRACTIONS:
        return "-"
    if "_per_" in name:
        return RATE
    if name.split("_")[0] in LENGTHS:
        return "mm"
    tail = name.rsplit("_", 1)[-1]
    return tail if "_" in name and tail in DECIMALS else None


def rounded(value: float, unit: str | None = None) -> float:
    """``value`` at its unit's precision; never -0.0; NaN and infinities as they are."""
    v = float(value)
    if not math.isfinite(v) or v == 0.0:
        return v + 0.0
    n = DECIMALS.get(unit)
    if n is None:
        n = SIGNIFICANT - 1 - math.floor(math.log10(abs(v)))
    return round(v, n) + 0.0


def solved(value: float) -> float:
    """A length a solver returned, at SOLVED decimals: what is judged, written and
    used downstream does not carry the solver's last digits (1e-13 mm on
    another machine): they reach it only across a 1e-9 mm rounding boundary."""
    return round(float(value), SOLVED) + 0.0


def text(value: float, unit: str | None = None) -> str:
    """The shortest decimal that reads back as the rounded value (no trailing ``.0``)."""
    s = repr(rounded(value, unit))
    return s[:-2] if s.endswith(".0") else s


def fixed(value: float, unit: str) -> str:
    """The rounded value with all of its unit's decimals (SVG), never ``-0.000000``."""
    return f"{rounded(value, unit):.{DECIMALS[unit]}f}"


def column(name: str, values) -> list[str]:
    """A CSV column's cells, at the precision its name states."""
    unit = unit_of(name)
    return [text(v, unit) for v in np.asarray(values, dtype=float).ravel()]


def lengths(values) -> list[float]:
    """Coordinates in mm (DXF, SVG), rounded."""
    return [rounded(v, "mm") for v in np.asarray(values, dtype=float).ravel()]


def tree(data, unit: str | None = None):
    """A JSON-ready copy of ``data`` with every float rounded by its name."""
    if isinstance(data, dict):
        own = data.get("unit") if isinstance(data.get("unit"), str) else None
        return {k: tree(v, _child(k, own, unit)) for k, v in data.items()}
    if isinstance(data, (list, tuple, np.ndarray)):
        return [tree(v, unit) for v in data]
    if isinstance(data, (bool, np.bool_)):
        return bool(data)
    if isinstance(data, (int, np.integer)):
        return int(data)
    if isinstance(data, (float, np.floating)):
        return rounded(data, unit)
    return data


def _child(key, record_unit, inherited):
    if key in RECORD and record_unit is not None:
        return record_unit
    own = unit_of(str(key))
    return inherited if own is None else own


# --- discrete decisions on computed values (docs/outputs.md lists each) -------------
TIE = 1e-9  # relative: a computed figure beats another only by more than this share of it
ANGLE_TIE = 1e-9  # rad: a computed angle's change counts as a direction only beyond this


def beats(a: float, b: float, sense: str = "min") -> bool:
    """Is ``a`` better than ``b`` by more than TIE (relative, at least 1e-9 absolute)?
    A tie keeps the earlier one: noise in the last digits cannot swap them."""
    room = TIE * max(abs(a), abs(b), 1.0)
    return a > b + room if sense == "max" else a < b - room
