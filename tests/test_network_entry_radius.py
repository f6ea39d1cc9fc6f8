"""MS-P entry radius of throat cross-sections (SPEC 4.3).

Checked against the SPEC's reference values, against an independent
computation of the morphological opening for theta = 0 (the eroded set bounded
by the offset circles, dilated back by the Steiner formula, solved with
brentq), against closed forms and a Monte Carlo estimate of the void area, and
for the invariances and the continuity the physics demands.
"""

import doctest
import importlib
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from largest_empty_circle import largest_empty_circle
from tetrapore import _core
from tetrapore.network._entry_radius import ThroatEntry, entry_radius

S3 = math.sqrt(3.0)
EQUILATERAL = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, S3]])
FIELDS = ("r_entry", "r_inscribed", "r_min", "void_area", "area_nw", "length_nw", "length_ns")


def circle_row(c, r):
    return [0.0, c[0], c[1], r, 0.0, 0.0]


def sections_from_circles(centres, radii):
    """(T, 3, 6) kernel input from (T, 3, 2) centres and (T, 3) radii."""
    t = centres.shape[0]
    s = np.zeros((t, 3, 6))
    s[:, :, 1:3] = centres
    s[:, :, 3] = radii
    return s


def random_triangles(rng, n, eps_lo, eps_hi):
    """Three circles with pair distances (Ri + Rj)(1 + eps), eps in [eps_lo, eps_hi]."""
    radii = rng.uniform(0.5, 1.5, size=(n, 3))
    eps = rng.uniform(eps_lo, eps_hi, size=(n, 3))
    d01 = (radii[:, 0] + radii[:, 1]) * (1 + eps[:, 0])
    d12 = (radii[:, 1] + radii[:, 2]) * (1 + eps[:, 1])
    d20 = (radii[:, 2] + radii[:, 0]) * (1 + eps[:, 2])
    x2 = (d01**2 + d20**2 - d12**2) / (2 * d01)
    y2 = np.sqrt(np.maximum(d20**2 - x2**2, 0.0))
    centres = np.zeros((n, 3, 2))
    centres[:, 1, 0] = d01
    centres[:, 2, 0] = x2
    centres[:, 2, 1] = y2
    # A random rigid motion: the answer must not depend on where the section sits.
    phi = rng.uniform(0, 2 * np.pi, n)
    rot = np.stack([np.cos(phi), -np.sin(phi), np.sin(phi), np.cos(phi)], -1).reshape(n, 2, 2)
    centres = np.einsum("tij,tkj->tki", rot, centres) + rng.uniform(-5, 5, size=(n, 1, 2))
    return centres, radii


# ---- independent reference for theta = 0: the morphological opening ---------------


def _offset_corner(ci, ri, cj, rj, ck):
    """Intersection of circles (ci, ri), (cj, rj) on the same side of line ci-cj as ck."""
    d = np.linalg.norm(cj - ci)
    a = (ri**2 - rj**2 + d**2) / (2 * d)
    h2 = ri**2 - a**2
    if h2 < 0:
        return None
    u = (cj - ci) / d
    v = np.array([-u[1], u[0]])
    side = np.sign(np.dot(ck - ci, v))
    return ci + a * u + side * math.sqrt(h2) * v


def cross2(a, b):
    """z component of a x b for 2-vectors (arrays of them along the last axis)."""
    a, b = np.asarray(a), np.asarray(b)
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _angle(a, b):
    cosv = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.acos(min(1.0, max(-1.0, cosv)))


