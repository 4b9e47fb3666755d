"""The loads model, written once and evaluated as CasADi Functions.

Units inside: mm, N, s, rad, A, V, ohm; torque N mm, energy mJ (N mm), power
mW (N mm / s), inertia N mm s^2 (= 1e-3 kg m^2).

Strings only pull (model notes, sections 7 and 9). Per loop i: stretch s_i(alpha,
beta) from rollers.py; elastic tension T_el = k smax(s_i) with smax(s) =
(s + sqrt(s^2 + w^2)) / 2, a smooth max(s, 0) of width w (it adds at most
k w / 2 of tension at s = 0 and k w^2 / (4 |s|) when slack, and gives IPOPT a
second derivative); the potential U = k sum P(s_i) with P' = smax, so the
elastic torques -dU/dbeta and dU/dalpha are exact for any profile. The
string's hysteresis is a viscous term c ds/dt switched on with the string
(smax') and cut so that the TOTAL tension never goes below zero: T = T_el
F(z), z = on c ds/dt / T_el, F(z) = smax(1 + kappa z, eps) / smax(1, eps), a
smooth max(1 + z, 0) with F(0) = 1 (no damping force at rest), F'(0) = 1
(kappa; small damping is c ds/dt unchanged) and F(z) - 1 of the sign of z
(the damping never delivers energy). T > 0 always.

Wing (both share beta through a rigid phase keeper; their own beta_L,
beta_R with a compliant one): inertia I_w each, and a
quasi-steady blade-element drag torque C_air beta_dot |beta_dot| each,
C_air = rho C_D / 2 * integral c(r) r^3 dr (Sane & Dickinson 2002; Whitney &
Wood 2010, J. Fluid Mech. 660: the drag-dominated term of the quasi-steady
model, normal force 1/2 rho C_N U^2 c dr at U = r beta_dot).

Losses where they act (model notes, section 9). Each strand pulls along its
tangent line (rollers.py: pulls, the closure model's or the forward
simulator's tangents); per unit tension a loop pulls its bearing by g_i (the
sum of its two strands' unit vectors) and its roller by -g_i.
- Bearing: a ball bearing, torque mu_b r_bore |T_L g_L + T_R g_R| (the VECTOR
  resultant), at the relative speed of its races: the inner one turns with the
  crank, the outer one is held by the strings, turning as the mean direction
  of the two loops' pulls does (rate omega (1 - psi'), psi' = the mean
  d(angle of g_i)/dalpha).
- Axles: each roller's own loop, torque mu_a r_axle T_i |g_i| at the roller's
  speed |beta_dot|.
- Bearings per string (bearings = "per_string", the article's double-layer
  bearing: one bearing per drive string on the crank pin): bearing i carries
  its own loop's resultant |T_i g_i|, torque mu_b r_bore |T_i g_i| at its own
  races' relative speed omega (1 - psi_i'); its outer race follows its own
  loop, so no string slides on a race (no capstan term).
- Capstan (off unless mu_s > 0; shared bearing only): the outer race cannot
  follow both loops, so each loop's string slides on it at
  r3 omega |psi_L' - psi_R'| / 2 with a friction force T_i (exp(mu_s wrap) - 1),
  wrap = pi.
- Phase keeper (keeper = True; off: rigid and pulling nothing): two strings
  of stiffness k_p, wound at radius r_p on both rollers, pretension s_p; the
  wings are two degrees of freedom beta_L, beta_R and the strings stretch
  s_p +- r_p (beta_L - beta_R). They are springs in tension only with the
  drive strings' hysteresis (same loss factor), in the potential U; both pull
  each roller toward the other along the line of centres (the crossing angle
  asin(r_p / d), 7 deg, left out), so each axle carries the vector sum
  |-T_i g_i + (T_a + T_b) e_i|, friction at its own roller's speed.
- A constant drag torque tau0 on the crank; air drag on the wings.
Every Coulomb term is smoothed through zero speed by tanh(speed / omega0); the
bearing's and capstan's power is charged to the crank (its torque times
omega equals the power they dissipate), the axles' and air's to beta.

Motor and gear: the gear passes power forward at eta and backward (the load
driving the motor) at eta_b, blended by a smooth |torque| (the gear loss is
>= 0 everywhere). A supply that cannot sink current (regenerative = 0, the
default): the current is smax(i, w_i) >= 0 and what the wing returns is heat.
Set frequency: i = I0 + (G(tau_crank) / N + b N omega) / k_t, G the gear's
motor-side torque. Set voltage: i = (V - k_e N omega) / R (k_e = k_t in SI
units), crank drive N g(k_t (i - I0) - b N omega), g the gear's crank-side
torque, rotor inertia N^2 eta J_m. regenerative = 1 and eta_b = 1 / eta give
back the symmetric model of issue 8 (a test pins it).
"""

