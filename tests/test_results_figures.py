"""Figures 5-7 and the exact plane sections they are drawn from."""

import dataclasses

import matplotlib

matplotlib.use("Agg")

import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_rgba

import tetrapore as tp
from packings import random_packing
from tetrapore.displacement import INVADED, NW_RESERVOIR, TRAPPED
from tetrapore.results import figures, slices


@pytest.fixture(scope="module")
def drained():
    pk = random_packing(300, np.random.default_rng(3), side=3e-3)
    net = tp.PoreNetwork.from_packing(pk)
    return net, tp.drainage(net)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# -- mean curve ------------------------------------------------------------------


def test_mean_curve_is_the_mean_of_right_continuous_steps():
    a = (np.array([1.0, 0.6, 0.2]), np.array([0.0, 1.0, 2.0]))
    b = (np.array([0.7, 0.4]), np.array([0.5, 1.5]))  # first point above P* = 0
    grid = [0.0, 0.5, 1.0, 1.2, 1.5, 2.0, 3.0]
    # By hand: the state after all invasions at P*, held until the next point,
    # and Sw = 1 below a run's first point.
    sa = np.array([1.0, 1.0, 0.6, 0.6, 0.6, 0.2, 0.2])
    sb = np.array([1.0, 0.7, 0.7, 0.7, 0.4, 0.4, 0.4])
    g, mean, std = figures.mean_curve([a, b], grid)
    assert np.array_equal(g, grid)
    assert np.allclose(mean, (sa + sb) / 2, rtol=0, atol=1e-15)
    assert np.allclose(std, np.abs(sa - sb) / 2, rtol=0, atol=1e-15)
    _, _, s1 = figures.mean_curve([a, b], grid, ddof=1)
    assert np.allclose(s1, np.abs(sa - sb) / np.sqrt(2), rtol=0, atol=1e-15)


def test_mean_curve_of_one_result_returns_its_points(drained):
    _, res = drained
    _, mean, std = figures.mean_curve([res], res.p_star)
    # Distinct Pc can round to one P*: there the step holds the last point's Sw.
    last = np.append(np.diff(res.p_star) > 0, True)
    assert np.array_equal(mean[last], res.sw[last]) and np.all(std == 0)
    ps = res.p_star.tolist()
    for i in range(len(ps)):
        j = i
        while j + 1 < len(ps) and ps[j + 1] == ps[i]:
            j += 1
        assert mean[i] == res.sw[j]


def test_branch_mean_curve_of_an_imbibition_and_its_grid():
    # Two imbibition branches, P* falling from their reversals (4 and 3.5) to 0.
    a = (np.array([0.2, 0.3, 0.5, 0.6]), np.array([4.0, 3.0, 1.0, 0.0]))
    b = (np.array([0.1, 0.4, 0.4]), np.array([3.5, 2.0, 0.0]))
    grid = np.arange(0.0, 5.0, 0.5)
    g, mean, std = figures.branch_mean_curve([a, b], grid, falling=True)
    # Only the points inside both branches: P* 0 .. 3.5.
    assert np.array_equal(g, grid[grid <= 3.5])
    # By hand: the state after every event at P* >= g, held as P* falls to the next.
    sa = np.array([0.6, 0.5, 0.5, 0.3, 0.3, 0.3, 0.3, 0.2])
    sb = np.array([0.4, 0.4, 0.4, 0.4, 0.4, 0.1, 0.1, 0.1])
    assert np.allclose(mean, (sa + sb) / 2, rtol=0, atol=1e-15)
    assert np.allclose(std, np.abs(sa - sb) / 2, rtol=0, atol=1e-15)
    # A drainage branch is mean_curve on the same points.
    d = (np.array([0.3, 0.2]), np.array([1.0, 2.0]))
    e = (np.array([0.4, 0.1]), np.array([0.5, 2.5]))
    g, mean, _ = figures.branch_mean_curve([d, e], grid)
    assert np.array_equal(g, [1.0, 1.5, 2.0])
    assert np.array_equal(mean, figures.mean_curve([d, e], g)[1])
    # Branches with no common grid point give empty arrays.
    g, mean, std = figures.branch_mean_curve([d], [0.0, 3.0])
    assert g.size == mean.size == std.size == 0
    with pytest.raises(ValueError, match="non-decreasing"):
        figures.branch_mean_curve([a], grid)  # a falling branch needs falling=True


