"""The one stated limit of each size, shared by the schema and the command
line options (beyond it: exit 2, one line). The upper limits keep a run
within memory and minutes on a laptop."""

from dataclasses import dataclass

from .errors import UserError


@dataclass(frozen=True)
class Limit:
    lower: int
    upper: int
    even: bool = False

    def check(self, value: int, what: str) -> int:
        """``value``, or a UserError naming ``what`` (an option or a field)."""
        if not self.lower <= value <= self.upper:
            raise UserError(f"{what}: must be between {self.lower} and {self.upper}, got {value}")
        if self.even and value % 2:
            raise UserError(f"{what}: must be even, got {value}")
        return value


SIMULATE_POINTS = Limit(8, 100_000)  # simulate --points: crank angles of one turn
SWEEP_POINTS = Limit(8, 3600)  # sweep --points: crank angles per run
SWEEP_COUNT = Limit(2, 1000)  # sweep --values START:STOP:COUNT
CAM_NODES = Limit(16, 4000, even=True)  # cam.nodes and cam --nodes
CAM_HARMONICS = Limit(1, 120)  # cam.harmonics
MARCH_STEPS = Limit(8, 20_000)  # cam.march_steps
SOLVER_NODES = Limit(8, 2000)  # solver.nodes
SOLVER_STARTS = Limit(1, 200)  # solver.starts
YIELD_SAMPLES = Limit(100, 10_000_000)  # tolerances.samples and yield --samples
# Loads (floats; proposed by the loads branch in docs/notes-loads.md): inside them the
# loads stage answers in bounded time (the judge's integration is stiff-safe) or
# fails with one line.
LOADS_FREQUENCY = Limit(0.5, 100.0)  # loads.operating.frequency_hz, --frequency, --sweep-frequency [Hz]
LOADS_VOLTAGE = Limit(0.001, 24.0)  # loads.operating.voltage, --voltage [V]; below V/R = I0 the stage says stall at once
STRING_STIFFNESS = Limit(0.1, 1000.0)  # loads.string.stiffness [N/mm]
