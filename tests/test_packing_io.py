"""Reading packing files as others write them: encodings, YADE's formats, and
errors that name the file line of the sphere at fault."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import PackingError

BOX = "# box 0 0 0 4 4 4\n"
SPHERES = "1 1 1 0.5\n3 3 3 0.5\n"


def _write(tmp_path, data, name="p.txt"):
    f = tmp_path / name
    f.write_bytes(data if isinstance(data, bytes) else data.encode())
    return f


def test_utf8_bom_is_accepted(tmp_path):
    plain = tp.read_packing(_write(tmp_path, BOX + SPHERES, "plain.txt"))
    bom = tp.read_packing(_write(tmp_path, b"\xef\xbb\xbf" + (BOX + SPHERES).encode()))
    assert np.array_equal(bom.box, plain.box) and np.array_equal(bom.centres, plain.centres)


def test_latin1_byte_in_a_comment_is_accepted_elsewhere_named(tmp_path):
    text = b"# made by Jos\xe9\n" + (BOX + SPHERES).encode()
    p = tp.read_packing(_write(tmp_path, text))
    assert p.n == 2
    bad = (BOX + "1 1 1 0.5\n3 3 3\xb5 0.5\n").encode("latin-1")
    with pytest.raises(PackingError, match=r"p\.txt:3: .*not a number"):
        tp.read_packing(_write(tmp_path, bad))


def test_folder_and_binary_files(tmp_path):
    with pytest.raises(PackingError, match="is a folder, not a packing file"):
        tp.read_packing(tmp_path)
    with pytest.raises(PackingError, match="not a text file"):
        tp.read_packing(_write(tmp_path, b"\x00\x01\x02 binary"))


def test_second_box_line_names_both_lines(tmp_path):
    f = _write(tmp_path, BOX + "1 1 1 0.5\n# box 0 0 0 9 9 9\n3 3 3 0.5\n")
    with pytest.raises(PackingError, match=r"p\.txt:3: a second box line \(the first is line 1\)"):
        tp.read_packing(f)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        # Sphere 1 is on line 4 (a comment and a blank line come before it).
        ("1 1 1 0.5\n\n3 3 3 -0.5\n", r"radii must be > 0 \(metres\) on sphere 1 \(line 4\)"),
        ("1 1 1 0.5\n\n3 3 9 0.5\n", r"outside the box.*\[sphere 1 \(line 4\)\]"),
        ("1 1 1 0.5\n\n3 3 3.9 0.5\n", r"cross a wall.*\[sphere 1 \(line 4\)\]"),
        (
            "1 1 1 0.5\n\n1.2 1 1 0.5\n",
            r"inside another.*\[sphere 0 \(line 2\), sphere 1 \(line 4\)\]",
        ),
        ("1 1 1 0.5\n\n3 3 3 nan\n", r"NaN or infinite numbers on sphere 1 \(line 4\)"),
    ],
)
def test_sphere_faults_name_index_and_line(tmp_path, body, message):
    with pytest.raises(PackingError, match=message):
        tp.read_packing(_write(tmp_path, BOX + body))


def test_yade_spherepack_save_with_clump_ids(tmp_path):
    # SpherePack.save(): 'x y z r clumpId', clumpId -1 for a sphere in no clump.
    text = "1 1 1 0.5 -1\n3 3 3 0.5 0\n3 1 3 0.5 0\n1 3 1 0.5 4\n"
    with pytest.warns(tp.PackingWarning, match="bounding box"):
        p = tp.read_packing(_write(tmp_path, text))
    with pytest.warns(tp.PackingWarning):
        q = tp.read_packing(
            _write(tmp_path, "\n".join(r.rsplit(" ", 1)[0] for r in text.splitlines()))
        )
    # The clump ids change nothing of the spheres; two clumps (0 and 4) are counted.
    assert np.array_equal(p.centres, q.centres) and np.array_equal(p.radii, q.radii)
    assert p.metadata == {"yade_clumps": 2} and q.metadata == {}


def test_yade_text_export_header(tmp_path):
    # yade.export.text writes a '#format x_y_z_r' comment, then 'x y z r' lines.
    f = _write(tmp_path, "#format x_y_z_r\n" + BOX + SPHERES)
    plain = tp.read_packing(f)
    assert plain.n == 2
    # textExt's 'x_y_z_r_matId': the fifth column is a material, not a clump.
    g = _write(tmp_path, "#format x_y_z_r_matId\n" + BOX + "1 1 1 0.5 3\n3 3 3 0.5 3\n", "m.txt")
    p = tp.read_packing(g)
    assert np.array_equal(p.centres, plain.centres) and p.metadata == {}
    h = _write(tmp_path, "#format x_y_z_r_matId\n" + BOX + SPHERES, "bad.txt")
    with pytest.raises(PackingError, match=r"bad\.txt:3: the '#format' line names 5 columns"):
        tp.read_packing(h)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("1 1 1 0.5 0.5\n", r":1: the fifth column \(YADE clump id\) must be an integer"),
        ("1 1 1 0.5 -2\n", r":1: the fifth column"),
        ("1 1 1 0.5 1 2\n", r":1: sphere line .* needs 4 numbers, found 6"),
    ],
)
def test_bad_yade_files(tmp_path, text, message):
    with pytest.raises(PackingError, match=message):
        tp.read_packing(_write(tmp_path, text))


def test_a_failed_save_leaves_the_previous_file(tmp_path, monkeypatch):
    import errno
    import pathlib

    p = tp.read_packing(_write(tmp_path, BOX + SPHERES, "src.txt"))
    target = p.save(tmp_path / "p.txt")
    before = target.read_bytes()
    real = pathlib.Path.write_text

    def full_disk(self, text, *args, **kwargs):
        real(self, text[: len(text) // 2])
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(pathlib.Path, "write_text", full_disk)
    moved = tp.Packing(p.centres + 0.1, p.radii, p.box)
    with pytest.raises(OSError, match=r"could not write .*p\.txt: No space left"):
        moved.save(target)
    assert target.read_bytes() == before
    assert sorted(f.name for f in tmp_path.iterdir()) == ["p.txt", "src.txt"]


def test_wall_tolerance_survives_a_text_round_trip(tmp_path):
    # A sphere crossing the bottom wall by 10 % of its radius needs wall_tolerance 0.2.
    c = np.array([[0.5, 0.5, 0.27], [0.5, 0.5, 0.8]]) * 1e-3
    r = np.array([0.3, 0.2]) * 1e-3
    p = tp.Packing(c, r, [[0, 0, 0], [1e-3, 1e-3, 1e-3]], wall_tolerance=0.2)
    back = tp.read_packing(p.save(tmp_path / "p.txt"))
    assert back.wall_tolerance == 0.2
    np.testing.assert_array_equal(back.centres, p.centres)
    with pytest.raises(tp.PackingError, match="cross a wall"):
        tp.read_packing(tmp_path / "p.txt", wall_tolerance=0.05)