def opening_measures(centres, radii, r):
    """Area and perimeter of the opening by a disc r of the void in the triangle.

    The eroded set E = {x : |x - ci| >= Ri + r} inside the triangle is the
    curvilinear triangle between the three offset circles; the opening is E
    dilated by r, whose area and perimeter follow from Steiner's formula
    A(E) + r L(E) + pi r^2 and L(E) + 2 pi r. Returns None when E is not that
    curvilinear triangle or its dilation leaves the triangle.
    """
    rho = radii + r
    m = []
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        p = _offset_corner(centres[i], rho[i], centres[j], rho[j], centres[k])
        if p is None or np.linalg.norm(p - centres[k]) <= rho[k]:
            return None
        m.append(p)
    # m[i] joins circles i and i+1: circle i carries the arc m[i-1] -> m[i].
    area_tri = 0.5 * abs(cross2(m[1] - m[0], m[2] - m[0]))
    seg, length = 0.0, 0.0
    for i in range(3):
        a, b = m[(i + 2) % 3] - centres[i], m[i] - centres[i]
        phi = _angle(a, b)
        # The arc must face the inside: its midpoint lies inside the triangle of m.
        mid = centres[i] + rho[i] * (a + b) / np.linalg.norm(a + b)
        if not _inside(mid, m):
            return None
        seg += 0.5 * rho[i] ** 2 * (phi - math.sin(phi))
        length += rho[i] * phi
        # The opening stays inside the section triangle: E at distance >= r from its edges.
        for t in np.linspace(0, 1, 25):
            x = centres[i] + rho[i] * _slerp(a, b, t)
            if _edge_distance(x, centres) < r:
                return None
    area_e = area_tri - seg
    return area_e + r * length + math.pi * r * r, length + 2 * math.pi * r


def _slerp(a, b, t):
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    om = math.acos(min(1.0, max(-1.0, float(np.dot(a, b)))))
    if om < 1e-12:
        return a
    return (math.sin((1 - t) * om) * a + math.sin(t * om) * b) / math.sin(om)


def _inside(x, tri):
    s = [cross2(tri[(k + 1) % 3] - tri[k], x - tri[k]) for k in range(3)]
    return all(v > 0 for v in s) or all(v < 0 for v in s)


def _edge_distance(x, tri):
    out = np.inf
    for k in range(3):
        a, b = tri[k], tri[(k + 1) % 3]
        out = min(out, abs(cross2(b - a, x - a)) / np.linalg.norm(b - a))
    return out


def opening_entry_radius(centres, radii):
    """Solve r = area / perimeter of the opening (theta = 0) with brentq, or None."""

    def g(r):
        meas = opening_measures(centres, radii, r)
        return None if meas is None else meas[0] - r * meas[1]

    grid = np.linspace(1e-6, float(radii.max()), 400)
    prev = None
    for r in grid:
        val = g(r)
        if val is None:
            prev = None
            continue
        if prev is not None and prev[1] > 0 >= val:
            return brentq(lambda x: g(x), prev[0], r, xtol=1e-14, rtol=1e-13)
        prev = (r, val)
    return None


# ---- reference values ----------------------------------------------------------------


def test_three_equal_touching_circles_reference():
    t = entry_radius(EQUILATERAL, [1.0, 1.0, 1.0])
    assert t.status == 0
    assert t.r_entry == pytest.approx(0.088341, rel=1e-5)
    assert 1.0 / t.r_entry == pytest.approx(11.3198, rel=1e-5)
    assert t.r_inscribed == pytest.approx(2 / S3 - 1, rel=1e-12)
    assert t.r_min == 0.0
    # The balance itself holds at the root.
    assert t.area_nw / t.r_entry == pytest.approx(t.length_nw + t.length_ns, rel=1e-10)


# 6.869 is given to four digits only: equal to those (half a unit in the last).
@pytest.mark.parametrize(
    ("deg", "pe", "tol"),
    [(20, 10.8975, {"rel": 1e-5}), (40, 9.4645, {"rel": 1e-5}), (60, 6.869, {"abs": 5e-4})],
)
def test_three_equal_touching_circles_with_contact_angle(deg, pe, tol):
    t = entry_radius(EQUILATERAL, [1.0, 1.0, 1.0], theta=deg, degrees=True)
    assert t.status == 0
    assert t.entry_pressure(1.0) == pytest.approx(pe, **tol)
    c = math.cos(math.radians(deg))
    assert t.area_nw / t.r_entry == pytest.approx(t.length_nw + c * t.length_ns, rel=1e-10)