from dataclasses import dataclass, field, replace
from functools import cache

import casadi as ca
import numpy as np

from ..geometry import backend as B
from ..solvers.collocation import angle_jet
from .rollers import Roller

SIDES = ("left", "right")
TENSION_CUT = 0.3  # eps of the damping's cut F(z) (0.02 took IPOPT 18 iterations against 12)
GEAR_SMOOTHING = 1e-3  # N mm: the smooth |torque| that blends eta and eta_b
CURRENT_SMOOTHING = 1e-4  # A: width of the smooth max(i, 0) of a non-regenerative supply
LOAD_SMOOTHING = 1e-6  # N: the smooth |F| of the bearing's resultant


@dataclass(frozen=True)
class Motor:
    kt: float  # torque constant [N mm / A]; the back-EMF constant is kt / 1000 [V s / rad]
    R: float  # terminal resistance [ohm]
    I0: float  # no-load current [A]
    Jm: float  # rotor inertia [N mm s^2]
    b: float  # viscous loss [N mm s / rad]
    N: float  # gear ratio (motor turns per crank turn)
    eta: float  # gear efficiency, power forward (motor drives the crank) [-]
    eta_b: float = 0.5  # gear efficiency, power backward (the crank drives the motor) [-]
    regen: float = 0.0  # 1: the supply sinks current (regenerative), 0: current >= 0


@dataclass(frozen=True)
class LoadModel:
    k: float  # loop stiffness [N/mm]
    s0: float  # assembly pretension [mm]
    width: float  # smooth max width [mm]
    loss_factor: float  # string hysteresis loss factor [-]
    I_wing: float  # one wing about its roller axis [N mm s^2]
    C_air: float  # one wing's drag torque / beta_dot^2 [N mm s^2]
    mu_b: float  # ball bearing friction coefficient, on its bore [-]
    r_bore: float  # bearing bore radius [mm]
    mu_a: float  # roller axle friction coefficient [-]
    r_axle: float  # roller axle radius [mm]
    mu_s: float  # string on the bearing race (capstan) [-]; 0 = off
    omega0: float  # friction smoothing speed [rad/s]
    tau0: float  # constant drag torque on the crank [N mm]
    motor: Motor
    drive: str = "frequency"  # or "voltage"
    frequency: float = 10.0  # crank frequency [Hz]: the set one, or the hysteresis' reference
    voltage: float = 2.0  # [V] under a voltage drive
    bearings: str = "shared"  # one bearing under both loops, or "per_string" (the article's double layer)
    keeper: bool = False  # a compliant phase keeper (False: rigid, no pull)
    k_keeper: float = 0.0  # each phase-keeper string's stiffness [N/mm]
    r_keeper: float = 0.0  # its winding radius on each roller [mm]
    s_keeper: float = 0.0  # its pretension (stretch at beta_L = beta_R) [mm]
    extra: dict = field(default_factory=dict, compare=False)

    def with_(self, **changes) -> "LoadModel":
        return replace(self, **changes)

    def with_motor(self, **changes) -> "LoadModel":
        return replace(self, motor=replace(self.motor, **changes))

    @property
    def damping(self) -> float:
        """Viscous string coefficient [N s/mm]: loss factor eta at the mismatch's
        frequency, twice the crank's (the mismatch has period pi)."""
        return self.loss_factor * self.k / (2.0 * 2.0 * 3.141592653589793 * self.frequency)

    def frictionless(self) -> "LoadModel":
        return self.with_(mu_b=0.0, mu_a=0.0, mu_s=0.0, tau0=0.0)

    def lossless(self) -> "LoadModel":
        return self.frictionless().with_(loss_factor=0.0, C_air=0.0)

    @property
    def keeper_stiffness(self):
        """The phase keeper's torsional stiffness about beta_L - beta_R [N mm/rad]
        (None: rigid): 2 k_p r_p^2 with both its strings taut (a pretension), k_p r_p^2 with one."""
        if not self.keeper:
            return None
        return (2.0 if self.s_keeper > 0 else 1.0) * self.k_keeper * self.r_keeper**2

    def mode_frequency(self, arm: float) -> float:
        """The string-wing mode with one loop taut [Hz]: sqrt(k a^2 / (2 I_w)) / 2 pi,
        a the loop's lever arm (2 r1 for a circle), both wings on a rigid phase
        keeper; the lower mode of string_wing_modes with a compliant one."""
        if self.keeper:
            return string_wing_modes(self.k * arm * arm, self.I_wing, self.keeper_stiffness)[0]
        return (self.k * arm * arm / (2.0 * self.I_wing)) ** 0.5 / (2.0 * 3.141592653589793)


