"""The problem file, as pydantic models. Lengths in mm, angles in degrees.

Only ``name`` and ``design`` are required: simulate, sweep and cam need no
more. The design search reads the rest, and every section has defaults
taken from the article's Table 1 (Ye et al. 2023), so a short file still
states a complete problem.
"""

import math
import types
import typing
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator

from .. import limits, objectives_catalog
from ..limits import (
    CAM_HARMONICS,
    CAM_NODES,
    DESIGN_LENGTH,
    LOADS_FREQUENCY,
    LOADS_NODES,
    LOADS_VOLTAGE,
    MARCH_STEPS,
    PRETENSION,
    SOLVER_NODES,
    SOLVER_STARTS,
    STRING_STIFFNESS,
    WING_CHORD,
    WING_DRAG,
    WING_MASS,
    YIELD_SAMPLES,
)

VARIABLES = ("r0", "r1", "r3", "d")  # the design search's unknowns
TRADEOFF_YIELDS = (0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999)  # tolerances.tradeoff_yields' default
ROUNDNESS = 1.0  # cam.roundness' default, and CamSpec's


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)

    @field_validator("*", mode="before")
    @classmethod
    def _strict_numbers(cls, v, info):
        """YAML reads yes/true as True, which pydantic would take for 1, and
        r0: "1.7" (a quoted number) as text, which pydantic would parse: a
        number field takes numbers only."""
        annotation = cls.model_fields[info.field_name].annotation
        numeric = _numeric(annotation)
        if isinstance(v, (list, tuple)) and _numeric_items(annotation):  # bounds.r3: ["1.5", true] too
            for x in v:
                _strict_number(x)
            return v
        if numeric:
            _strict_number(v)
        return v


def _strict_number(v) -> None:
    if isinstance(v, bool):
        raise ValueError("booleans are not numbers")
    if isinstance(v, str) and _parses(v):
        raise ValueError("must be a number, not text (remove the quotes)")


