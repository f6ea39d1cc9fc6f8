"""`PoreNetwork.save` keeps everything; `PoreNetwork.load` checks everything (issue 8, 3).

The fuzz runs in this process on purpose: a crash of the compiled core would
kill pytest, which is itself a failure.
"""

import json
import re
import struct
import zipfile

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.network import FORMAT_VERSION, NetworkFileError
from tetrapore.network import network as network_module

R = 0.5e-3


def crossing_packing():
    """FCC of radius R (m) whose bottom layer crosses the z-min wall by 10 % of R."""
    p = tp.fcc_packing(2, radius=R)
    box = p.box.copy()
    box[0, 2] += 0.1 * R
    meta = {"source": "test", "layers": [1, 2, 3], "nested": {"seed": 7, "window": None}}
    return tp.Packing(p.centres, p.radii, box, wall_tolerance=0.2, metadata=meta)


def random_crossing_packing():
    """A random packing (m) with one sphere moved to cross the x-max wall by 10 % of its radius."""
    p = random_packing(150, np.random.default_rng(3), side=2e-3, overlap=1.02)
    c, r = p.centres.copy(), p.radii.copy()
    i = int(np.argmax(c[:, 0]))
    c[i, 0] = p.box[1, 0] - 0.9 * r[i]
    return tp.Packing(c, r, p.box, wall_tolerance=0.2, metadata={"kind": "random"})


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    net = tp.PoreNetwork.from_packing(random_crossing_packing(), theta=0.2, threads=1)
    path = net.save(tmp_path_factory.mktemp("net") / "net.npz")
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    return path, net, arrays


def assert_same(a: tp.PoreNetwork, b: tp.PoreNetwork) -> None:
    for name in network_module._ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype, name
        np.testing.assert_array_equal(x, y, err_msg=name, strict=True)
    for name in ("centres", "radii", "box"):
        np.testing.assert_array_equal(getattr(a.packing, name), getattr(b.packing, name))
    assert a.packing.metadata == b.packing.metadata
    assert a.packing.wall_tolerance == b.packing.wall_tolerance
    assert a.theta == b.theta and a.timings == b.timings


@pytest.mark.parametrize("make", [crossing_packing, random_crossing_packing])
def test_round_trip_keeps_every_array_and_attribute(tmp_path, make):
    packing = make()
    with pytest.raises(tp.PackingError, match="cross a wall"):
        tp.Packing(packing.centres, packing.radii, packing.box)  # the default 5 % refuses it
    net = tp.PoreNetwork.from_packing(packing, theta=0.3, threads=1)
    back = tp.PoreNetwork.load(net.save(tmp_path / "n.npz"))
    assert_same(net, back)
    assert back.packing.wall_tolerance == 0.2
    np.testing.assert_array_equal(back.entry_pressure(theta=0.1), net.entry_pressure(theta=0.1))
    # A second round trip writes the same arrays.
    again = tp.PoreNetwork.load(back.save(tmp_path / "m.npz"))
    assert_same(net, again)


def test_compressed_and_plain_files_hold_the_same_network(tmp_path, saved):
    """Both ways of saving give back the same network; np.load reads the plain file
    as the arrays themselves (it is an ordinary .npz archive)."""
    _, net, arrays = saved
    plain = net.save(tmp_path / "plain.npz")
    packed = net.save(tmp_path / "packed.npz", compress=True)
    with zipfile.ZipFile(plain) as z:
        assert {i.compress_type for i in z.infolist()} == {zipfile.ZIP_STORED}
    with zipfile.ZipFile(packed) as z:
        assert {i.compress_type for i in z.infolist()} == {zipfile.ZIP_DEFLATED}
    assert packed.stat().st_size < plain.stat().st_size
    assert_same(tp.PoreNetwork.load(plain), tp.PoreNetwork.load(packed))
    with np.load(plain) as z:
        assert set(z.files) == set(arrays)
        for name in z.files:
            np.testing.assert_array_equal(z[name], arrays[name], strict=True)