def test_two_equal_touching_circles_on_a_wall_reference():
    t = entry_radius([[-1.0, 1.0], [1.0, 1.0]], [1.0, 1.0], walls=[((0.0, 0.0), (0.0, 1.0))])
    assert t.status == 0
    # The SPEC gives 0.14348 and 6.970: equal to those digits (half a unit in the last).
    assert t.r_entry == pytest.approx(0.14348, abs=5e-6)
    assert t.entry_pressure(1.0) == pytest.approx(6.970, abs=5e-4)
    assert t.r_inscribed == pytest.approx(0.25, rel=1e-12)
    # Trapezoid 2 x 1 minus two quarter discs.
    assert t.void_area == pytest.approx(2.0 - math.pi / 2, rel=1e-12)


def test_circle_in_a_wall_corner_closed_forms():
    t = entry_radius([[1.0, 1.0]], [1.0], walls=[((0, 0), (1, 0)), ((0, 0), (0, 1))])
    # Circle tangent to a unit circle and both walls: r = 3 - 2 sqrt(2).
    assert t.r_inscribed == pytest.approx(3 - 2 * math.sqrt(2), rel=1e-12)
    assert t.void_area == pytest.approx(1 - math.pi / 4, rel=1e-12)
    assert t.r_min <= t.r_entry <= t.r_inscribed
    assert t.area_nw / t.r_entry == pytest.approx(t.length_nw + t.length_ns, rel=1e-10)


def test_equilateral_void_area_closed_form():
    t = entry_radius(EQUILATERAL * 2.5e-4, [2.5e-4] * 3)
    assert t.void_area == pytest.approx((S3 - math.pi / 2) * 2.5e-4**2, rel=1e-12)


def test_closed_section_is_never_entered():
    # Three strongly overlapping circles cover the triangle of their centres.
    t = entry_radius([[0.0, 0.0], [1.2, 0.0], [0.6, 1.0]], [1.0, 1.0, 1.0])
    assert t.status == 4 and t.r_entry == 0 and t.void_area == 0
    assert t.entry_pressure(0.0728) == math.inf


def test_result_is_a_frozen_dataclass():
    t = entry_radius(EQUILATERAL, [1.0, 1.0, 1.0])
    assert isinstance(t, ThroatEntry)
    with pytest.raises(AttributeError):
        t.r_entry = 1.0
    assert t.entry_pressure(0.0728) == pytest.approx(0.0728 / t.r_entry)


