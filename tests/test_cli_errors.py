"""The command line as a user meets it: every mistake ends with one line that
names the cause, a nonzero exit code, no traceback, and no output changed;
checks that can be made before the work are made before it."""

import json
import re

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.case import Case
from tetrapore.cli import main


def _fails(capsys, argv, pattern, code=None):
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse: a bad command line
        rc = exc.code
    err = capsys.readouterr().err
    assert rc != 0 and (code is None or rc == code), (rc, err)
    assert "Traceback" not in err and err.count("\n") == 1, err
    assert re.search(pattern, err), err
    return err


@pytest.fixture
def pack_file(tmp_path):
    return tp.fcc_packing(2, radius=1e-4).save(tmp_path / "fcc.txt")


def _no_work(monkeypatch, module, name):
    def refuse(*args, **kwargs):
        raise AssertionError(f"{name} ran before the command line was checked")

    monkeypatch.setattr(module, name, refuse)


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (["run", "c.toml", "--workers", "two"], r"--workers: 'two' is not an integer"),
        (["drain", "p.txt", "-o", "o", "--axis", "w"], r"--axis: invalid choice: 'w'"),
        (["drain", "p.txt", "-o", "o", "--window", "0", "0", "nan", "1", "1", "1"], "finite"),
        (["pack", "--porosity", "0.4", "--n", "1e9", "-o", "p"], r"'1e9' is not an integer"),
    ],
)
def test_unparsable_command_lines_are_one_line(capsys, argv, pattern):
    _fails(capsys, argv, pattern, code=2)


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (
            ["drain", "p.txt", "-o", "o", "--theta-deg", "95"],
            r"--theta-deg is the contact angle in degrees .* \[0, 90\).* got 95$",
        ),
        (["network", "p.txt", "--theta-deg", "-3"], r"\[0, 90\)"),
        (["run", "c.toml", "--workers", "-1"], r"--workers must be an integer >= 1, got -1"),
        (["demo", "--workers", "0"], r"--workers must be an integer >= 1, got 0"),
        (["run", "c.toml", "--runs", "0"], r"--runs must be an integer >= 1"),
        (["drain", "p.txt", "-o", "o", "--sigma", "0"], r"--sigma must be > 0 \(N/m\)"),
        (["drain", "p.txt", "-o", "o", "--steps", "0"], r"--steps must be an integer >= 1"),
        (["pack", "--porosity", "1.2", "--n", "5", "-o", "p"], r"between 0 and 1"),
        (["pack", "--porosity", "0.4", "--n", "0", "-o", "p"], r"--n must be an integer >= 1"),
        (["network", "p.txt", "--threads", "-2"], r"--threads must be an integer >= 0"),
        (["network", "p.txt", "--compress"], r"--compress deflates the file of --out: give --out"),
    ],
)
def test_values_out_of_range_are_one_line_before_any_work(capsys, argv, pattern):
    # Checked before anything is read: the files named here do not exist.
    _fails(capsys, argv, pattern, code=1)


def test_negative_numbers_in_exponent_form_are_numbers(tmp_path, pack_file, capsys):
    # A window that reaches below the box: negative coordinates in exponent form.
    packing = tp.read_packing(pack_file)
    hi = packing.box[1]
    window = [-1e-3, -1e-3, -1e-3, *(float(v) for v in 0.5 * hi)]
    argv = ["drain", str(pack_file), "-o", str(tmp_path / "o"), "--window"]
    assert main([*argv, "-1e-3", "-1E-3", "-.1e-2", *map(repr, window[3:])]) == 0
    capsys.readouterr()
    res = tp.drainage(tp.PoreNetwork.from_packing(packing), window=window)
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["window_m"] == window
    assert summary["residual_sw"] == res.residual_sw


def test_pack_checks_the_output_folder_first(tmp_path, capsys, monkeypatch):
    import tetrapore.packing.generate as gen

    _no_work(monkeypatch, gen, "generate_packing")
    out = tmp_path / "missing" / "dir" / "p.txt"
    argv = ["pack", "--porosity", "0.4", "--n", "50", "-o", str(out)]
    _fails(capsys, argv, r"folder of the output file .*missing/dir does not exist", code=1)
    _fails(capsys, [*argv[:-1], str(tmp_path)], r"is a folder: give a file name")
    assert not (tmp_path / "missing").exists()