def test_hysteresis_figure(tmp_path):
    runs = [
        [("drainage", np.array([1.0, 0.5, 0.2]), np.array([0.0, 1.0, 4.0])),
         ("imbibition", np.array([0.2, 0.6]), np.array([4.0, 0.0]))],
        [("drainage", np.array([1.0, 0.3]), np.array([0.0, 4.0])),
         ("imbibition", np.array([0.3, 0.5]), np.array([4.0, 0.0]))],
    ]  # fmt: skip
    grid = np.linspace(0, 4, 9)
    means = [
        (d, *figures.branch_mean_curve([r[k][1:] for r in runs], grid, falling=d == "imbibition"))
        for k, d in enumerate(("drainage", "imbibition"))
    ]
    exp = tmp_path / "exp.csv"
    exp.write_text("sw,p_star\n1,0\n0.3,3\n")
    ax = figures.plot_hysteresis(runs, means, exp)
    # One line collection of runs a direction, the two means and the experiment.
    assert len(ax.collections) == 2 + 2  # and the two bands
    mean_lines = [ln for ln in ax.lines if ln.get_linewidth() == 2.0]
    assert [ln.get_color() for ln in mean_lines] == [
        figures.BRANCH_COLOURS["drainage"],
        figures.BRANCH_COLOURS["imbibition"],
    ]
    # The runs are drawn as steps: Sw holds from one point's P* to the next.
    path = ax.collections[0].get_segments()[0]
    assert np.array_equal(path, [[1.0, 0.0], [1.0, 1.0], [0.5, 1.0], [0.5, 4.0], [0.2, 4.0]])
    _check_image(ax.figure, tmp_path, "hysteresis")
    with pytest.raises(ValueError, match="one or more runs"):
        figures.plot_hysteresis([], means)


def test_mean_curve_errors():
    with pytest.raises(ValueError, match="empty"):
        figures.mean_curve([], [0.0])
    with pytest.raises(ValueError, match="non-decreasing"):
        figures.mean_curve([([1.0, 0.5], [2.0, 1.0])], [0.0])
    with pytest.raises(TypeError, match="pair"):
        figures.mean_curve([3.0], [0.0])
    with pytest.raises(ValueError, match="ddof=1"):
        figures.mean_curve([([1.0], [0.0])], [0.0], ddof=1)


@pytest.mark.parametrize(
    "text",
    [
        "sw,p_star\n1,0\n0.5,2\n0.2,5\n",
        "# Culligan 2004\nS_w [-], P* (-), run\n1,0,1\n0.5,2,1\n0.2,5,1\n",
        "p_star,Sw\n0,1\n2,0.5\n5,0.2\n",
        "1,0\n0.5,2\n0.2,5\n",
    ],
)
def test_experiment_csv_formats(tmp_path, text):
    path = tmp_path / "exp.csv"
    path.write_text(text)
    sw, ps = figures.read_experiment_csv(path)
    assert np.array_equal(sw, [1.0, 0.5, 0.2]) and np.array_equal(ps, [0.0, 2.0, 5.0])


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("saturation_x,pressure\n1,0\n", "name them 'sw' and 'p_star'"),
        ("1,0,3\n0.5,2,3\n", "3 unnamed columns"),
        ("sw,p_star\n100,0\n50,2\n", "percentages"),
        ("sw,p_star\n", "no data rows"),
        ("sw,p_star\n1,a\n", "not numeric"),
    ],
)
def test_experiment_csv_errors(tmp_path, text, match):
    path = tmp_path / "exp.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        figures.read_experiment_csv(path)


