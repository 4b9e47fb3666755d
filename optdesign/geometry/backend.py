"""Elementary functions that work on numpy arrays and on CasADi SX/MX/DM.

Every formula in geometry/ and model/ is written with these, so the numeric
path (vectorised over crank angles) and the symbolic path (inside the NLPs)
are one definition.
"""

import casadi as ca
import numpy as np

_CASADI = (ca.SX, ca.MX, ca.DM)
pi = np.pi


def is_symbolic(*xs) -> bool:
    return any(isinstance(x, _CASADI) for x in xs)


def _dispatch(np_fn, ca_fn):
    def fn(*xs):
        return ca_fn(*xs) if is_symbolic(*xs) else np_fn(*xs)

    fn.__name__ = np_fn.__name__
    return fn


sqrt = _dispatch(np.sqrt, ca.sqrt)
sin = _dispatch(np.sin, ca.sin)
cos = _dispatch(np.cos, ca.cos)
acos = _dispatch(np.arccos, ca.acos)
fmin = _dispatch(np.fmin, ca.fmin)
atan2 = _dispatch(np.arctan2, ca.atan2)
