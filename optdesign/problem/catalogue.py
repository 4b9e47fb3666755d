"""Catalogues of parts a designer buys: problems/catalogue/<name>.yaml.

A catalogue is a list of entries, each a name and its dimensions [mm], with
its source named. bearings: bore, outer_diameter and width of miniature
deep-groove ball bearings; an entry sets r3 = outer_diameter / 2 and the
loads' bearing_bore_radius = bore / 2.
"""

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import yaml

from ..errors import UserError

FOLDER = Path(__file__).resolve().parents[2] / "problems" / "catalogue"


@dataclass(frozen=True)
class Bearing:
    name: str
    bore: float  # [mm]
    outer_diameter: float  # [mm]
    width: float  # [mm]

    @property
    def r3(self) -> float:
        return 0.5 * self.outer_diameter

    @property
    def bore_radius(self) -> float:
        return 0.5 * self.bore


def names() -> list[str]:
    return sorted(p.stem for p in FOLDER.glob("*.yaml"))


@lru_cache(maxsize=8)
def bearings(name: str = "bearings") -> tuple[Bearing, ...]:
    """The entries of catalogue ``name``; a malformed file is one line."""
    f = FOLDER / f"{name}.yaml"
    try:
        data = yaml.safe_load(f.read_text(encoding="utf-8"))
        if not (isinstance(data, dict) and str(data.get("source") or "").strip()):
            raise ValueError("it names no source")
        out = tuple(Bearing(str(e["name"]), *(float(e[k]) for k in ("bore", "outer_diameter", "width")))
                    for e in data["entries"])
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise UserError(f"{f}: not a bearing catalogue: {exc}") from None
    bad = [b.name for b in out if not 0 < b.bore < b.outer_diameter or b.width <= 0]
    if not out or bad:
        raise UserError(f"{f}: entries {', '.join(bad) or '(none)'} need 0 < bore < outer_diameter and width > 0")
    return out


def entries_of(bound) -> tuple[Bearing, ...]:
    """The entries a bound's ``catalogue`` (and its ``entries`` filter, checked by the schema) offers, in the catalogue's order."""
    out = bearings(bound.catalogue)
    return out if bound.entries is None else tuple(b for b in out if b.name in bound.entries)
