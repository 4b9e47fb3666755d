"""mechanism.gif: the drive through one crank turn.

Gear, bearing, both drive strings (external strand, wrap on the bearing's far
side, crossed strand, and the part wound on the roller), both rollers (circles
or cams) and both wings, frame by frame. The parts are drawn as made (a line
of diameter t: the roller outline and the bearing t/2 inside the pitch
curves), the string along its centre line. Every pose comes from the closure
code (cam.frames: the poses a Study's animation holds); nothing here
re-derives a tangent. Plain Figure
objects drawn once; each frame redraws only what moves (blitting), and Pillow
writes the GIF: the same input gives the same bytes.
"""

import numpy as np
from matplotlib import cm
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import Normalize
from matplotlib.patches import Circle
from PIL import Image

from ..cam.frames import MechanismFrames
from ..model.closure import SIDES, roller_centre_x
from .style import new_figure

FPS = 12
SIZE_IN, DPI = (8.0, 3.6), 80  # 640 x 288 pixels
STRING_COLOURS = {"left": "C0", "right": "C3"}


def _rot(theta, x, y):
    c, s = np.cos(theta), np.sin(theta)
    return c * x - s * y, s * x + c * y


def _on_roller(profile, theta, cx, phi):
    """World points of the roller-frame normal angles ``phi``, roller turned by theta."""
    x, y = _rot(theta, *profile.point(np.asarray(phi, float)))
    return cx + x, y


def loop_polyline(f: MechanismFrames, side: str, i: int, n: int = 40):
    """The drive string of ``side`` at frame i, as one polyline: wound part
    from E to A, external strand A -> B, wrap on the bearing B -> C, crossed
    strand C -> D, wound part D -> E."""
    theta, psi_e, psi_c = f.poses[side][:, i]
    r3, cx = f.design.r3, roller_centre_x(side, f.design.d)
    bx, by = f.design.r0 * np.cos(f.alpha[i]), f.design.r0 * np.sin(f.alpha[i])
    ea = _on_roller(f.profile, theta, cx, np.linspace(0.0, psi_e - theta, n))
    wrap = np.linspace(psi_e, psi_c - np.pi, n)  # the far side of the bearing
    bearing = bx + r3 * np.cos(wrap), by + r3 * np.sin(wrap)
    de = _on_roller(f.profile, theta, cx, np.linspace(psi_c - theta, 0.0, n))
    return np.concatenate([ea[0], bearing[0], de[0]]), np.concatenate([ea[1], bearing[1], de[1]])


def wing_angle(f: MechanismFrames, side: str, i: int) -> float:
    """World angle of a wing spar: outward at mid-stroke, turned with its
    roller (beta_L = -(theta_L - theta_L0), beta_R = theta_R - theta_R0)."""
    return float(np.pi - f.flap["left"][i]) if side == "left" else float(f.flap["right"][i])


