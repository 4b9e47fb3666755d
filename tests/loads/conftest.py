import pytest

from optdesign.loads.model import LoadModel, Motor
from optdesign.loads.rollers import CircleRoller


@pytest.fixture(scope="module")
def model() -> LoadModel:
    """A test load in the ranges of the shipped files (every number an assumption)."""
    motor = Motor(kt=0.7, R=1.5, I0=0.08, Jm=1e-5, b=0.0, N=40, eta=0.8, eta_b=0.75, regen=0.0)
    return LoadModel(k=20.0, s0=0.02, width=5e-4, loss_factor=0.05, I_wing=4.6e-4, C_air=1.0e-5,
                     mu_b=0.003, r_bore=0.75, mu_a=0.2, r_axle=0.5, mu_s=0.0, omega0=1.0, tau0=0.1,
                     motor=motor, frequency=10.0)


@pytest.fixture(scope="module")
def circle():
    from optdesign.model import Design

    return CircleRoller(Design(1.7, 1.2, 1.9, 10.15, 34.7))
