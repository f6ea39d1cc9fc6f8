"""Speed of the MS-P entry radius kernel on random three-circle throat sections.

Run: ``.venv/bin/python benchmarks/bench_entry_radius.py [--n 1000000]``. Writes
``benchmarks/results/entry_radius.md`` with the machine and the command.
Sections: radii uniform in [0.5, 1.5], pair distances (Ri + Rj)(1 + eps) with
eps uniform in [-0.05, 0.05] (overlaps, contacts and small gaps, as in dense
packings), theta = 0 and theta uniform in [0, 60] degrees.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from tetrapore import _core


def random_sections(n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    radii = rng.uniform(0.5, 1.5, size=(n, 3))
    eps = rng.uniform(-0.05, 0.05, size=(n, 3))
    d01 = (radii[:, 0] + radii[:, 1]) * (1 + eps[:, 0])
    d12 = (radii[:, 1] + radii[:, 2]) * (1 + eps[:, 1])
    d20 = (radii[:, 2] + radii[:, 0]) * (1 + eps[:, 2])
    x2 = (d01**2 + d20**2 - d12**2) / (2 * d01)
    s = np.zeros((n, 3, 6))
    s[:, 1, 1] = d01
    s[:, 2, 1] = x2
    s[:, 2, 2] = np.sqrt(d20**2 - x2**2)
    s[:, :, 3] = radii
    return s * 1e-3  # millimetre grains, in metres


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "entry_radius.md"))
    args = ap.parse_args(argv)
    sections = random_sections(args.n)
    rng = np.random.default_rng(2)
    thetas = {
        "0": np.zeros(args.n),
        "U[0, 60] deg": np.radians(rng.uniform(0, 60, args.n)),
    }
    rows = []
    for label, theta in thetas.items():
        ref = None
        for threads in (1, 2):
            best = np.inf
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                out = _core.entry_radii(sections, theta, threads, True)
                best = min(best, time.perf_counter() - t0)
            if ref is None:
                ref = out
            same = all(np.array_equal(out[k], ref[k], equal_nan=k != "status") for k in ref)
            counts = np.bincount(out["status"], minlength=5)
            rows.append((label, threads, best, 1e9 * best / args.n, same, counts))
            print(
                f"theta {label:>13}  threads {threads}  {best:.3f} s  "
                f"{1e9 * best / args.n:.0f} ns/throat  identical={same}  status={counts}"
            )
    cmd = "python " + " ".join([os.path.relpath(__file__)] + (argv or sys.argv[1:]))
    lines = [
        "# MS-P entry radius: kernel speed",
        "",
        f"- command: `{cmd}` (best of {args.repeat}, kernel call only)",
        f"- machine: {cpu_name()}, {os.cpu_count()} cores, {platform.system()} "
        f"{platform.release()}; Python {platform.python_version()}, numpy {np.__version__}",
        f"- sections: {args.n} random three-circle sections (radii U[0.5, 1.5] mm, pair "
        "distances (Ri + Rj)(1 + U[-0.05, 0.05])); the machine is shared, so times are upper "
        "bounds",
        "",
        "| theta | threads | time (s) | ns/throat | same as threads=1 | status 0/1/2/3/4 |",
        "|---|---|---|---|---|---|",
    ]
    for label, threads, best, ns, same, counts in rows:
        lines.append(
            f"| {label} | {threads} | {best:.3f} | {ns:.0f} | {same} | "
            f"{'/'.join(str(c) for c in counts)} |"
        )
    Path(args.out).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
