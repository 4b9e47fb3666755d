"""The mechanism: drive-string loops, both rollers, stroke and stuck/slack."""

from .closure import Loop, drive_loop
from .dimensions import PARAMS, Design, GeometryError, ModelValidityError, check_closes
from .kinematics import JUDGE_POINTS, Kinematics, simulate

__all__ = ["JUDGE_POINTS", "PARAMS", "Design", "GeometryError", "Kinematics", "ModelValidityError", "Loop",
           "check_closes", "drive_loop", "simulate"]
