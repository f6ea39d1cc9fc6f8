"""The same physical problem gives the same drainage however it is written.

On DEM packings (where 15 to 46 % of the throats share their entry pressure
with another, through the gap rule): renumbering the spheres, translating by
1 m, changing the length unit (x 1e-3, x 1e3), mirroring and exchanging axes
(draining along the matching axis) give the same final state of every pore,
the same residual saturation, and invasion and breakthrough pressures that
scale with 1 / length. Pores are matched across the two networks by their
vertices (spheres and walls mapped by the transformation), never by number.
"""

import numpy as np
import pytest

import tetrapore as tp

N_PACKINGS = 20
# Pressures scale exactly but for round-off (MS-P to ~1e-12). A shift by 1 m
# rounds every coordinate to 2.2e-16 m: the shifted packing is not quite the
# same one, and a threshold set by a gap g between two grains (the gap rule)
# moves by about 2e-16 m / g of itself, 2e-9 for g = 0.1 um. The states, which
# the tie rule protects, must not move at all.
PC_RTOL = {"shifted 1 m": 1e-6}
PC_RTOL_DEFAULT = 1e-9


@pytest.fixture(scope="module")
def packings():
    return [
        # REFD directly: this loose a target is far from the jam, where the
        # fast method would fall back to it after trying.
        tp.generate_packing(
            "culligan2004", 0.45, n=250, seed=seed, start_friction=0.15, method="refd",
            progress=False,
        )
        for seed in range(N_PACKINGS)
    ]


def _identity_walls():
    return {w: w for w in range(-6, 0)}


def transformations(packing, rng):
    """(name, packing, sphere map new -> old, wall map new -> old, length factor, axis, inlet)."""
    c, r, box = packing.centres, packing.radii, packing.box
    n = c.shape[0]
    ident = np.arange(n)
    walls = _identity_walls()
    out = []
    perm = rng.permutation(n)
    out.append(("permuted", tp.Packing(c[perm], r[perm], box), perm, walls, 1.0, "z", "high"))
    out.append(("shifted 1 m", tp.Packing(c + 1.0, r, box + 1.0), ident, walls, 1.0, "z", "high"))
    for s in (1e-3, 1e3):
        scaled = tp.Packing(c * s, r * s, box * s)
        out.append((f"scaled {s:g}", scaled, ident, walls, s, "z", "high"))
    mx = c.copy()
    mx[:, 0] = box[0, 0] + box[1, 0] - c[:, 0]
    out.append(
        ("mirrored x", tp.Packing(mx, r, box), ident, {**walls, -1: -2, -2: -1}, 1.0, "z", "high")
    )
    mz = c.copy()
    mz[:, 2] = box[0, 2] + box[1, 2] - c[:, 2]
    # Upside down, the non-wetting phase comes from the (new) bottom.
    out.append(
        ("mirrored z", tp.Packing(mz, r, box), ident, {**walls, -5: -6, -6: -5}, 1.0, "z", "low")
    )
    sw = [2, 1, 0]
    out.append(
        (
            "x and z exchanged",
            tp.Packing(c[:, sw], r, box[:, sw]),
            ident,
            {**walls, -1: -5, -2: -6, -5: -1, -6: -2},
            1.0,
            "x",
            "high",
        )
    )
    return out


def pore_keys(network, sphere_map, wall_map):
    """Each pore's vertices in the original packing's numbering, as a sorted tuple."""
    v = network.pore_vertices
    walls = np.array([wall_map[w] for w in range(-6, 0)])
    mapped = np.where(v >= 0, sphere_map[np.maximum(v, 0)], walls[np.clip(v + 6, 0, 5)])
    return [tuple(row) for row in np.sort(mapped, axis=1)]


def transformed_networks(packing, keys, rng, *, shifted=True):
    """(name, network, idx, scale, axis, inlet) for each way `transformations` writes
    `packing`: idx[i] is the pore of the new network that is pore i (key keys[i]) of
    the original one. `shifted=False` leaves out the 1 m translation."""
    for name, other, smap, wmap, scale, axis, inlet in transformations(packing, rng):
        if name == "shifted 1 m" and not shifted:
            continue
        onet = tp.PoreNetwork.from_packing(other)
        where = {key: i for i, key in enumerate(pore_keys(onet, smap, wmap))}
        assert sorted(where) == sorted(keys), f"{name}: other pores"
        yield name, onet, np.array([where[key] for key in keys]), scale, axis, inlet


