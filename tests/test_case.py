"""TOML cases: the shipped example parses, each kind of bad key or value gets its error."""

from pathlib import Path

import pytest

from tetrapore.case import Case, CaseError, StepSpec

ROOT = Path(__file__).resolve().parents[1]


def test_shipped_example_parses():
    case = Case.from_toml(ROOT / "examples" / "culligan2004.toml")
    assert case.runs == 100 and case.packing.psd == "culligan2004"
    assert case.packing.porosity == 0.41 and case.packing.box == 7.0e-3
    assert case.packing.start_friction == 0.5
    assert case.drainage.sides == "open" and case.drainage.window_side == 5.0e-3
    assert case.drainage.sigma == 0.0728 and case.drainage.theta_deg == 0.0
    # Main imbibition from P* = 30 to 0 with the imbibition's own defaults.
    assert case.drainage.p_star_end == 30.0
    assert case.steps == (StepSpec("imbibition", p_star_end=0.0),)
    assert case.imbibition_options() == {}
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


IMB0 = {"kind": "imbibition", "p_star_end": 0.0}
STEPPED = {"mode": "stepped", "pressures": [0.0, 1000.0, 2000.0]}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"steps": {"kind": "imbibition"}}, r"steps: must be a list of tables"),
        ({"steps": [3]}, r"steps\[0\]: must be a table"),
        ({"steps": [{**IMB0, "colour": 1}]}, r"steps\[0\]\.colour: unknown key"),
        ({"steps": [{"p_star_end": 0.0}]}, r"steps\[0\]\.kind: must be 'imbibition' or"),
        ({"steps": [{**IMB0, "kind": "drainage"}]}, r"steps\[0\]\.kind: must be 'imbibition':"),
        ({"steps": [IMB0, IMB0]}, r"steps\[1\]\.kind: must be 'drainage': the steps alternate"),
        ({"steps": [{"kind": "imbibition"}]}, r"steps\[0\]: give exactly one of pc_end"),
        ({"steps": [{**IMB0, "pc_end": 0.0}]}, r"steps\[0\]: give exactly one of pc_end"),
        ({"steps": [{**IMB0, "p_star_end": "low"}]}, r"steps\[0\]\.p_star_end: must be a finite"),
        ({"steps": [{**IMB0, "criterion": "ring"}]}, r"steps\[0\]\.criterion: must be one of"),
        (
            {"steps": [{**IMB0, "snap_off": 1}]},
            r"steps\[0\]\.snap_off: must be true, false or one of",
        ),
        ({"steps": [{**IMB0, "snap_off": "arcs"}]}, r"steps\[0\]\.snap_off: must be true, false"),
        ({"steps": [{**IMB0, "films": "yes"}]}, r"steps\[0\]\.films: must be true or false"),
        (
            {"steps": [IMB0, {"kind": "drainage", "pc_end": 900.0, "snap_off": False}]},
            r"steps\[1\]\.snap_off: is an option of imbibition steps only",
        ),
        (
            {
                "steps": [
                    {**IMB0, "criterion": "inscribed"},
                    {"kind": "drainage", "p_star_end": 20.0},
                    {**IMB0, "criterion": "rings"},
                ]
            },
            r"steps\[2\]: imbibition options .* differ from those of steps\[0\]",
        ),
        (
            {"steps": [{"kind": "imbibition", "pc_end": -5.0}, {"kind": "drainage", "pc_end": 9}]},
            r"steps\[1\]\.kind: a drainage cannot start from the forced imbibition",
        ),
        (
            {"steps": [IMB0, {"kind": "drainage", "p_star_end": 0.0}]},
            r"steps\[1\]\.p_star_end: 0 Pa \(P\* 0\) must be above the end of steps\[0\], 0 Pa",
        ),
        # Pa against P*: 5000 Pa is P* 59.6 for the culligan2004 beads (Dbar 0.8675 mm).
        (
            {"drainage": {"p_star_end": 30.0}, "steps": [{"kind": "imbibition", "pc_end": 5000}]},
            r"steps\[0\]\.pc_end: 5000 Pa \(P\* 59\.58.*\) must be below the end of the primary "
            r"drainage, 2517\.58 Pa \(P\* 30\): an imbibition lowers Pc",
        ),
        (
            {"drainage": STEPPED, "steps": [{"kind": "imbibition", "pc_end": 2000.0}]},
            r"steps\[0\]\.pc_end: .*below the end of the primary drainage, .*where the drainage",
        ),
        ({"drainage": {"p_star_end": 30.0}}, r"drainage\.p_star_end: ends the primary drainage"),
        (
            {"drainage": {"p_star_end": 30.0, "pc_end": 9.0}, "steps": [IMB0]},
            r"drainage\.pc_end: give pc_end \(Pa\) or p_star_end, not both",
        ),
        (
            {"drainage": {**STEPPED, "p_star_end": 30.0}, "steps": [IMB0]},
            r"drainage\.p_star_end: goes with mode = 'continuous'",
        ),
        ({"drainage": {"pc_end": 0.0}, "steps": [IMB0]}, r"drainage\.pc_end: must be > 0"),
    ],
)
def test_bad_steps_name_the_key(data, message):
    with pytest.raises(CaseError, match=message):
        Case.from_dict({**BASE, **data})


