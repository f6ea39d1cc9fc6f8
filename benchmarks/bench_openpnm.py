"""Benchmark: tetrapore's drainage against OpenPNM's invasion percolation, side by side.

One network (bench_network's ``dense_packing(n)``, saved once), the same
entry pressures (MS-P, water-air, theta = 0), the same inlet and outlet
pores (the top and bottom wall pores; open sides). Each side runs in a
fresh process that loads the network, so its peak memory (VmHWM) is its own:

- tetrapore: ``tetrapore.drainage(network)``, continuous, trapping on (the
  whole call: roles, engine, curve, clusters);
- OpenPNM (installed in the venv for the tests): ``InvasionPercolation`` with
  the inlets set, ``run()`` then ``apply_trapping()`` with the outlets, after a
  warm-up on a small network (its numba kernels compile on first use; the
  compile is not counted). The building of its Network and Phase objects is
  timed apart.

Each side reports wall time and CPU time (the process's, all its threads):
on a shared machine the wall time of either side swings with the others'
load, the CPU time much less.

The two trap differently (OpenPNM traps after the invasion, by throats;
tetrapore after every event, by pores), so only the times are compared.

    python benchmarks/bench_openpnm.py [--spheres 1.7e5] [--repeat K]

With ``--repeat K`` each side runs K times, alternating, and the ratio is that
of the medians (OpenPNM's own time moves by 20 % from run to run).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))


def _peak_mib() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return float(line.split()[1]) / 1024
    return float("nan")


def _tetrapore(path: str) -> dict:
    import tetrapore as tp

    net = tp.PoreNetwork.load(path)
    t, c = time.perf_counter(), time.process_time()
    res = tp.drainage(net)
    return {
        "drainage_s": time.perf_counter() - t,
        "drainage_cpu_s": time.process_time() - c,
        "engine_s": res.timings["engine_s"],
        "trapped_pores": int((res.trapped.pore_cluster >= 0).sum()),
        "peak_mib": _peak_mib(),
    }


def _invasion_percolation(op, coords, conns, pe, inlets, outlets) -> tuple:
    t0 = time.perf_counter()
    pn = op.network.Network(coords=coords, conns=conns)
    phase = op.phase.Phase(network=pn)
    phase["throat.entry_pressure"] = pe
    ip = op.algorithms.InvasionPercolation(network=pn, phase=phase)
    t1 = time.perf_counter()
    c1 = time.process_time()
    ip.set_inlet_BC(pores=inlets)
    ip.run()
    ip.set_outlet_BC(pores=outlets)
    ip.apply_trapping()
    t2 = time.perf_counter()
    return ip, t1 - t0, t2 - t1, time.process_time() - c1


def _openpnm(path: str) -> dict:
    import numpy as np
    import openpnm as op

    import tetrapore as tp

    op.Workspace().settings.loglevel = 50
    net = tp.PoreNetwork.load(path)
    role = tp.BoundaryConditions.from_walls(net).roles()
    pe = net.entry_pressure()
    pe = np.where(np.isfinite(pe), pe, 1e300)  # closed throats: never invaded
    inlets, outlets = np.flatnonzero(role == 1), np.flatnonzero(role == 2)
    # Warm-up on a small network: numba compiles the kernels once.
    small = tp.PoreNetwork.from_packing(tp.simple_cubic_packing(3, radius=1e-4), progress=False)
    srole = tp.BoundaryConditions.from_walls(small).roles()
    spe = np.where(np.isfinite(small.entry_pressure()), small.entry_pressure(), 1e300)
    _invasion_percolation(
        op, small.pore_centroid, small.throat_pores, spe,
        np.flatnonzero(srole == 1), np.flatnonzero(srole == 2),
    )  # fmt: skip
    op.Workspace().clear()
    ip, build_s, run_s, run_cpu_s = _invasion_percolation(
        op, net.pore_centroid, net.throat_pores, pe, inlets, outlets
    )
    return {
        "build_s": build_s,
        "ip_with_trapping_s": run_s,
        "ip_with_trapping_cpu_s": run_cpu_s,
        "trapped_pores": int(ip["pore.trapped"].sum()),
        "peak_mib": _peak_mib(),
    }


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spheres", type=float, default=1.7e5)
    ap.add_argument(
        "--repeat", type=int, default=1, help="runs of each side, alternating (medians reported)"
    )
    ap.add_argument("--child", nargs=2, metavar=("SIDE", "NET"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        side, path = args.child
        print(json.dumps((_tetrapore if side == "tetrapore" else _openpnm)(path)))
        return
    import tetrapore as tp
    from bench_network import dense_packing

    print(f"# {platform.node()} {platform.machine()}, python {platform.python_version()}")
    with tempfile.TemporaryDirectory() as tmp:
        path = str(Path(tmp) / "net.npz")
        net = tp.PoreNetwork.from_packing(dense_packing(int(args.spheres)), progress=False)
        net.save(path)
        print(f"network: {net.packing.n} spheres, {net.n_pores} pores, {net.n_throats} throats")
        rows = {"tetrapore": [], "openpnm": []}
        for _ in range(args.repeat):  # the sides alternate: both see the same moments
            for side in rows:
                out = subprocess.run(
                    [sys.executable, __file__, "--child", side, path],
                    check=True, capture_output=True, text=True,
                )  # fmt: skip
                rows[side].append(json.loads(out.stdout.splitlines()[-1]))
                print(side, rows[side][-1])

    def median(side, key):
        return statistics.median(row[key] for row in rows[side])

    ratio = median("openpnm", "ip_with_trapping_s") / median("tetrapore", "drainage_s")
    cpu = median("openpnm", "ip_with_trapping_cpu_s") / median("tetrapore", "drainage_cpu_s")
    print(
        f"OpenPNM invasion + trapping / tetrapore drainage = {ratio:.1f} (wall), {cpu:.1f} (CPU)"
        + (f", medians of {args.repeat} runs each" if args.repeat > 1 else "")
    )


if __name__ == "__main__":
    main()