def test_docstring_examples():
    er_module = importlib.import_module("tetrapore.network._entry_radius")
    result = doctest.testmod(er_module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


# ---- independent opening construction (theta = 0) ------------------------------------


def test_random_sections_agree_with_the_opening_construction():
    rng = np.random.default_rng(2024)
    centres, radii = random_triangles(rng, 160, -0.15, 0.04)
    out = _core.entry_radii(sections_from_circles(centres, radii), np.zeros(160), 1, True)
    compared, gaps = 0, 0
    for k in range(160):
        ref = opening_entry_radius(centres[k], radii[k])
        if ref is None:
            continue
        compared += 1
        d = np.linalg.norm(np.roll(centres[k], -1, axis=0) - centres[k], axis=1)
        gaps += bool(np.any(d > radii[k] + np.roll(radii[k], -1)))
        assert out["status"][k] == 0
        assert out["r_entry"][k] == pytest.approx(ref, rel=1e-4)
    # The comparison must cover most cases, including sections with gaps.
    assert compared >= 120 and gaps >= 20


# ---- bounds and invariances --------------------------------------------------------------


@pytest.fixture(scope="module")
def random_case():
    rng = np.random.default_rng(7)
    centres, radii = random_triangles(rng, 3000, -0.15, 0.25)
    theta = rng.uniform(0, np.radians(80), 3000)
    sec = sections_from_circles(centres, radii)
    return sec, theta, _core.entry_radii(sec, theta, 1, True)


def test_bounds_hold(random_case):
    _, _, out = random_case
    r, lo, hi, st = out["r_entry"], out["r_min"], out["r_inscribed"], out["status"]
    assert np.all(r <= hi * (1 + 1e-12))
    ok = ~np.isin(st, (3, 5))
    assert np.all(r[ok] >= lo[ok] * (1 - 1e-12))
    # status 3 is the documented case r_min > upper bound: r_c = min(r_min, r_inscribed);
    # status 5 (void in parts): the easiest part's largest empty circle.
    three, five = st == 3, st == 5
    assert np.all(r[three] == np.minimum(lo[three], hi[three]))
    assert np.all(r[five] == hi[five])
    assert set(np.unique(st)) >= {0, 1}
    closed = st == 4
    assert np.all(out["void_area"][closed] == 0) and np.all(r[closed] == 0)
    assert np.all(np.isnan(out["area_nw"][~ok])) and np.all(np.isnan(out["length_ns"][~ok]))
    described = ~closed & ok
    assert np.all(out["area_nw"][described] > 0) and np.all(out["length_ns"][described] > 0)
    # With every pair touching or overlapping the NW domain lies in the void.
    shut = described & (lo == 0)
    assert np.all(out["area_nw"][shut] <= out["void_area"][shut] * (1 + 1e-12))


def test_balance_holds_at_every_solved_root(random_case):
    _, theta, out = random_case
    solved = out["status"] == 0
    lhs = out["area_nw"][solved] / out["r_entry"][solved]
    rhs = out["length_nw"][solved] + np.cos(theta[solved]) * out["length_ns"][solved]
    np.testing.assert_allclose(lhs, rhs, rtol=1e-9)


def test_threads_give_identical_results(random_case):
    sec, theta, out1 = random_case
    out2 = _core.entry_radii(sec, theta, 2, True)
    for name in (*FIELDS, "status"):
        assert np.array_equal(out1[name], out2[name], equal_nan=name != "status"), name


def test_scale_invariance(random_case):
    sec, theta, out = random_case
    for s in (1e-4, 7.3):
        scaled = sec.copy()
        scaled[:, :, 1:4] *= s
        o = _core.entry_radii(scaled, theta, 1, True)
        for name, power in (("r_entry", 1), ("r_min", 1), ("r_inscribed", 1), ("void_area", 2)):
            np.testing.assert_allclose(o[name], out[name] * s**power, rtol=1e-10, atol=0)
        assert np.array_equal(o["status"], out["status"])
        # A_n and the lengths: to sqrt(eps) at r_min (see the invariance test below).
        rtol = np.where(np.isin(out["status"], (1, 3)), 1e-6, 1e-9)
        for name, power in (("area_nw", 2), ("length_nw", 1), ("length_ns", 1)):
            want = out[name] * s**power
            same = np.abs(o[name] - want) <= rtol * np.abs(want)
            assert np.all(same | (np.isnan(o[name]) & np.isnan(want))), name


def test_cyclic_shift_and_mirror_invariance(random_case):
    sec, theta, out = random_case
    shifted = np.roll(sec, 1, axis=1)
    mirrored = sec.copy()
    mirrored[:, :, 1] *= -1  # clockwise now: reoriented by the kernel
    # At r_min the meniscus centre of the just-bridged pair moves like sqrt(r - r_min):
    # there A_n and the lengths are conditioned to sqrt(machine epsilon), not eps.
    at_rmin = np.isin(out["status"], (1, 3))
    for variant in (shifted, mirrored, mirrored[:, ::-1]):
        o = _core.entry_radii(np.ascontiguousarray(variant), theta, 1, True)
        assert np.array_equal(o["status"], out["status"])
        for name in FIELDS:
            rtol = np.where(at_rmin, 1e-6, 1e-9) if name in FIELDS[4:] else 1e-9
            same = np.abs(o[name] - out[name]) <= rtol * np.abs(out[name]) + 1e-14
            assert np.all(same | (np.isnan(o[name]) & np.isnan(out[name]))), name


def test_entry_radius_increases_with_contact_angle(random_case):
    sec, _, _ = random_case
    n = sec.shape[0]
    prev = None
    for deg in np.linspace(0, 85, 18):
        r = _core.entry_radii(sec, np.full(n, np.radians(deg)), 1, True)["r_entry"]
        if prev is not None:
            assert np.all(r >= prev * (1 - 1e-12))
        prev = r


def test_entry_radius_continuous_in_theta_through_dry_wall_corner():
    # In a right-angled wall corner the wetting film vanishes at theta = 45 degrees.
    degs = np.linspace(0, 89, 891)
    r = np.array(
        [
            entry_radius(
                [[1.0, 1.2]],
                [1.0],
                walls=[((0, 0), (1, 0)), ((0, 0), (0, 1))],
                theta=d,
                degrees=True,
            ).r_entry
            for d in degs
        ]
    )
    assert np.all(np.diff(r) >= -1e-12)
    assert np.max(np.diff(r)) < 0.01


@pytest.mark.parametrize("deg", [0.0, 40.0])
def test_pressure_continuous_and_monotone_as_a_gap_opens(deg):
    # Circles 0 and 1 move apart; circle 2 keeps touching both.
    gaps = np.linspace(0.0, 1.6, 1601)
    dx = 2.0 + gaps
    centres = np.zeros((gaps.size, 3, 2))
    centres[:, 1, 0] = dx
    centres[:, 2, 0] = dx / 2
    centres[:, 2, 1] = np.sqrt(4.0 - (dx / 2) ** 2)
    sec = sections_from_circles(centres, np.ones((gaps.size, 3)))
    out = _core.entry_radii(sec, np.full(gaps.size, np.radians(deg)), 1, True)
    pe = 1.0 / out["r_entry"]
    st = out["status"]
    # Monotone while the gap governs: a wider gap is entered more easily. Once half the
    # gap reaches the largest empty circle (status 3) circle 2, sinking into the gap,
    # narrows the opening: r_c is that circle, which shrinks, until circle 2 crosses
    # the edge between 0 and 1 and splits the void (status 5).
    gap_rule = np.isin(st, (0, 1))
    n_gap = int(np.argmin(gap_rule))
    assert np.all(gap_rule[:n_gap]) and not np.any(gap_rule[n_gap:])
    assert np.all(np.diff(pe[:n_gap]) <= 1e-12)
    assert np.all(out["r_entry"][n_gap:] == out["r_inscribed"][n_gap:])
    assert np.all(np.isin(st[n_gap:], (3, 5))) and st[-1] == 5
    # Continuous: no jump, where the clamp to r_min takes over, at status 3 and at the split.
    assert np.max(np.abs(np.diff(out["r_entry"]))) < 2.0 * (gaps[1] - gaps[0])
    assert st[0] == 0 and 1 in st
    k = int(np.argmax(st == 1))
    # At the switch the root meets r_min (which rises by half a gap step a step).
    assert out["r_min"][k - 1] <= out["r_entry"][k - 1] <= out["r_min"][k] + 1e-12


# ---- void area -------------------------------------------------------------------------------


def _monte_carlo_void(centres, radii, n, rng):
    """Void area of the triangle of `centres` outside the discs, and its standard error."""
    lo, hi = centres.min(0), centres.max(0)
    pts = rng.uniform(lo, hi, size=(n, 2))
    tri = centres if cross2(centres[1] - centres[0], centres[2] - centres[0]) > 0 else centres[::-1]
    inside = np.ones(n, bool)
    for k in range(3):
        a, b = tri[k], tri[(k + 1) % 3]
        inside &= cross2(b - a, pts - a) > 0
    for c, r in zip(centres, radii, strict=True):
        inside &= np.sum((pts - c) ** 2, axis=1) > r * r
    box = np.prod(hi - lo)
    p = inside.mean()
    return p * box, math.sqrt(p * (1 - p) / n) * box


def test_void_area_against_monte_carlo():
    rng = np.random.default_rng(99)
    centres = np.array([[0.0, 0.0], [1.7, 0.2], [0.6, 1.6]])
    radii = np.array([1.0, 0.85, 0.9])  # every pair overlaps
    est, err = _monte_carlo_void(centres, radii, 400_000, rng)
    assert abs(entry_radius(centres, radii).void_area - est) < 4 * err


def test_void_area_continuous_as_a_circle_crosses_the_opposite_edge():
    # Circle 2 grows through the long edge c0-c1 (at distance 1 from it, R2 = 1), which
    # turns its part of the triangle from a corner sector into a sector cut by that edge.
    centres = np.array([[0.0, 0.0], [4.0, 0.0], [2.0, 1.0]])
    r2 = np.linspace(0.8, 1.3, 501)
    sec = sections_from_circles(
        np.repeat(centres[None], r2.size, 0), np.column_stack([np.full((r2.size, 2), 0.5), r2])
    )
    area = _core.entry_radii(sec, np.zeros(r2.size), 1, True)["void_area"]
    # dA/dR2 = -(length of circle 2's arc on the void boundary), at most R2 * (angle at c2).
    angle2 = math.pi - 2 * math.atan2(1.0, 2.0)
    assert np.all(np.diff(area) <= 1e-15)
    assert np.all(-np.diff(area) <= r2[1:] * angle2 * (r2[1] - r2[0]) * (1 + 1e-9))
    rng = np.random.default_rng(5)
    for k in (100, 400):  # R2 = 0.9 (corner sector) and 1.2 (cut by the edge)
        est, err = _monte_carlo_void(centres, [0.5, 0.5, r2[k]], 200_000, rng)
        assert abs(area[k] - est) < 4 * err


# ---- bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"centres": [[0, 0], [2, 0], [1, np.nan]]}, "NaN or infinite"),
        ({"radii": [1.0, 0.0, 1.0]}, "radius must be finite and > 0"),
        ({"radii": [1.0, -1.0, 1.0]}, "radius must be finite and > 0"),
        ({"centres": [[0, 0], [0.5, 0], [1, S3]]}, "lies inside circle"),
        ({"theta": -0.1}, "theta must be a contact angle"),
        ({"theta": math.pi / 2}, "theta must be a contact angle"),
        ({"theta": 95.0, "degrees": True}, "theta must be a contact angle"),
        ({"theta": "wet"}, "theta must be a real number"),
        ({"centres": [[0, 0], [2, 0], [4, 0]]}, "degenerate"),
        ({"radii": [1.0, 1.0]}, "one radius per centre"),
        ({"centres": [[0, 0], [2, 0]], "radii": [1, 1]}, "three solids"),
        ({"centres": [0, 0, 2, 0, 1, 1]}, "shape"),
    ],
)
def test_bad_three_circle_input(kwargs, match):
    args = {"centres": EQUILATERAL, "radii": [1.0, 1.0, 1.0]}
    args.update(kwargs)
    centres, radii = args.pop("centres"), args.pop("radii")
    with pytest.raises(ValueError, match=match):
        entry_radius(centres, radii, **args)


