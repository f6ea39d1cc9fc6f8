"""Relative permeability: corner films, phase conductances and kr along displacements."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import _core
from tetrapore.flow import FilmGeometry, phase_conductances
from tetrapore.flow._relperm import _phase_flow
from tetrapore.network._entry_radius import entry_radius


@pytest.fixture(scope="module")
def packing():
    return tp.generate_packing(
        "culligan2004", 0.45, n=300, seed=11, start_friction=0.15, progress=False
    )


@pytest.fixture(scope="module")
def net(packing):
    return tp.PoreNetwork.from_packing(packing)


@pytest.fixture(scope="module")
def drained(net):
    return tp.drainage(net)


@pytest.fixture(scope="module")
def kr(net, drained):
    return tp.relative_permeability(net, drained, max_points=60)


def _solids(centres, radii):
    s = np.zeros((len(centres), 3, 6))
    s[:, :, 1:3] = centres
    s[:, :, 3] = radii
    return s


# -- corner films of one section ------------------------------------------------------


def _touching_corner(R, r):
    """Wetting area and wetted arc of the cusp between two touching circles of radius R
    behind a meniscus of radius r, theta = 0: triangle of the three centres less the
    three sectors."""
    alpha = np.arccos(R / (R + r))
    h = np.sqrt((R + r) ** 2 - R**2)
    return R * h - R * R * alpha - 0.5 * r * r * (np.pi - 2 * alpha), 2 * R * alpha


@pytest.mark.parametrize("r", [1e-3, 0.02, 0.05, 0.0883])
def test_corner_of_touching_circles_is_the_closed_form(r):
    c = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, np.sqrt(3.0)]])
    area, wetted = _core.section_corner_films(_solids(c[None], 1.0), 0.0, np.array([r]))
    a, w = _touching_corner(1.0, r)
    np.testing.assert_allclose(area[0], a, rtol=1e-12, atol=1e-14)  # R^2 = 1: round-off
    np.testing.assert_allclose(wetted[0], w, rtol=1e-12)


def _dense_section(rng):
    """Three circles whose pair gaps are those of a dense packing: -5 % to +5 % of a radius."""
    radii = rng.uniform(0.5, 1.5, 3)
    gap = rng.uniform(-0.05, 0.05, 3) * radii.min()
    d01, d12, d20 = (
        radii[0] + radii[1] + gap[0],
        radii[1] + radii[2] + gap[1],
        radii[2] + radii[0] + gap[2],
    )
    x = (d01**2 + d20**2 - d12**2) / (2 * d01)
    return np.array([[0.0, 0.0], [d01, 0.0], [x, np.sqrt(d20**2 - x**2)]]), radii


def test_corners_and_the_non_wetting_domain_tile_the_void(rng):
    # At the MS-P entry radius the kernel reports A_n: corners + A_n = void area, for
    # sections with touching, overlapping and slightly open pairs and any contact angle.
    for _ in range(300):
        c, radii = _dense_section(rng)
        theta = rng.uniform(0.0, 1.2)
        e = entry_radius(c, radii, theta=theta)
        assert e.status <= 2
        area, _ = _core.section_corner_films(_solids(c[None], radii), theta, np.array([e.r_entry]))
        assert area.sum() + e.area_nw == pytest.approx(e.void_area, rel=1e-9)


def test_corner_films_grow_with_the_meniscus_radius():
    c = np.array([[0.0, 0.0], [2.05, 0.0], [1.0, 1.8]])
    radii = np.array([1.0, 1.0, 0.9])
    e = entry_radius(c, radii)
    r = np.linspace(1e-3, e.r_entry, 50)
    area, wetted = _core.section_corner_films(_solids(np.repeat(c[None], 50, 0), radii), 0.0, r)
    factor = (area**3 / np.where(wetted > 0, wetted, 1.0) ** 2).sum(axis=1)
    assert (np.diff(area.sum(axis=1)) >= 0).all() and (np.diff(factor) >= 0).all()
    # The gap of pair 0 (0.05 wide) holds no corner until a meniscus can bridge it.
    assert area[0, 0] == 0 and area[-1, 0] > 0


def test_corner_film_input_is_checked():
    c = np.array([[[0.0, 0.0], [2.0, 0.0], [1.0, 1.7]]])
    with pytest.raises(ValueError, match="r"):
        _core.section_corner_films(_solids(c, 1.0), 0.0, np.array([0.0]))
    with pytest.raises(ValueError, match="theta"):
        _core.section_corner_films(_solids(c, 1.0), 2.0, np.array([0.1]))


# -- the flow of one phase on a graph of known conductances -----------------------------


def test_parallel_and_series_paths_give_the_closed_form():
    # Inlet 0, outlet 5. Path A: 0-1-2-5 (series 1, 2, 4), path B: 0-3-5 (3, 6), a dead
    # end 1-4 and an island 6-7 that must carry nothing (and not break the solve).
    tp_ = np.array([[0, 1], [1, 2], [2, 5], [0, 3], [3, 5], [1, 4], [6, 7]])
    g = np.array([1.0, 2.0, 4.0, 3.0, 6.0, 5.0, 7.0])
    inlet = np.zeros(8, bool)
    outlet = np.zeros(8, bool)
    inlet[0], outlet[5] = True, True
    g_a = 1 / (1 / 1.0 + 1 / 2.0 + 1 / 4.0)
    g_b = 1 / (1 / 3.0 + 1 / 6.0)
    q, _ = _phase_flow(tp_, g, inlet, outlet, 2.0, "direct", 1e-12)
    assert q == pytest.approx(2.0 * (g_a + g_b), rel=1e-12)
    only_a = np.where(np.isin(np.arange(7), [0, 1, 2, 5, 6]), g, 0.0)
    q_a, _ = _phase_flow(tp_, only_a, inlet, outlet, 2.0, "amg", 1e-12)
    assert q_a / q == pytest.approx(g_a / (g_a + g_b), rel=1e-10)  # kr of path A
    cut = g.copy()
    cut[[2, 4]] = 0.0
    assert _phase_flow(tp_, cut, inlet, outlet, 2.0, "amg", 1e-12) == (0.0, 0)


# -- phase conductances on a real network --------------------------------------------


def test_phase_conductances_follow_the_rules(net, drained):
    geo = FilmGeometry(net, drained.sigma, drained.theta)
    pc = 1.2 * drained.breakthrough_pc
    state = drained.state_at(pc)
    fixed = net.touches("zmin") | net.touches("zmax")
    g = phase_conductances(geo, state, pc, fixed=fixed)
    a, b = net.throat_pores.T
    wet = np.isin(state, tp.displacement.phases.WETTING_PHASES) | (
        np.isin(state, [tp.Phase.NW_RESERVOIR, tp.Phase.W_RESERVOIR]) & fixed
    )
    bulk = wet[a] & wet[b] & (geo.bulk > 0)
    np.testing.assert_array_equal(g.wetting[bulk], geo.bulk[bulk])
    assert (g.wetting[g.corner] < geo.bulk[g.corner]).all()
    assert (g.wetting + g.non_wetting <= geo.bulk * (1 + 1e-15)).all()
    nw = g.non_wetting > 0
    assert not (nw & (bulk & ~(fixed[a] | fixed[b]))).any()
    assert (geo.entry_pressure[nw] <= pc).all()
    # The films shrink as Pc rises: every conductance of the wetting phase falls.
    higher = phase_conductances(geo, state, 3 * pc, fixed=fixed)
    assert (higher.wetting <= g.wetting).all()
    assert (higher.film_area[g.corner] < g.film_area[g.corner]).any()


def test_phase_conductances_check_the_state(net, drained):
    geo = FilmGeometry(net, drained.sigma, drained.theta)
    with pytest.raises(ValueError, match="Phase codes"):
        phase_conductances(geo, np.zeros(3, np.int8), 100.0)
    with pytest.raises(ValueError, match="Phase codes"):
        phase_conductances(geo, np.full(net.n_pores, 9), 100.0)
    with pytest.raises(ValueError, match="pc"):
        phase_conductances(geo, drained.state, -1.0)


# -- kr along primary drainage ----------------------------------------------------------


def test_kr_w_is_one_at_full_saturation(kr):
    assert kr.sw[0] == 1.0 and kr.pc[0] == 0.0
    assert kr.kr_w[0] == pytest.approx(1.0, abs=1e-9)
    assert kr.kr_nw[0] == 0.0


def test_kr_nw_is_zero_before_breakthrough_and_not_after(kr, drained):
    before = kr.pc < drained.breakthrough_pc
    assert before.sum() > 3 and (kr.kr_nw[before] == 0).all()
    assert (kr.kr_nw[~before] > 0).all()


def test_kr_w_falls_monotonically_along_primary_drainage(kr):
    assert (np.diff(kr.kr_w) <= 1e-8 * kr.kr_w[:-1]).all()
    assert kr.kr_w[-1] < 0.05 * kr.kr_w[0]


def test_relative_permeabilities_add_up_to_at_most_one(kr):
    assert (kr.kr_w + kr.kr_nw <= 1 + 1e-8).all()
    assert (kr.kr_w >= 0).all() and (kr.kr_nw >= 0).all()


def test_saturations_are_the_recorded_ones(kr, drained):
    idx = np.searchsorted(drained.pc, kr.pc)
    np.testing.assert_allclose(kr.sw, drained.sw[idx], rtol=0, atol=1e-12)


def test_kr_does_not_depend_on_viscosities_and_flows_do(net, drained, kr):
    pcs = kr.pc[::6]
    other = tp.relative_permeability(net, drained, pcs, mu_w=2e-3, mu_nw=1e-3, delta_p=10.0)
    pick = np.isin(kr.pc, pcs)
    np.testing.assert_allclose(other.kr_w, kr.kr_w[pick], rtol=1e-7)
    np.testing.assert_allclose(other.kr_nw, kr.kr_nw[pick], rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(other.q_w, kr.q_w[pick] * 10.0 / 2.0, rtol=1e-7)
    assert other.k == pytest.approx(kr.k, rel=1e-9)


def _kr_of(packing):
    net = tp.PoreNetwork.from_packing(packing)
    return tp.relative_permeability(net, tp.drainage(net), max_points=12)


@pytest.mark.parametrize("scale", [1e-3, 1e3])
def test_kr_does_not_depend_on_the_length_unit(packing, scale):
    ref = _kr_of(packing)
    scaled = _kr_of(tp.Packing(packing.centres * scale, packing.radii * scale, packing.box * scale))
    np.testing.assert_allclose(scaled.sw, ref.sw, rtol=0, atol=1e-12)
    np.testing.assert_allclose(scaled.pc, ref.pc / scale, rtol=1e-9)
    np.testing.assert_allclose(scaled.kr_w, ref.kr_w, rtol=1e-6)
    np.testing.assert_allclose(scaled.kr_nw, ref.kr_nw, rtol=1e-6, atol=1e-12)


def test_kr_does_not_depend_on_sphere_order_or_mirroring(packing, rng):
    ref = _kr_of(packing)
    order = rng.permutation(packing.n)
    c = packing.centres[order].copy()
    c[:, 0] = packing.box[0, 0] + packing.box[1, 0] - c[:, 0]
    moved = _kr_of(tp.Packing(c, packing.radii[order], packing.box))
    np.testing.assert_allclose(moved.sw, ref.sw, rtol=0, atol=1e-12)
    np.testing.assert_allclose(moved.kr_w, ref.kr_w, rtol=1e-6)
    np.testing.assert_allclose(moved.kr_nw, ref.kr_nw, rtol=1e-6, atol=1e-12)


# -- imbibition and the cycle -----------------------------------------------------------


def test_cycle_branches_and_bounds(net, drained):
    loops = tp.cycle(net, [1.5 * drained.breakthrough_pc, 0.0])
    r = tp.relative_permeability(net, loops, max_points=15)
    assert r.directions == ("drainage", "imbibition")
    assert set(r.branch.tolist()) == {0, 1}
    assert (r.kr_w + r.kr_nw <= 1 + 1e-8).all()
    imb = r.branch == 1
    # Trapped non-wetting clusters stay in place: at Pc = 0 after imbibition the
    # non-wetting phase does not flow, and the wetting phase has less room than at Sw = 1.
    assert r.pc[imb][-1] == 0.0 and r.kr_nw[imb][-1] == 0.0
    assert 0 < r.kr_w[imb][-1] < 1
    # Imbibition from the same state by itself gives the same points.
    alone = tp.relative_permeability(net, loops.branches[1].result, r.pc[imb])
    np.testing.assert_allclose(alone.kr_w, r.kr_w[imb], rtol=1e-9)


def test_curve_outputs(kr, tmp_path):
    kr.to_csv(tmp_path / "kr.csv")
    rows = (tmp_path / "kr.csv").read_text().splitlines()
    assert rows[0] == "branch,direction,pc_pa,sw,kr_w,kr_nw" and len(rows) == len(kr.pc) + 1
    assert "relative permeability along z" in kr.summary()
    kw, knw = kr.on_sw_grid([kr.sw.min(), 0.5, 1.0, 1.5])
    assert kw[2] == pytest.approx(kr.kr_w[0]) and np.isnan(kw[3]) and np.isfinite(knw[:3]).all()
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    ax = kr.plot()
    assert len(ax.lines) == 2


def test_bad_arguments_are_named(net, drained, packing):
    with pytest.raises(TypeError, match="DrainageResult"):
        tp.relative_permeability(net, "result")
    with pytest.raises(ValueError, match="pressures"):
        tp.relative_permeability(net, drained, [-1.0])
    with pytest.raises(ValueError, match="axis"):
        tp.relative_permeability(net, drained, axis="w")
    with pytest.raises(ValueError, match="mu_nw"):
        tp.relative_permeability(net, drained, mu_nw=0.0)
    other = tp.PoreNetwork.from_packing(
        tp.Packing(packing.centres[:-5], packing.radii[:-5], packing.box)
    )
    with pytest.raises(ValueError, match="network that was displaced"):
        tp.relative_permeability(other, drained)
    loops = tp.cycle(net, [500.0, 0.0])
    with pytest.raises(ValueError, match="cycle"):
        tp.relative_permeability(net, loops, [100.0])


def test_solvers_agree(net, drained, kr):
    pcs = kr.pc[::8]
    for solver in ("direct", "amg"):
        other = tp.relative_permeability(net, drained, pcs, solver=solver)
        pick = np.isin(kr.pc, pcs)
        np.testing.assert_allclose(other.kr_w, kr.kr_w[pick], rtol=1e-7)
        np.testing.assert_allclose(other.kr_nw, kr.kr_nw[pick], rtol=1e-7, atol=1e-12)
