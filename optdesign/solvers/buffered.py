"""A CasADi Function called on numbers many times over (an ODE's right-hand
side and its Jacobian inside solve_ivp), through CasADi's buffer interface:
the arguments are copied into fixed arrays instead of being converted to DM
and back, about 4 us a call against 0.2 ms for an ordinary call here."""

import casadi as ca
import numpy as np


class Buffered:
    """``Buffered(f)(*args)``: f's outputs as dense numpy arrays (one array for
    a single output, else a list), like ``f(*args)``. Inputs must be dense."""

    def __init__(self, f: ca.Function):
        for i in range(f.n_in()):
            if not f.sparsity_in(i).is_dense():
                raise ValueError(f"{f.name()}: input {f.name_in(i)} is sparse; Buffered takes dense inputs")
        self.f = f
        self._in = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())]
        self._out = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
        self._buffer, self._eval = f.buffer()
        for i, a in enumerate(self._in):
            self._buffer.set_arg(i, memoryview(a))
        for i, r in enumerate(self._out):
            self._buffer.set_res(i, memoryview(r))
        self._shapes = []  # (rows, cols, triplet rows, triplet cols or None when dense)
        for i in range(f.n_out()):
            sp = f.sparsity_out(i)
            rows, cols = (None, None) if sp.is_dense() else map(np.asarray, sp.get_triplet())
            self._shapes.append((sp.size1(), sp.size2(), rows, cols))

    def __call__(self, *args):
        for i, (a, x) in enumerate(zip(self._in, args, strict=True)):
            x = np.asarray(x, dtype=float)
            if x.ndim == 2 and x.shape != self.f.size_in(i):
                raise ValueError(f"{self.f.name()}: input {self.f.name_in(i)} is {x.shape}, "
                                 f"expected {self.f.size_in(i)}")
            a[:] = np.ravel(x, order="F")  # CasADi's column-major order
        if self._eval():
            raise RuntimeError(f"{self.f.name()}: evaluation failed")
        outs = []
        for r, (n, m, rows, cols) in zip(self._out, self._shapes):
            if rows is None:
                outs.append(r.reshape((n, m), order="F").copy())
            else:
                dense = np.zeros((n, m))
                dense[rows, cols] = r
                outs.append(dense)
        return outs[0] if len(outs) == 1 else outs

    def vector(self, *args) -> np.ndarray:
        """The first output as a flat array (a copy), each input a number or a
        flat array of its entries: the ODE's right-hand side, without
        __call__'s shape handling (about 10 us a call less; solve_ivp makes
        some 13 000 calls a judge)."""
        if self._shapes[0][2] is not None:  # a sparse output: scattered as __call__ does
            return self(*args).ravel(order="F")
        for a, x in zip(self._in, args, strict=True):
            a[:] = x
        if self._eval():
            raise RuntimeError(f"{self.f.name()}: evaluation failed")
        return self._out[0].copy()
