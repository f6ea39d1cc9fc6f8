"""The compiled multigrid CG (`_core.AmgSolver`, solver="amg") against independent answers."""

import concurrent.futures
import math
import os
import select
import signal

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import tetrapore as tp
from tetrapore import _core
from tetrapore.flow import pressure_system, solve_spd, throat_conductances


def _random_graph(rng, n, spread):
    """A connected random graph: a chain through a random order of the nodes and
    random chords between nearby ranks, conductances log-uniform over `spread` orders."""
    order = rng.permutation(n)
    chain = np.stack([order[:-1], order[1:]], 1)
    i = rng.integers(0, n, 3 * n)
    j = np.clip(i + rng.integers(1, 40, 3 * n), 0, n - 1)
    chords = np.stack([order[i], order[j]], 1)[i != j]
    edges = np.concatenate([chain, chords])
    g = 10.0 ** rng.uniform(-spread, 0.0, len(edges)) * 1e-9  # m^3 / (Pa s)
    return edges, g


def _grid(rng, side, spread):
    """A side^3 lattice; edges along x, y, z; conductances log-uniform over `spread` orders."""
    index = np.arange(side**3).reshape(side, side, side)
    edges = np.concatenate(
        [
            np.stack([index[:-1].ravel(), index[1:].ravel()], 1),
            np.stack([index[:, :-1].ravel(), index[:, 1:].ravel()], 1),
            np.stack([index[:, :, :-1].ravel(), index[:, :, 1:].ravel()], 1),
        ]
    )
    g = 10.0 ** rng.uniform(-spread, 0.0, len(edges))
    fixed = np.full(side**3, np.nan)
    fixed[index[:, :, 0].ravel()] = 1.0
    fixed[index[:, :, -1].ravel()] = 0.0
    return edges, g, fixed


def _solver(a, dirichlet, threads=0):
    index = np.int64
    return _core.AmgSolver(
        a.indptr.astype(index), a.indices.astype(index), a.data, dirichlet, threads=threads
    )


@pytest.mark.parametrize("spread", [0, 5, 10])
def test_random_graphs_match_a_direct_solve(rng, spread):
    n = 3000
    edges, g = _random_graph(rng, n, spread)
    fixed = np.full(n, np.nan)
    held = rng.choice(n, 30, replace=False)
    fixed[held] = rng.uniform(-50.0, 200.0, 30)  # Pa
    a, b, _ = pressure_system(n, edges, g, fixed)
    x, info = solve_spd(a, b, solver="amg", rtol=1e-12)
    exact = scipy.sparse.linalg.spsolve(a.tocsc(), b)
    assert info.residual <= 1e-10
    # The error is bounded by the condition number times the residual; the
    # pressures are O(100 Pa) and the direct solve's own round-off ~1e-10 here.
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-6 * np.abs(exact).max())
    assert len(_solver(a, np.maximum(a.sum(axis=1).A1, 0)).level_sizes) >= 3


def _held_system(rng, n=2000):
    """A random graph (six orders of conductance) whose fixed nodes hold 200
    nodes through conductances 1e2 to 1e6 times their others (pores tied to
    the inlet by a flat cell): the rows `HeldRows` eliminates, some of them
    neighbours."""
    edges, g = _random_graph(rng, n, 6)
    fixed = np.full(n + 2, np.nan)
    fixed[n], fixed[n + 1] = 250.0, -40.0  # Pa
    held = rng.choice(n, 200, replace=False)
    ties = np.stack([held, np.where(np.arange(200) % 2, n, n + 1)], 1)
    strong = 10.0 ** rng.uniform(2.0, 6.0, 200) * 1e-9
    edges = np.concatenate([edges, ties, [[0, n]]])
    g = np.concatenate([g, strong, [1e-9]])
    return pressure_system(n + 2, edges, g, fixed), held