def string_wing_modes(K_s, I_wing, K_p=None) -> tuple:
    """The string-wing modes [Hz] (numbers or CasADi), K_s = k a^2 one loop's
    torsional stiffness, I_w one wing. Rigid keeper (K_p None): one loop taut,
    sqrt(K_s / (2 I_w)), and both, sqrt 2 higher. A keeper of torsional
    stiffness K_p between two wings (docs/methods.md): one loop taut, stiffness
    [[K_s + K_p, -K_p], [-K_p, K_p]], omega^2 = (K_s + 2 K_p -+ R) / (2 I_w),
    R = sqrt(K_s^2 + 4 K_p^2) (the lower written 2 K_s K_p / (I_w (K_s + 2 K_p + R)));
    both taut, [[K_s + K_p, -K_p], [-K_p, K_s + K_p]]: in phase K_s / I_w (the
    keeper unstretched), against each other (K_s + 2 K_p) / I_w. Order: one
    loop's lower, both in phase, both against each other, one loop's upper."""
    two_pi = 2.0 * np.pi
    if K_p is None:
        one = B.sqrt(K_s / (2.0 * I_wing)) / two_pi
        return one, np.sqrt(2.0) * one
    R = B.sqrt(K_s * K_s + 4.0 * K_p * K_p)
    low = B.sqrt(2.0 * K_s * K_p / (I_wing * (K_s + 2.0 * K_p + R))) / two_pi
    high = B.sqrt((K_s + 2.0 * K_p + R) / (2.0 * I_wing)) / two_pi
    return low, B.sqrt(K_s / I_wing) / two_pi, B.sqrt((K_s + 2.0 * K_p) / I_wing) / two_pi, high


def smax(s, w):
    return 0.5 * (s + B.sqrt(s * s + w * w))


def smax_slope(s, w):
    return 0.5 * (1.0 + s / B.sqrt(s * s + w * w))


def smax_energy(s, w):
    """P(s) with P' = smax (an antiderivative, P(-inf) unbounded but periodic use only)."""
    r = B.sqrt(s * s + w * w)
    return 0.25 * s * s + 0.25 * (s * r + w * w * B.asinh(s / w))


def sabs(x, w):
    return B.sqrt(x * x + w * w)


def string_tensions(T_el, on, viscous):
    """T_el F(z): the damping acts only while taut, and never makes T < 0.
    F(z) = smax(1 + kappa z, eps) / smax(1, eps), kappa = smax(1, eps) / smax'(1, eps),
    so F(0) = 1 and F'(0) = 1 exactly: a small viscous term is c ds/dt unchanged."""
    e = TENSION_CUT
    top = smax(1.0, e)
    kappa = top / smax_slope(1.0, e)
    return T_el * smax(1.0 + kappa * on * viscous / T_el, e) / top


