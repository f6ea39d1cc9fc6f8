"""DEM packings (REFD and fast): target reached, validity, overlaps, determinism, clear errors."""

import time

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import _core
from tetrapore.cli import main
from tetrapore.packing.generate import random_close_porosity, window_porosity

MONO = tp.GrainSizeDistribution.monodisperse(1e-3)
METHODS = ["fast", "refd"]
KERNELS = {"fast": _core.dem_fast, "refd": _core.dem_refd}


@pytest.fixture(scope="module", params=METHODS)
def culligan(request):
    """(method asked, packing)."""
    packing = tp.generate_packing(
        tp.culligan2004, 0.42, n=400, seed=0, progress=False, method=request.param
    )
    return request.param, packing


def _brute_force_largest_overlap(p):
    c, r = p.centres, p.radii
    d = np.linalg.norm(c[:, None, :] - c[None, :, :], axis=2)
    ov = r[:, None] + r[None, :] - d
    np.fill_diagonal(ov, -np.inf)
    walls = np.concatenate([r[:, None] - (c - p.box[0]), r[:, None] - (p.box[1] - c)], axis=1)
    return max(ov.max(), walls.max(), 0.0)


def _check_packing(p, target):
    rep = p.metadata["dem"]
    assert rep["status"] == "reached"
    assert abs(p.porosity - target) < 0.005
    assert rep["porosity_box"] == pytest.approx(p.porosity, abs=1e-12)
    assert rep["unbalanced_force_ratio"] < 1e-3
    dmin = 2 * p.radii.min()
    largest = _brute_force_largest_overlap(p)
    assert largest < 0.005 * dmin
    assert rep["max_overlap"] == pytest.approx(largest, rel=0.05, abs=1e-3 * dmin)
    # Every sphere inside the box, to within its (tiny) wall overlap.
    assert np.all(p.centres - p.radii[:, None] >= p.box[0] - 0.005 * dmin)
    assert np.all(p.centres + p.radii[:, None] <= p.box[1] + 0.005 * dmin)
    # A jammed packing: each sphere has several contacts on average.
    assert rep["coordination"] > 3.0
    # Revalidates by SPEC 2 (Packing raises on any violation).
    tp.Packing(p.centres, p.radii, p.box)


def test_culligan_reaches_target_and_is_valid(culligan):
    method, culligan = culligan
    _check_packing(culligan, 0.42)
    # The fast method needs no fallback at this target, and its geometric stage ran.
    assert culligan.metadata["dem"]["method"] == method
    assert (culligan.metadata["dem"]["relax_iterations"] > 0) == (method == "fast")
    meta = culligan.metadata
    assert meta["porosity_target"] == 0.42 and meta["seed"] == 0 and meta["n"] == 400
    assert meta["psd"]["name"] == "culligan2004" and meta["version"] == tp.__version__
    # Radii are exactly the sampled diameters / 2 (the box side followed).
    d = tp.culligan2004.sample(400, np.random.default_rng(0))
    np.testing.assert_array_equal(culligan.radii, d / 2)
    np.testing.assert_allclose(tp.culligan2004.mass_fractions_of(d), [0.30, 0.35, 0.35], atol=0.02)
    # The inner window is denser than the box: the walls add loose layers.
    assert meta["dem"]["porosity_window"] < culligan.porosity


@pytest.mark.parametrize("method", METHODS)
def test_monodisperse_reaches_a_loose_target(method):
    p = tp.generate_packing(MONO, 0.45, n=300, seed=0, progress=False, method=method)
    _check_packing(p, 0.45)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("psd, porosity, n", [(tp.culligan2004, 0.34, 400), (MONO, 0.37, 300)])
def test_bulk_targets_reached_or_reported_unreachable(psd, porosity, n, method):
    try:
        p = tp.generate_packing(psd, porosity, n=n, seed=0, progress=False, method=method)
    except tp.UnreachablePorosityError as exc:
        # The walls keep a box of a few grains looser than the bulk value.
        assert exc.reachable > porosity
        assert exc.reachable >= random_close_porosity(np.full(3, 1.0)) - 0.05
        assert "not reachable" in str(exc) and f"{exc.reachable:.4f}" in str(exc)
    else:
        _check_packing(p, porosity)


def test_same_seed_same_bytes_other_seed_other_packing(culligan, tmp_path):
    method, culligan = culligan
    again = tp.generate_packing(
        tp.culligan2004, 0.42, n=400, seed=0, progress=False, method=method, threads=2
    )
    a, b = culligan.save(tmp_path / "a.txt"), again.save(tmp_path / "b.txt")
    assert a.read_bytes() == b.read_bytes()
    other = tp.generate_packing(
        tp.culligan2004, 0.42, n=400, seed=1, progress=False, method=method
    )
    assert not np.array_equal(other.centres, culligan.centres)


@pytest.mark.parametrize(
    "kernel, psd, porosity", [("refd", MONO, 0.47), ("fast", tp.culligan2004, 0.42)]
)
def test_one_and_two_threads_identical(kernel, psd, porosity):
    d = psd.sample(600, 0)
    side = (np.sum(np.pi / 6 * d**3) / (1 - porosity)) ** (1 / 3)
    runs = []
    for threads in (1, 2):
        # parallel_min=0 makes both loops really run on two threads.
        opts = {"seed": 5, "threads": threads, "target_porosity": porosity, "parallel_min": 0}
        runs.append(KERNELS[kernel](d / 2, np.zeros(3), np.full(3, side), opts, None))
    assert runs[0]["status"] == 0
    np.testing.assert_array_equal(runs[0]["centres"], runs[1]["centres"])
    assert runs[0]["steps"] == runs[1]["steps"]
    assert runs[0]["relax_iterations"] == runs[1]["relax_iterations"]