def test_network_checks_out_first(tmp_path, pack_file, capsys, monkeypatch):
    _no_work(monkeypatch, tp, "read_packing")
    argv = ["network", str(pack_file), "--out", str(tmp_path / "no" / "net.npz")]
    _fails(capsys, argv, r"folder of --out .*no does not exist")


def test_drain_refuses_an_output_that_is_a_file(tmp_path, pack_file, capsys, monkeypatch):
    _no_work(monkeypatch, tp, "read_packing")
    _fails(capsys, ["drain", str(pack_file), "-o", str(pack_file)], r"is a file, not a folder")
    below = str(pack_file / "sub")
    _fails(capsys, ["drain", str(pack_file), "-o", below], r"cannot be made: .*fcc\.txt is a file")


@pytest.mark.parametrize(
    ("bad", "pattern"),
    [
        ("folder", r"is a folder, not a packing file"),
        ("second_box", r"a second box line \(the first is line 1\)"),
        ("missing", r"does not exist"),
    ],
)
def test_bad_packing_files_are_one_line(tmp_path, capsys, bad, pattern):
    f = tmp_path / "p.txt"
    if bad == "folder":
        f.mkdir()
    elif bad == "second_box":
        f.write_text("# box 0 0 0 1 1 1\n# box 0 0 0 2 2 2\n0.5 0.5 0.5 0.1\n")
    _fails(capsys, ["drain", str(f), "-o", str(tmp_path / "o" / "new")], pattern, code=1)
    _fails(capsys, ["network", str(f)], pattern, code=1)
    assert not (tmp_path / "o").exists()  # the output folder is made only for output


def _toml(tmp_path, text, name="case.toml"):
    f = tmp_path / name
    f.write_text(text)
    return str(f)


SMALL = """name = "tiny"
runs = 1
[packing]
psd = [[1.0, 0.8e-3, 1.2e-3]]
porosity = 0.56
n = 40
"""


def test_unknown_psd_name_is_one_line(tmp_path, capsys):
    case = _toml(tmp_path, SMALL.replace("psd = [[1.0, 0.8e-3, 1.2e-3]]", 'psd = "sand"'))
    _fails(capsys, ["run", case, "-o", str(tmp_path / "o")], r"packing\.psd: unknown distribution")
    assert not (tmp_path / "o").exists()


def test_experiment_is_read_before_the_ensemble(tmp_path, capsys, monkeypatch):
    import tetrapore.ensembles.runner as ens

    _no_work(monkeypatch, ens, "ensemble")
    argv = ["run", _toml(tmp_path, SMALL), "-o", str(tmp_path / "o")]
    _fails(capsys, [*argv, "--experiment", str(tmp_path / "nope.csv")], r"nope\.csv.* not found")
    bad = tmp_path / "bad.csv"
    bad.write_text("sw,p_star\n0.5,x\n")
    _fails(capsys, [*argv, "--experiment", str(bad)], r"bad\.csv: a data row is not numeric")
    assert not (tmp_path / "o").exists()


def test_runs_with_a_packing_file_are_refused(tmp_path, pack_file, capsys):
    case = _toml(tmp_path, f'name = "one"\n[packing]\nfile = "{pack_file.name}"\n')
    out = tmp_path / "o"
    err = _fails(capsys, ["run", case, "--runs", "3", "-o", str(out)], r"3 runs: must be 1")
    assert "every run would repeat the same numbers" in err
    assert not out.exists()


