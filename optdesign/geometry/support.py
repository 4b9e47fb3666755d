"""Convex curves by their support function h(phi) about the origin.

h(phi) is the largest extent of the curve along n(phi) = (cos, sin). The
curve's point with outward normal n is h n + h' t, t = (-sin, cos); its radius
of curvature is h + h'' (convex iff >= 0, a linear condition in h); the arc
length from normal angle a to b is H(b) - H(a) with H' = h + h''.

Here h is a Fourier series, h = a0 + sum_k (a_k cos k phi + b_k sin k phi),
whose coefficients may be numbers or CasADi symbols.
"""

from dataclasses import dataclass

import numpy as np

from . import backend as B


@dataclass(frozen=True)
class SupportValues:
    h: object
    dh: object
    d2h: object
    arc: object


@dataclass(frozen=True)
class FourierSupport:
    a: object  # a[0..K]; a[0] is the mean radius
    b: object  # b[0..K]; b[0] unused (0)

    @property
    def order(self) -> int:
        a = self.a
        return (a.numel() if hasattr(a, "numel") else len(a)) - 1

    @classmethod
    def circle(cls, r, order=0, dx=0.0, dy=0.0) -> "FourierSupport":
        """A circle of radius r centred at (dx, dy)."""
        a = np.zeros(order + 1)
        b = np.zeros(order + 1)
        a[0] = r
        if order >= 1:
            a[1], b[1] = dx, dy
        elif dx or dy:
            raise ValueError("an off-centre circle needs order >= 1")
        return cls(a, b)

    def harmonics(self, phi):
        """[(cos k phi, sin k phi) for k = 0..K], shared by h, h', h'' and H."""
        return [(1.0 + 0.0 * phi, 0.0 * phi)] + [
            (B.cos(k * phi), B.sin(k * phi)) for k in range(1, self.order + 1)
        ]

    def at(self, phi) -> "SupportValues":
        """h, h', h'' and the arc antiderivative H at phi, from one set of harmonics."""
        h = dh = d2h = 0.0
        arc = self.a[0] * phi
        for k, (ck, sk) in enumerate(self.harmonics(phi)):
            a, b = self.a[k], (self.b[k] if k else 0.0)
            h = h + a * ck + b * sk
            dh = dh + k * (b * ck - a * sk)
            d2h = d2h - k * k * (a * ck + b * sk)
            if k >= 2:
                arc = arc + (1.0 / k - k) * (a * sk - b * ck)
        return SupportValues(h, dh, d2h, arc)

    def h(self, phi):
        return self.at(phi).h

    def dh(self, phi):
        return self.at(phi).dh

    def d2h(self, phi):
        return self.at(phi).d2h

    def radius_of_curvature(self, phi):
        v = self.at(phi)
        return v.h + v.d2h

    def arc(self, phi):
        """H(phi): an antiderivative of the radius of curvature (arc length)."""
        return self.at(phi).arc

    def offset(self, delta) -> "FourierSupport":
        """The parallel curve at distance ``delta`` outward (inward if < 0):
        support function h + delta, radius of curvature h + h'' + delta."""
        if delta == 0:
            return self
        a = np.array(self.a, dtype=float)
        a[0] += delta
        return FourierSupport(a, self.b)

    def point(self, phi):
        """(x, y) of the curve's point with outward normal angle phi."""
        h, dh = self.h(phi), self.dh(phi)
        c, s = B.cos(phi), B.sin(phi)
        return h * c - dh * s, h * s + dh * c


def support_of_points(x, y, phi):
    """Exact support function of a point set (e.g. a polyline) at angles phi."""
    return np.max(np.outer(np.cos(phi), x) + np.outer(np.sin(phi), y), axis=1)


def fit_support(x, y, order: int, samples: int = 4096) -> FourierSupport:
    """Fourier series of the support function of a closed convex polyline.

    The polyline's own support function is sampled exactly and projected on
    ``order`` harmonics (an FFT), which smooths the vertex-to-vertex steps of
    h' over about 2 pi / order: for a dense polyline of a smooth curve this
    is the curve itself to within the polyline's own sagitta."""
    phi = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    c = np.fft.rfft(support_of_points(np.asarray(x, float), np.asarray(y, float), phi)) / samples
    a = np.zeros(order + 1)
    b = np.zeros(order + 1)
    a[0] = c[0].real
    a[1:] = 2 * c[1 : order + 1].real
    b[1:] = -2 * c[1 : order + 1].imag
    return FourierSupport(a, b)
