"""TOML cases: the shipped example parses, each kind of bad key or value gets its error."""

from pathlib import Path

import pytest

from tetrapore.case import Case, CaseError

ROOT = Path(__file__).resolve().parents[1]


def test_shipped_example_parses():
    case = Case.from_toml(ROOT / "examples" / "culligan2004.toml")
    assert case.runs == 100 and case.packing.psd == "culligan2004"
    assert case.packing.porosity == 0.41 and case.packing.box == 7.0e-3
    assert case.packing.start_friction == 0.5
    assert case.drainage.sides == "open" and case.drainage.window_side == 5.0e-3
    assert case.drainage.sigma == 0.0728 and case.drainage.theta_deg == 0.0
    # The central 5 mm cube of a 7 mm box.
    import numpy as np

    assert np.allclose(case.window(np.array([[0, 0, 0], [7e-3] * 3])), [1e-3] * 3 + [6e-3] * 3)
    # Round trip through the dictionary form.
    assert Case.from_dict(case.to_dict()) == case


BASE = {"packing": {"n": 50}}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"colour": 1}, r"colour: unknown key"),
        ({"packing": {"n": 50, "size": 3}}, r"packing\.size: unknown key"),
        ({"drainage": {"side": "open"}, **BASE}, r"drainage\.side: unknown key"),
        ({"runs": 0, **BASE}, r"runs: must be an integer >= 1"),
        ({"runs": 2.5, **BASE}, r"runs: must be an integer"),
        ({"seed": -1, **BASE}, r"seed: must be an integer >= 0"),
        ({"packing": {"n": 50, "porosity": 1.2}}, r"packing\.porosity: must be < 1"),
        ({"packing": {"n": 50, "porosity": "a lot"}}, r"packing\.porosity: must be a finite"),
        ({"packing": {"n": 50, "box": 1e-3}}, r"packing: give exactly one of n"),
        ({"packing": {}}, r"packing: give exactly one of n"),
        ({"packing": {"box": -1.0}}, r"packing\.box: must be > 0"),
        ({"packing": {"n": 5, "start_friction": -0.1}}, r"packing\.start_friction: must be >= 0"),
        ({"packing": {"box": [0, 0, 0, 1]}}, r"packing\.box: must be 6 numbers"),
        ({"packing": {"n": 5, "psd": 3}}, r"packing\.psd: must be a built-in name"),
        ({"packing": {"n": 5, "psd": [[1.0, 1e-3]]}}, r"packing\.psd: must be 3 numbers"),
        ({"packing": {"n": 5, "psd": "sand"}}, r"packing\.psd: unknown distribution 'sand'"),
        ({"packing": {"n": 5, "psd": [[1.0, 2e-3, 1e-3]]}}, r"packing\.psd: dmin > dmax"),
        ({"packing": {"n": 5, "psd": [[-1.0, 1e-3, 2e-3]]}}, r"packing\.psd: mass fractions"),
        ({"packing": {"file": "p.txt"}, "runs": 3}, r"runs: must be 1 when packing\.file"),
        ({"drainage": {"sides": "half"}, **BASE}, r"drainage\.sides: must be 'open' or 'closed'"),
        ({"drainage": {"sigma": 0}, **BASE}, r"drainage\.sigma: must be > 0"),
        ({"drainage": {"theta_deg": 90}, **BASE}, r"drainage\.theta_deg: must be < 90"),
        ({"drainage": {"window": [0, 0, 0, 1, 1]}, **BASE}, r"drainage\.window: must be 6"),
        ({"drainage": {"window": [0, 0, 1, 1, 1, 0]}, **BASE}, r"drainage\.window: needs x0"),
        (
            {"drainage": {"window": [0] * 3 + [1] * 3, "window_side": 1.0}, **BASE},
            r"window_side: give window or",
        ),
        ({"drainage": {"mode": "fast"}, **BASE}, r"drainage\.mode: must be"),
        ({"drainage": {"steps": 10}, **BASE}, r"drainage\.mode: steps and pressures go with"),
        ({"drainage": {"mode": "stepped"}, **BASE}, r"needs exactly one of steps and pressures"),
        (
            {"drainage": {"mode": "stepped", "pressures": [3, 2]}, **BASE},
            r"drainage\.pressures: must be >= 0 and strictly increasing",
        ),
        ({"output": {"p_star_grid": [10, 5, 3]}, **BASE}, r"output\.p_star_grid: must be"),
    ],
)
def test_bad_cases_name_the_key(data, message):
    with pytest.raises(CaseError, match=message):
        Case.from_dict(data)


def test_bad_files(tmp_path):
    with pytest.raises(CaseError, match="does not exist"):
        Case.from_toml(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("runs = = 3\n")
    with pytest.raises(CaseError, match="not valid TOML"):
        Case.from_toml(bad)
    with pytest.raises(CaseError, match="is a folder, not a case file"):
        Case.from_toml(tmp_path)
    bad.write_bytes('name = "Jos\xe9"\n[packing]\nn = 5\n'.encode("latin-1"))
    with pytest.raises(CaseError, match=r"not UTF-8 text .* byte 0xe9 at offset 11"):
        Case.from_toml(bad)
    bad.write_bytes(b"\xef\xbb\xbf" + b'name = "bom"\n[packing]\nn = 5\n')
    assert Case.from_toml(bad).name == "bom"


def test_packing_file_is_relative_to_the_case(tmp_path):
    (tmp_path / "case.toml").write_text('[packing]\nfile = "pack.txt"\n')
    case = Case.from_toml(tmp_path / "case.toml")
    assert Path(case.packing.file) == tmp_path / "pack.txt"