# -- sections --------------------------------------------------------------------


def _affine_keeping_z(v, rng):
    """A random affine map that keeps z: sections z = h scale by |det A|."""
    a = rng.normal(size=(2, 2)) + 2 * np.eye(2)
    c = rng.normal(size=2)
    out = v.copy()
    out[:, :2] = v[:, :2] @ a.T + np.outer(v[:, 2], c) + rng.normal(size=2)
    return out, abs(np.linalg.det(a))


@pytest.mark.parametrize("h", [0.1, 0.37, 0.5, 0.9])
def test_tetrahedron_sections_match_closed_forms(h):
    rng = np.random.default_rng(int(h * 100))
    # The corner simplex: section z = h is the right triangle of legs 1 - h.
    simplex = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    # Two skew unit segments at z = 0 and z = 1: section z = h is the
    # parallelogram (1 - h) [AB] + h [CD] of area h (1 - h) |AB x CD|.
    skew = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 1], [0, 1, 1.0]])
    for tet, area in ((simplex, (1 - h) ** 2 / 2), (skew, h * (1 - h))):
        for _ in range(3):
            v, scale = _affine_keeping_z(tet, rng)
            poly = slices.convex_section(v[rng.permutation(4)], 2, h)
            assert slices.polygon_area(poly) == pytest.approx(area * scale, rel=1e-12)
    # A plane through a face gives the face; one through a vertex, nothing.
    assert slices.polygon_area(slices.convex_section(simplex, 2, 0.0)) == pytest.approx(0.5)
    assert len(slices.convex_section(simplex, 2, 1.0)) < 3


