"""`tetrapore demo`: the main job on the built-in case."""

from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("demo", help="run the main job on the built-in case and print the results")
    p.add_argument("--out", default="results/demo", help="output folder (default results/demo)")
    p.set_defaults(run=run)


def run(args) -> int:
    from pathlib import Path

    import tetrapore as tp

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    # A face-centred cubic packing of 0.8675 mm beads (the paper's mean size).
    packing = tp.fcc_packing(cells=4, radius=0.8675e-3 / 2)
    packing.save(out / "packing.txt")
    print(packing.summary())
    network = tp.PoreNetwork.from_packing(packing)
    print(network.summary())
    result = tp.drainage(network, sides="closed", continuous=True)
    print(result.summary())
    result.to_csv(out / "curve.csv")
    print(f"results written to {out}/")
    return 0
