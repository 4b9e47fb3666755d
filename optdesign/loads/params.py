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


def load_model(problem: Problem, drive=None, frequency=None, voltage=None) -> LoadModel:
    """The problem's loads model; a frequency or voltage given here (the command
    line, a sweep) is held to limits.py's bounds as the file's are (UserError)."""
    if frequency is not None:
        LOADS_FREQUENCY.check(float(frequency), "--frequency (limits.LOADS_FREQUENCY) [Hz]")
    if voltage is not None:
        LOADS_VOLTAGE.check(float(voltage), "--voltage (limits.LOADS_VOLTAGE) [V]")
    L = problem.loads
    s, w, air, loss, mo, op = L.string, L.wing_load, L.air, L.losses, L.motor, L.operating
    inertia, c_air, mass = rod(w.length, w.radius, w.density, air.density, air.drag_coefficient)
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
        extra={"wing_mass_g": 1e3 * mass, "wing_inertia_kg_m2": 1e-3 * inertia},
    )
