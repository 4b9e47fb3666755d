"""Plane geometry, written once for numpy arrays and CasADi symbols alike."""

from .tangents import Tangent, common_tangent, relative_angle, tangent_pair

__all__ = ["Tangent", "common_tangent", "relative_angle", "tangent_pair"]