@pytest.mark.parametrize("compress", [False, True])
def test_progress_counts_every_byte_in_pieces(tmp_path, saved, monkeypatch, compress):
    """write_npz and read_npz report bytes that add up to the arrays' and to the
    members', in pieces of at most CHUNK bytes (Ctrl-C gets through between them)."""
    from tetrapore import _npz

    _, _, arrays = saved
    monkeypatch.setattr(_npz, "CHUNK", 4096)  # several pieces even for this small network
    written, read = [], []
    path = tmp_path / "n.npz"
    with open(path, "wb") as f:
        _npz.write_npz(f, arrays, compress=compress, progress=lambda n, t: written.append((n, t)))
    with open(path, "rb") as f:
        back = _npz.read_npz(f, progress=lambda n, t: read.append((n, t)))
    for name, value in arrays.items():
        np.testing.assert_array_equal(back[name], value, strict=True)
    data = sum(v.nbytes for v in arrays.values())
    with zipfile.ZipFile(path) as z:
        members = sum(i.file_size for i in z.infolist())
    assert sum(n for n, _ in written) == data and {t for _, t in written} == {data}
    assert sum(n for n, _ in read) == members and {t for _, t in read} == {members}
    assert len(written) > 10 and max(n for n, _ in written + read) <= 4096


def test_save_and_load_show_progress_when_asked(tmp_path, saved, capsys):
    _, net, _ = saved
    path = net.save(tmp_path / "n.npz", progress=True)
    assert_same(net, tp.PoreNetwork.load(path, progress=True))
    err = capsys.readouterr().err
    assert "network saved" in err and "network loaded" in err
    tp.PoreNetwork.load(net.save(tmp_path / "quiet.npz", progress=False), progress=False)
    assert capsys.readouterr().err == ""  # and by default for small networks
    tp.PoreNetwork.load(net.save(tmp_path / "default.npz"))
    assert capsys.readouterr().err == ""


def test_one_flipped_bit_in_a_plain_array_is_caught_by_its_crc(tmp_path, saved):
    """A flip inside the data of a stored member (a value that could pass every other
    check) is refused by the member's CRC-32, naming the member."""
    path, _, _ = saved
    raw = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as z:
        info = z.getinfo("throat_area.npy")
    name_length, extra_length = struct.unpack("<HH", raw[info.header_offset + 26 :][:4])
    start = info.header_offset + 30 + name_length + extra_length
    raw[start + info.file_size - 8] ^= 0x01  # the lowest bit of the last area
    target = tmp_path / "flipped.npz"
    target.write_bytes(bytes(raw))
    with pytest.raises(NetworkFileError, match=r"flipped\.npz.*throat_area\.npy.*CRC-32"):
        tp.PoreNetwork.load(target)


def test_file_holds_a_format_version_and_exactly_the_known_arrays(saved):
    arrays = saved[2]
    assert int(arrays["format_version"]) == FORMAT_VERSION
    assert str(arrays["format"]) == "tetrapore.PoreNetwork"
    assert set(arrays) == network_module._KEYS - network_module._PERIODIC_KEYS
    assert set(network_module._SPEC) == (
        set(network_module._ARRAYS)
        | set(network_module._PERIODIC_ARRAYS)
        | {"centres", "radii", "box", "periodic"}
    )
    assert json.loads(str(arrays["packing_metadata"])) == {"kind": "random"}


