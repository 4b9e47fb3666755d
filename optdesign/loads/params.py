"""The problem file's `loads` section as a LoadModel (units of loads/model.py)."""

import numpy as np

from ..limits import LOADS_FREQUENCY, LOADS_VOLTAGE
from ..problem.schema import Problem
from .model import LoadModel, Motor


def rod(length_mm, radius_mm, density, rho_air, cd):
    """(inertia [N mm s^2], drag coefficient [N mm s^2]) of a rod from the axis.

    Inertia m l^2 / 3 (a rod about its end). Drag: blade element, chord
    c = 2 radius, normal force 1/2 rho C_D c (r beta_dot)^2 dr at radius r, so
    torque 1/2 rho C_D c beta_dot |beta_dot| int_0^l r^3 dr = rho C_D c l^4 / 8."""
    length, radius = 1e-3 * length_mm, 1e-3 * radius_mm
    mass = density * np.pi * radius**2 * length
    inertia = mass * length**2 / 3.0  # kg m^2
    c_air = 0.5 * rho_air * cd * (2 * radius) * length**4 / 4.0  # N m s^2
    return 1e3 * inertia, 1e3 * c_air, mass


def plate(length_mm, chord_mm, mass_mg, rho_air, cd):
    """(inertia [N mm s^2], drag coefficient [N mm s^2], mass [kg]) of a flat
    plate wing of uniform mass and chord from the axis: inertia m l^2 / 3, drag
    1/2 rho C_D c beta_dot |beta_dot| int_0^l r^3 dr = rho C_D c l^4 / 8 (the
    rod's blade element with the plate's chord)."""
    length, chord, mass = 1e-3 * length_mm, 1e-3 * chord_mm, 1e-6 * mass_mg
    return 1e3 * mass * length**2 / 3.0, 1e3 * 0.5 * rho_air * cd * chord * length**4 / 4.0, mass


def wing_of(problem: Problem, kind: str):
    """(inertia, drag coefficient, mass) of the wing load ``kind``: the rod of
    loads.wing_load, or the plate wing the wingtip rule reads (wing.length)."""
    L = problem.loads
    if kind == "plate":
        w = problem.wing
        return plate(w.length, w.chord, w.mass_mg, L.air.density, w.drag_coefficient)
    w = L.wing_load
    return rod(w.length, w.radius, w.density, L.air.density, L.air.drag_coefficient)


def point_name(problem: Problem, point) -> str:
    """How a message names an operating point: its name, or its values."""
    if point.name:
        return point.name
    op = problem.loads.operating
    words = [f"{point.voltage:g} V" if point.voltage is not None else
             f"{op.frequency_hz if point.frequency_hz is None else point.frequency_hz:g} Hz"]
    if point.stiffness is not None:
        words.append(f"k {point.stiffness:g} N/mm")
    if point.pretension_um is not None:
        words.append(f"s0 {point.pretension_um:g} um")
    if point.wing is not None:
        words.append(f"{point.wing} wing")
    return ", ".join(words)


def operating_points(problem: Problem) -> list[tuple[str, LoadModel]]:
    """(name, LoadModel) of each loads.points entry; none listed: loads.operating alone."""
    op = problem.loads.operating
    if not problem.loads.points:
        return [(f"{op.frequency_hz:g} Hz" if op.drive == "frequency" else f"{op.voltage:g} V", load_model(problem))]
    out = []
    for pt in problem.loads.points:
        drive = "voltage" if pt.voltage is not None else ("frequency" if pt.frequency_hz is not None else op.drive)
        m = load_model(problem, drive, pt.frequency_hz, pt.voltage, wing=pt.wing)
        if pt.stiffness is not None:
            m = m.with_(k=pt.stiffness)
        if pt.pretension_um is not None:
            m = m.with_(s0=1e-3 * pt.pretension_um)
        out.append((point_name(problem, pt), m))
    return out


def load_model(problem: Problem, drive=None, frequency=None, voltage=None, wing=None) -> LoadModel:
    """The problem's loads model; a frequency or voltage given here (the command
    line, a sweep) is held to limits.py's bounds as the file's are (UserError).
    ``wing``: rod or plate (default loads.wing_load.model)."""
    if frequency is not None:
        LOADS_FREQUENCY.check(float(frequency), "--frequency (limits.LOADS_FREQUENCY) [Hz]")
    if voltage is not None:
        LOADS_VOLTAGE.check(float(voltage), "--voltage (limits.LOADS_VOLTAGE) [V]")
    L = problem.loads
    s, loss, mo, op = L.string, L.losses, L.motor, L.operating
    inertia, c_air, mass = wing_of(problem, wing or L.wing_load.model)
    motor = Motor(kt=mo.kt, R=mo.resistance, I0=1e-3 * mo.no_load_current,
                  Jm=1e-4 * mo.rotor_inertia,  # g cm^2 = 1e-7 kg m^2 = 1e-4 N mm s^2
                  b=mo.viscous, N=mo.gear_ratio, eta=mo.efficiency, eta_b=mo.backward_efficiency,
                  regen=1.0 if mo.regenerative else 0.0)
    return LoadModel(
        k=s.stiffness, s0=1e-3 * s.pretension_um, width=1e-3 * s.smoothing_um, loss_factor=s.loss_factor,
        I_wing=inertia, C_air=c_air, mu_b=loss.bearing_friction, r_bore=loss.bearing_bore_radius,
        mu_a=loss.axle_friction, r_axle=loss.axle_radius, mu_s=loss.race_friction, omega0=loss.smoothing_speed,
        tau0=loss.drag_torque, motor=motor, drive=drive or op.drive,
        frequency=op.frequency_hz if frequency is None else float(frequency),
        voltage=op.voltage if voltage is None else float(voltage),
        extra={"wing_mass_g": 1e3 * mass, "wing_inertia_kg_m2": 1e-3 * inertia}, bearings=L.bearings,
        **keeper_of(L.phase_keeper),
    )


def keeper_of(pk) -> dict:
    """LoadModel fields of loads.phase_keeper (None: a rigid keeper, no fields)."""
    if pk is None:
        return {}
    return {"keeper": True, "k_keeper": pk.stiffness, "r_keeper": pk.radius, "s_keeper": 1e-3 * pk.pretension_um}
