"""Buffered: a CasADi Function's numbers without DM conversion, equal to an ordinary call."""

import casadi as ca
import numpy as np
import pytest

from optdesign.solvers.buffered import Buffered


def test_equals_an_ordinary_call_for_vectors_matrices_and_sparse_outputs():
    x, M, a = ca.SX.sym("x", 3), ca.SX.sym("M", 2, 3), ca.SX.sym("a")
    f = ca.Function("f", [x, M, a], [ca.sin(x) * a, ca.mtimes(M, x), ca.jacobian(ca.vertcat(x[0] * x[1], x[2] ** 2, a), x)])
    assert not f.sparsity_out(2).is_dense()  # the Jacobian: scattered into a dense array
    b = Buffered(f)
    rng = np.random.default_rng(1)
    for _ in range(3):  # the buffers are reused
        xv, Mv, av = rng.standard_normal(3), rng.standard_normal((2, 3)), float(rng.standard_normal())
        got, want = b(xv, Mv, av), [np.asarray(o) for o in f(xv, Mv, av)]
        assert all(g.shape == w.shape and np.array_equal(g, w) for g, w in zip(got, want, strict=True))
    one = Buffered(ca.Function("g", [x], [2 * x]))
    assert np.array_equal(one([1.0, 2.0, 3.0]), np.array([[2.0], [4.0], [6.0]]))  # one output: an array


def test_wrong_sizes_and_sparse_inputs_are_refused():
    x = ca.SX.sym("x", 3)
    b = Buffered(ca.Function("g", [x], [2 * x]))
    with pytest.raises(ValueError):
        b(np.ones(4))
    M = ca.SX.sym("M", 2, 3)
    with pytest.raises(ValueError, match=r"is \(3, 2\), expected \(2, 3\)"):
        Buffered(ca.Function("m", [M], [M]))(np.ones((3, 2)))  # a transposed matrix: its numbers would be misread
    s = ca.SX.sym("s", ca.Sparsity.diag(3))
    with pytest.raises(ValueError, match="sparse"):
        Buffered(ca.Function("h", [s], [s]))


def test_vector_is_the_first_output_flat_and_a_copy():
    x, a = ca.SX.sym("x", 3), ca.SX.sym("a")
    dense = Buffered(ca.Function("f", [x, a], [ca.sin(x) * a]))
    sparse = Buffered(ca.Function("s", [x, a], [ca.vertcat(x[0] * a, ca.SX(1, 1), x[2])]))
    assert not sparse.f.sparsity_out(0).is_dense()
    rng = np.random.default_rng(2)
    for b in (dense, sparse):
        xv, av = rng.standard_normal(3), float(rng.standard_normal())
        got = b.vector(xv, av)
        assert got.shape == (3,) and np.array_equal(got, np.asarray(b.f(xv, av)).ravel())
        again = b.vector(2 * xv, av)
        assert not np.array_equal(got, again)  # the first answer is not the buffer the second wrote
