"""The pressure system and its solvers on graphs of known solution (no packing)."""

import math

import numpy as np
import pytest

from tetrapore.flow import SOLVERS, pressure_system, solve_spd

MU = 1e-3  # Pa s


def _chain(radii, lengths, dp):
    """Tubes in series: node i to i + 1 through a tube of Poiseuille conductance."""
    g = math.pi * np.asarray(radii) ** 4 / (8 * MU * np.asarray(lengths))
    n = len(g) + 1
    edges = np.stack([np.arange(n - 1), np.arange(1, n)], 1)
    fixed = np.full(n, np.nan)
    fixed[0], fixed[-1] = dp, 0.0
    return n, edges, g, fixed


@pytest.mark.parametrize("solver", SOLVERS)
def test_chain_of_tubes_is_poiseuille_in_series(solver, rng):
    radii = rng.uniform(1e-5, 1e-4, 40)
    lengths = rng.uniform(1e-4, 1e-3, 40)
    dp = 250.0
    n, edges, g, fixed = _chain(radii, lengths, dp)
    a, b, free = pressure_system(n, edges, g, fixed)
    x, info = solve_spd(a, b, solver=solver, rtol=1e-13)
    assert info.unknowns == n - 2
    q = dp / np.sum(8 * MU * lengths / (math.pi * radii**4))
    p = np.empty(n)
    p[[0, -1]] = dp, 0.0
    p[free] = x
    # Each tube carries Q; the pressure falls by Q over its conductance.
    np.testing.assert_allclose(g * (p[:-1] - p[1:]), q, rtol=1e-9)
    np.testing.assert_allclose(p[1:-1], dp - q * np.cumsum(1 / g)[:-1], rtol=1e-9, atol=1e-9 * dp)


def test_matrix_is_symmetric_positive_definite_and_rows_balance(rng):
    n = 60
    edges = np.array([(i, j) for i in range(n) for j in range(i + 1, n) if rng.random() < 0.1])
    g = rng.uniform(0.1, 10.0, len(edges))
    fixed = np.full(n, np.nan)
    fixed[:3], fixed[-3:] = 1.0, 0.0
    a, _, _ = pressure_system(n, edges, g, fixed)
    dense = a.toarray()
    np.testing.assert_array_equal(dense, dense.T)
    assert np.linalg.eigvalsh(dense).min() > 0
    # Row sums are the conductances to fixed nodes: with every fixed node at 1, b is the row sum.
    a1, b1, _ = pressure_system(n, edges, g, np.where(np.isnan(fixed), np.nan, 1.0))
    np.testing.assert_allclose(b1, np.asarray(a1.sum(axis=1)).ravel(), rtol=1e-12, atol=1e-12)


def test_nodes_cut_off_from_fixed_pressures_are_left_out():
    # 0 - 1 - 2 fixed at the ends; 3 - 4 joined only to each other; 5 joined by g = 0.
    edges = np.array([[0, 1], [1, 2], [3, 4], [1, 5]])
    g = np.array([1.0, 1.0, 2.0, 0.0])
    fixed = np.array([1.0, np.nan, 0.0, np.nan, np.nan, np.nan])
    a, b, free = pressure_system(6, edges, g, fixed)
    np.testing.assert_array_equal(free, [1])
    x, _ = solve_spd(a, b, solver="direct")
    assert x[0] == pytest.approx(0.5)


def test_unknown_solver_is_named():
    with pytest.raises(ValueError, match="solver='lu' is not known"):
        solve_spd(None, np.ones(2), solver="lu")