def test_save_to_a_name_without_suffix_and_no_partial_file(tmp_path):
    net = tp.PoreNetwork.from_packing(crossing_packing())
    path = net.save(tmp_path / "network")
    assert path.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["network"]
    assert_same(net, tp.PoreNetwork.load(path))
    with pytest.raises(OSError, match=r"could not write .*missing.*n\.npz.*nothing was changed"):
        net.save(tmp_path / "missing" / "n.npz")
    net.packing.metadata["bad"] = np.arange(3)  # not JSON
    with pytest.raises(ValueError, match="packing metadata cannot be saved"):
        net.save(tmp_path / "other.npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["network"]


def _write(tmp_path, arrays, name="bad.npz"):
    path = tmp_path / name
    np.savez(path, **arrays)
    return path


@pytest.mark.parametrize("version", [0, 2, 99, -1])
def test_unknown_format_version_is_refused(tmp_path, saved, version):
    arrays = dict(saved[2], format_version=np.array(version))
    with pytest.raises(
        NetworkFileError, match=f"format version {version} .*but this tetrapore reads"
    ):
        tp.PoreNetwork.load(_write(tmp_path, arrays))


def test_file_without_format_is_refused(tmp_path, saved):
    old = {k: v for k, v in saved[2].items() if k not in ("format", "format_version")}
    with pytest.raises(NetworkFileError, match="not a tetrapore network file"):
        tp.PoreNetwork.load(_write(tmp_path, old))


def test_wall_tolerance_is_checked_and_kept():
    p = crossing_packing()
    assert p.wall_tolerance == 0.2
    for bad in (float("nan"), -0.1, 1.5, "0.2", None):
        with pytest.raises(tp.PackingError, match="wall_tolerance"):
            tp.Packing(p.centres, p.radii, p.box, wall_tolerance=bad)


# -- fuzz -------------------------------------------------------------------


def load_or_clear_error(path):
    """Load, then compute entry pressures: a network, or an error naming the file."""
    try:
        net = tp.PoreNetwork.load(path)
    except NetworkFileError as exc:
        assert str(path) in str(exc)
        return None
    try:
        net.entry_pressure(theta=0.3)
    except ValueError as exc:  # a section the kernel refuses, named
        assert "throat" in str(exc)
    return net


def _mutations(arrays, rng):
    """(case, arrays) with one array spoilt; each must be refused."""
    for name, value in arrays.items():
        if name not in network_module._OPTIONAL_KEYS:
            yield f"{name}-missing", {k: v for k, v in arrays.items() if k != name}
        if value.ndim == 0:
            continue
        yield f"{name}-short", dict(arrays, **{name: value[:-1]})
        yield f"{name}-extra-column", dict(arrays, **{name: np.stack([value, value], axis=-1)})
        other = np.float32 if value.dtype != np.float32 else np.float64
        yield f"{name}-dtype", dict(arrays, **{name: value.astype(other)})
        flat = value.ravel()
        k = int(rng.integers(len(flat)))
        if value.dtype == np.float64:
            for bad in (np.nan, np.inf, -1.0):
                spoilt = flat.copy()
                spoilt[k] = bad
                yield f"{name}-{bad}", dict(arrays, **{name: spoilt.reshape(value.shape)})
        elif value.dtype == np.int64:
            for bad in (-7, 10**7, -(2**62)):
                spoilt = flat.copy()
                spoilt[k] = bad
                yield f"{name}-{bad}", dict(arrays, **{name: spoilt.reshape(value.shape)})
    scalars = {
        "format": ["tetrapore.Other", 1.0],
        "format_version": [1.0, "1", np.array([1, 1])],
        "theta": [np.nan, 2.0, -0.5, "x"],
        "wall_tolerance": [np.nan, 5.0, 0.0, "x"],
        "packing_metadata": ["[1, 2]", "{", 3.0],
        "timings": ["oops", 2.0],
    }
    for name, values in scalars.items():
        for v in values:
            yield f"{name}-{v!r}", dict(arrays, **{name: np.asarray(v)})
    yield "unknown-array", dict(arrays, extra=np.zeros(3))
    yield "throat-rows-swapped", dict(arrays, throat_pores=arrays["throat_pores"][::-1])
    yield "walls-flipped", dict(arrays, pore_walls=arrays["pore_walls"] ^ np.uint8(1))
    yield "all-hidden", dict(arrays, hidden=np.ones_like(arrays["hidden"]))
    swapped = arrays["pore_vertices"].copy()
    swapped[:, [0, 1]] = swapped[:, [1, 0]]
    yield "pore-vertices-swapped", dict(arrays, pore_vertices=swapped)


def test_fuzz_spoilt_arrays_are_refused_naming_the_array(tmp_path, saved):
    _, _, arrays = saved
    cases = list(_mutations(arrays, np.random.default_rng(11)))
    assert len(cases) > 120
    for case, spoilt in cases:
        path = _write(tmp_path, spoilt, "spoilt.npz")
        with pytest.raises(NetworkFileError) as err:
            tp.PoreNetwork.load(path)
            pytest.fail(f"{case}: accepted")
        message = str(err.value)
        assert str(path) in message, case
        name = case.split("-")[0]
        if name in arrays:
            assert name in message, (case, message)


def test_fuzz_random_values_load_with_a_clear_error_or_work(tmp_path, saved):
    """One entry of one array set to a random value: refused, or a network whose entry
    pressures compute (an in-range id or a plausible number cannot be told from the truth)."""
    _, _, arrays = saved
    rng = np.random.default_rng(99)
    n = len(arrays["radii"])
    names = [k for k, v in arrays.items() if v.ndim > 0]
    outcomes = {"refused": 0, "loaded": 0}
    for _ in range(200):
        name = names[int(rng.integers(len(names)))]
        value = arrays[name].copy()
        flat = value.reshape(-1)
        k = int(rng.integers(len(flat)))
        if value.dtype == np.float64:
            flat[k] = rng.choice([np.nan, np.inf, -np.inf, 0.0, 1e300, -1e-3, flat[k] * 1.001])
        elif value.dtype == np.bool_:
            flat[k] = not flat[k]
        else:
            new = int(rng.integers(-8, n + 8))
            flat[k] = new % 256 if value.dtype == np.uint8 else new
        path = _write(tmp_path, dict(arrays, **{name: value}), "random.npz")
        net = load_or_clear_error(path)
        outcomes["refused" if net is None else "loaded"] += 1
        if net is not None:
            assert "PoreNetwork" in net.summary()
    assert outcomes["refused"] > outcomes["loaded"] > 0


def test_fuzz_truncated_and_flipped_files(tmp_path, saved):
    path, _, _ = saved
    raw = path.read_bytes()
    rng = np.random.default_rng(2026)
    target = tmp_path / "damaged.npz"
    sizes = [0, 1, 3, 4, 30, len(raw) // 2, len(raw) - 22, len(raw) - 1]
    sizes += sorted(int(s) for s in rng.integers(1, len(raw), 30))
    for size in sizes:
        target.write_bytes(raw[:size])
        with pytest.raises(NetworkFileError, match=r"damaged\.npz"):
            tp.PoreNetwork.load(target)
    loaded = 0
    for _ in range(120):
        data = bytearray(raw)
        for k in rng.integers(0, len(raw), int(rng.integers(1, 5))):
            data[k] = int(rng.integers(256))
        target.write_bytes(bytes(data))
        loaded += load_or_clear_error(target) is not None
    assert loaded < 120  # most flips are caught (zip CRC, then the checks)


def test_fuzz_flips_in_uncompressed_file(tmp_path, saved):
    """Uncompressed members: flips land in array headers and data, not in deflate streams."""
    _, _, arrays = saved
    raw = _write(tmp_path, arrays, "plain.npz").read_bytes()
    rng = np.random.default_rng(7)
    target = tmp_path / "plain-damaged.npz"
    for _ in range(120):
        data = bytearray(raw)
        for k in rng.integers(0, len(raw), int(rng.integers(1, 4))):
            data[k] = int(rng.integers(256))
        target.write_bytes(bytes(data))
        load_or_clear_error(target)


def test_not_a_network_file(tmp_path, saved):
    text = tmp_path / "text.npz"
    text.write_text("# box 0 0 0 1 1 1\n")
    single = tmp_path / "one.npy"
    np.save(single, np.zeros(3))
    empty = tmp_path / "empty.npz"
    empty.write_bytes(b"")
    other_zip = tmp_path / "other.npz"
    with zipfile.ZipFile(other_zip, "w") as z:
        z.writestr("format", "tetrapore.PoreNetwork")
    pickled = tmp_path / "pickled.npz"
    np.savez(pickled, **dict(saved[2], timings=np.array([{"a": 1}], dtype=object)))
    for path in (text, single, empty, other_zip, pickled, tmp_path):
        with pytest.raises(NetworkFileError, match=re.escape(path.name)):
            tp.PoreNetwork.load(path)
    with pytest.raises(FileNotFoundError, match=r"missing\.npz"):
        tp.PoreNetwork.load(tmp_path / "missing.npz")