def test_held_rows_are_eliminated_and_the_solution_is_the_direct_one(rng):
    (a, b, _), held = _held_system(rng)
    dirichlet = np.maximum(a.sum(axis=1).A1, 0.0)
    assert (dirichlet[held] > 0.9 * a.diagonal()[held]).all()
    solver = _solver(a, dirichlet)
    # Neighbouring held rows are not both eliminated: fewer rows go than are held.
    assert len(b) - 200 < solver.level_sizes[0] < len(b)
    x, iterations, _ = solver.solve(b, 1e-13, 500)
    exact = scipy.sparse.linalg.spsolve(a.tocsc(), b)
    # As in test_random_graphs_match_a_direct_solve: the condition number times the
    # residual, which is measured against the right-hand side left after the
    # elimination (the held rows' b, 1e2 to 1e6 times the rest, says nothing).
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-6 * 250.0)
    # The residual through the reduced matrix is b - A x of the whole system.
    for v in (x, exact, np.random.default_rng(1).normal(size=len(b))):
        scale = np.abs(a @ v).max()
        np.testing.assert_allclose(solver.residual(b, v), b - a @ v, rtol=0, atol=1e-12 * scale)
    assert 0 < iterations < 500


@pytest.fixture(scope="module")
def net():
    packing = tp.generate_packing(
        "culligan2004", 0.45, n=300, seed=7, start_friction=0.15, progress=False
    )
    return tp.PoreNetwork.from_packing(packing)


@pytest.mark.parametrize("extra", [0.0, 5.0])
def test_network_systems_match_a_direct_solve(net, extra):
    """The network's dual-length conductances (seven orders: flat cells), and those
    scattered by up to `extra` more orders at random (over ten in all)."""
    rng = np.random.default_rng(3)
    g = throat_conductances(net, length="dual").conductance
    g = g * 10.0 ** rng.uniform(-extra, 0.0, len(g))
    assert g.max() / g.min() > 10.0 ** (5 + extra)
    fixed = np.full(net.n_pores, np.nan)
    fixed[net.touches("zmin")], fixed[net.touches("zmax")] = 1000.0, 0.0
    a, b, _ = pressure_system(net.n_pores, net.throat_pores, g, fixed)
    x, _ = solve_spd(a, b, solver="amg", rtol=1e-13)
    exact = scipy.sparse.linalg.spsolve(a.tocsc(), b)
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-8 * 1000.0)


def test_permeability_solvers_agree(net):
    direct = tp.permeability(net, "z", solver="direct")
    for solver in ("amg", "pyamg"):
        other = tp.permeability(net, "z", solver=solver)
        assert other.k == pytest.approx(direct.k, rel=1e-9)
        assert other.mass_balance <= 1e-10


def test_long_chain_is_poiseuille_in_series(rng):
    """5000 tubes in series over three orders of conductance (three levels):
    Q = dp / sum(1 / g). Over more orders the pressures of a long series chain are
    ill-conditioned for any solver (SuperLU's err by 2e-5 Pa at six orders)."""
    n = 5001
    g = 10.0 ** rng.uniform(-3.0, 0.0, n - 1) * 1e-10
    edges = np.stack([np.arange(n - 1), np.arange(1, n)], 1)
    fixed = np.full(n, np.nan)
    fixed[0], fixed[-1] = 300.0, 0.0
    a, b, _ = pressure_system(n, edges, g, fixed)
    x, info = solve_spd(a, b, solver="amg", rtol=1e-12)
    q = 300.0 / np.sum(1.0 / g)
    p = np.concatenate([[300.0], x, [0.0]])
    np.testing.assert_allclose(p[1:-1], 300.0 - q * np.cumsum(1.0 / g)[:-1], atol=1e-9 * 300.0)
    assert info.iterations > 0


