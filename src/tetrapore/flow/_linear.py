"""Steady flow on a graph of conductances: the sparse SPD system and its solvers.

Packing-free: nodes, edges and conductances in, node pressures out, so that
the solver is tested on graphs of known solution (a chain is Poiseuille's
tube in series).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

#: Linear solvers: classical algebraic multigrid + CG (pyamg), sparse LU (SciPy's SuperLU),
#: Jacobi-preconditioned CG (SciPy).
SOLVERS = ("amg", "direct", "cg")


def _scipy():
    try:
        import scipy.sparse
        import scipy.sparse.csgraph
        import scipy.sparse.linalg
    except ImportError:
        raise ImportError(
            "flow needs SciPy (and pyamg for solver='amg'): pip install 'tetrapore[flow]'"
        ) from None
    return scipy


@dataclass(frozen=True)
class SolverInfo:
    """How a pressure system was solved.

    Attributes
    ----------
    solver : str
        One of `SOLVERS`.
    unknowns : int
        Free nodes solved for (connected to a node of fixed pressure).
    iterations : int
        Krylov iterations (0 for the direct solver).
    residual : float
        ||b - A x|| / ||b|| of the solution (0 when b = 0).
    """

    solver: str
    unknowns: int
    iterations: int
    residual: float


def pressure_system(n: int, edges: np.ndarray, g: np.ndarray, fixed: np.ndarray):
    """The SPD system A p_free = b of steady flow with some node pressures fixed.

    Parameters
    ----------
    n : int
        Number of nodes.
    edges : (T, 2) int64
        Node pairs.
    g : (T,) float64
        Conductance of each edge (m^3 / (Pa s)), >= 0; flux g (p_i - p_j) from i to j.
    fixed : (n,) float64
        Fixed pressure of a node (Pa), NaN for a free node.

    Returns
    -------
    a : scipy.sparse.csr_matrix
        Sum over edges of g on the diagonal and -g off it, on the free nodes
        that a path of edges with g > 0 joins to a fixed node (others have no
        defined pressure and are left out).
    b : (F,) float64
        Flux into each free node from its fixed neighbours at p = 0 inside.
    free : (F,) int64
        The node of each unknown.
    """
    sp = _scipy()
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    g = np.asarray(g, dtype=np.float64)
    is_fixed = ~np.isnan(fixed)
    live = g > 0
    e, w = edges[live], g[live]
    graph = sp.sparse.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, label = sp.sparse.csgraph.connected_components(graph, directed=False)
    reached = np.zeros(label.max() + 1 if n else 0, dtype=bool)
    reached[label[is_fixed]] = True
    free = np.nonzero(~is_fixed & reached[label])[0] if n else np.zeros(0, np.int64)
    index = np.full(n, -1, dtype=np.int64)
    index[free] = np.arange(len(free))
    i, j = index[e[:, 0]], index[e[:, 1]]
    both = (i >= 0) & (j >= 0)
    rows = np.concatenate([i[both], j[both], i[i >= 0], j[j >= 0]])
    cols = np.concatenate([j[both], i[both], i[i >= 0], j[j >= 0]])
    vals = np.concatenate([-w[both], -w[both], w[i >= 0], w[j >= 0]])
    a = sp.sparse.coo_matrix((vals, (rows, cols)), shape=(len(free),) * 2).tocsr()
    pf = np.where(is_fixed, fixed, 0.0)
    to_i = (i >= 0) & is_fixed[e[:, 1]]
    to_j = (j >= 0) & is_fixed[e[:, 0]]
    b = np.bincount(i[to_i], w[to_i] * pf[e[to_i, 1]], minlength=len(free))
    b += np.bincount(j[to_j], w[to_j] * pf[e[to_j, 0]], minlength=len(free))
    return a, b, free


def solve_spd(a, b: np.ndarray, *, solver: str = "amg", rtol: float = 1e-12):
    """Solve the SPD system a x = b to ||b - a x|| <= rtol ||b||.

    Parameters
    ----------
    a : scipy.sparse matrix
        Symmetric positive definite (F, F).
    b : (F,) float64
        Right-hand side.
    solver : {"amg", "direct", "cg"}
        See `SOLVERS`.
    rtol : float
        Relative residual to reach.

    Returns
    -------
    x : (F,) float64
    info : SolverInfo

    Raises
    ------
    ValueError
        For an unknown solver.
    RuntimeError
        When the true residual exceeds 100 rtol (the message says which
        residual it reached and what to try).

    Notes
    -----
    The iterative solvers stop on their recurrence's residual, which near
    round-off drifts from the true one: the true residual, returned in
    `SolverInfo.residual`, may then be up to 100 times rtol.
    """
    solve = prepare_solver(a, solver)
    x, iterations = solve(b, rtol)
    return x, check_residual(a, b, x, solver, iterations, rtol)


def prepare_solver(a, solver: str):
    """A function ``solve(b, rtol) -> (x, iterations)`` for the SPD matrix a.

    The setup (multigrid hierarchy, LU factors) is done once here, so that
    several right-hand sides (the refinements of a solution) share it.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver={solver!r} is not known: use one of {', '.join(SOLVERS)}")
    if a.shape[0] == 0:
        return lambda b, rtol: (np.zeros(0), 0)
    with _one_blas_thread():
        solve = {"amg": _amg, "direct": _direct, "cg": _jacobi_cg}[solver](a)

    def limited(b, rtol):
        with _one_blas_thread():
            return solve(b, rtol)

    return limited


