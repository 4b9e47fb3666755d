"""The outcome of a solve, in the manner of OpenMDAO's DriverResult."""

from dataclasses import dataclass, field

from .ipopt import Header


@dataclass
class SolveResult(Header):
    """A search's outcome. Its header sums the solves; ``success`` here means the
    solver converged AND the exact model meets every constraint."""

    objective: dict = field(default_factory=dict)  # {name, value, unit}
    design: object = None  # Design, or None when nothing usable came back
    constraints: list = field(default_factory=list)  # rows of design.constraints.evaluate
    starts: int = 1
    message: str = ""

    def violated(self) -> list:
        return [row for row in self.constraints if row["violated"]]
