"""DrainageResult.save / load: everything kept bit for bit, and every kind of
damaged file refused with an error that names the file."""

import json
import zipfile

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.displacement.result import DrainageResult


@pytest.fixture(scope="module")
def drained():
    pk = random_packing(200, np.random.default_rng(3), side=2e-3)
    pk.metadata["seed"] = 3
    net = tp.PoreNetwork.from_packing(pk)
    return net, tp.drainage(net, sides="closed", window=(2e-4,) * 3 + (1.8e-3,) * 3)


def _same(a, b):
    for name in ("pc", "p_star", "sw", "invasion_pc", "state", "counted", "pore_volume"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and np.array_equal(x, y), name
    for name in ("pore_cluster", "pc_trap", "volume", "counted_volume", "n_pores"):
        assert np.array_equal(getattr(a.trapped, name), getattr(b.trapped, name)), name
    for name in (
        "mode",
        "breakthrough_pc",
        "residual_sw",
        "sigma",
        "theta",
        "mean_diameter",
        "sides",
        "window",
        "axis",
        "inlet",
        "n_pores",
        "n_throats",
        "timings",
    ):
        assert getattr(a, name) == getattr(b, name), name


def test_round_trip_keeps_everything(drained, tmp_path):
    _net, res = drained
    assert len(res.trapped) > 0 and np.isinf(res.invasion_pc).any()  # a real test case
    path = res.save(tmp_path / "res")
    assert path.name == "res.npz"
    back = DrainageResult.load(path)
    _same(res, back)
    assert back.provenance["packing"] == {"seed": 3}
    assert back.provenance["tetrapore_version"] == tp.__version__
    assert back.network is None
    # What is derived from the saved arrays is the same too.
    pc = float(res.pc[len(res.pc) // 2])
    assert np.array_equal(back.state_at(pc), res.state_at(pc))
    assert back.summary() == res.summary()
    # A second save of the loaded result gives the same arrays again.
    _same(back, DrainageResult.load(back.save(tmp_path / "again.npz")))


def test_round_trip_stepped_low_inlet_along_x(tmp_path):
    net = tp.PoreNetwork.from_packing(tp.fcc_packing(2, radius=1e-4))
    res = tp.drainage(net, steps=7, axis="x", inlet="low", sides="open")
    _same(res, DrainageResult.load(res.save(tmp_path / "r.npz")))


def _arrays(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def _rewrite(path, arrays):
    with open(path, "wb") as f:
        np.savez(f, **arrays)


def _meta_with(arrays, **change):
    meta = json.loads(str(arrays["meta"]))
    meta.update(change)
    return {**arrays, "meta": np.array(json.dumps(meta))}


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda a: {k: v for k, v in a.items() if k != "state"}, "arrays state are missing"),
        (lambda a: {**a, "sw": a["sw"][:-1]}, r"array sw has shape"),
        (lambda a: {**a, "invasion_pc": a["invasion_pc"][:-2]}, r"array invasion_pc has shape"),
        (lambda a: {**a, "pore_volume": a["pore_volume"].astype(np.float32)}, "expected float64"),
        (lambda a: {**a, "counted": a["counted"].astype(np.int64)}, "expected bool"),
        (lambda a: {**a, "state": a["state"] + 7}, "int8 codes 0..6"),
        (lambda a: {**a, "pore_cluster": a["pore_cluster"] + 10**6}, "pore_cluster has ids"),
        (lambda a: {**a, "invasion_pc": a["invasion_pc"] * np.nan}, "NaN or negative"),
        (lambda a: {**a, "sw": a["sw"] + 2}, r"outside \[0, 1\]"),
        (lambda a: {**a, "scalars": a["scalars"][:3]}, "array scalars"),
        (lambda a: {**a, "meta": np.array("{not json")}, "not valid JSON"),
        (lambda a: {k: v for k, v in a.items() if k != "meta"}, "no meta record"),
        (lambda a: _meta_with(a, format="other"), "does not name the format"),
        (lambda a: _meta_with(a, version=99), "format version 99"),
        (lambda a: _meta_with(a, sides="half"), "meta entry 'sides'"),
        (lambda a: _meta_with(a, axis=5), "meta entry 'axis'"),
        (lambda a: _meta_with(a, n_pores=3), "has shape"),
        (lambda a: _meta_with(a, window=[0, 1]), "meta entry 'window'"),
    ],
)
def test_damaged_files_are_refused(drained, tmp_path, damage, message):
    path = drained[1].save(tmp_path / "r.npz")
    _rewrite(path, damage(_arrays(path)))
    with pytest.raises(ValueError, match=message) as exc:
        DrainageResult.load(path)
    assert str(path) in str(exc.value)


def test_truncated_and_foreign_files(drained, tmp_path):
    path = drained[1].save(tmp_path / "r.npz")
    data = path.read_bytes()
    for cut in (10, len(data) // 2, len(data) - 30):
        path.write_bytes(data[:cut])
        with pytest.raises(ValueError, match="not a readable DrainageResult"):
            DrainageResult.load(path)
    # One flipped byte anywhere in the compressed data.
    for at in range(0, len(data), max(1, len(data) // 400)):
        path.write_bytes(data[:at] + bytes([data[at] ^ 0xFF]) + data[at + 1 :])
        try:
            DrainageResult.load(path)
        except ValueError as exc:
            assert str(path) in str(exc)
    path.write_text("x y z r\n")
    with pytest.raises(ValueError, match="not a readable DrainageResult"):
        DrainageResult.load(path)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        DrainageResult.load(tmp_path / "none.npz")
    assert zipfile.is_zipfile(drained[1].save(tmp_path / "ok.npz"))
