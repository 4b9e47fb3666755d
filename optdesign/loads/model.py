"""The loads model, written once and evaluated as CasADi Functions.

Units inside: mm, N, s, rad, A, V, ohm; torque N mm, energy mJ (N mm), power
mW (N mm / s), inertia N mm s^2 (= 1e-3 kg m^2).

Per loop i: stretch s_i(alpha, beta) from rollers.py; elastic tension
k smax(s_i) with smax(s) = (s + sqrt(s^2 + w^2)) / 2, a smooth max(s, 0)
of width w (it adds at most k w / 2 of tension at s = 0 and k w^2 / (4 |s|)
when slack, and gives IPOPT a second derivative); a viscous term c ds/dt,
switched on with the string (smax'); the potential U = k sum P(s_i) with
P' = smax, so the elastic torques -dU/dbeta and dU/dalpha are exact for
any profile (CasADi derivatives, no moment arm written by hand).

Wing (both share beta through the phase keeper): inertia I_w each, and a
quasi-steady blade-element drag torque C_air beta_dot |beta_dot| each,
C_air = rho C_D / 2 * integral c(r) r^3 dr (Sane & Dickinson 2002; Whitney &
Wood 2010, J. Fluid Mech. 660: the drag-dominated term of the quasi-steady
model, normal force 1/2 rho C_N U^2 c dr at U = r beta_dot).

Losses: Coulomb friction lambda T at the bearing (on the crank) and at the
roller axles (on beta), smoothed through zero speed by tanh(omega / omega0);
the string's hysteresis as the viscous term; a constant drag torque on the
crank. Motor: i = (V - k_e N omega) / R (k_e = k_t in SI units), crank torque
N eta (k_t (i - I0) - J_m N omega_dot - b N omega).
"""

from dataclasses import dataclass, field, replace
from functools import cache

import casadi as ca

from ..geometry import backend as B
from ..solvers.collocation import angle_jet
from .rollers import Roller

SIDES = ("left", "right")


@dataclass(frozen=True)
class Motor:
    kt: float  # torque constant [N mm / A]; the back-EMF constant is kt / 1000 [V s / rad]
    R: float  # terminal resistance [ohm]
    I0: float  # no-load current [A]
    Jm: float  # rotor inertia [N mm s^2]
    b: float  # viscous loss [N mm s / rad]
    N: float  # gear ratio (motor turns per crank turn)
    eta: float  # gear efficiency [-]


@dataclass(frozen=True)
class LoadModel:
    k: float  # loop stiffness [N/mm]
    s0: float  # assembly pretension [mm]
    width: float  # smooth max width [mm]
    loss_factor: float  # string hysteresis loss factor [-]
    I_wing: float  # one wing about its roller axis [N mm s^2]
    C_air: float  # one wing's drag torque / beta_dot^2 [N mm s^2]
    lam: float  # Coulomb friction lever [mm]
    omega0: float  # friction smoothing speed [rad/s]
    tau0: float  # constant drag torque on the crank [N mm]
    motor: Motor
    drive: str = "frequency"  # or "voltage"
    frequency: float = 10.0  # crank frequency [Hz]: the set one, or the hysteresis' reference
    voltage: float = 2.0  # [V] under a voltage drive
    extra: dict = field(default_factory=dict, compare=False)

    def with_(self, **changes) -> "LoadModel":
        return replace(self, **changes)

    @property
    def damping(self) -> float:
        """Viscous string coefficient [N s/mm]: loss factor eta at the mismatch's
        frequency, twice the crank's (the mismatch has period pi)."""
        return self.loss_factor * self.k / (2.0 * 2.0 * 3.141592653589793 * self.frequency)

    def lossless(self) -> "LoadModel":
        return self.with_(loss_factor=0.0, C_air=0.0, lam=0.0, tau0=0.0)


def smax(s, w):
    return 0.5 * (s + B.sqrt(s * s + w * w))


def smax_slope(s, w):
    return 0.5 * (1.0 + s / B.sqrt(s * s + w * w))


def smax_energy(s, w):
    """P(s) with P' = smax (an antiderivative, P(-inf) unbounded but periodic use only)."""
    r = B.sqrt(s * s + w * w)
    return 0.25 * s * s + 0.25 * (s * r + w * w * B.asinh(s / w))


def mechanics(roller, m: LoadModel, alpha, beta, omega, v):
    """Everything at one state (CasADi symbols): tensions, torques, powers."""
    sl, sr = roller.stretches(alpha, beta, m.s0)
    s = ca.vertcat(sl, sr)
    q = ca.vertcat(alpha, beta)
    U = m.k * (smax_energy(sl, m.width) + smax_energy(sr, m.width))
    dU = ca.jacobian(U, q)  # [dU/dalpha, dU/dbeta]
    ds = ca.jacobian(s, q)  # 2 x 2
    rate = ds[:, 0] * omega + ds[:, 1] * v
    on = smax_slope(s, m.width)  # 0 slack .. 1 taut
    T_el = m.k * smax(s, m.width)
    T_d = m.damping * on * rate
    T = T_el + T_d
    grip = B.tanh(omega / m.omega0), B.tanh(v / m.omega0)
    fric = m.lam * (T_el[0] + T_el[1])
    tau_crank = dU[0] + ca.dot(T_d, ds[:, 0]) + (fric + m.tau0) * grip[0]  # the crank supplies
    Q_beta = -dU[1] - ca.dot(T_d, ds[:, 1]) - fric * grip[1] - 2.0 * m.C_air * v * ca.fabs(v)
    accel = Q_beta / (2.0 * m.I_wing)
    dissipated = (ca.dot(T_d, rate) + fric * (omega * grip[0] + v * grip[1]) + m.tau0 * omega * grip[0]
                  + 2.0 * m.C_air * ca.fabs(v) ** 3)
    energy = U + m.I_wing * v * v
    return dict(s=s, T=T, T_el=T_el, U=U, tau_crank=tau_crank, accel=accel,
                dissipated=dissipated, energy=energy)