def pull_rate(roller, alpha, side):
    """(g = the loop's pull on the bearing per unit tension (2), d(angle of g)/dalpha)."""
    gx, gy = roller.pulls(alpha, side)
    dgx, dgy = ca.jacobian(gx, alpha), ca.jacobian(gy, alpha)
    return ca.vertcat(gx, gy), (gx * dgy - gy * dgx) / (gx * gx + gy * gy)


LOSSES = ("hysteresis", "bearing", "axles", "capstan", "crank_drag", "air")


def keeper_stretches(m: LoadModel, beta_l, beta_r):
    """The two phase-keeper strings' stretches [mm]: s_p +- r_p (beta_L - beta_R)."""
    twist = m.r_keeper * (beta_l - beta_r)
    return m.s_keeper + twist, m.s_keeper - twist


def bearing_torque(m: LoadModel, T, gl, pl, gr, pr, omega):
    """(the bearings' friction torque on the crank, the pin's resultant load [N]):
    one bearing under both loops (shared), or one per loop (per_string)."""
    F = T[0] * gl + T[1] * gr  # the bearing's resultant [N]
    load_b = B.sqrt(ca.dot(F, F) + LOAD_SMOOTHING**2)
    if m.bearings == "per_string":
        M_b = 0.0
        for Ti, g, p in ((T[0], gl, pl), (T[1], gr, pr)):
            rho = 1.0 - p  # this bearing's races: the inner with the crank, the outer with its own loop
            M_b = M_b + m.mu_b * m.r_bore * Ti * B.sqrt(ca.dot(g, g)) * rho * B.tanh(omega * rho / m.omega0)
        return M_b, load_b
    rho = 1.0 - 0.5 * (pl + pr)  # bearing races' relative speed per crank speed
    return m.mu_b * m.r_bore * load_b * rho * B.tanh(omega * rho / m.omega0), load_b  # on the crank: power M_b omega


def axle_loads(m: LoadModel, T, gl, gr, T_keeper=None):
    """Each roller's axle load [N]: its own loop's pull -T_i g_i, plus with a
    keeper both keeper strings' pull toward the other roller (+x on the left)."""
    if T_keeper is None:
        return ca.vertcat(T[0] * B.sqrt(ca.dot(gl, gl)), T[1] * B.sqrt(ca.dot(gr, gr)))
    pull = T_keeper[0] + T_keeper[1]
    left = -T[0] * gl + ca.vertcat(pull, 0.0)
    right = -T[1] * gr + ca.vertcat(-pull, 0.0)
    return ca.vertcat(*(B.sqrt(ca.dot(f, f) + LOAD_SMOOTHING**2) for f in (left, right)))