@pytest.mark.parametrize("case", ["fcc", "random"])
def test_polygons_tile_the_box_section(case, drained):
    if case == "fcc":
        net = tp.PoreNetwork.from_packing(tp.fcc_packing(cells=3, radius=1.0))
    else:
        net = drained[0]
    box = net.box
    centres = net.packing.centres
    for axis in range(3):
        # The middle, a generic plane and a plane through sphere centres
        # (faces of tetrahedra lie in it: each must be counted once).
        for pos in (None, box[0, axis] + 0.3137 * (box[1, axis] - box[0, axis])):
            for p in (pos, centres[len(centres) // 2, axis]):
                sec = slices.section(net, axis, p)
                assert sec.areas.sum() == pytest.approx(sec.box_area, rel=1e-9)
                assert np.all(sec.areas > 0) and len(sec.pores) == len(set(sec.pores))


def test_discs_are_the_sphere_sections(drained):
    net, _ = drained
    pos = 1.234e-3
    sec = slices.section(net, "y", pos)
    c, r = net.packing.centres, net.packing.radii
    d = c[:, 1] - pos
    cut = np.abs(d) < r
    assert np.array_equal(sec.spheres, np.flatnonzero(cut))
    assert np.allclose(sec.disc_radii**2 + d[cut] ** 2, r[cut] ** 2, rtol=1e-12)
    assert np.array_equal(sec.disc_centres, c[cut][:, [0, 2]])


def test_section_errors(drained):
    net, _ = drained
    with pytest.raises(ValueError, match="outside the box"):
        slices.section(net, "y", 1.0)
    with pytest.raises(ValueError, match="axis must be"):
        slices.section(net, "w")


# -- images ----------------------------------------------------------------------


def _check_image(fig, tmp_path, name):
    png, pdf = figures.save_figure(fig, tmp_path / name, dpi=100)
    w, h = np.round(fig.get_size_inches() * 100).astype(int)
    img = mpimg.imread(png)
    assert img.shape[:2] == (h, w)
    assert img[..., :3].var() > 0
    assert pdf.stat().st_size > 1000 and pdf.read_bytes()[:5] == b"%PDF-"


def test_figure5_ensemble(drained, tmp_path):
    _, res = drained
    runs = [res, (res.sw[::2], res.p_star[::2])]
    mean = figures.mean_curve(runs, np.linspace(0, res.p_star[-1], 50))
    exp = tmp_path / "exp.csv"
    exp.write_text("sw,p_star\n1,0\n0.6,1.5\n0.2,4\n")
    ax = figures.plot_ensemble(runs, mean, exp)
    assert ax.get_xlim() == (0.0, 1.0)
    assert "S_w" in ax.get_xlabel() and "P^*" in ax.get_ylabel()
    assert len(ax.lines) == 2  # the mean and the experiment
    _check_image(ax.figure, tmp_path, "fig5")
    with pytest.raises(ValueError, match="equal length"):
        figures.plot_ensemble(runs, (mean[0], mean[1][:3], mean[2]))


def test_figure6_phase_slices_colour_each_pore_by_its_phase(drained, tmp_path):
    net, res = drained
    pcs = [0.0, res.breakthrough_pc, float(res.pc[-1])]
    fig = res.plot_phase_slices(pcs)
    axes = fig.axes
    assert len(axes) == 3
    sec = slices.section(net, "y")
    for ax, pc in zip(axes, pcs, strict=True):
        assert ax.get_aspect() == 1.0
        polys = ax.collections[0]
        want = [to_rgba(figures.STATE_COLOURS[int(s)]) for s in res.state_at(pc)[sec.pores]]
        assert np.allclose(polys.get_facecolor(), want)
    # At Pc = 0 only the inlet's reservoir pores are non-wetting.
    first = axes[0].collections[0].get_facecolor()
    nw = np.all(np.isclose(first, to_rgba(figures.NONWETTING_COLOUR)), axis=1)
    assert np.array_equal(nw, res.state[sec.pores] == NW_RESERVOIR)
    _check_image(fig, tmp_path, "fig6")
    with pytest.raises(ValueError, match="pcs must be"):
        res.plot_phase_slices([-1.0])
    with pytest.raises(ValueError, match="state has shape"):
        figures.plot_phase_slices(net, [res.state[:-1]])


def test_figure7_pressure_slice(drained, tmp_path):
    net, res = drained
    ax = res.plot_pressure_slice(axis="x")
    pn = float(res.pc[-1])
    sec = slices.section(net, "x")
    p = np.asarray(ax.collections[0].get_array())
    state = res.state_at(pn)[sec.pores]
    assert np.all(p[state == INVADED] == pn)
    tr = state == TRAPPED
    assert tr.any()
    cl = res.trapped.pore_cluster[sec.pores[tr]]
    assert np.allclose(p[tr], pn - res.trapped.pc_trap[cl], rtol=0, atol=1e-12)
    assert ax.get_aspect() == 1.0 and "y (mm)" == ax.get_xlabel()
    _check_image(ax.figure, tmp_path, "fig7")


def test_result_without_network_needs_one(drained):
    net, res = drained
    bare = dataclasses.replace(res, network=None)
    with pytest.raises(ValueError, match="holds no network"):
        bare.plot_pressure_slice()
    assert bare.plot_pressure_slice(net) is not None


def test_a_failed_save_keeps_the_previous_files_whole(tmp_path, monkeypatch):
    import errno

    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [0, 1])
    png, pdf = figures.save_figure(fig, tmp_path / "f", dpi=50)
    before = png.read_bytes(), pdf.read_bytes()
    real = type(fig).savefig

    def full_after_half(self, fname, **kwargs):
        real(self, fname, **kwargs)
        with open(fname, "r+b") as f:  # the disk fills half-way through the file
            f.truncate(len(before[1]) // 2)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(type(fig), "savefig", full_after_half)
    ax.plot([0, 1], [1, 0])
    with pytest.raises(
        OSError, match=r"could not write .*f\.png: No space left.*nothing was changed"
    ):
        figures.save_figure(fig, tmp_path / "f", dpi=50)
    assert (png.read_bytes(), pdf.read_bytes()) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.pdf", "f.png"]
    plt.close(fig)