def motor_current(m: LoadModel, omega, tau_crank, omega_dot=0.0):
    """Current for a crank torque at crank speed omega (and acceleration)."""
    mo = m.motor
    return mo.I0 + (tau_crank / (mo.N * mo.eta) + mo.Jm * mo.N * omega_dot + mo.b * mo.N * omega) / mo.kt


def crank_accel(m: LoadModel, omega, tau_crank):
    """Voltage drive: omega_dot from the motor's equation of motion."""
    mo = m.motor
    i = (m.voltage - 1e-3 * mo.kt * mo.N * omega) / mo.R
    drive = mo.N * mo.eta * (mo.kt * (i - mo.I0) - mo.b * mo.N * omega)
    return (drive - tau_crank) / (mo.N**2 * mo.eta * mo.Jm), i


STATE_NAMES = {"frequency": ("beta", "v"), "voltage": ("beta", "v", "omega")}
OUTPUTS = ("T_left", "T_right", "tau_crank", "current", "dissipated", "energy", "dt_dalpha",
           "s_left", "s_right")
FIELDS = ("k", "s0", "width", "loss_factor", "I_wing", "C_air", "lam", "omega0", "tau0",
          "frequency", "voltage")
MOTOR_FIELDS = ("kt", "R", "I0", "Jm", "b", "N", "eta")


def as_vector(m: LoadModel) -> list:
    return [getattr(m, f) for f in FIELDS] + [getattr(m.motor, f) for f in MOTOR_FIELDS]


def from_vector(P, drive: str) -> LoadModel:
    """A LoadModel whose numbers are the entries of P (numbers or CasADi)."""
    n = len(FIELDS)
    motor = Motor(**{f: P[n + i] for i, f in enumerate(MOTOR_FIELDS)})
    return LoadModel(**{f: P[i] for i, f in enumerate(FIELDS)}, motor=motor, drive=drive)


def node_rhs(roller, m: LoadModel, a, x):
    """(dx/dalpha, OUTPUTS) at crank angle a and state x (CasADi)."""
    if m.drive == "frequency":
        omega = 2 * ca.pi * m.frequency
    else:
        omega = x[2]
    mech = mechanics(roller, m, a, x[0], omega, x[1])
    if m.drive == "frequency":
        rhs = ca.vertcat(x[1], mech["accel"]) / omega
        current = motor_current(m, omega, mech["tau_crank"])
    else:
        wdot, current = crank_accel(m, omega, mech["tau_crank"])
        rhs = ca.vertcat(x[1], mech["accel"], wdot) / omega
    out = ca.vertcat(mech["T"], mech["tau_crank"], current, mech["dissipated"],
                     mech["energy"], 1.0 / omega, mech["s"])
    return rhs, out


def ode_function(roller, m: LoadModel) -> ca.Function:
    """(alpha, x) -> (dx/dalpha, outputs): the ODE in the crank angle, for the judge.

    x = [beta, v (= dbeta/dt)] at a set frequency, plus omega (= dalpha/dt)
    at a set voltage; outputs OUTPUTS: both tensions [N], the crank's torque
    [N mm], the motor current [A], the dissipated power [mW], the mechanism's
    energy (strings and wings; not the motor's rotor) [mJ], dt/dalpha [s],
    both stretches [mm]."""
    a = ca.SX.sym("alpha")
    x = ca.SX.sym("x", len(STATE_NAMES[m.drive]))
    rhs, out = node_rhs(roller, m, a, x)
    return ca.Function("loads_ode", [a, x], [rhs, out], ["alpha", "x"], ["dx", "out"])


JET = 14  # per node: (theta_t, theta_t', a, a', b, b') left and right, theta0 left and right


class JetRoller(Roller):
    """A roller known at one crank angle by its first-order jet in alpha: what
    the collocation NLP needs at fixed nodes (exact values and first alpha
    derivatives), with small expressions that build in milliseconds."""

    def __init__(self, jet):
        self.jet = jet
        self.theta0 = {"left": jet[12], "right": jet[13]}

    def taut(self, eps, side):
        j = self.jet[0:6] if side == "left" else self.jet[6:12]
        return j[0] + j[1] * eps, j[2] + j[3] * eps, j[4] + j[5] * eps


def jet_function(roller, inputs=()) -> ca.Function:
    """(a, *inputs) -> the roller's JET rows at crank angle a; ``inputs``: the
    CasADi symbols a symbolic roller's design is written in."""
    return angle_jet(lambda a: [f for side in SIDES for f in roller.taut(a, side)],
                     (roller.theta0["left"], roller.theta0["right"]), inputs)


def jets(roller, alpha) -> ca.DM:
    """JET x len(alpha): the roller's jet at each crank angle."""
    return jet_function(roller).map(len(alpha))(ca.DM(alpha).T)


@cache
def loads_node_function(drive: str) -> ca.Function:
    """(x, jet, P) -> (dx/dalpha, outputs) at one node: the collocation's piece."""
    x = ca.SX.sym("x", len(STATE_NAMES[drive]))
    jet = ca.SX.sym("jet", JET)
    P = ca.SX.sym("P", len(FIELDS) + len(MOTOR_FIELDS))
    eps = ca.SX.sym("eps")
    rhs, out = node_rhs(JetRoller(jet), from_vector(P, drive), eps, x)
    rhs, out = ca.substitute([rhs, out], [eps], [0.0])
    return ca.Function("loads_node", [x, jet, P], [rhs, out], ["x", "jet", "P"], ["dx", "out"])
