"""Steady flow on a graph of conductances: the sparse SPD system and its solvers.

Packing-free: nodes, edges and conductances in, node pressures out, so that
the solver is tested on graphs of known solution (a chain is Poiseuille's
tube in series).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

#: Linear solvers: aggregation multigrid + CG (compiled, `_core.AmgSolver`), classical
#: algebraic multigrid + CG (pyamg), sparse LU (SciPy's SuperLU), Jacobi-preconditioned CG (SciPy).
SOLVERS = ("amg", "pyamg", "direct", "cg")

#: CG steps after which the multigrid solvers give up (the caller then raises or falls back).
MAX_ITERATIONS = 500


def _scipy():
    try:
        import scipy.sparse
        import scipy.sparse.csgraph
        import scipy.sparse.linalg
    except ImportError:
        raise ImportError(
            "flow needs SciPy (and pyamg for solver='pyamg'): pip install 'tetrapore[flow]'"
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
    setup_seconds, solve_seconds : float
        Wall time of the assembly and solver setup (multigrid hierarchy, LU
        factors), and of the solve with its refinements and fluxes (0 where
        not measured).
    """

    solver: str
    unknowns: int
    iterations: int
    residual: float
    setup_seconds: float = 0.0
    solve_seconds: float = 0.0


def pressure_system(n: int, edges: np.ndarray, g: np.ndarray, fixed: np.ndarray, *, threads=0):
    """The SPD system A p_free = b of steady flow with some node pressures fixed.

    Parameters
    ----------
    n : int
        Number of nodes.
    edges : (T, 2) int64
        Node pairs, two different nodes each.
    g : (T,) float64
        Conductance of each edge (m^3 / (Pa s)), finite and >= 0; flux g (p_i - p_j) from i to j.
    fixed : (n,) float64
        Fixed pressure of a node (Pa), NaN for a free node.
    threads : int
        Worker threads (0: all cores); the result does not depend on it.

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

    Raises
    ------
    ValueError
        For a negative or non-finite conductance, a node id out of range, an
        edge from a node to itself, or `fixed` not of length n.
    """
    a, b, free, _ = _pressure_system(n, edges, g, fixed, threads)
    return a, b, free


def _pressure_system(n, edges, g, fixed, threads=0):
    """`pressure_system` and the conductance of each unknown to fixed nodes, (F,)."""
    from tetrapore import _core

    sp = _scipy()
    fixed, edges, g = _system_arrays(n, edges, g, fixed)
    indptr, indices, data, b, free, dirichlet = _core.pressure_system(edges, g, fixed, threads)
    a = sp.sparse.csr_matrix((data, indices, indptr), shape=(len(free),) * 2)
    return a, b, free, dirichlet


def _system_arrays(n, edges, g, fixed):
    fixed = np.asarray(fixed, dtype=np.float64)
    if fixed.shape != (n,):
        raise ValueError(f"fixed has shape {fixed.shape}, not ({n},): one entry a node")
    edges = np.ascontiguousarray(edges, dtype=np.int64).reshape(-1, 2)
    return fixed, edges, np.ascontiguousarray(g, dtype=np.float64)


def flow_system(n, edges, g, fixed, solver: str, *, threads: int = 0):
    """The pressure system of `pressure_system`, ready to solve with `solver`.

    Returns ``(solve, residual, b, free)``: ``solve(b, rtol) -> (x, iterations)``
    as `prepare_solver` gives it, ``residual(x) -> b - A x``, and b and free as
    `pressure_system` gives them. For solver "amg" the matrix goes from the
    assembly into the compiled solver without a copy in Python (at 6e6
    unknowns its CSR arrays and their copy are 1 GB of fresh pages).
    """
    if solver != "amg":
        a, b, free, dirichlet = _pressure_system(n, edges, g, fixed, threads)
        solve = prepare_solver(a, solver, dirichlet=dirichlet, threads=threads)
        return solve, lambda x: b - a @ x, b, free
    from tetrapore import _core

    fixed, edges, g = _system_arrays(n, edges, g, fixed)
    ml, b, free, _ = _core.pressure_solver(edges, g, fixed, threads=threads)
    return _amg_solve(ml), lambda x: ml.residual(b, x), b, free


def solve_spd(a, b: np.ndarray, *, solver: str = "amg", rtol: float = 1e-12):
    """Solve the SPD system a x = b to ||b - a x|| <= rtol ||b||.

    Parameters
    ----------
    a : scipy.sparse matrix
        Symmetric positive definite (F, F).
    b : (F,) float64
        Right-hand side.
    solver : {"amg", "pyamg", "direct", "cg"}
        See `SOLVERS`; "amg" needs the matrix of a graph of conductances
        (off-diagonal entries <= 0, rows diagonally dominant), as
        `pressure_system` makes.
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


def prepare_solver(a, solver: str, *, dirichlet=None, threads: int = 0):
    """A function ``solve(b, rtol) -> (x, iterations)`` for the SPD matrix a.

    The setup (multigrid hierarchy, LU factors) is done once here, so that
    several right-hand sides (the refinements of a solution) share it.
    `dirichlet`: the conductance of each unknown to fixed pressures (from
    `pressure_system`), which tells solver "amg" that the system is not
    singular; by default the row sums of a. `threads`: of solver "amg" (0:
    all cores), whose result does not depend on it.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver={solver!r} is not known: use one of {', '.join(SOLVERS)}")
    if a.shape[0] == 0:
        return lambda b, rtol: (np.zeros(0), 0)
    if solver == "amg":
        return _compiled_amg(a, dirichlet, threads)
    with _one_blas_thread():
        solve = {"pyamg": _pyamg, "direct": _direct, "cg": _jacobi_cg}[solver](a)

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
    """||b - a x|| / ||b|| (0 when b = 0); `a` a matrix, or a function x -> b - a x."""
    norm_b = float(np.linalg.norm(b))
    r = a(x) if callable(a) else b - a @ x
    return float(np.linalg.norm(r)) / norm_b if norm_b else 0.0


def _direct(a):
    lu = _scipy().sparse.linalg.splu(a.tocsc())
    return lambda b, rtol: (lu.solve(b), 0)


def _compiled_amg(a, dirichlet, threads):
    from tetrapore import _core

    a = a.tocsr()
    if not a.has_canonical_format:
        a = a.copy()
        a.sum_duplicates()
    if dirichlet is None:
        dirichlet = np.maximum(np.asarray(a.sum(axis=1)).ravel(), 0.0)
    index = np.int64
    ml = _core.AmgSolver(
        np.asarray(a.indptr, index), np.asarray(a.indices, index), np.asarray(a.data, float),
        np.asarray(dirichlet, float), threads=threads,
    )
    return _amg_solve(ml)


def _amg_solve(ml):
    def solve(b, rtol):
        # A margin for the drift of CG's recurrence residual from the true one.
        x, iterations, _ = ml.solve(np.ascontiguousarray(b, float), 0.5 * rtol, MAX_ITERATIONS)
        return x, iterations

    return solve


def _pyamg(a):
    try:
        import pyamg
    except ImportError:
        raise ImportError(
            "solver='pyamg' needs pyamg: pip install pyamg (or use solver='amg', 'direct' or 'cg')"
        ) from None
    ml = _AMG(pyamg, a)

    def solve(b, rtol):
        if not b.any():
            return np.zeros_like(b), 0
        residuals: list = []
        # pyamg's tolerance is relative to ||b||, like ours; a margin for its own round-off.
        x = ml.solve(b, tol=0.5 * rtol, accel="cg", maxiter=MAX_ITERATIONS, residuals=residuals)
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