def mechanics(roller, m: LoadModel, alpha, beta, omega, v):
    """Everything at one state (CasADi symbols): tensions, torques, powers.
    A compliant keeper (m.keeper): beta and v are the pairs (left, right)."""
    sl, sr = roller.stretches(alpha, beta, m.s0)
    s = ca.vertcat(sl, sr)
    if m.keeper:
        q, vel = ca.vertcat(alpha, *beta), ca.vertcat(*v)
        pa, pb = keeper_stretches(m, *beta)
        s = ca.vertcat(s, pa, pb)
        U = m.k * (smax_energy(sl, m.width) + smax_energy(sr, m.width)) + m.k_keeper * (
            smax_energy(pa, m.width) + smax_energy(pb, m.width))
        k = ca.vertcat(m.k, m.k, m.k_keeper, m.k_keeper)
        damping = m.damping / m.k * k  # the keeper's line has the drive strings' loss factor
    else:
        q = ca.vertcat(alpha, beta)
        U = m.k * (smax_energy(sl, m.width) + smax_energy(sr, m.width))
        k, damping = m.k, m.damping
    dU = ca.jacobian(U, q)  # [dU/dalpha, dU/dbeta(s)]
    ds = ca.jacobian(s, q)  # strings x coordinates
    rate = ds[:, 0] * omega + (ca.mtimes(ds[:, 1:], vel) if m.keeper else ds[:, 1] * v)
    on = smax_slope(s, m.width)  # 0 slack .. 1 taut
    T_el = k * smax(s, m.width)
    T = string_tensions(T_el, on, damping * rate)
    T_d = T - T_el
    (gl, pl), (gr, pr) = pull_rate(roller, alpha, "left"), pull_rate(roller, alpha, "right")
    M_b, load_b = bearing_torque(m, T, gl, pl, gr, pr, omega)
    load_a = axle_loads(m, T, gl, gr, T[2:] if m.keeper else None)
    if m.bearings == "per_string":
        M_s = 0.0  # each outer race follows its own loop: no string slides on it
    else:
        sigma = roller.r3 * 0.5 * (pl - pr)  # string sliding on the race per crank speed [mm/rad]
        F_s = (ca.exp(m.mu_s * B.pi) - 1.0) * (T[0] + T[1])
        M_s = F_s * sigma * B.tanh(omega * sigma / (roller.r3 * m.omega0 + 1e-9))
    drag = m.tau0 * B.tanh(omega / m.omega0)
    tau_crank = dU[0] + ca.dot(T_d, ds[:, 0]) + M_b + M_s + drag  # the crank supplies
    if m.keeper:  # each wing on its own axle and in its own air
        M_a = m.mu_a * m.r_axle * load_a * B.tanh(vel / m.omega0)
        air = m.C_air * vel * ca.fabs(vel)
        Q = -dU[1:].T - ca.mtimes(ds[:, 1:].T, T_d) - M_a - air
        accel = Q / m.I_wing
        wing_losses = (ca.dot(M_a, vel), ca.dot(air, vel))
        energy = U + 0.5 * m.I_wing * ca.dot(vel, vel)
    else:
        M_a = m.mu_a * m.r_axle * (load_a[0] + load_a[1]) * B.tanh(v / m.omega0)
        air = 2.0 * m.C_air * v * ca.fabs(v)
        Q_beta = -dU[1] - ca.dot(T_d, ds[:, 1]) - M_a - air
        accel = Q_beta / (2.0 * m.I_wing)
        wing_losses = (M_a * v, air * v)
        energy = U + m.I_wing * v * v
    losses = ca.vertcat(ca.dot(T_d, rate), M_b * omega, wing_losses[0], M_s * omega, drag * omega, wing_losses[1])
    return dict(s=s[:2], T=T[:2], T_el=T_el[:2], T_keeper=T[2:], U=U, tau_crank=tau_crank, accel=accel,
                losses=losses, dissipated=ca.sum1(losses), energy=energy, bearing_load=load_b, axle_load=load_a)


def gear_motor_torque(mo: Motor, tau):
    """Motor-side torque of a crank torque tau (> 0: the motor drives): tau / eta
    forward, tau eta_b backward, blended by a smooth |tau|."""
    a, b = 1.0 / mo.eta, mo.eta_b
    return (0.5 * (a + b) * tau + 0.5 * (a - b) * sabs(tau, GEAR_SMOOTHING)) / mo.N


def gear_crank_torque(mo: Motor, tau_m):
    """Crank-side torque of a motor torque tau_m: N eta tau_m forward, N tau_m / eta_b backward."""
    a, b = mo.eta, 1.0 / mo.eta_b
    t = mo.N * tau_m
    return 0.5 * (a + b) * t + 0.5 * (a - b) * sabs(t, GEAR_SMOOTHING)


def supply(mo: Motor, i):
    """The current a supply gives: i if it sinks current (regen = 1), else smax(i, 0)."""
    return mo.regen * i + (1.0 - mo.regen) * smax(i, CURRENT_SMOOTHING)


def motor_current(m: LoadModel, omega, tau_crank, omega_dot=0.0):
    """Current for a crank torque at crank speed omega (and acceleration); the gear's loss [mW]."""
    mo = m.motor
    tau_m = gear_motor_torque(mo, tau_crank)
    i = mo.I0 + (tau_m + mo.Jm * mo.N * omega_dot + mo.b * mo.N * omega) / mo.kt
    return supply(mo, i), omega * (mo.N * tau_m - tau_crank)