@pytest.mark.parametrize(
    ("centres", "walls", "match"),
    [
        ([[-1, 1], [1, 1]], [((0, 0), (0, 2.0))], "normal has length"),
        ([[-1, 1], [1, 1]], [((0, 0), (0, np.inf))], "NaN or infinite"),
        ([[-1, 1], [1, 1]], [((0, 0), (0, -1.0))], "void side"),
        ([[1, 1]], [((0, 0), (1, 0)), ((3, 0), (-1, 0))], "parallel"),
        ([[1, 1]], [((0, 0), (1, 0)), ((0, 0), (1, 0), (0, 1))], "pair"),
        ([[1, 1]], [((0, 0), (1, 0)), ((0, 0, 0), (0, 1))], "2 coordinates"),
        ([[0, 1], [0, 3]], [((0, 0), (0, 1.0))], "degenerate"),
        (np.zeros((0, 2)), [((0, 0), (0, 1))] * 3, "at least one circle"),
    ],
)
def test_bad_wall_input(centres, walls, match):
    radii = [1.0] * len(centres)
    with pytest.raises(ValueError, match=match):
        entry_radius(centres, radii, walls=walls)


def test_kernel_rejects_clockwise_when_not_reoriented_and_names_the_section():
    sec = sections_from_circles(EQUILATERAL[None, ::-1].copy(), np.ones((1, 3)))
    with pytest.raises(ValueError, match=r"section 0: .*clockwise"):
        _core.entry_radii(sec, np.zeros(1), 1, False)
    with pytest.raises(ValueError, match="one value per section"):
        _core.entry_radii(sec, np.zeros(2), 1, True)