@pytest.mark.parametrize(
    "kernel, psd, porosity", [("refd", MONO, 0.47), ("fast", tp.culligan2004, 0.42)]
)
def test_renumbered_packing_comes_back_in_the_callers_order(kernel, psd, porosity):
    # Big packings are worked along a space-filling curve; forced here at 600
    # spheres. The spheres must come back in the order of the radii given, the
    # packing as static and as dense, the same on one and two threads.
    d = psd.sample(600, 0)
    side = (np.sum(np.pi / 6 * d**3) / (1 - porosity)) ** (1 / 3)
    runs = {}
    for threads, order_min in ((1, 0), (2, 0), (1, 10**9)):
        opts = {"seed": 5, "threads": threads, "target_porosity": porosity, "parallel_min": 0,
                "spatial_order_min": order_min}
        runs[threads, order_min] = KERNELS[kernel](d / 2, np.zeros(3), np.full(3, side), opts,
                                                   None)
    sorted_run, kept = runs[1, 0], runs[1, 10**9]
    np.testing.assert_array_equal(sorted_run["centres"], runs[2, 0]["centres"])
    for run in (sorted_run, kept):
        assert run["status"] == 0 and run["unbalanced"] < 1e-3
        # Radius i is the growth times the radius given for sphere i.
        np.testing.assert_allclose(run["radii"], run["growth"] * d / 2, rtol=1e-15)
        packing = tp.Packing(run["centres"], run["radii"], [[0, 0, 0], [side] * 3])
        assert packing.porosity == pytest.approx(porosity, abs=2e-3)
    # Another summation order is another trajectory, to an equally valid end.
    assert not np.array_equal(sorted_run["centres"], kept["centres"])


@pytest.mark.parametrize("method", METHODS)
def test_box_given_keeps_the_box(method):
    p = tp.generate_packing(MONO, 0.47, box=6e-3, seed=2, progress=False, method=method)
    np.testing.assert_array_equal(p.box, [[0, 0, 0], [6e-3, 6e-3, 6e-3]])
    # n from the box: round(V (1 - porosity) / grain volume).
    assert p.n == round(6e-3**3 * 0.53 / (np.pi / 6 * 1e-9))
    assert abs(p.porosity - 0.47) < 0.005


def test_window_porosity_of_one_sphere_cut_in_half():
    # A sphere centred on a face of the window: exactly half of it inside.
    r = 1e-3
    por = window_porosity([[0.0, 2e-3, 2e-3]], [r], [0, 0, 0], [4e-3, 4e-3, 4e-3])
    assert 1 - por == pytest.approx(2 / 3 * np.pi * r**3 / 64e-9, rel=1e-3)


@pytest.mark.parametrize("kernel", METHODS)
def test_ctrl_c_stops_the_loop_cleanly(kernel):
    d = tp.culligan2004.sample(400, 0)
    side = (np.sum(np.pi / 6 * d**3) / 0.66) ** (1 / 3)

    def interrupt(*args):
        raise KeyboardInterrupt

    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        KERNELS[kernel](d / 2, np.zeros(3), np.full(3, side), {"target_porosity": 0.34}, interrupt)
    assert time.perf_counter() - t0 < 2.0


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"porosity": 0.20, "n": 400}, tp.UnreachablePorosityError, "random close packing"),
        ({"porosity": 0.70, "n": 400}, tp.UnreachablePorosityError, "above any static"),
        ({"porosity": 0.40, "n": 0}, ValueError, "n must be"),
        ({"porosity": 0.40}, ValueError, "exactly one of n"),
        ({"porosity": -0.1, "n": 10}, ValueError, "porosity"),
        ({"porosity": 0.40, "box": 1e-4}, ValueError, "holds no grain"),
        ({"porosity": 0.40, "n": 10, "max_steps": -1}, ValueError, "max_steps must be"),
        ({"porosity": 0.40, "n": 10, "max_steps": 2.5}, ValueError, "max_steps must be"),
        ({"porosity": 0.40, "n": 10, "method": "lbs"}, ValueError, "method must be one of"),
    ],
)
def test_impossible_requests_fail_at_once(kwargs, error, match):
    t0 = time.perf_counter()
    with pytest.raises(error, match=match):
        tp.generate_packing(tp.culligan2004, progress=False, **kwargs)
    assert time.perf_counter() - t0 < 0.5


def test_cli_pack_writes_a_readable_file(tmp_path, capsys):
    out = tmp_path / "pack.txt"
    code = main(
        [
            "pack",
            "--psd",
            "culligan2004",
            "--porosity",
            "0.48",
            "--n",
            "150",
            "--seed",
            "7",
            "--quiet",
            "-o",
            str(out),
        ]
    )
    assert code == 0
    text = out.read_text()
    assert "# meta" in text and '"seed": 7' in text
    p = tp.read_packing(out)
    assert p.n == 150 and abs(p.porosity - 0.48) < 0.005
    assert main(["pack", "--porosity", "0.2", "--n", "100", "-o", str(out), "--quiet"]) == 1
    assert "random close packing" in capsys.readouterr().err


@pytest.mark.parametrize("method, n", [("refd", 3000), ("fast", 30000)])
def test_real_sigint_raises_keyboard_interrupt_promptly(method, n):
    import os
    import signal
    import threading

    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        tp.generate_packing(tp.culligan2004, 0.40, n=n, progress=False, method=method)
    timer.join()
    assert time.perf_counter() - t0 < 2.0