def test_drainage_is_invariant_on_dem_packings(packings):
    rng = np.random.default_rng(2026)
    n_tied = []
    for k, packing in enumerate(packings):
        net = tp.PoreNetwork.from_packing(packing)
        pe = net.entry_pressure(0.0728, 0.0)
        finite = np.sort(pe[np.isfinite(pe)])
        n_tied.append(np.mean(np.isclose(finite[1:], finite[:-1], rtol=1e-12, atol=0)))
        keys = pore_keys(net, np.arange(packing.n), _identity_walls())
        ref = {sides: tp.drainage(net, sides=sides) for sides in ("open", "closed")}
        for name, onet, idx, scale, axis, inlet in transformed_networks(packing, keys, rng):
            for sides, res in ref.items():
                got = tp.drainage(onet, sides=sides, axis=axis, inlet=inlet)
                what = f"packing {k}, {name}, {sides} sides"
                np.testing.assert_array_equal(got.state[idx], res.state, err_msg=what)
                assert got.residual_sw == pytest.approx(res.residual_sw, abs=1e-12), what
                rtol = PC_RTOL.get(name, PC_RTOL_DEFAULT)
                np.testing.assert_allclose(
                    got.invasion_pc[idx] * scale, res.invasion_pc, rtol=rtol, err_msg=what
                )
                assert got.breakthrough_pc * scale == pytest.approx(
                    res.breakthrough_pc, rel=rtol
                ), what
                trapped = res.trapped.pore_cluster >= 0
                np.testing.assert_allclose(
                    got.trapped.pc_trap[got.trapped.pore_cluster[idx][trapped]] * scale,
                    res.trapped.pc_trap[res.trapped.pore_cluster[trapped]],
                    rtol=rtol,
                    err_msg=what,
                )
    # The check has teeth only if the packings are full of tied thresholds.
    assert np.median(n_tied) > 0.05


def test_imbibition_and_snap_off_are_invariant(packings):
    # The falling branch too: filling by meeting rings and snap-off from the
    # sections, YADE's filling with snap-off by rings, and imbibition without
    # films give the same states renumbered, rescaled and mirrored.
    rng = np.random.default_rng(7)
    packing = packings[0]
    net = tp.PoreNetwork.from_packing(packing)
    keys = pore_keys(net, np.arange(packing.n), _identity_walls())
    options = (
        {"snap_off": "section"},
        {"criterion": "yade", "snap_off": "rings"},
        {"films": False},
    )
    drained = tp.drainage(net)
    refs = [tp.imbibition(net, drained, **opts) for opts in options]
    assert np.isfinite(refs[0].snap_pc).sum() > 10 and len(refs[0].trapped_nw) > 3
    assert np.isfinite(refs[1].snap_pc).sum() > 0 and len(refs[2].trapped) > 0
    # Not shifted: gap-set thresholds move with the rounded coordinates (see above).
    for name, onet, idx, scale, axis, inlet in transformed_networks(
        packing, keys, rng, shifted=False
    ):
        odrained = tp.drainage(onet, axis=axis, inlet=inlet)
        for opts, ref in zip(options, refs, strict=True):
            what = f"{name}, {opts}"
            got = tp.imbibition(onet, odrained, axis=axis, inlet=inlet, **opts)
            np.testing.assert_array_equal(got.state[idx], ref.state, err_msg=what)
            assert got.residual_nw == pytest.approx(ref.residual_nw, abs=1e-12), what
            np.testing.assert_allclose(
                got.filling_pc[idx] * scale, ref.filling_pc, rtol=PC_RTOL_DEFAULT, err_msg=what
            )


def test_cycles_are_invariant(packings):
    # The secondary drainage after a main imbibition (cut-off non-wetting
    # clusters that join, the certificates of docs/model.md), with and without
    # films: the same states of every branch renumbered, rescaled and mirrored.
    rng = np.random.default_rng(11)
    packing = packings[1]
    net = tp.PoreNetwork.from_packing(packing)
    keys = pore_keys(net, np.arange(packing.n), _identity_walls())
    # A reversal above the last invasion, so that round-off in the scaled
    # thresholds cannot move a pore across it.
    pmax = 1.01 * float(tp.drainage(net).pc[-1])
    refs = {films: tp.cycle(net, [pmax, 0.0, pmax], films=films) for films in (True, False)}
    secondary = refs[True].branches[2].result
    assert np.isfinite(secondary.invasion_pc).sum() > 10 and len(secondary.trapped) > 0
    # Not shifted: gap-set thresholds move with the rounded coordinates (see above).
    for name, onet, idx, scale, axis, inlet in transformed_networks(
        packing, keys, rng, shifted=False
    ):
        for films, ref in refs.items():
            got = tp.cycle(onet, [pmax / scale, 0.0, pmax / scale], films=films, axis=axis,
                           inlet=inlet)  # fmt: skip
            for k, (a, b) in enumerate(zip(got.branches, ref.branches, strict=True)):
                what = f"{name}, films={films}, branch {k}"
                np.testing.assert_array_equal(a.result.state[idx], b.result.state, err_msg=what)
            a, b = got.branches[2].result, ref.branches[2].result
            np.testing.assert_allclose(
                a.invasion_pc[idx] * scale, b.invasion_pc, rtol=PC_RTOL_DEFAULT, err_msg=name
            )


def test_snap_off_lies_between_entry_and_inscribed_radius(packings):
    # Every section, walls included: the thread snaps off as Pc falls below
    # entry (r_snap >= r_entry) and before the menisci fill the section.
    from tetrapore.network.snap_off import snap_off_radius

    net = tp.PoreNetwork.from_packing(packings[1])
    r = snap_off_radius(net)
    some = r > 0
    assert some.mean() > 0.3 and (net.throat_vertices[some] < 0).any()
    assert np.all(r[some] >= net.throat_entry_radius[some] * (1 - 1e-12))
    assert np.all(r[some] <= net.throat_inscribed_radius[some] * (1 + 1e-8))
