"""Benchmark: continuous primary drainage with trapping on random pore graphs.

The graphs are shaped like the networks of dense packings (about 6.5 pores a
sphere, 4 throats a pore, spatially local numbering): pores on an nx*ny*nz
grid, each joined to 2 of its 3 forward grid neighbours chosen at random
(mean degree 4), entry pressures uniform in [1000, 3000] Pa, volumes uniform.
The top and bottom layers are the reservoirs, the four sides the side pores.

Each size runs in a fresh process that loads the graph from disk, so the peak
memory (VmHWM) is that of the drainage on top of its input arrays.

    python benchmarks/bench_drainage.py [--pores 6.5e4 6.5e5 6.5e6] [--networks NET.npz ...]
                                        [--spheres 1e5 1e6]

``--networks`` also drains real networks saved with `PoreNetwork.save` (e.g.
of bench_network's ``dense_packing(n)``, pores numbered along a Morton curve).
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

import numpy as np


def make_graph(m_target: int, seed: int = 1):
    n = max(4, round(m_target ** (1 / 3)))
    nx = ny = nz = n
    m = nx * ny * nz
    rng = np.random.default_rng(seed)
    idx = np.arange(m).reshape(nz, ny, nx)
    parts = []
    drop = rng.integers(0, 3, m).reshape(nz, ny, nx)  # the forward neighbour not joined
    for d, (a, b) in enumerate(
        [
            (idx[:, :, :-1], idx[:, :, 1:]),
            (idx[:, :-1, :], idx[:, 1:, :]),
            (idx[:-1, :, :], idx[1:, :, :]),
        ]
    ):
        keep = drop[tuple(slice(0, s) for s in a.shape)] != d
        parts.append(np.stack([a[keep], b[keep]], axis=1))
    throats = np.ascontiguousarray(np.concatenate(parts).astype(np.int64))
    k, j, i = np.unravel_index(np.arange(m), (nz, ny, nx))
    walls = (i == 0) * 1 | (i == nx - 1) * 2 | (j == 0) * 4 | (j == ny - 1) * 8
    walls |= (k == 0) * 16 | (k == nz - 1) * 32
    centroid = np.stack([i, j, k], axis=1).astype(np.float64) * 1e-4
    return {
        "throat_pores": throats,
        "pe": rng.uniform(1000.0, 3000.0, throats.shape[0]),
        "pore_void_volume": rng.uniform(0.5, 1.5, m) * 1e-12,
        "pore_centroid": centroid,
        "pore_walls": walls.astype(np.uint8),
    }


def _vm(field: str) -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field):
            return int(line.split()[1]) / 1024.0  # MiB
    return float("nan")


def run_one(path: str, real: bool = False) -> dict:
    import tetrapore as tp

    if real:
        if path.startswith("spheres:"):
            sys.path.insert(0, str(Path(__file__).parent))
            from bench_network import dense_packing

            net = tp.PoreNetwork.from_packing(dense_packing(int(float(path[8:]))))
        else:
            net = tp.PoreNetwork.load(path)
        net.entry_pressure(0.0728, 0.0)
        return _drain(tp, net)
    with np.load(path) as z:
        d = {k: z[k] for k in z.files}
    m, nt = d["pore_void_volume"].shape[0], d["throat_pores"].shape[0]
    pe = d.pop("pe")
    net = types.SimpleNamespace(
        n_pores=m,
        n_throats=nt,
        box=np.array([[0.0] * 3, [1.0] * 3]),
        mean_diameter=8.675e-4,
        entry_pressure=lambda s, t: pe,
        **d,
    )
    return _drain(tp, net)


def _drain(tp, net) -> dict:
    m, nt = net.n_pores, net.n_throats
    rss0 = _vm("VmRSS")
    t0 = time.perf_counter()
    r = tp.drainage(net)
    wall = time.perf_counter() - t0
    return {
        "pores": m,
        "throats": nt,
        "wall_s": wall,
        "engine_s": r.timings["engine_s"],
        "engine_us_per_pore": 1e6 * r.timings["engine_s"] / m,
        "us_per_pore": 1e6 * wall / m,
        "rss_before_mib": rss0,
        "peak_mib": _vm("VmHWM"),
        "trapped_clusters": len(r.trapped),
        "residual_sw": r.residual_sw,
        "points": int(r.pc.shape[0]),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pores", nargs="+", type=float, default=[6.5e4, 6.5e5, 6.5e6])
    ap.add_argument("--networks", nargs="*", default=[], help="saved PoreNetwork .npz files")
    ap.add_argument(
        "--spheres",
        nargs="*",
        type=float,
        default=[],
        help="also drain the networks of bench_network's dense packings of N spheres",
    )
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--real", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(run_one(args.one, args.real)))
        return 0
    print(
        f"# {platform.node()} {platform.processor() or platform.machine()}, "
        f"python {platform.python_version()}"
    )
    print(
        "| pores | throats | drainage wall (s) | engine (s) | us/pore | engine us/pore "
        "| RSS before (MiB) | peak (MiB) | trapped clusters | residual Sw |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        jobs = [(None, mt) for mt in args.pores] + [(p, None) for p in args.networks]
        jobs += [(f"spheres:{n:g}", None) for n in args.spheres]
        for real_path, mt in jobs:
            path = real_path or str(Path(tmp) / "g.npz")
            if real_path is None:
                np.savez(path, **make_graph(int(mt)))
            out = subprocess.run(
                [sys.executable, __file__, "--one", path] + (["--real"] if real_path else []),
                check=True,
                capture_output=True,
                text=True,
            ).stdout
            r = json.loads(out)
            print(
                f"| {r['pores']:.3g}{' (network)' if real_path else ''} | {r['throats']:.3g} | "
                f"{r['wall_s']:.3f} | {r['engine_s']:.3f} | {r['us_per_pore']:.3f} | "
                f"{r['engine_us_per_pore']:.3f} | {r['rss_before_mib']:.0f} | "
                f"{r['peak_mib']:.0f} | {r['trapped_clusters']} | {r['residual_sw']:.4f} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