class MechanismPlot:
    """Two axes, the mechanism close up and the wings whole, whose artists
    are made once and moved by ``draw_frame``. ``tension`` [N], per frame,
    shape (frames,) or (frames, 2) [left, right]: the strings coloured by it
    (the loads model's hook); None: each string its plain colour."""

    def __init__(self, ax, wing_ax, f: MechanismFrames, tension=None):
        self.f, self.ax, self.wing_ax = f, ax, wing_ax
        self.tension, self.norm = _tension(tension, f.alpha.size)
        d, r0, r3, r1 = f.design.d, f.design.r0, f.part_r3, float(f.part.a[0])  # parts as made
        ax.add_patch(Circle((0, 0), r0 + 0.35 * max(r3, 0.3), fc="0.88", ec="0.55", lw=0.8))  # centre gear
        (self.arm,) = ax.plot([], [], color="0.45", lw=1.2)  # crank arm
        self.bearing = ax.add_patch(Circle((0, 0), max(r3, 0.05), fc="w", ec="k", lw=1.0))
        self.rollers, self.anchors, self.spars, self.strings, self.wings = {}, {}, {}, {}, {}
        for side in SIDES:
            (self.spars[side],) = ax.plot([], [], color="0.3", lw=2.5, solid_capstyle="butt")
            self.rollers[side] = ax.fill([0], [0], fc="0.93", ec="k", lw=1.0)[0]
            (self.anchors[side],) = ax.plot([], [], "ko", ms=3)  # E: both string ends
            (self.strings[side],) = ax.plot([], [], color=STRING_COLOURS[side], lw=1.4)
            (self.wings[side],) = wing_ax.plot([], [], color=STRING_COLOURS[side], lw=2)
            wing_ax.add_patch(Circle((roller_centre_x(side, d), 0), r1, fc="0.8", ec="k", lw=0.6))
        span = d + 1.8 * r1
        ax.set(xlim=(-span, span), ylim=(-0.56 * span, 0.56 * span), aspect="equal", xlabel="x [mm]", ylabel="y [mm]")
        reach = 1.05 * (d + f.wing_length)
        wing_ax.axvline(0, color="0.6", ls=":", lw=0.8)  # the mirror plane
        wing_ax.set(xlim=(-reach, reach), ylim=(-reach, reach), aspect="equal", xlabel="x [mm]", ylabel="y [mm]")
        self.label = ax.set_title("", fontsize=9, family="monospace")
        self.wing_label = wing_ax.set_title("", fontsize=9, family="monospace")

    def moving(self) -> list:
        """The artists that draw_frame moves (everything else is drawn once),
        among themselves in the order a full draw paints them (by zorder, then
        as added), all over the still ones (the dotted mirror plane and the
        spines lie under the wings now, not over them)."""
        per_side = [self.spars, self.rollers, self.anchors, self.strings, self.wings]
        mine = {id(a) for a in [self.arm, self.bearing, *(a[s] for a in per_side for s in SIDES)]}
        out = []
        for ax, title in ((self.ax, self.label), (self.wing_ax, self.wing_label)):
            kids = [a for a in ax.get_children() if id(a) in mine]
            out += sorted(kids, key=lambda a: a.get_zorder()) + [title]
        return out

    def draw_frame(self, i: int) -> None:
        f, d = self.f, self.f.design.d
        a = f.alpha[i]
        bx, by = f.design.r0 * np.cos(a), f.design.r0 * np.sin(a)
        self.arm.set_data([0, bx], [0, by])
        self.bearing.set_center((bx, by))
        phi = np.linspace(0, 2 * np.pi, 181)
        for j, side in enumerate(SIDES):
            theta, cx = f.poses[side][0, i], roller_centre_x(side, d)
            self.rollers[side].set_xy(np.column_stack(_on_roller(f.part, theta, cx, phi)))
            self.anchors[side].set_data(*_on_roller(f.profile, theta, cx, [0.0]))  # E, on the string's centre line
            w = wing_angle(f, side, i)
            spar = [cx, cx + f.wing_length * np.cos(w)], [0, f.wing_length * np.sin(w)]
            self.spars[side].set_data(*spar)
            self.wings[side].set_data(*spar)
            self.strings[side].set_data(*loop_polyline(f, side, i))
            if self.tension is not None:
                t = self.tension[i] if self.tension.ndim == 1 else self.tension[i, j]
                self.strings[side].set_color(cm.viridis(self.norm(t)))
        self.label.set_text(f"α = {np.degrees(a):5.1f}°  stuck/slack {1e3 * f.stuck_slack[i]:+7.1f} µm "
                            f"(peak {1e3 * np.max(np.abs(f.stuck_slack)):.1f})")
        self.wing_label.set_text(f"β_L {np.degrees(f.flap['left'][i]):+6.1f}°, "
                                 f"β_R {np.degrees(f.flap['right'][i]):+6.1f}°")


def _tension(tension, n):
    if tension is None:
        return None, None
    t = np.asarray(tension, float)
    if t.shape[0] != n or t.ndim not in (1, 2) or (t.ndim == 2 and t.shape[1] != 2):
        raise ValueError(f"tension must have shape ({n},) or ({n}, 2), got {t.shape}")
    hi = float(t.max()) if t.max() > t.min() else float(t.min()) + 1.0
    return t, Normalize(float(t.min()), hi)


def write_animation(path, f: MechanismFrames, title: str, tension=None) -> int:
    """mechanism.gif at ``path``; returns the number of frames."""
    fig, (ax, wing_ax) = new_figure(1, 2, figsize=SIZE_IN, width_ratios=[1.6, 1], constrained_layout=False)
    fig.subplots_adjust(left=0.08, right=0.97, bottom=0.15, top=0.84, wspace=0.25)  # fixed: no jitter
    FigureCanvasAgg(fig)
    fig.suptitle(f"{title}: {f.roller} rollers, one crank turn", fontsize=10)
    plot = MechanismPlot(ax, wing_ax, f, tension)
    if plot.norm is not None:
        fig.colorbar(cm.ScalarMappable(norm=plot.norm, cmap="viridis"), ax=ax, label="string tension [N]", shrink=0.8)
    fig.set_dpi(DPI)
    moving = plot.moving()
    for a in moving:
        a.set_animated(True)  # left out of the still picture
    canvas = fig.canvas
    canvas.draw()
    still = canvas.copy_from_bbox(fig.bbox)
    frames = []
    for i in range(f.alpha.size):
        plot.draw_frame(i)
        canvas.restore_region(still)
        for a in moving:
            fig.draw_artist(a)
        rgba = Image.frombuffer("RGBA", canvas.get_width_height(), bytes(canvas.buffer_rgba()), "raw", "RGBA", 0, 1)
        frames.append(rgba.convert("RGB"))
    frames[0].save(str(path), format="GIF", save_all=True, append_images=frames[1:], duration=int(1000 / FPS), loop=0)
    return f.alpha.size