def test_sigma_must_be_positive():
    t = entry_radius(EQUILATERAL, [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="sigma"):
        t.entry_pressure(-0.07)


# ---- regression against the stored results of the reference kernel -------------------------


def test_kernel_reproduces_stored_reference_results():
    """The kernel's results on 3000 stored sections equal those of the reference version.

    tests/data/entry_radius_reference.npz holds 3000 random sections (three circles from
    overlapping to gapped, at millimetre and unit scale, in both orientations; two circles on
    a wall; one circle in a wall corner; all under random rigid motions; theta from 0 to
    85 degrees) and the results the kernel of commit 7ee1466 gave for them. That kernel was
    checked by the tests above; any faster version must reproduce it to round-off.
    """
    ref = np.load(Path(__file__).parent / "data" / "entry_radius_reference.npz")
    out = _core.entry_radii(ref["sections"], ref["theta"], 1, True)
    assert set(np.unique(ref["status"])) == {0, 1, 2, 3, 4}
    # The reference kernel's upper bound was the circle tangent to the three solids even
    # where that circle leaves the polygon or is not the largest: in those sections (wide
    # gaps, 171 of 3000) the largest empty circle is smaller and checked against brute force.
    same_bound = np.abs(out["r_inscribed"] - ref["r_inscribed"]) <= 1e-10 * ref["r_inscribed"]
    moved = np.nonzero(~same_bound)[0]
    assert len(moved) < 0.06 * len(same_bound)
    for k in moved[::4]:
        lec = largest_empty_circle(ref["sections"][k])
        assert abs(out["r_inscribed"][k] - lec) <= 1e-9 * lec
        assert ref["r_inscribed"][k] > lec * (1 + 1e-6)
    assert np.all(out["r_entry"][moved] <= out["r_inscribed"][moved])
    assert np.all(np.isin(ref["status"][moved], (1, 2, 3)))
    out = {name: value[same_bound] for name, value in out.items()}
    ref = {name: ref[name][same_bound] for name in ref.files if name != "sections"}
    assert np.array_equal(out["status"], ref["status"])
    for name in ("r_entry", "r_inscribed", "void_area"):
        np.testing.assert_allclose(out[name], ref[name], rtol=1e-10, atol=0, err_msg=name)
    # A_n and the lengths: conditioned to sqrt(machine epsilon) at r_min (see above).
    rtol = np.where(np.isin(ref["status"], (1, 3)), 1e-6, 1e-9)
    for name in ("r_min", "area_nw", "length_nw", "length_ns"):
        want, got = ref[name], out[name]
        same = np.abs(got - want) <= rtol * np.abs(want)
        assert np.all(same | (np.isnan(got) & np.isnan(want))), name


def test_a_grain_tangent_to_a_wall_gives_one_answer_for_any_vertex_order():
    """Two grains exactly touching the bottom wall (as a packing clipped to its walls
    has them): the facet's MS-P radius must not depend on the order of its vertices.
    Shifting and scaling the section used to round the tangency to a crossing of one
    ulp for one order, whose sliver counted as a void part of its own (status 5, the
    inscribed radius), up to 74 % off the other order's radius."""
    from tetrapore import _core

    rng = np.random.default_rng(0)
    box = np.array([[-5.0, -5.0, 0.0], [8.0, 8.0, 10.0]])
    for _ in range(300):
        ra, rb = rng.uniform(0.4, 0.6, 2)
        gap = rng.uniform(ra + rb + 0.01, ra + rb + 0.5)
        angle = rng.uniform(0, 2 * np.pi)
        c = np.array([[1.0, 2.0, ra], [1.0 + gap * np.cos(angle), 2.0 + gap * np.sin(angle), rb]])
        r = np.array([ra, rb])
        one, other = (
            _core.throat_geometry(c, r, box, np.array([facet]), 0.0, 1)
            for facet in ([0, -5, 1], [1, -5, 0])
        )
        (area_a, r_in_a, r_a), (area_b, r_in_b, r_b) = one, other
        assert r_a[0] == pytest.approx(r_b[0], rel=1e-12)
        assert r_in_a[0] == pytest.approx(r_in_b[0], rel=1e-12)
        # At a tangency the arcs' ends are known to the square root of the
        # round-off only (about 1e-8 of the radius): so is the void area.
        assert area_a[0] == pytest.approx(area_b[0], rel=1e-7)