@pytest.mark.parametrize(
    ("flow", "message"),
    [
        ({"permeability": "yes"}, r"flow\.permeability: must be true or false"),
        ({"permeability": True, "axis": "w"}, r"flow\.axis: must be 'x', 'y' or 'z'"),
        ({"permeability": True, "mu": -1.0}, r"flow\.mu"),
        ({"viscosity": 1e-3}, r"flow\.viscosity: unknown key"),
    ],
)
def test_bad_flow_names_the_key(flow, message):
    with pytest.raises(CaseError, match=message):
        Case.from_dict({**BASE, "flow": flow})


def test_steps_parse_and_convert_to_pascals():
    data = {
        **BASE,
        "drainage": {"p_star_end": 30.0, "sigma": 0.07},
        "steps": [
            {"kind": "imbibition", "p_star_end": 5.0, "criterion": "inscribed", "snap_off": False},
            {"kind": "drainage", "pc_end": 3000.0},
            {"kind": "imbibition", "pc_end": -100.0, "criterion": "inscribed", "snap_off": False},
        ],
    }
    case = Case.from_dict(data)
    assert [s.kind for s in case.steps] == ["imbibition", "drainage", "imbibition"]
    assert case.imbibition_options() == {"criterion": "inscribed", "snap_off": False}
    films = {**data, "steps": [{"kind": "imbibition", "pc_end": 0.0, "films": False}]}
    assert Case.from_dict(films).imbibition_options() == {"films": False}
    section = {**data, "steps": [{"kind": "imbibition", "pc_end": 0.0, "snap_off": "section"}]}
    assert Case.from_dict(section).imbibition_options() == {"snap_off": "section"}
    assert Case.from_dict(case.to_dict()) == case
    dbar = 1.0e-3  # P* = Pc Dbar / sigma
    assert case.reversals(dbar, 123.0) == pytest.approx((2100.0, 350.0, 3000.0, -100.0))
    # A drainage without its own end ends where its drainage did (given in Pa).
    runtime = Case.from_dict({**data, "drainage": {"sigma": 0.07}})
    assert runtime.reversals(dbar, 2500.0) == pytest.approx((2500.0, 350.0, 3000.0, -100.0))
    with pytest.raises(CaseError, match=r"p_star_end: 350 Pa \(P\* 5\) must be below .*P\* 3\)"):
        runtime.reversals(dbar, 210.0)
    with pytest.raises(CaseError, match=r"drainage: the primary drainage ends at Pc = 0\.0 Pa"):
        runtime.reversals(dbar, 0.0)


def test_a_case_without_steps_is_written_as_before():
    # The dictionary (and so the case key of ensembles) of a case without steps
    # holds the keys it held before steps existed.
    d = Case.from_dict({**BASE, "drainage": STEPPED}).to_dict()
    assert set(d) == {"name", "runs", "seed", "packing", "drainage", "output"}
    assert set(d["drainage"]) == {"sides", "sigma", "theta_deg", "mode", "pressures"}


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
