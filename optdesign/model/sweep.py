"""One-parameter studies of the closure model (the article's Figs. 7-11)."""

from dataclasses import dataclass

import numpy as np

from .. import options
from .dimensions import PARAMS, Design, GeometryError
from .kinematics import Kinematics, simulate

SWEEP_PARAMS = PARAMS + ("k_r",)  # k_r = r0 / r1, varied through r0 at fixed r1
DEFAULT_SWEEP_POINTS = 720  # crank angles per run of a sweep


def vary(design: Design, param: str, value: float) -> Design:
    if param not in SWEEP_PARAMS:
        raise ValueError(f"unknown sweep parameter {param!r}; use one of {', '.join(SWEEP_PARAMS)}")
    if param == "k_r":
        return design.with_(r0=value * design.r1)
    return design.with_(**{param: value})


@dataclass(frozen=True)
class Sweep:
    param: str
    values: np.ndarray
    runs: list[Kinematics]

    def column(self, fn) -> np.ndarray:
        return np.array([fn(k) for k in self.runs])

    @property
    def stroke_left(self) -> np.ndarray:
        return self.column(lambda k: k.stroke_left)


def sweep(design: Design, param: str, values, points: int = 720) -> Sweep:
    """Simulate every value; a value with impossible geometry names itself."""
    values = np.asarray(values, dtype=float)
    designs = []
    for v in values:
        try:
            designs.append(vary(design, param, v))
        except GeometryError as exc:
            raise GeometryError(f"{param} = {v:g}: {exc}") from None
    runs = []
    for v, d in zip(values, options.progress(designs, f"sweep {param}")):
        try:
            runs.append(simulate(d, points))
        except GeometryError as exc:  # beyond the model's validity
            raise type(exc)(f"{param} = {v:g}: {exc}") from None
    return Sweep(param, values, runs)


def fit_line(x, y) -> dict:
    """Least-squares y = K x + B (Eq. 13); y in degrees."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    K, B = np.polyfit(x, y, 1)
    rmse = float(np.sqrt(np.mean((K * x + B - y) ** 2)))
    return {"K": float(K), "B": float(B), "rmse_deg": rmse, "range": [float(x.min()), float(x.max())]}