def crank_accel(m: LoadModel, omega, tau_crank):
    """Voltage drive: (omega_dot, current, gear loss [mW]) from the motor's equation of motion."""
    mo = m.motor
    i = supply(mo, (m.voltage - 1e-3 * mo.kt * mo.N * omega) / mo.R)
    tau_m = mo.kt * (i - mo.I0) - mo.b * mo.N * omega
    drive = gear_crank_torque(mo, tau_m)
    return (drive - tau_crank) / (mo.N**2 * mo.eta * mo.Jm), i, omega * (mo.N * tau_m - drive)


STATE_NAMES = {"frequency": ("beta", "v"), "voltage": ("beta", "v", "omega")}
OUTPUTS = ("T_left", "T_right", "tau_crank", "current", "dissipated", "energy", "dt_dalpha",
           "s_left", "s_right", "bearing_load", "axle_load_left", "axle_load_right", "gear_loss",
           *(f"loss_{n}" for n in LOSSES))
FIELDS = ("k", "s0", "width", "loss_factor", "I_wing", "C_air", "mu_b", "r_bore", "mu_a", "r_axle", "mu_s",
          "omega0", "tau0", "frequency", "voltage")
MOTOR_FIELDS = ("kt", "R", "I0", "Jm", "b", "N", "eta", "eta_b", "regen")


KEEPER_FIELDS = ("k_keeper", "r_keeper", "s_keeper")  # in the parameter vector only with a compliant keeper
KEEPER_STATES = ("beta_right", "v_right")  # the right wing's own angle and speed (x[0], x[1]: the left's)


def state_names(drive: str, keeper: bool = False) -> tuple:
    return STATE_NAMES[drive] + (KEEPER_STATES if keeper else ())


def parameter_count(keeper: bool = False) -> int:
    return len(FIELDS) + len(MOTOR_FIELDS) + (len(KEEPER_FIELDS) if keeper else 0)


def as_vector(m: LoadModel) -> list:
    keeper = [getattr(m, f) for f in KEEPER_FIELDS] if m.keeper else []
    return [getattr(m, f) for f in FIELDS] + [getattr(m.motor, f) for f in MOTOR_FIELDS] + keeper


def from_vector(P, drive: str, bearings: str = "shared", keeper: bool = False) -> LoadModel:
    """A LoadModel whose numbers are the entries of P (numbers or CasADi)."""
    n, nm = len(FIELDS), len(MOTOR_FIELDS)
    motor = Motor(**{f: P[n + i] for i, f in enumerate(MOTOR_FIELDS)})
    more = {f: P[n + nm + i] for i, f in enumerate(KEEPER_FIELDS)} if keeper else {}
    return LoadModel(**{f: P[i] for i, f in enumerate(FIELDS)}, motor=motor, drive=drive, bearings=bearings,
                     keeper=keeper, **more)


def node_rhs(roller, m: LoadModel, a, x):
    """(dx/dalpha, OUTPUTS) at crank angle a and state x (CasADi); with a
    compliant keeper the right wing's (beta, v) follow the drive's states."""
    if m.drive == "frequency":
        omega = 2 * ca.pi * m.frequency
    else:
        omega = x[2]
    n = len(STATE_NAMES[m.drive])
    if m.keeper:
        mech = mechanics(roller, m, a, (x[0], x[n]), omega, (x[1], x[n + 1]))
        right = ca.vertcat(x[n + 1], mech["accel"][1])
        accel = mech["accel"][0]
    else:
        mech = mechanics(roller, m, a, x[0], omega, x[1])
        right, accel = ca.DM(0, 1), mech["accel"]
    if m.drive == "frequency":
        rhs = ca.vertcat(x[1], accel, right) / omega
        current, gear = motor_current(m, omega, mech["tau_crank"])
    else:
        wdot, current, gear = crank_accel(m, omega, mech["tau_crank"])
        rhs = ca.vertcat(x[1], accel, wdot, right) / omega
    out = ca.vertcat(mech["T"], mech["tau_crank"], current, mech["dissipated"],
                     mech["energy"], 1.0 / omega, mech["s"], mech["bearing_load"], mech["axle_load"], gear,
                     mech["losses"])
    return rhs, out


PER_SIDE = 10  # theta_t, a, b, g_x, g_y and their alpha-derivatives
JET = 2 * PER_SIDE + 3  # per node: both sides, theta0 left and right, r3