def test_refused_rerun_keeps_the_other_case_json(tmp_path, capsys, monkeypatch):
    import tetrapore.ensembles.runner as ens

    out = tmp_path / "o"
    out.mkdir()
    other = Case.from_dict({"name": "other", "packing": {"n": 60}})
    (out / "case.json").write_text(json.dumps(other.to_dict(), indent=2))
    before = (out / "case.json").read_bytes()
    _no_work(monkeypatch, ens, "run_one")
    argv = ["run", _toml(tmp_path, SMALL), "-o", str(out), "--no-figures"]
    _fails(capsys, argv, r"holds the runs of another case \('other'\)")
    assert (out / "case.json").read_bytes() == before
    assert sorted(p.name for p in out.iterdir()) == ["case.json"]


@pytest.mark.parametrize(
    ("change", "pattern"),
    [
        (
            ("n = 40", "n = 1000000000"),
            r"1,000,000,000 spheres needs about .* TB of memory.*"
            r"use at most [\d,]+ spheres",
        ),
        (("n = 40", "box = 1.0"), r"this box holds about [\d,]+ spheres .* shrink each side"),
        (("runs = 1", "runs = 1000000000"), r"1,000,000,000 run\(s\) .*use at most [\d,]+ runs"),
        (
            ("n = 40", "n = 40\n[output]\np_star_grid = [0.0, 30.0, 1000000000]"),
            r"grid of 1,000,000,000 points .* at most [\d,]+ P\* grid points",
        ),
    ],
)
def test_absurd_sizes_are_refused_before_anything(tmp_path, capsys, monkeypatch, change, pattern):
    import tetrapore.ensembles.runner as ens

    _no_work(monkeypatch, ens, "run_one")
    case = _toml(tmp_path, SMALL.replace(*change))
    out = tmp_path / "o"
    _fails(capsys, ["run", case, "-o", str(out), "--workers", "1"], pattern)
    assert not out.exists()


def test_pack_refuses_absurd_sizes(tmp_path, capsys, monkeypatch):
    import tetrapore.packing.generate as gen

    _no_work(monkeypatch, gen, "generate_packing")
    out = str(tmp_path / "p.txt")
    _fails(capsys, ["pack", "--porosity", "0.4", "--n", "1000000000", "-o", out], r"at most")
    _fails(capsys, ["pack", "--porosity", "0.4", "--box", "1.0", "-o", out], r"shrink each side")


def test_a_failing_figure_write_is_one_line_and_leaves_no_file(
    tmp_path, pack_file, capsys, monkeypatch
):
    import errno

    import matplotlib.figure

    def full_disk(self, fname, **kwargs):
        with open(fname, "wb") as f:
            f.write(b"%PDF-1.4 trunc")  # a partial file, then the disk is full
        raise OSError(errno.ENOSPC, "No space left on device")

    out = tmp_path / "o"
    case = _toml(tmp_path, f'name = "one"\n[packing]\nfile = "{pack_file.name}"\n')
    argv = ["run", case, "-o", str(out), "--quiet"]
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full_disk)
    _fails(capsys, argv, r"could not write .*figure5_pstar_sw\.png: No space left on device")
    assert not list(out.glob("figure*")) and not list(out.glob(".*tmp"))
    # The runs finished before the figures are kept: the rerun reuses them.
    monkeypatch.undo()
    assert main(argv) == 0
    assert "(1 reused)" in capsys.readouterr().out
    assert (out / "figure5_pstar_sw.pdf").read_bytes().startswith(b"%PDF")
    assert np.isfinite(json.loads((out / "summary.json").read_text())["residual_sw_mean"])


def test_pack_box_corners_may_be_negative(tmp_path, capsys):
    out = tmp_path / "p.txt"
    box = ["-1.5e-3", "-1.5e-3", "-1.5e-3", "1.5e-3", "1.5e-3", "1.5e-3"]
    argv = ["pack", "--psd", "culligan2004", "--porosity", "0.5", "--box", *box, "--quiet"]
    assert main([*argv, "--seed", "1", "-o", str(out)]) == 0
    capsys.readouterr()
    assert np.array_equal(tp.read_packing(out).box, [[-1.5e-3] * 3, [1.5e-3] * 3])
    _fails(
        capsys, ["pack", "--porosity", "0.5", "--box", "-2e-3", "-o", str(out)], r"side must be > 0"
    )