def test_threads_give_the_same_bits(rng):
    """The kernels split work in fixed blocks and add block sums in order."""
    edges, g, fixed = _grid(rng, 40, 8)  # 6.4e4 unknowns: enough work to share
    a, b, _, = pressure_system(len(fixed), edges, g, fixed)
    dirichlet = np.maximum(a.sum(axis=1).A1, 0)
    runs = [_solver(a, dirichlet, threads).solve(b, 1e-10, 500) for threads in (1, 2, 2)]
    for x, iterations, residual in runs[1:]:
        np.testing.assert_array_equal(x, runs[0][0])
        assert (iterations, residual) == runs[0][1:]
    assert runs[0][1] > 1


def test_threads_build_the_same_hierarchy(rng):
    """The setup's passes (check, matching, the lone rows' pairs to join, Galerkin
    products, smoother) run in parallel on a system this size, and their results do
    not depend on the threads: the same levels, and the same bits of the solution."""
    edges, g, fixed = _flat_cells(rng, 40)
    a, b, _ = pressure_system(len(fixed), edges, g, fixed)
    dirichlet = np.maximum(a.sum(axis=1).A1, 0)
    solvers = [_solver(a, dirichlet, threads) for threads in (1, 2)]
    assert len(solvers[0].level_sizes) > 2
    assert solvers[0].level_sizes == solvers[1].level_sizes
    assert solvers[0].level_nonzeros == solvers[1].level_nonzeros
    (x, iterations, _), (y, again, _) = (s.solve(b, 1e-10, 500) for s in solvers)
    np.testing.assert_array_equal(x, y)
    assert iterations == again


@pytest.mark.parametrize("threads", [1, 2])
def test_the_first_bad_row_is_named_on_any_thread_count(rng, threads):
    """Rows are checked in parallel blocks of 8192: of two bad rows in different
    blocks, the first in row order is the one named."""
    edges, g, fixed = _grid(rng, 40, 2)
    a, _, _ = pressure_system(len(fixed), edges, g, fixed)
    dirichlet = np.maximum(a.sum(axis=1).A1, 0)
    for row in (50_000, 20_000):
        dirichlet[row] += a[row, row]  # a conductance to a fixed pressure the diagonal lacks
    with pytest.raises(ValueError, match=r"row 20000 has the diagonal .* must be their sum"):
        _solver(a, dirichlet, threads)


def _flat_cells(rng, side):
    """A lattice with a random set of disjoint pairs (one edge in ten tried) joined by
    edges 1e2 to 1e6 times stronger than the rest: the pairs that flat cells join
    with dual lengths."""
    edges, g, fixed = _grid(rng, side, 2)
    used = np.zeros(len(fixed), bool)
    strong = np.zeros(len(g), bool)
    for e in rng.permutation(len(g))[: len(g) // 10]:
        i, j = edges[e]
        if not (used[i] or used[j]):
            used[i] = used[j] = strong[e] = True
    g[strong] *= 10.0 ** rng.uniform(2.0, 6.0, strong.sum())
    return edges, g, fixed


def test_flat_cell_pairs_match_a_direct_solve(rng):
    """Dominant pairs are smoothed as 2 x 2 blocks: with the diagonal alone their
    difference modes sat at the top of the spectrum (500 iterations did not reach
    1e-10 on these lattices; 12 reach 1e-12 with the blocks). The pressures are O(1)."""
    edges, g, fixed = _flat_cells(rng, 24)
    a, b, _ = pressure_system(len(fixed), edges, g, fixed)
    x, iterations, residual = _solver(a, np.maximum(a.sum(axis=1).A1, 0)).solve(b, 1e-12, 500)
    exact = scipy.sparse.linalg.spsolve(a.tocsc(), b)
    assert residual <= 1e-12
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-7)
    assert iterations <= 30