class JetRoller(Roller):
    """A roller known at one crank angle by its first-order jet in alpha: what
    the collocation NLP needs at fixed nodes (exact values and first alpha
    derivatives), with small expressions that build in milliseconds."""

    def __init__(self, jet):
        self.jet = jet
        self.theta0 = {"left": jet[2 * PER_SIDE], "right": jet[2 * PER_SIDE + 1]}
        self.r3 = jet[2 * PER_SIDE + 2]

    def _side(self, eps, side, first, count):
        j = self.jet[(0 if side == "left" else PER_SIDE) + 2 * first:]
        return tuple(j[2 * i] + j[2 * i + 1] * eps for i in range(count))

    def taut(self, eps, side):
        return self._side(eps, side, 0, 3)

    def pulls(self, eps, side):
        return self._side(eps, side, 3, 2)


def jet_function(roller, inputs=(), kind=ca.MX) -> ca.Function:
    """(a, *inputs) -> the roller's JET rows at crank angle a (each side's taut
    angle, contact angle and free length, then its two pulls on the bearing, each
    with its derivative in a; then both theta0 and r3). ``inputs``: the CasADi
    symbols a symbolic roller's design is written in; ``kind``: SX for a graph
    the judge's ODE inlines."""
    return angle_jet(lambda a: [f for side in SIDES for f in (*roller.taut(a, side), *roller.pulls(a, side))],
                     (roller.theta0["left"], roller.theta0["right"], roller.r3), inputs, kind=kind)


def jets(roller, alpha) -> ca.DM | ca.MX:
    """JET x len(alpha): the roller's jet at each crank angle (numbers, or
    CasADi when the roller's design is symbolic)."""
    if hasattr(roller, "jet_values"):
        return ca.DM(roller.jet_values(np.asarray(alpha, float)))
    return jet_function(roller).map(len(alpha))(ca.DM(alpha).T)


def numeric_jet(roller):
    """alpha (numbers) -> the JET x n jet as numpy: what the judge evaluates at every step."""
    if hasattr(roller, "jet_values"):
        return roller.jet_values
    fn = jet_function(roller).expand()
    maps = {}

    def values(alpha):
        alpha = np.atleast_1d(np.asarray(alpha, float))
        if alpha.size == 1:
            return np.asarray(fn(alpha[0]))
        if alpha.size not in maps:
            maps[alpha.size] = fn.map(alpha.size)
        return np.asarray(maps[alpha.size](alpha.reshape(1, -1)))

    return values


def node_function(m: LoadModel) -> ca.Function:
    """loads_node_function for m's drive, bearings and keeper."""
    return loads_node_function(m.drive, m.bearings, m.keeper)


@cache
def loads_node_function(drive: str, bearings: str = "shared", keeper: bool = False) -> ca.Function:
    """(x, jet, P) -> (dx/dalpha, outputs) at one node: the collocation's piece,
    and the judge's right-hand side (fed the exact jet at each angle).

    x = [beta, v (= dbeta/dt)] at a set frequency, plus omega (= dalpha/dt)
    at a set voltage, plus the right wing's (beta, v) with a compliant keeper
    (then x[0], x[1] are the left wing's); P gains KEEPER_FIELDS with it;
    ``bearings``: "shared" or "per_string"; outputs OUTPUTS: both tensions [N], the crank's torque
    [N mm], the motor current [A], the dissipated power [mW], the mechanism's
    energy (strings and wings; not the motor's rotor) [mJ], dt/dalpha [s],
    both stretches [mm], the bearing's and both axles' loads [N], the gear's
    loss [mW] and the dissipated power by loss (LOSSES) [mW]."""
    x = ca.SX.sym("x", len(state_names(drive, keeper)))
    jet = ca.SX.sym("jet", JET)
    P = ca.SX.sym("P", parameter_count(keeper))
    eps = ca.SX.sym("eps")
    rhs, out = node_rhs(JetRoller(jet), from_vector(P, drive, bearings, keeper), eps, x)
    rhs, out = ca.substitute([rhs, out], [eps], [0.0])
    return ca.Function("loads_node", [x, jet, P], [rhs, out], ["x", "jet", "P"], ["dx", "out"])
