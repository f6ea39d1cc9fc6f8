"""Benchmark: primary drainage, main imbibition and a full cycle on one network.

The network is bench_network's ``dense_packing(n)`` (jittered FCC, polydisperse
radii, pores numbered along a Morton curve). Reported per stage, wall time in
seconds: primary drainage; the first main imbibition (it computes the
thresholds' geometry, pore filling by meeting rings and throat snap-off,
kept for the network and contact angle) and a second one; the imbibition
without films; the cycle primary drainage -> main imbibition (Pc = 0) ->
secondary drainage, whole and by branch (each branch's call: the secondary
drainage is the cycle's third).

    python benchmarks/bench_cycle.py [--spheres 1e5 1e6] [--threads 2] [--repeat K]
                                     [--join-trapping [auto forward reverse]]

``--repeat K`` saves the network and runs the stages in K fresh processes that
load it, reporting each stage's median and range: the process that has just
built a network faults its later arrays in slowly on some machines (on this
project's VM its first drainage took twice as long as in a process that loaded
the same network), so the ratios between stages are fairer this way.
``--join-trapping`` times the secondary drainage's engine by the ways given
(``join_trapping`` = auto, forward, reverse; all three when none is named),
checking that they give the same result, instead.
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

from bench_network import dense_packing


def one(n: int, threads: int) -> dict:
    import tetrapore as tp

    net = tp.PoreNetwork.from_packing(dense_packing(n), threads=threads, progress=False)
    return {"spheres": n, **stages(net)}


def stages(net) -> dict:
    """Wall time (s) of each stage on `net`, in the order of the module's docstring."""
    import numpy as np

    import tetrapore as tp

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
    d0, i1, secondary = (sum(b.result.timings.values()) for b in cyc.branches)
    return {
        "pores": net.n_pores,
        "drainage_s": t_drain,
        "imbibition_first_s": t_cold,
        "imbibition_s": t_imb,
        "imbibition_engine_s": imb.timings["engine_s"],
        "imbibition_no_films_s": t_dry,
        "secondary_drainage_s": secondary,
        "cycle_s": t_cycle,
        "cycle_primary_s": d0,
        "cycle_imbibition_s": i1,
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


def repeated(n: int, threads: int, repeat: int) -> dict:
    """The stages in `repeat` fresh processes on one saved network: medians, with
    each time stage's range and its ratio to the primary drainage's median."""
    import tetrapore as tp

    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        path = str(Path(tmp) / "net.npz")
        net = tp.PoreNetwork.from_packing(dense_packing(n), threads=threads, progress=False)
        net.save(path, progress=False)
        del net  # the children load their own
        for _ in range(repeat):
            out = subprocess.run(
                [sys.executable, __file__, "--child", path],
                check=True, capture_output=True, text=True,
            )  # fmt: skip
            runs.append(json.loads(out.stdout.splitlines()[-1]))
            print("#", runs[-1])
    row = {"spheres": n, "runs": repeat}
    primary = statistics.median(r["drainage_s"] for r in runs)
    for key, first in runs[0].items():  # the results are the same in every run
        values = [r[key] for r in runs]
        row[key] = first
        if key.endswith("_s"):
            row[key] = f"{statistics.median(values):.3g} ({min(values):.3g}-{max(values):.3g})"
    for key in ("imbibition_s", "imbibition_no_films_s", "secondary_drainage_s", "cycle_s"):
        row[f"{key[:-2]}/drainage"] = statistics.median(r[key] for r in runs) / primary
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spheres", type=float, nargs="+", default=[1e5])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument(
        "--repeat", type=int, help="stages in this many fresh processes on a saved network"
    )
    ap.add_argument("--child", metavar="NET", help=argparse.SUPPRESS)
    ap.add_argument(
        "--join-trapping",
        nargs="*",
        choices=("auto", "forward", "reverse"),
        help="time the secondary drainage's engine by these ways (none given: all three)",
    )
    args = ap.parse_args()
    if args.child:
        import tetrapore as tp

        net = tp.PoreNetwork.load(args.child, progress=False)
        print(json.dumps(stages(net)))
        return
    print(f"# {platform.node()} {platform.machine()}, python {platform.python_version()}")
    keys = None
    for n in args.spheres:
        if args.repeat:
            row = repeated(int(n), args.threads, args.repeat)
        elif args.join_trapping is None:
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