@pytest.mark.parametrize("power", [-200, -60, 60, 200])
def test_power_of_two_units_give_the_same_bits(rng, power):
    """Conductances and flows times 2^power leave the pressures unchanged, bit for bit:
    the single-precision cycle works on the system scaled by a power of two into
    its range, which 2^-200 and 2^200 times these values are far outside."""
    edges, g, fixed = _flat_cells(rng, 12)
    a, b, _ = pressure_system(len(fixed), edges, g, fixed)
    dirichlet = np.maximum(a.sum(axis=1).A1, 0)
    x, iterations, _ = _solver(a, dirichlet).solve(b, 1e-10, 500)
    s = 2.0**power
    y, again, _ = _solver(a * s, dirichlet * s).solve(b * s, 1e-10, 500)
    np.testing.assert_array_equal(x, y)
    assert again == iterations > 1


def test_permeability_is_the_same_for_any_thread_count():
    net = tp.PoreNetwork.from_packing(tp.fcc_packing(6, radius=0.5e-3))
    one = tp.permeability(net, "z", length="centroid", threads=1)
    two = tp.permeability(net, "z", length="centroid", threads=2)
    np.testing.assert_array_equal(one.pore_pressure, two.pore_pressure)
    assert one.solver.solver == "amg"


def test_zero_right_hand_side_gives_zero():
    a = scipy.sparse.csr_matrix(np.array([[2.0, -1.0], [-1.0, 2.0]]))
    x, iterations, _ = _solver(a, np.array([1.0, 1.0])).solve(np.zeros(2), 1e-10)
    np.testing.assert_array_equal(x, [0.0, 0.0])
    assert iterations == 0


