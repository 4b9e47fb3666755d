"""A prescribed flapping waveform: CSV of alpha_deg, flap_deg over one turn."""

import csv
from dataclasses import dataclass

import numpy as np

from .. import limits
from ..errors import UserError
from ..limits import WAVEFORM_FLAP_DEG


def load_waveform(path) -> tuple[np.ndarray, np.ndarray]:
    """(alpha [rad], flap [rad]); every way it can be wrong is one UserError line."""
    limits.check_input_file(path, "waveform")
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:  # utf-8-sig: drops a BOM (Excel's "CSV UTF-8")
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: cannot read waveform: {getattr(exc, 'strerror', None) or exc}") from None
    if not rows or [c.strip() for c in rows[0]] != ["alpha_deg", "flap_deg"]:
        raise UserError(f"{path}: waveform header must be 'alpha_deg,flap_deg'")
    try:
        data = np.array([[float(c) for c in r] for r in rows[1:] if r], dtype=float)
    except ValueError as exc:
        raise UserError(f"{path}: waveform: {exc}") from None
    if data.ndim != 2 or data.shape[1] != 2:
        raise UserError(f"{path}: waveform rows must have two numbers")
    if not np.all(np.isfinite(data)):
        raise UserError(f"{path}: waveform has NaN or infinite values")
    a, f = data[:, 0], data[:, 1]
    worst = f[np.argmax(np.abs(f))] if f.size else 0.0
    if not WAVEFORM_FLAP_DEG.lower <= worst <= WAVEFORM_FLAP_DEG.upper:  # 1e300 would reach IPOPT (exit 3)
        raise UserError(f"{path}: waveform flap_deg must lie in {WAVEFORM_FLAP_DEG.text()}, got {worst:g}")
    if a.size < limits.WAVEFORM_POINTS_MIN:
        raise UserError(f"{path}: waveform has {a.size} points; at least {limits.WAVEFORM_POINTS_MIN} are needed")
    if np.any(np.diff(a) <= 0):
        raise UserError(f"{path}: waveform alpha_deg must increase strictly")
    step = np.max(np.diff(a))
    if a[0] != 0 or not (360 - 2 * step <= a[-1] <= 360):
        raise UserError(f"{path}: waveform must cover one turn, alpha_deg from 0 to 360 (got {a[0]:g} to {a[-1]:g})")
    if a[-1] == 360:
        if abs(f[-1] - f[0]) > 1e-6:
            raise UserError(f"{path}: waveform is not periodic: flap at 360 ({f[-1]:g}) != flap at 0 ({f[0]:g})")
        a, f = a[:-1], f[:-1]
    else:
        jump = abs(f[0] - f[-1])
        if jump > 3 * np.max(np.abs(np.diff(f))) + 1e-9:
            raise UserError(f"{path}: waveform is not periodic: it jumps {jump:.4g} deg from its last point back to 0")
    return np.radians(a), np.radians(f)


def at_nodes(alpha_w, flap_w, alpha_nodes) -> np.ndarray:
    return np.interp(alpha_nodes, alpha_w, flap_w, period=2 * np.pi)


@dataclass(frozen=True)
class Tracking:
    """A prescribed waveform against the forward simulator's re-simulation of
    the cam at the design's string length (the one the NLP tracked it at).
    The flapping angle's zero is free (the mid-stroke angle is an assembly
    choice), so both figures are for the offset that makes the peak least."""

    alpha: np.ndarray  # crank angles of the target [rad]
    target: np.ndarray  # [rad]
    achieved: np.ndarray  # re-simulated left flapping angle there, less the offset [rad]
    offset: float  # [rad]
    peak_deg: float
    rms_deg: float
    tolerance_deg: float

    @property
    def met(self) -> bool:
        return self.peak_deg <= self.tolerance_deg

    def as_dict(self) -> dict:
        deg = np.degrees
        return {"met": self.met, "peak_error_deg": self.peak_deg, "rms_error_deg": self.rms_deg,
                "tolerance_deg": self.tolerance_deg,
                "profile": "transcription",  # the march does not track waveforms
                "judged_by": "forward simulator at the design's string length; best constant offset",
                "target": {"alpha_deg": [float(a) for a in deg(self.alpha)],
                           "flap_deg": [float(f) for f in deg(self.target)]}}


def tracking(alpha_t, target, alpha_sim, flap_sim, tolerance_deg: float) -> Tracking:
    """Peak and RMS of flap_sim - target (periodic interpolation onto the
    simulator's crank angles), for the minimax constant offset."""
    err = np.asarray(flap_sim, float) - np.interp(alpha_sim, alpha_t, target, period=2 * np.pi)
    offset = 0.5 * (err.max() + err.min())  # minimises max |err - offset|
    e = err - offset
    achieved = np.interp(alpha_t, alpha_sim, np.asarray(flap_sim) - offset, period=2 * np.pi)
    return Tracking(np.asarray(alpha_t, float), np.asarray(target, float), achieved, float(offset),
                    float(np.degrees(np.max(np.abs(e)))), float(np.degrees(np.sqrt(np.mean(e**2)))),
                    float(tolerance_deg))
