"""Benchmark: primary drainage, main imbibition and a full cycle on one network.

The network is bench_network's ``dense_packing(n)`` (jittered FCC, polydisperse
radii, pores numbered along a Morton curve). Reported per stage, wall time in
seconds: primary drainage; the first main imbibition (it computes the
thresholds' geometry, pore filling by meeting rings and throat snap-off,
kept for the network and contact angle) and a second one; the imbibition
without films; the cycle primary drainage -> main imbibition (Pc = 0) ->
secondary drainage.

    python benchmarks/bench_cycle.py [--spheres 1e5 1e6] [--threads 2]
                                     [--join-trapping [auto forward reverse]]

``--join-trapping`` times the secondary drainage's engine by the ways given
(``join_trapping`` = auto, forward, reverse; all three when none is named),
checking that they give the same result, instead.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from bench_network import dense_packing


def one(n: int, threads: int) -> dict:
    import numpy as np

    import tetrapore as tp

    net = tp.PoreNetwork.from_packing(dense_packing(n), threads=threads, progress=False)
    t = time.perf_counter()
    drained = tp.drainage(net)
    t_drain = time.perf_counter() - t
    # The first imbibition computes the thresholds' geometry; later ones on
    # the same network (and contact angle) reuse it.
    t = time.perf_counter()
    tp.imbibition(net, drained)
    t_cold = time.perf_counter() - t
    t = time.perf_counter()
    imb = tp.imbibition(net, drained)
    t_imb = time.perf_counter() - t
    t = time.perf_counter()
    dry = tp.imbibition(net, drained, films=False)
    t_dry = time.perf_counter() - t
    pmax = float(drained.pc[-1])
    t = time.perf_counter()
    cyc = tp.cycle(net, [pmax, 0.0, pmax])
    t_cycle = time.perf_counter() - t
    secondary = cyc.branches[2].result
    return {
        "spheres": n,
        "pores": net.n_pores,
        "drainage_s": t_drain,
        "imbibition_first_s": t_cold,
        "imbibition_s": t_imb,
        "imbibition_engine_s": imb.timings["engine_s"],
        "imbibition_no_films_s": t_dry,
        "secondary_drainage_s": sum(secondary.timings.values()),
        "cycle_s": t_cycle,
        "residual_sw": drained.residual_sw,
        "residual_nw": imb.residual_nw,
        "residual_nw_no_films": dry.residual_nw,
        "snapped": int(np.isfinite(imb.snap_pc).sum()),
    }


def join_trapping(n: int, threads: int, methods: list[str]) -> dict:
    """Secondary drainage from the end of main imbibition, by each way of trapping.

    The primary drainage's engine (from full wetting saturation) is timed too, for
    the ratio; wall and CPU time (the engines run on one thread: on a loaded machine
    the CPU time is the fairer measure). Also checks that every way gives the same
    drainage pressures.
    """
    import numpy as np

    import tetrapore as tp
    from tetrapore import _core

    net = tp.PoreNetwork.from_packing(dense_packing(n), threads=threads, progress=False)
    end = tp.imbibition(net, tp.drainage(net)).state_at(0.0)
    role = tp.BoundaryConditions.from_walls(net).roles()
    nw0 = np.isin(end, (tp.Phase.NON_WETTING, tp.Phase.TRAPPED_NON_WETTING)) & (role == 0)
    pe = net.entry_pressure()
    row = {"spheres": n, "pores": net.n_pores}
    t, c = time.perf_counter(), time.process_time()
    _core.drainage(net.throat_pores, pe, role, None, None, 0.0, 1e-9, "auto")
    row["primary_s"] = time.perf_counter() - t
    row["primary_cpu_s"] = time.process_time() - c
    first = None
    for method in methods:
        t, c = time.perf_counter(), time.process_time()
        out = _core.drainage(
            net.throat_pores, pe, role, nw0.view(np.uint8), None, 0.0, 1e-9, method
        )
        row[f"{method}_s"] = time.perf_counter() - t
        row[f"{method}_cpu_s"] = time.process_time() - c
        row[f"{method}_passes"] = int(out["trapping_passes"])
        if first is None:
            first = out["invasion_pc"]
        elif not np.array_equal(first, out["invasion_pc"]):
            raise SystemExit(f"join_trapping={method} gave other drainage pressures")
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spheres", type=float, nargs="+", default=[1e5])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument(
        "--join-trapping",
        nargs="*",
        choices=("auto", "forward", "reverse"),
        help="time the secondary drainage's engine by these ways (none given: all three)",
    )
    args = ap.parse_args()
    print(f"# {platform.node()} {platform.machine()}, python {platform.python_version()}")
    keys = None
    for n in args.spheres:
        if args.join_trapping is None:
            row = one(int(n), args.threads)
        else:
            methods = args.join_trapping or ["auto", "forward", "reverse"]
            row = join_trapping(int(n), args.threads, methods)
        if keys is None:
            keys = list(row)
            print("| " + " | ".join(keys) + " |")
            print("|" + "---|" * len(keys))
        cells = (f"{v:.3g}" if isinstance(v, float) else str(v) for v in row.values())
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
