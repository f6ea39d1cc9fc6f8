"""SPEC 2: every kind of bad packing gets its own clear error."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import PackingError

BOX = [[0, 0, 0], [4, 4, 4]]


def test_valid_packing_round_trip(tmp_path, rng):
    c = rng.uniform(1, 3, (20, 3))
    r = np.full(20, 0.01)
    p = tp.Packing(c, r, BOX, metadata={"seed": 3})
    q = tp.read_packing(p.save(tmp_path / "p.txt"))
    assert np.array_equal(q.centres, p.centres) and np.array_equal(q.radii, p.radii)
    assert np.array_equal(q.box, p.box) and q.metadata == {"seed": 3}


@pytest.mark.parametrize(
    ("centres", "radii", "box", "message"),
    [
        ([[1, 1, np.nan]], [0.5], BOX, "NaN"),
        ([[1, 1, 1]], [np.inf], BOX, "NaN or infinite"),
        ([[1, 1, 1], [3, 3, 3]], [0.5, -0.1], BOX, r"radii must be > 0.*spheres 1"),
        ([[1, 1, 1]], [0.0], BOX, "radii must be > 0"),
        ([[1, 1, 5]], [0.5], BOX, "outside the box"),
        ([[0.2, 1, 1]], [0.5], BOX, "cross a wall"),
        ([[1, 1, 1], [1.3, 1, 1]], [0.5, 0.5], BOX, r"inside another.*\(0, 1\)"),
        ([], [], BOX, "at least one sphere"),
        ([[1, 1, 1]], [0.5, 0.5], BOX, "2 radii"),
        ([[1, 1, 1]], [0.5], [[0, 0, 0], [4, -1, 4]], "min < max"),
        ([[1, 1]], [0.5], BOX, r"shape \(N, 3\)"),
    ],
)
def test_bad_packings(centres, radii, box, message):
    with pytest.raises(PackingError, match=message):
        tp.Packing(centres, radii, box)


def test_overlap_allowed_but_centre_inside_refused():
    ok = tp.Packing([[1, 1, 1], [1.9, 1, 1]], [0.5, 0.5], BOX)
    assert len(ok.overlapping_pairs) == 1
    with pytest.raises(PackingError, match="inside another"):
        tp.Packing([[1, 1, 1], [1.45, 1, 1]], [0.5, 0.5], BOX)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "no spheres"),
        ("# box 0 0 0 1 1 1\n", "no spheres"),
        ("# box 0 0 0 1 1 1\n0.5 0.5 0.5\n", r":2: sphere line .* needs 4 numbers, found 3"),
        ("# box 0 0 0 1 1 1\n0.5 0.5 0.5 x\n", r":2: .*not a number"),
        ("# box 0 0 1 1 1\n0.5 0.5 0.5 0.1\n", r":1: box line needs 6"),
        ("# box 0 0 0 1 1 1\n0.5 0.5 0.5 -0.1\n", "radii must be > 0"),
    ],
)
def test_bad_files(tmp_path, text, message):
    f = tmp_path / "bad.txt"
    f.write_text(text)
    with pytest.raises(PackingError, match=message):
        tp.read_packing(f)


def test_missing_file(tmp_path):
    with pytest.raises(PackingError, match="does not exist"):
        tp.read_packing(tmp_path / "nope.txt")


def test_plain_four_columns_warns_and_uses_bounding_box(tmp_path):
    f = tmp_path / "yade.txt"
    f.write_text("1 1 1 0.5\n2.5 1, 1, 0.5\n")
    with pytest.warns(tp.PackingWarning, match="bounding box"):
        p = tp.read_packing(f)
    assert np.allclose(p.box, [[0.5, 0.5, 0.5], [3.0, 1.5, 1.5]])


def test_lattice_porosities():
    # Simple cubic in a box its outer spheres touch: exactly the bulk porosity.
    p = tp.simple_cubic_packing(3, radius=1.0)
    assert p.n == 27
    assert np.isclose(p.porosity, 1 - np.pi / 6, rtol=1e-12)
    # One FCC cell: 14 whole spheres (the box reaches one radius past the sites).
    f = tp.fcc_packing(1, radius=1.0)
    assert f.n == 14 and len(f.overlapping_pairs) == 0
    assert np.isclose(f.solid_volume, 14 * 4 / 3 * np.pi, rtol=1e-12)
    assert np.isclose(f.box_volume, (2 * np.sqrt(2) + 2) ** 3)
