"""Pendular rings (issue 11): the toroidal bridge against closed forms and Laplace-Young."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import tetrapore as tp
from tetrapore.mechanics import pendular_rings

SIGMA = 0.0728


@pytest.mark.parametrize("ratio", [1.0, 0.5, 0.2])
@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_vanishing_ring_between_touching_spheres_tends_to_2_pi_r_sigma_cos_theta(ratio, theta):
    r1, r2 = 1e-3, ratio * 1e-3
    r_eff = 2 * r1 * r2 / (r1 + r2)
    pc = np.array([1e3, 1e4, 1e5, 1e6]) * SIGMA / r1  # Pc R / sigma from 1e3 to 1e6
    f = pendular_rings(r1, r2, r1 + r2, pc, sigma=SIGMA, theta=theta)["force"]
    gap = np.abs(f / (2 * math.pi * r_eff * SIGMA * math.cos(theta)) - 1.0)
    assert np.all(np.diff(gap) < 0), gap  # closer at every step
    assert gap[-1] < 2e-3


def _laplace_young_force(radius, gap, pc, theta):
    """Force of the axisymmetric bridge of mean curvature pc / sigma between two equal
    spheres, by shooting (scipy): the profile y(x) solves sigma (y'' / (1 + y'^2)^1.5 -
    1 / (y (1 + y'^2)^0.5)) = pc, leaves the sphere at its filling angle beta at the
    contact angle, and must reach the mid-plane x = 0 flat (symmetry). Returns the gorge
    force of the bridge with the largest neck, or None without a bridge."""
    kappa = pc / SIGMA
    xc = 0.5 * gap + radius  # the sphere's centre on the axis

    def rhs(_, u):
        y, s = u
        w = 1.0 + s * s
        return [s, w * (kappa * math.sqrt(w) + 1.0 / y)]

    def axis(_, u):
        return u[0] - 1e-9 * radius

    axis.terminal = True

    def neck(beta):
        x0, y0 = xc - radius * math.cos(beta), radius * math.sin(beta)
        # Towards the mid-plane the interface runs along (-sin(beta + theta), -cos(beta + theta)).
        slope = 1.0 / math.tan(beta + theta)
        sol = solve_ivp(rhs, (x0, 0.0), [y0, slope], events=axis, rtol=1e-10, atol=1e-15)
        if sol.status != 0:
            return np.nan, np.nan
        return sol.y[1, -1], sol.y[0, -1]

    betas = np.linspace(0.02, 1.5, 40)
    slopes = np.array([neck(b)[0] for b in betas])
    roots = [
        brentq(lambda b: neck(b)[0], betas[k], betas[k + 1], xtol=1e-14)
        for k in range(len(betas) - 1)
        if np.isfinite(slopes[k]) and np.isfinite(slopes[k + 1]) and slopes[k] * slopes[k + 1] < 0
    ]
    if not roots:
        return None
    y0 = max(neck(b)[1] for b in roots)  # the stable bridge: the larger neck
    return 2 * math.pi * SIGMA * y0 + math.pi * y0**2 * pc


@pytest.mark.parametrize(
    "gap, pc_star, theta",
    [(0.0, 50.0, 0.0), (0.02, 10.0, 0.0), (0.05, 5.0, 0.0), (0.02, 20.0, 0.3)],
)
def test_separated_pair_against_a_numerical_laplace_young_bridge(gap, pc_star, theta):
    radius = 1e-3
    pc = pc_star * SIGMA / radius
    exact = _laplace_young_force(radius, gap * radius, pc, theta)
    ring = pendular_rings(radius, radius, (2 + gap) * radius, pc, sigma=SIGMA, theta=theta)
    assert exact is not None and ring["force"][0] > 0
    # The toroidal meridian is a circle, the Laplace-Young one is not: the torus is a
    # few per cent low (1.6 % touching at Pc R / sigma = 50, 3.5 to 4.9 % here).
    assert 0.94 * exact < ring["force"][0] < exact


def test_rupture_the_bridge_exists_below_a_largest_gap_that_falls_with_pc():
    radius = 1e-3
    gaps = np.linspace(0.0, 0.5, 501) * radius
    largest = []
    for pc_star in (2.0, 5.0, 10.0, 20.0):
        pc = pc_star * SIGMA / radius
        f = pendular_rings(radius, radius, 2 * radius + gaps, pc, sigma=SIGMA)["force"]
        exists = f > 0
        last = np.flatnonzero(exists).max()
        assert exists[: last + 1].all() and not exists[last + 1 :].any()  # one interval
        # The meridian (curvature 1/r1 > Pc / sigma) spans a gap of at most 2 r1.
        assert gaps[last] < 2 * SIGMA / pc
        largest.append(gaps[last])
    assert np.all(np.diff(largest) < 0)


def test_no_laplace_young_bridge_where_the_torus_has_ruptured_far_beyond():
    radius, pc = 1e-3, 10.0 * SIGMA / 1e-3
    assert _laplace_young_force(radius, 0.3 * radius, pc, 0.0) is None
    assert pendular_rings(radius, radius, 2.3 * radius, pc, sigma=SIGMA)["force"][0] == 0.0


def test_ring_is_symmetric_in_its_two_spheres_and_scales_with_length():
    f12 = pendular_rings(1e-3, 0.4e-3, 1.41e-3, 800.0, sigma=SIGMA, theta=0.2)
    f21 = pendular_rings(0.4e-3, 1e-3, 1.41e-3, 800.0, sigma=SIGMA, theta=0.2)
    assert f12["force"][0] == pytest.approx(f21["force"][0], rel=1e-9)
    assert f12["filling_1"][0] == pytest.approx(f21["filling_2"][0], rel=1e-9)
    big = pendular_rings(1.0, 0.4, 1.41, 0.8, sigma=SIGMA, theta=0.2)
    assert big["force"][0] == pytest.approx(1e3 * f12["force"][0], rel=1e-9)  # F ~ sigma L
    assert big["area"][0] == pytest.approx(1e6 * f12["area"][0], rel=1e-9)


def test_ring_in_a_drained_two_sphere_packing_pulls_the_pair_together():
    r = 1e-3
    c = np.array([[2.5e-3, 2.5e-3, 2.0e-3], [2.5e-3, 2.5e-3, 2.0e-3 + 2 * r]])
    packing = tp.Packing(c, np.full(2, r), [[0, 0, 0], [5e-3, 5e-3, 6e-3]])
    net = tp.PoreNetwork.from_packing(packing)
    pc = 300.0
    state = np.full(net.n_pores, int(tp.Phase.NON_WETTING), dtype=np.int8)
    loads = tp.capillary_loads(
        net, state, np.full(net.n_pores, pc), pn=pc, pw=0.0, sigma=SIGMA, theta=0.0
    )
    ring = pendular_rings(r, r, 2 * r, pc, sigma=SIGMA)["force"][0]
    np.testing.assert_array_equal(loads.ring_pairs, [[0, 1]])
    np.testing.assert_allclose(loads.sphere_force[0], [0, 0, ring], atol=1e-12 * ring)
    np.testing.assert_allclose(loads.sphere_force[1], [0, 0, -ring], atol=1e-12 * ring)
    # Love-Weber: the pair's attraction F at the branch 2 r is a tension F 2 r / V along z.
    volume = float(np.prod(packing.box[1] - packing.box[0]))
    assert loads.stress_by_kind["rings"][2, 2] == pytest.approx(ring * 2 * r / volume)
