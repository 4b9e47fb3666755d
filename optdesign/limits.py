"""The one stated limit of each size, shared by the schema and the command
line options (beyond it: exit 2, one line). The upper limits keep a run
within memory and minutes on a laptop; the physical ranges (frequency,
voltage, string stiffness) are where the loads model answers in bounded time.
A float limit also refuses NaN and infinities."""

import math
import os
import stat
from dataclasses import dataclass

from .errors import UserError


def _num(x) -> str:
    """``x`` short, but never rounded (100.0001 was shown as 100)."""
    if isinstance(x, int) or float(f"{x:g}") != x:
        return repr(x)
    return f"{x:g}"


@dataclass(frozen=True)
class Limit:
    lower: float
    upper: float
    even: bool = False
    unit: str = ""  # shown after the numbers in messages

    def check(self, value, what: str):
        """``value``, or a UserError naming ``what`` (an option or a field) and the amount."""
        unit = f" {self.unit}" if self.unit else ""
        if isinstance(value, float) and not math.isfinite(value):
            raise UserError(f"{what}: must be a finite number between {_num(self.lower)} and {_num(self.upper)}{unit}, "
                            f"got {value}")
        if not self.lower <= value <= self.upper:
            raise UserError(f"{what}: must be between {_num(self.lower)} and {_num(self.upper)}{unit}, "
                            f"got {_num(value)}")
        if self.even and value % 2:
            raise UserError(f"{what}: must be even, got {value}")
        return value

    def bounds(self) -> dict:
        """The limit as pydantic Field constraints (ge, le, multiple_of): JSON Schema states it too."""
        return {"ge": self.lower, "le": self.upper, **({"multiple_of": 2} if self.even else {})}

    def text(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"[{_num(self.lower)}, {_num(self.upper)}]{unit}" + (", even" if self.even else "")


# --- input files ---------------------------------------------------------------
# A problem file is a page of YAML and a waveform a few thousand rows: 4 MiB
# holds either a hundred times over. Beyond it, or not a regular file (a
# device such as /dev/zero, a pipe): one line, before anything is read.
INPUT_FILE_BYTES = 4 * 1024 * 1024


def check_input_file(path, what: str) -> None:
    """UserError naming ``path`` unless it is a regular file of at most INPUT_FILE_BYTES
    (a missing file is left to the reader, whose error names it)."""
    try:
        st = os.stat(path)
    except OSError:
        return
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise UserError(f"{path}: cannot read {what}: {kind}")
    if st.st_size > INPUT_FILE_BYTES:
        raise UserError(f"{path}: cannot read {what}: {st.st_size} bytes, more than the {INPUT_FILE_BYTES} "
                        "a file of this kind may have")


# --- sizes -------------------------------------------------------------------
# A design's lengths: 1 nm to 1000 km, far past any mechanism, but where their
# squares neither underflow nor overflow (r0 = 1e-200 mm gave NaN figures and
# exit 0; d = 1e200 mm an 'inf mm short' string).
DESIGN_LENGTH = Limit(1e-6, 1e9, unit="mm")
SIMULATE_POINTS = Limit(8, 100_000)  # simulate --points: crank angles of one turn
SWEEP_POINTS = Limit(8, 3600)  # sweep --points: crank angles per run
SWEEP_COUNT = Limit(2, 1000)  # sweep --values START:STOP:COUNT, loads --sweep-frequency A:B:N
# The node-count rule of every crank-node NLP (cam, co-design, periodic loads): even (the right roller
# is read half a turn later), and at least FEWEST_NODES (the transcription's and the collocation's accuracy).
FEWEST_NODES = 16
CAM_NODES = Limit(FEWEST_NODES, 4000, even=True)  # cam.nodes, cam --nodes and robust.nodes
CAM_HARMONICS = Limit(1, 120)  # cam.harmonics
MARCH_STEPS = Limit(8, 20_000)  # cam.march_steps
SOLVER_NODES = Limit(8, 2000)  # solver.nodes
SOLVER_STARTS = Limit(1, 200)  # solver.starts
LOADS_NODES = Limit(FEWEST_NODES, 20_000, even=True)  # loads.operating.nodes: collocation nodes over one turn
# tolerances.samples and yield --samples: 1,000,000 builds take about 1 GB and a minute (issue 16);
# the 10,000,000 allowed before would have needed about 10 GB.
YIELD_SAMPLES = Limit(100, 1_000_000)
# name: a folder name, and its staging folder's (.staging-<pid>-<token>-<name>) must fit the 255 bytes of one
# (a longer one raised a raw OSError once the results root existed, and stopped run-all)
NAME_CHARS = 200
# Lists: a 4 MiB file held a million plots through one alias (19 CPU-hours); these are every pair and design.
PLOT_PAIRS = 12  # plots: every ordered pair of the four design variables
CAM_DESIGNS = 3  # cam.designs: baseline, optimum, robust
# robust.samples and codesign --samples: each route's Monte Carlo simulates every build's cam;
# 1,000,000 cost about 35 CPU-minutes (issue 27 item 13), 100,000 about 3.5
CODESIGN_SAMPLES = Limit(100, 100_000)
# bounds: every combination of the listed and catalogue values is one design search (ye2023: about 1 s
# each at 8 starts), so 100 values on each of four variables (1e8 searches) are refused at once
CHOICES = 200
KEEP_SAMPLES = Limit(0, 1_000_000)  # yield --keep-samples: rows of samples.csv (and points of its scatter)

# --- memory of a cam NLP -------------------------------------------------------
# Every crank node of the transcription depends on every Fourier coefficient:
# its derivatives' graph grows as nodes x harmonics, and its dense parts as
# harmonics^3. Peaks measured (RSS, ye2023, nodes/harmonics: MB): 360/6: 258,
# 360/12: 499, 360/20: 926, 720/6: 397, 120/24: 870, 360/30: about 2000; the
# estimate lies above each. At the 120 harmonics cam.harmonics allows, a cam
# reached 18.5 GB and was still growing (issue 27): so the product is checked
# before any cam is made (the problem file, --nodes, every stage that makes one).
CAM_MEMORY_MB = 4096


def cam_memory_mb(nodes: int, harmonics: int) -> float:
    """Estimated peak memory of one cam NLP (build and solve) [MB]."""
    return 110 + 0.08 * nodes * harmonics + 0.045 * harmonics**3


def check_cam_memory(nodes: int, harmonics: int, what: str) -> None:
    """UserError naming ``what`` when a cam of ``nodes`` x ``harmonics`` would need more than CAM_MEMORY_MB."""
    need = cam_memory_mb(nodes, harmonics)
    if need > CAM_MEMORY_MB:
        raise UserError(f"{what}: a cam of {harmonics} harmonics at {nodes} nodes would need about "
                        f"{need / 1024:.1f} GB, more than the {CAM_MEMORY_MB // 1024} GB a cam may use; "
                        "lower cam.harmonics or the nodes")


# --- time of an ODE --------------------------------------------------------------
# solve_ivp has no step limit: each integration (the loads' judge, its starts)
# stops after this many right-hand side calls (exit 3, naming it). ye2023's
# loads need at most 25,000 (at 0.5, 10 Hz and 3 V); a string smoothed over 1e-300 um ran for ever.
ODE_EVALUATIONS = 1_000_000

# --- physical ranges (the loads model answers inside them in bounded time) ----
# (the numbers the loads branch proposes in docs/notes-loads.md)
LOADS_FREQUENCY = Limit(0.5, 100.0, unit="Hz")  # loads.operating.frequency_hz, --frequency, --sweep-frequency
LOADS_VOLTAGE = Limit(0.001, 24.0, unit="V")  # loads.operating.voltage, --voltage (below V/R = I0 the stage says stall at once)
STRING_STIFFNESS = Limit(0.1, 1000.0, unit="N/mm")  # loads.string.stiffness
PRETENSION = Limit(-1000.0, 10_000.0, unit="um")  # loads.string.pretension_um and a point's: a stretch of 10 mm is no assembly
# loads.string.smoothing_um: the width of the smooth max(s, 0); at 1e-300 or 1e300 the judge's ODE never
# ended, at 1e-6 scipy warned (issue 27 items 6, 14); 0.01 um to 100 um (pretensions are tens of um)
LOADS_SMOOTHING = Limit(0.01, 100.0, unit="um")
# The plate wing (wing.mass_mg, chord, drag_coefficient): a flapping-wing MAV's wing, far either side
# (ye2023-flight: 200 mg, 25 mm, 3.4). At 1e300 mg the loads said "stroke 0.0 deg" with exit 0; at 1e-300
# mg the judge's Radau step raised a traceback; a flat plate's C_D is at most about 3.5.
WING_MASS = Limit(0.01, 100_000.0, unit="mg")
WING_CHORD = Limit(0.01, 1000.0, unit="mm")
WING_DRAG = Limit(0.0, 10.0)
WAVEFORM_FLAP_DEG = Limit(-360.0, 360.0, unit="deg")  # flap_deg values of a --waveform file
WAVEFORM_POINTS_MIN = 16  # rows of a --waveform file: fewer cannot set the cam's turn
WAVEFORM_TOLERANCE_MAX_DEG = 180.0  # cam.waveform_tolerance_deg and --waveform-tolerance alike (above 0)