def _laplacian(values=None):
    """A 4-node chain 0 - 1 - 2 - 3 with node 0 also held at a fixed pressure by g = 1."""
    dense = np.array(
        [[3.0, -2.0, 0, 0], [-2.0, 3.0, -1.0, 0], [0, -1.0, 1.5, -0.5], [0, 0, -0.5, 0.5]]
    )
    a = scipy.sparse.csr_matrix(dense if values is None else values)
    return a, np.array([1.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    "spoil, match",
    [
        (lambda a, d: (a.indptr, a.indices, _nan(a.data), d), r"data\[\d\] is nan"),
        (lambda a, d: (a.indptr, a.indices, _no_fixed_pressure(a), 0 * d), "singular"),
        (lambda a, d: (a.indptr, a.indices, _positive_off(a), d), "conductance must be >= 0"),
        (lambda a, d: (a.indptr, a.indices, _asymmetric(a), d), "must be symmetric"),
        (lambda a, d: (a.indptr, a.indices, a.data, 2 * d), "the diagonal must be their sum"),
        (lambda a, d: (a.indptr, a.indices, a.data, -d), "must be >= 0"),
        (lambda a, d: (a.indptr[:-1], a.indices, a.data, d), r"indptr must have shape"),
        (lambda a, d: (a.indptr, a.indices + 1, a.data, d), "out of range"),
        (lambda a, d: (a.indptr, a.indices.astype(np.int32), a.data, d), "int64"),
    ],
)
def test_bad_systems_are_refused(spoil, match):
    a, d = _laplacian()
    a.indices, a.indptr = a.indices.astype(np.int64), a.indptr.astype(np.int64)
    with pytest.raises(ValueError, match=match):
        _core.AmgSolver(*spoil(a, d))


def _nan(data):
    out = data.copy()
    out[1] = np.nan
    return out


def _no_fixed_pressure(a):
    out = a.data.copy()
    out[0] = 2.0  # row 0 without its conductance to the fixed pressure: a pure Laplacian
    return out


def _positive_off(a):
    out = a.data.copy()
    out[1] = -out[1]  # row 0, column 1: +2
    return out


def _asymmetric(a):
    out = a.data.copy()
    out[1] *= 1.5
    return out


def test_singular_laplacian_without_fixed_pressure_is_refused():
    edges = np.array([[0, 1], [1, 2], [2, 0], [2, 3]])
    a, _, _ = pressure_system(4, edges, np.ones(4), np.zeros(4))  # all fixed: nothing to solve
    assert a.shape == (0, 0)
    lap = scipy.sparse.csgraph.laplacian(
        scipy.sparse.coo_matrix((np.ones(4), edges.T), shape=(4, 4)), symmetrized=True
    ).tocsr()
    with pytest.raises(ValueError, match="singular"):
        solve_spd(lap, np.ones(4), solver="amg")


@pytest.mark.parametrize(
    "g, match",
    [
        (np.array([1.0, -1e-9]), r"g\[1\] is -1e-09"),
        (np.array([1.0, np.nan]), r"g\[1\] is nan"),
        (np.array([np.inf, 1.0]), r"g\[0\] is inf"),
    ],
)
def test_bad_conductances_are_refused(g, match):
    fixed = np.array([1.0, np.nan, 0.0])
    with pytest.raises(ValueError, match=match):
        pressure_system(3, np.array([[0, 1], [1, 2]]), g, fixed)


def test_bad_solve_arguments_are_refused():
    a, d = _laplacian()
    s = _core.AmgSolver(a.indptr.astype(np.int64), a.indices.astype(np.int64), a.data, d)
    with pytest.raises(ValueError, match="b must have shape"):
        s.solve(np.ones(3), 1e-10)
    with pytest.raises(ValueError, match=r"b\[2\] is nan"):
        s.solve(np.array([1.0, 0.0, math.nan, 0.0]), 1e-10)
    with pytest.raises(ValueError, match="rtol = 0"):
        s.solve(np.ones(4), 0.0)
    with pytest.raises(ValueError, match="max_iterations = 0"):
        s.solve(np.ones(4), 1e-10, 0)
    x, _, _ = s.solve(np.array([1.0, 0.0, 0.0, 0.0]), 1e-12)
    # Node 0 is held by g = 1 at 0 Pa and fed 1 m^3/s: every node ends at 1 Pa.
    np.testing.assert_allclose(x, np.ones(4), rtol=1e-12)


def _grid_system(rng):
    """A 40^3 lattice's system: enough work for the parallel loops to use the worker pool."""
    edges, g, fixed = _grid(rng, 40, 3)
    a, b, _ = pressure_system(len(fixed), edges, g, fixed)
    return a, b, np.maximum(a.sum(axis=1).A1, 0)


def test_solves_from_two_threads_at_once_give_the_same_bits(rng):
    """The worker pool serves one loop at a time; a solve that finds it busy starts
    threads of its own, with the same blocks and sums."""
    a, b, dirichlet = _grid_system(rng)
    alone = _solver(a, dirichlet, 2).solve(b, 1e-10, 500)
    solvers = [_solver(a, dirichlet, 2) for _ in range(2)]
    with concurrent.futures.ThreadPoolExecutor(2) as runner:
        both = list(runner.map(lambda s: s.solve(b, 1e-10, 500), solvers))
    for x, iterations, _ in both:
        np.testing.assert_array_equal(x, alone[0])
        assert iterations == alone[1]


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork on this platform")
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_a_forked_child_solves_with_workers_of_its_own(rng):
    """A forked child has none of its parent's pooled worker threads: it makes its
    own (waiting on the parent's would hang) and gets the parent's bits."""
    a, b, dirichlet = _grid_system(rng)
    x, iterations, _ = _solver(a, dirichlet, 2).solve(b, 1e-10, 500)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        y, again, _ = _solver(a, dirichlet, 2).solve(b, 1e-10, 500)
        os.write(write, b"1" if np.array_equal(x, y) and again == iterations else b"0")
        os._exit(0)
    os.close(write)
    ready, _, _ = select.select([read], [], [], 120.0)  # a child left waiting never writes
    if not ready:
        os.kill(pid, signal.SIGKILL)
    _, status = os.waitpid(pid, 0)
    assert ready and os.read(read, 1) == b"1" and status == 0