def _one_blas_thread():
    """BLAS on one thread: the solvers' vector operations are too small to share,
    and OpenBLAS's waiting threads made a solve 6 times slower on a loaded
    2-core machine (measured: 9.6 s against 1.6 s at 6.4e4 pores)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def check_residual(a, b, x, solver: str, iterations: int, rtol: float) -> SolverInfo:
    """SolverInfo of x; RuntimeError when its true residual exceeds 100 rtol.

    The Krylov recurrences drift from the true residual near round-off: a
    factor of up to 100 is that drift, more is a solver that did not converge.
    """
    residual = relative_residual(a, b, x)
    if not residual <= 100.0 * rtol:
        raise RuntimeError(
            f"solver {solver!r} reached a relative residual of {residual:.3g} after "
            f"{iterations} iterations, not rtol = {rtol:g}: loosen rtol or use solver='direct'"
        )
    return SolverInfo(solver, len(b), iterations, residual)


def relative_residual(a, b, x) -> float:
    """||b - a x|| / ||b|| (0 when b = 0)."""
    norm_b = float(np.linalg.norm(b))
    return float(np.linalg.norm(b - a @ x)) / norm_b if norm_b else 0.0


def _direct(a):
    lu = _scipy().sparse.linalg.splu(a.tocsc())
    return lambda b, rtol: (lu.solve(b), 0)


def _amg(a):
    try:
        import pyamg
    except ImportError:
        raise ImportError(
            "solver='amg' needs pyamg: pip install pyamg (or use solver='direct' or 'cg')"
        ) from None
    ml = _AMG(pyamg, a)

    def solve(b, rtol):
        if not b.any():
            return np.zeros_like(b), 0
        residuals: list = []
        # pyamg's tolerance is relative to ||b||, like ours; a margin for its own round-off.
        x = ml.solve(b, tol=0.5 * rtol, accel="cg", maxiter=500, residuals=residuals)
        return np.asarray(x), max(len(residuals) - 1, 0)

    return solve


def _AMG(pyamg, a):
    # Classical (Ruge-Stueben) coarsening: measured 2 to 3 times faster than smoothed
    # aggregation on these systems (docs/model.md), whose conductances spread over
    # ten orders of magnitude; its setup has no random start, so results repeat.
    return pyamg.ruge_stuben_solver(a, max_coarse=500)


def _jacobi_cg(a):
    sp = _scipy()
    diagonal = a.diagonal()
    m = sp.sparse.linalg.LinearOperator(a.shape, matvec=lambda v: v / diagonal)

    def solve(b, rtol):
        count = [0]

        def step(_):
            count[0] += 1

        x, _ = sp.sparse.linalg.cg(
            a, b, rtol=0.5 * rtol, atol=0.0, maxiter=20 * len(b), M=m, callback=step
        )
        return x, count[0]

    return solve