def _parses(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _numeric_items(annotation) -> bool:
    """list[float], tuple[float, ...], or either or None: a list of numbers."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        return any(_numeric_items(a) for a in typing.get_args(annotation) if a is not type(None))
    return typing.get_origin(annotation) in (list, tuple) and all(
        a in (int, float, Ellipsis) for a in typing.get_args(annotation))


def _numeric(annotation) -> bool:
    """int, float, or either or None."""
    if annotation in (int, float):
        return True
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        return bool(args) and all(a in (int, float) for a in args)
    return False


class DesignBlock(Strict):
    """One drive-train geometry [mm]."""

    r0: float = Field(**DESIGN_LENGTH.bounds(), description="bearing-centre radius on the centre gear [mm]")
    r1: float = Field(**DESIGN_LENGTH.bounds(), description="roller radius [mm]")
    r3: float = Field(ge=0, le=DESIGN_LENGTH.upper, description="bearing radius [mm]; 0 = point bearing")
    d: float = Field(**DESIGN_LENGTH.bounds(), description="gear centre to roller centre [mm]")
    L: float = Field(**DESIGN_LENGTH.bounds(), description="length of one drive string [mm]")


class Envelope(Strict):
    """Size limits of the mechanism and the aircraft [mm] (Table 1)."""

    D_width: float = Field(7.5, gt=0, description="largest width across the gear [mm]")
    D_span: float = Field(25.0, gt=0, description="largest span across both rollers [mm]")
    D_flapping_span: float = Field(160.0, gt=0, description="largest wing span [mm]")
    height: float | None = Field(None, gt=0, description=(
        "largest height along the axles [mm]; a catalogue bearing's double layer (two bearings, each its width) "
        "must fit; null: no limit"))


class Wing(Strict):
    """Wing length and the wingtip-clearance rule (Eqs. 7-8)."""

    length: float = Field(65.0, gt=0, description="wing length l_w [mm]")
    redundancy: float = Field(
        0.7, gt=0, le=1, description="redundancy factor on the allowed flapping angle [-]"
    )
    clearance_reading: Literal["tip_mirror", "fixed", "none"] = Field(
        "tip_mirror",
        description=(
            "reading of theta_allow_max: tip_mirror = 2 pi - 2 arccos(d / (l_w + r1)) "
            "(a spar of length l_w + r1 reaches the mirror plane); fixed = "
            "theta_allow_max_deg; none = rule dropped, as the article's Eq. 11 does"
        ),
    )
    theta_allow_max_deg: float | None = Field(
        None, gt=0, le=360, description="allowed flapping angle when clearance_reading = fixed [deg]"
    )
    mass_mg: float | None = Field(None, **WING_MASS.bounds(), description=(
        "mass of one wing [mg]: a flat plate of length l_w from the roller axis (loads.wing_load.model: plate)"))
    chord: float | None = Field(None, **WING_CHORD.bounds(), description="mean chord of the plate wing [mm]")
    drag_coefficient: float = Field(3.4, **WING_DRAG.bounds(), description=(
        "quasi-steady C_D of the plate wing (3.4 at 90 deg angle of attack, Dickinson, Lehmann and Sane 1999) [-]"))

    @model_validator(mode="after")
    def _fixed_needs_value(self):
        if self.clearance_reading == "fixed" and self.theta_allow_max_deg is None:
            raise ValueError("clearance_reading 'fixed' needs theta_allow_max_deg")
        return self


class Stroke(Strict):
    """The required stroke (peak to peak flapping angle) [deg]."""

    target_deg: float = Field(gt=0, lt=360, description="required stroke [deg]")
    tolerance_deg: float | None = Field(
        0.5, gt=0, description="allowed error on the target [deg]; null: target is a minimum"
    )
    model: Literal["exact", "fast"] = Field(
        "exact", description="exact closure model, or the fitted law of Eq. 14 (fast)"
    )
    judged: Literal["kinematic", "loaded"] = Field("kinematic", description=(
        "the stroke the band applies to: kinematic (the closure model, the article's) or loaded (the "
        "periodic loads model at every loads.points entry; adds loaded_stroke and mode_separation)"))
    separation: float = Field(0.15, gt=0, lt=1, description=(
        "mode_separation: each crank harmonic at least this fraction of the string-wing mode away from it [-]"))
    harmonics: int = Field(4, ge=1, le=12, description="mode_separation: the crank harmonics 1..H that count")

    @model_validator(mode="after")
    def _loaded_needs_exact(self):
        if self.judged == "loaded" and self.model == "fast":
            raise ValueError("judged 'loaded' needs model 'exact' (the wingtip rule reads the exact turning points)")
        return self


class Manufacturing(Strict):
    """Smallest radii that can be made (Eq. 12) [mm]."""

    r1_min: float = Field(0.8, ge=0, description="smallest roller radius [mm]")
    r3_min: float = Field(0.8, ge=0, description="smallest bearing radius [mm]")
    min_radius_of_curvature: float = Field(
        0.3, gt=0, description="smallest radius of curvature of a cam profile [mm]"
    )


class StringLine(Strict):
    """The drive string as bought (issue 24)."""

    diameter: float = Field(0.0, ge=0, le=1.0, description=(
        "line diameter t [mm]; design radii are part radii and the line's centre line wraps at the "
        "pitch radii r1 + t/2, r3 + t/2; 0 = a line of no thickness (the article's radii are pitch radii)"))
    tolerance: float = Field(0.0, ge=0, le=0.5, description=(
        "error of the line diameter, +-t [mm], distributed as tolerances.distribution: one spool, so every "
        "pitch radius r1, r3 moves by half of it (Monte Carlo, first-order sigmas and back-offs; the co-design "
        "NLP's p95 leaves it out)"))


def _bound_schema(schema: dict) -> None:
    """JSON Schema of a Bound as a file may write it: an interval, or one of the other forms alone."""
    schema.pop("required", None)
    schema["anyOf"] = [{"required": ["lower", "upper"]}, *({"required": [k]} for k in CHOICES)]


def _bounds_schema(schema: dict) -> None:
    """Each variable of Bounds may also be a plain list of values."""
    for name, prop in schema["properties"].items():
        if name != "L":
            ref = prop.pop("$ref")
            prop["anyOf"] = [{"$ref": ref}, {"type": "array", "items": {"type": "number"}, "minItems": 1}]


class Bound(Strict):
    """Search interval of one variable [mm]; or one value, a list of values, or a catalogue's entries."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True, json_schema_extra=_bound_schema)

    lower: float = Field(ge=0, description="[mm]")
    upper: float = Field(ge=0, description="[mm]")  # a fixed pin r3 = 0 has lower = upper = 0
    fixed: float | None = Field(None, ge=0, description="the variable takes this value (lower = upper = it) [mm]")
    values: list[float] | None = Field(
        None, min_length=1, max_length=100, description="the search tries each value (also written as a plain list) [mm]")
    catalogue: str | None = Field(
        None, description="the search tries each entry of problems/catalogue/<name>.yaml (r3: bearings)")
    entries: list[str] | None = Field(
        None, min_length=1, max_length=100, description="with catalogue: only these entries, by name")

    @model_validator(mode="before")
    @classmethod
    def _plain_list(cls, data):
        return {"values": data} if isinstance(data, list) else data

    @field_validator("catalogue")
    @classmethod
    def _known(cls, v):
        from .catalogue import names

        if v is not None and v not in names():
            raise ValueError(f"unknown catalogue {v!r} (known: {', '.join(names())})")
        return v

    @field_validator("entries", mode="before")
    @classmethod
    def _names(cls, v):
        """YAML reads 681 unquoted as a number: a whole number names the entry it spells."""
        if isinstance(v, list):
            return [str(e) if isinstance(e, int) and not isinstance(e, bool) else e for e in v]
        return v

    @model_validator(mode="after")
    def _ordered(self):
        given = [k for k in CHOICES if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError(f"give one of {', '.join(CHOICES)}, not {' and '.join(given)}")
        if self.fixed is not None:
            if not self.lower <= self.fixed <= self.upper:
                raise ValueError(f"fixed {self.fixed:g} lies outside the bounds [{self.lower:g}, {self.upper:g}]")
            object.__setattr__(self, "lower", self.fixed)  # a fixed variable: equal bounds
            object.__setattr__(self, "upper", self.fixed)
        elif self.lower >= self.upper:
            raise ValueError(f"lower ({self.lower:g}) must be below upper ({self.upper:g})")
        if self.entries is not None:
            self._check_entries()
        twice = sorted({v for v in self.values or () if self.values.count(v) > 1})
        if twice:  # as entries: one choice searched twice, two rows of one name in choices.csv
            raise ValueError(f"values: {', '.join(f'{v:g}' for v in twice)} given twice")
        outside = [v for v in self.values or () if not self.lower <= v <= self.upper]
        if outside:
            raise ValueError(f"values {', '.join(f'{v:g}' for v in outside)} lie outside the bounds "
                             f"[{self.lower:g}, {self.upper:g}]")
        return self


    def _check_entries(self) -> None:
        from .catalogue import bearings

        if self.catalogue is None:
            raise ValueError("entries: name entries of a catalogue (give catalogue: bearings beside)")
        known = [b.name for b in bearings(self.catalogue)]
        unknown = [e for e in self.entries if e not in known]
        twice = sorted({e for e in self.entries if self.entries.count(e) > 1})
        if unknown or twice:
            raise ValueError(f"entries: {', '.join(map(repr, unknown))} not in catalogue {self.catalogue} "
                             f"(known: {', '.join(known)})" if unknown else f"entries: {', '.join(twice)} given twice")


CHOICES = ("fixed", "values", "catalogue")  # a Bound's other forms than an interval


class Bounds(Strict):
    """Search bounds of the design variables and the string length [mm].

    A variable may instead be fixed ({fixed: 1.5}), a list of values, or a
    catalogue ({catalogue: bearings}); the interval then defaults to the one below."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True, json_schema_extra=_bounds_schema)

    r0: Bound = Field(Bound(lower=0.5, upper=5.0), description="bearing-centre radius, default [0.5, 5] [mm]")
    r1: Bound = Field(Bound(lower=0.5, upper=4.0), description="roller radius, default [0.5, 4] [mm]")
    r3: Bound = Field(Bound(lower=0.0, upper=4.0), description="bearing radius, default [0, 4] [mm]")
    d: Bound = Field(Bound(lower=3.0, upper=20.0), description="roller distance, default [3, 20] [mm]")
    L: Bound = Field(Bound(lower=10.0, upper=60.0), description="string length, default [10, 60] [mm]")

    @model_validator(mode="before")
    @classmethod
    def _default_interval(cls, data):
        """A fixed, listed or catalogue variable keeps the default interval unless it gives one."""
        if not isinstance(data, dict):
            return data
        out = dict(data)
        for name, raw in data.items():
            raw = {"values": raw} if isinstance(raw, list) else raw
            field = cls.model_fields.get(name)
            if field is not None and isinstance(raw, dict) and any(k in raw for k in (*CHOICES, "entries")):
                out[name] = {"lower": field.default.lower, "upper": field.default.upper, **raw}
        return out

    @model_validator(mode="after")
    def _choices_where_they_apply(self):
        if any(getattr(self.L, k) is not None for k in CHOICES):
            raise ValueError("L: the string length follows from the design; it takes an interval only")
        for name in VARIABLES:
            if name != "r3" and getattr(self, name).catalogue is not None:
                raise ValueError(f"{name}: a catalogue gives bearings, so r3 (the outer radius) only")
        counts = [(n, _count(getattr(self, n))) for n in VARIABLES if _count(getattr(self, n)) > 1]
        if math.prod(c for _, c in counts) > limits.CHOICES:
            raise ValueError(f"{' x '.join(f'{c} ({n})' for n, c in counts)} = {math.prod(c for _, c in counts)} "
                             f"choices, each a design search: at most {limits.CHOICES}")
        return self


def _count(bound: Bound) -> int:
    """How many choices a bound gives (1: an interval or a fixed value)."""
    if bound.catalogue is not None:
        from .catalogue import entries_of

        return len(entries_of(bound))
    return len(bound.values) if bound.values is not None else 1


class Solver(Strict):
    """Settings of the design search (and of the cam's IPOPT solve)."""

    starts: int = Field(8, ge=SOLVER_STARTS.lower, le=SOLVER_STARTS.upper, description="multi-start count (the first is the baseline)")
    seed: int = Field(0, ge=0, description="seed of the other starts")
    max_iter: int = Field(300, ge=1, description="IPOPT iteration limit per start")
    nodes: int = Field(90, ge=SOLVER_NODES.lower, le=SOLVER_NODES.upper, description="crank nodes over half a turn for stuck/slack")


class Cam(Strict):
    """Settings of the cam synthesis (`optdesign cam`)."""

    designs: list[Literal["optimum", "baseline", "robust"]] = Field(
        default_factory=lambda: ["optimum"], max_length=limits.CAM_DESIGNS,
        description="designs that make optimize gives a cam"
    )
    nodes: int = Field(360, **CAM_NODES.bounds(), description="crank nodes of the transcription (even)")
    harmonics: int = Field(6, ge=CAM_HARMONICS.lower, le=CAM_HARMONICS.upper, description="Fourier order K of the support function")
    stroke_tolerance_deg: float = Field(0.5, gt=0, description="cam stroke within this of the circle's [deg]")
    min_radius: float | None = Field(None, gt=0, description="the profile contains this disc [mm]; default 0.5 r1")
    max_radius: float | None = Field(
        None, gt=0, description="the profile lies inside this disc [mm]; default min(1.5 r1, d - r0 - r3 - 0.1)"
    )
    smoothing: float = Field(1e-3, ge=0, description="weight of the smoothness term [-]")
    roundness: float = Field(
        ROUNDNESS, ge=0,
        description=(
            "weight keeping the part no string touches on the circle [-]; at ye2023's Table 2, "
            "1.0 costs 0.9% of peak and shrinks that part's bulge from 0.59 to 0.06 mm"
        ),
    )
    max_wrap_turns: float = Field(
        1.0, gt=0, le=3,
        description=("each strand's wrap on its roller from its anchor, at most this many turns [-]: a "
                     "longer wrap would stack the string on itself, which the model does not hold"),
    )
    axle_wall: float = Field(
        0.2, ge=0, le=2,
        description=("wall the profile keeps around its axle [mm]: the least distance from the axis is at "
                     "least loads.losses.axle_radius + this, and at least manufacturing.r1_min"),
    )
    march_steps: int = Field(360, ge=MARCH_STEPS.lower, le=MARCH_STEPS.upper, description="steps of the article's march (baseline)")
    waveform_tolerance_deg: float = Field(
        1.0, gt=0, le=limits.WAVEFORM_TOLERANCE_MAX_DEG,
        description=("largest peak error of the re-simulated left flapping angle against a --waveform target "
                     "(best constant offset) [deg]; beyond it the cam exits 3"),
    )



# --- loads (optdesign loads; model notes section 7) ----------------------------


class StringLoad(Strict):
    """The drive strings as springs in tension only."""

    stiffness: float = Field(20.0, **STRING_STIFFNESS.bounds(),
                             description="one loop's stiffness k = EA / length, frame compliance in series [N/mm]")
    pretension_um: float = Field(20.0, **PRETENSION.bounds(), description="assembly pretension s0: stretch at the taut angle [um]")
    loss_factor: float = Field(0.05, ge=0, description="hysteresis loss factor of the string (viscous, at twice the crank frequency) [-]")
    smoothing_um: float = Field(0.5, **limits.LOADS_SMOOTHING.bounds(), description="width of the smooth max(s, 0) [um]")


class WingLoad(Strict):
    """What each roller carries: a rod (or a wing of that size) from the roller axis."""

    model: Literal["rod", "plate"] = Field("rod", description=(
        "rod: the rod below; plate: the problem's wing (a flat plate of wing.length, wing.mass_mg and "
        "wing.chord, drag coefficient wing.drag_coefficient), the wing the wingtip rule reads"))

    length: float = Field(80.0, gt=0, description="rod length from the roller axis [mm]")
    radius: float = Field(0.75, gt=0, description="rod radius [mm]; the chord is 2 radius")
    density: float = Field(1550.0, gt=0, description="rod material density [kg/m^3]")


class Air(Strict):
    """The air the wing load moves in (blade-element drag)."""

    density: float = Field(1.2, ge=0, description="air density [kg/m^3]")
    drag_coefficient: float = Field(1.1, ge=0, description="C_D of the rod in cross-flow [-]")


class Losses(Strict):
    """Friction where it acts (model notes section 9), and a constant drag."""

    bearing_friction: float = Field(0.003, ge=0, le=1, description=(
        "ball bearing friction coefficient mu_b: torque mu_b r_bore times the magnitude of the vector "
        "resultant of the four strand forces [-]"))
    bearing_bore_radius: float = Field(0.75, ge=0, description="bearing bore radius r_bore [mm]")
    axle_friction: float = Field(0.2, ge=0, le=1, description=(
        "roller axle friction coefficient mu_a: torque mu_a r_axle times the magnitude of the resultant "
        "of the roller's own two strand forces [-]"))
    axle_radius: float = Field(0.5, ge=0, description="roller axle (pin) radius r_axle [mm]")
    race_friction: float = Field(0.0, ge=0, le=1, description=(
        "capstan friction mu_s of the strings sliding on the bearing's race; 0 = off [-]"))
    smoothing_speed: float = Field(1.0, gt=0, description="friction smoothed by tanh(speed / this) [rad/s]")
    drag_torque: float = Field(0.0, ge=0, description="constant drag torque on the crank [N mm]")


class MotorBlock(Strict):
    """A DC motor and gear (an 8 mm coreless class by default)."""

    kt: float = Field(0.7, gt=0, description="torque constant [mN m/A]")
    resistance: float = Field(1.5, gt=0, description="terminal resistance [ohm]")
    no_load_current: float = Field(80.0, ge=0, description="no-load current I0 [mA]")
    rotor_inertia: float = Field(0.1, ge=0, description="rotor inertia [g cm^2]")
    viscous: float = Field(0.0, ge=0, description="viscous loss b [N mm s/rad]")
    gear_ratio: float = Field(40.0, gt=0, description="motor turns per crank turn [-]")
    efficiency: float = Field(0.8, gt=0, le=1, description="gear efficiency, power forward (motor drives the crank) [-]")
    backward_efficiency: float = Field(0.75, gt=0, le=1, description=(
        "gear efficiency, power backward (the wing drives the motor) [-]"))
    regenerative: bool = Field(False, description=(
        "the supply sinks current (true); false: current >= 0, what the wing returns is heat"))

    @field_validator("regenerative", mode="before")
    @classmethod
    def _true_or_false(cls, v):
        """YAML's true/false only (pydantic would also take 1, "yes" or "on")."""
        if not isinstance(v, bool):
            raise ValueError("regenerative must be true or false")
        return v


class Operating(Strict):
    """The operating point: a set crank frequency or a set motor voltage."""

    drive: Literal["frequency", "voltage"] = Field("frequency", description="set crank frequency, or set motor voltage")
    frequency_hz: float = Field(10.0, **LOADS_FREQUENCY.bounds(),
                                description="crank frequency (and the hysteresis' reference) [Hz]")
    voltage: float = Field(2.0, **LOADS_VOLTAGE.bounds(), description="motor voltage under a voltage drive [V]")
    nodes: int = Field(360, **LOADS_NODES.bounds(), description="collocation nodes over one crank turn (even)")


class Point(Strict):
    """One operating point of the design (stroke.judged: loaded); what it leaves out is loads.operating's."""

    name: str | None = Field(None, max_length=60, description=(
        "how messages name it (visible text, no line breaks); default from its values, so two unnamed "
        "points differ in them"))
    frequency_hz: float | None = Field(None, **LOADS_FREQUENCY.bounds(), description="a set crank frequency [Hz]")
    voltage: float | None = Field(None, **LOADS_VOLTAGE.bounds(), description="a set motor voltage [V]")
    stiffness: float | None = Field(None, **STRING_STIFFNESS.bounds(), description="loop stiffness here [N/mm]")
    pretension_um: float | None = Field(None, **PRETENSION.bounds(), description="assembly pretension here [um]")
    wing: Literal["rod", "plate"] | None = Field(None, description="wing load here (loads.wing_load.model)")

    @field_validator("name")
    @classmethod
    def _printable(cls, v):
        """A message names the point in its one line: no line breaks or other control characters, not blank."""
        if v is not None and (not v.strip() or any(ord(ch) < 32 or ord(ch) == 127 for ch in v)):
            raise ValueError(f"{v!r}: a point's name is printed in one-line messages: give visible text "
                             "without line breaks or control characters")
        return v

    @model_validator(mode="after")
    def _one_drive(self):
        if self.frequency_hz is not None and self.voltage is not None:
            raise ValueError("give frequency_hz or voltage, not both")
        return self


class PhaseKeeper(Strict):
    """The phase-keeper strings as springs (absent: a rigid keeper that pulls nothing):
    two strings wound at ``radius`` on both rollers; each wing its own angle."""

    stiffness: float = Field(**STRING_STIFFNESS.bounds(), description=(
        "each phase-keeper string's stiffness EA / length, frame compliance in series [N/mm]"))
    radius: float = Field(gt=0, le=10.0, description=(
        "the strings' winding radius on each roller [mm]: above loads.losses.axle_radius, and 2 r below "
        "design.d and bounds.d.lower (the two hubs must not overlap)"))
    pretension_um: float = Field(20.0, **PRETENSION.bounds(), description=(
        "each string's stretch with the wings in phase [um]; > 0: both taut, the keeper's torsional "
        "stiffness 2 k r^2, else k r^2"))


class Loads(Strict):
    """The loads model's numbers (one section: the design search never reads them
    unless its objective is a loads one)."""

    bearings: Literal["shared", "per_string"] = Field("shared", description=(
        "shared: one bearing on the crank pin under both loops' resultant; per_string: the article's "
        "double-layer bearing, one bearing per drive string, each under its own loop's pull and at its "
        "own races' speed (no string slides on a race: loads.losses.race_friction unused)"))
    phase_keeper: PhaseKeeper | None = Field(None, description=(
        "the phase-keeper strings' compliance and pull on the roller axles; absent: rigid, no pull"))

    string: StringLoad = StringLoad()
    wing_load: WingLoad = WingLoad()
    air: Air = Air()
    losses: Losses = Losses()
    motor: MotorBlock = MotorBlock()
    operating: Operating = Operating()
    points: list[Point] = Field(default_factory=list, max_length=12, description=(
        "operating points a loaded design must hold at (stroke.judged: loaded); none: loads.operating alone"))

    @model_validator(mode="after")
    def _race_friction_used(self):
        """per_string: no string slides on a race, so a race friction would be dropped unsaid."""
        if self.bearings == "per_string" and self.losses.race_friction > 0:
            raise ValueError(f"losses.race_friction: {self.losses.race_friction:g} is unused under bearings: "
                             "per_string (each string rolls with its own bearing's race, none slides): "
                             "give 0, or bearings: shared")
        return self

    @model_validator(mode="after")
    def _points_named_once(self):
        names = [p.name for p in self.points if p.name is not None]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:  # messages and records name a point by its name: two of one name could not be told apart
            raise ValueError(f"points: the name {twice[0]!r} is given to more than one point")
        seen = {}
        for i, p in enumerate(self.points):  # unnamed, the same values: one point judged twice, named alike
            key = tuple(sorted(p.model_dump(exclude={"name"}).items()))
            if p.name is None and key in seen:
                raise ValueError(f"points.{i}: the same operating point as points.{seen[key]} "
                                 "(give it other values, or a name)")
            seen.setdefault(key, i) if p.name is None else None
        return self

class Assembly(Strict):
    """The phase a person sets between the two rollers: each build's best or the nominal one, within +-P."""

    phase: Literal["adjusted", "fixed"] = Field(
        "adjusted",
        description=("adjusted: each build is re-phased to its best phase (its strings' lengths taken up); "
                     "fixed: the nominal phase and string lengths stay, no build is re-centred"),
    )
    precision_deg: float = Field(
        0.0, ge=0, le=10,
        description=("P: the phase set by hand lands uniformly within +-P of the aimed one [deg]; "
                     "0 is perfect adjustment"),
    )


class Tolerances(Strict):
    """Manufacturing tolerances of the built parts: Monte Carlo yield and the robust search."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True, populate_by_name=True)

    r0: float = Field(0.005, ge=0, le=1, description="error of r0, +-t [mm]")
    r1: float = Field(0.005, ge=0, le=1, description="error of r1, +-t [mm]")
    r3: float = Field(0.005, ge=0, le=1, description="error of r3, +-t [mm]")
    d: float = Field(0.005, ge=0, le=1, description="error of d, +-t [mm]")
    L: float = Field(0.005, ge=0, le=5, description="error of L (string stretch, assembly), +-t [mm]")
    distribution: Literal["uniform", "normal"] = Field(
        "uniform", description="uniform on +-t, or normal with sigma = t/3"
    )
    samples: int = Field(20000, ge=YIELD_SAMPLES.lower, le=YIELD_SAMPLES.upper,
                         description="Monte Carlo samples of the final verdict")
    seed: int = Field(0, ge=0, description="seed of the Monte Carlo samples")
    target_yield: float = Field(
        0.95, gt=0, lt=1, alias="yield", description="yield the robust design must reach [-]"
    )
    parts: Literal["independent", "shared"] = Field(
        "independent",
        description=("independent: the bearing (r0, r3) is one part, each roller draws its own r1 and d, each "
                     "string its own L; shared: one error per dimension for both sides (the older model)"),
    )
    assembly: Assembly = Field(
        Assembly(),
        description=("how each build's rollers are phased (model notes, section 8); the plain forms "
                     "'adjusted' and 'fixed' read as {phase: adjusted or fixed, precision_deg: 0}"),
    )

    @field_validator("assembly", mode="before")
    @classmethod
    def _plain_assembly(cls, v):
        return {"phase": v} if isinstance(v, str) else v

    cam_form: float = Field(
        0.0, ge=0, le=0.5,
        description=("a cam's form error: each roller's profile gets random harmonics 2..cam_form_harmonics "
                     "of its support function, whose largest normal deviation is uniform in [0, t] [mm]"),
    )
    cam_form_harmonics: int = Field(8, ge=2, le=48, description="highest harmonic K of the cam's form error [-]")
    tradeoff_yields: tuple[float, ...] = Field(
        TRADEOFF_YIELDS, min_length=1, max_length=20,
        description="target yields of tradeoff.csv, rising: the robust optimum that meets each on the quick sample [-]",
    )

    @field_validator("tradeoff_yields")
    @classmethod
    def _rising_yields(cls, v):
        if any(not 0 < y < 1 for y in v):
            raise ValueError("each yield must lie strictly between 0 and 1")
        if any(b <= a for a, b in zip(v, v[1:])):
            raise ValueError("yields must rise")
        return v


class RobustSettings(Strict):
    """What the robust search and the co-design optimise (issue 13)."""

    objective: Literal["nominal", "p95"] = Field(
        "p95",
        description=("stuck/slack the robust co-design minimises: nominal = the nominal build's peak; p95 = the "
                     "95th percentile of the built peak, first order (nominal + 1.645 sigma, exact derivatives "
                     "with respect to every part's error), judged by the Monte Carlo"),
    )
    nodes: int = Field(72, **CAM_NODES.bounds(),
                       description="crank nodes of the co-design NLP over a turn (even); the forward simulator judges at 360")
    samples: int = Field(2000, **limits.CODESIGN_SAMPLES.bounds(),
                         description="Monte Carlo builds that judge each co-design route (forward simulator)")
    loaded_band: Literal["judged", "held"] = Field(
        "judged",
        description=("stroke.judged: loaded: judged = the co-design NLP holds the cam's kinematic band and the loads "
                     "stage judges its loaded stroke at every loads.points entry (a route outside the band is not "
                     "kept); held = the NLP also carries the loaded stroke of each point as rows (loaded_stroke at "
                     "<point>: 40-node collocations on the cam; minutes of IPOPT: 9 of ye2023-flight's 10.6)"),
    )


class Problem(Strict):
    """A prototype: what it must do, and the baseline design."""

    _as_read: "Problem | None" = PrivateAttr(None)  # the file's part radii, when problem.pitch moved them

    name: str = Field(
        pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", max_length=limits.NAME_CHARS, description="results go to results/<name>/"
    )
    sources: list[str] = Field(default_factory=list, description="citations for the numbers")
    notes: str | None = Field(default=None, description="free text")
    design: DesignBlock = Field(description="the baseline design: what simulate runs, and what the optimum is compared with")
    envelope: Envelope = Envelope()
    wing: Wing = Wing()
    stroke: Stroke | None = Field(None, description="required stroke; default: the baseline's")
    collision_margin: float = Field(
        0.75, gt=0, le=1, description="r0 + r3 + r1 <= collision_margin * d (Eq. 10) [-]"
    )
    manufacturing: Manufacturing = Manufacturing()
    string: StringLine = StringLine()
    bounds: Bounds = Bounds()
    objective: Literal[objectives_catalog.NAMES] = Field(
        "min_mismatch", description=objectives_catalog.describe())
    solver: Solver = Solver()
    cam: Cam = Cam()
    loads: Loads = Loads()
    tolerances: Tolerances = Tolerances()
    robust: RobustSettings = RobustSettings()
    plots: list[tuple[Literal[VARIABLES], Literal[VARIABLES]]] = Field(
        default_factory=lambda: [("r1", "r3"), ("r0", "r1")], max_length=limits.PLOT_PAIRS,
        description="variable pairs of the feasible-region plots",
    )

    @model_validator(mode="after")
    def _keeper_fits(self):
        """The keeper strings wind on a hub of loads.phase_keeper.radius on each roller: the
        hub lies outside the roller's axle, and the two hubs, d apart, do not overlap."""
        k = self.loads.phase_keeper
        if k is None:
            return self
        axle = self.loads.losses.axle_radius
        if k.radius <= axle:
            raise ValueError(f"loads.phase_keeper.radius: {k.radius:g} mm lies inside the roller's axle "
                             f"(loads.losses.axle_radius {axle:g} mm), by {axle - k.radius:.4g} mm")
        d = min(self.design.d, self.bounds.d.lower)
        if 2 * k.radius >= d:
            where = "design.d" if d == self.design.d else "bounds.d.lower"
            raise ValueError(f"loads.phase_keeper.radius: {k.radius:g} mm: the two rollers' keeper hubs overlap "
                             f"at {where} = {d:g} mm{'' if where == 'design.d' else ', where the search may put the rollers'} "
                             f"(2 r >= d), by {2 * k.radius - d:.4g} mm")
        return self

    @model_validator(mode="after")
    def _held_band_loaded(self):
        """robust.loaded_band: held puts loaded rows in the co-design NLP: without a loaded stroke it would be dropped unsaid."""
        if self.robust.loaded_band == "held" and self.stroke.judged != "loaded":
            raise ValueError("robust.loaded_band: held applies under stroke.judged: loaded only (there is no "
                             "loaded band to hold here): remove it, or judge the stroke loaded")
        return self

    @model_validator(mode="after")
    def _tolerance_not_loaded(self):
        """max_tolerance centres the design in the tolerance LP, which under a loaded
        stroke holds the sizing rules only: its steps leave the loaded band, and
        each rejected step costs a loads judge (issue 27: past 300 s)."""
        if self.objective == "max_tolerance" and self.stroke.judged == "loaded":
            raise ValueError("objective: max_tolerance is not supported under stroke.judged: loaded: its tolerance LP "
                             "linearises the sizing rules, not the loaded stroke band, so its centring leaves "
                             "the band; use max_margin, the search it starts from")
        return self

    @model_validator(mode="after")
    def _plate_wing_stated(self):
        """A plate wing load needs the wing's mass and chord (no default: a wing is a design fact)."""
        plates = self.loads.wing_load.model == "plate" or any(p.wing == "plate" for p in self.loads.points)
        if plates and (self.wing.mass_mg is None or self.wing.chord is None):
            missing = " and ".join(f"wing.{n}" for n in ("mass_mg", "chord") if getattr(self.wing, n) is None)
            raise ValueError(f"{missing}: a plate wing load (loads.wing_load.model or a point's wing: plate) "
                             "needs the wing's mass and chord")
        return self
