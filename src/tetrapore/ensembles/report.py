"""The figures and ParaView file of an ensemble (the paper's figures 5, 6 and 7, and
the hysteresis loops of a case with steps)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def slice_pressures(result, count: int = 4) -> np.ndarray:
    """`count` distinct increasing Pc (Pa) that show a drainage unfold: the
    recorded equilibria where Sw first falls below 1 - f (1 - Sw_end) for f
    spread over (0, 1], the last one the end of drainage."""
    pc, sw = np.asarray(result.pc), np.asarray(result.sw)
    drop = 1.0 - sw[-1]
    picks = []
    for f in np.linspace(0.05, 1.0, count):
        k = int(np.argmax(sw <= 1.0 - f * drop + 1e-12))
        while picks and k <= picks[-1] and k + 1 < len(pc):
            k += 1  # one jump can cross several levels: show the next equilibrium
        picks.append(k)
    return np.unique(pc[picks])


def write_figures(ensemble_result, experiment_csv=None, *, vtk: bool = True) -> list[Path]:
    """Write figure 5 (all runs and the mean, P* against Sw, with an experimental
    curve when `experiment_csv` names one), with steps the hysteresis loops
    (every run's cycle and each branch's mean, the experiment overlaid),
    with relative permeabilities kr_w and kr_nw against Sw (runs and means),
    with chi Bishop's chi against Sw,
    figures 6 and 7 (slices of run 0) and, with `vtk`, run 0's ParaView
    files, into the ensemble's folder.

    Returns the paths written.
    """
    import matplotlib

    from tetrapore.ensembles.runner import drain_packing, run_dir
    from tetrapore.packing import read_packing
    from tetrapore.results.figures import save_figure

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    out = Path(ensemble_result.out)
    case = ensemble_result.case
    paths = []
    ax = ensemble_result.plot(experiment_csv=experiment_csv)
    ax.set_title(f"{case.name}: {len(ensemble_result.runs)} packings")
    paths += save_figure(ax.figure, out / "figure5_pstar_sw")
    plt.close(ax.figure)
    if case.steps:
        ax = ensemble_result.plot_hysteresis(experiment_csv=experiment_csv)
        ax.set_title(f"{case.name}: {len(ensemble_result.runs)} packings")
        paths += save_figure(ax.figure, out / "hysteresis_pstar_sw")
        plt.close(ax.figure)
    if case.mechanics.chi_points:
        ax = ensemble_result.plot_chi()
        ax.set_title(f"{case.name}: {len(ensemble_result.runs)} packings")
        paths += save_figure(ax.figure, out / "chi_sw")
        plt.close(ax.figure)
    if case.flow.relperm_points:
        ax = ensemble_result.plot_relperm()
        ax.set_title(f"{case.name}: {len(ensemble_result.runs)} packings")
        paths += save_figure(ax.figure, out / "relperm_sw")
        plt.close(ax.figure)

    first = ensemble_result.runs[0]
    packing = read_packing(run_dir(out, first.index) / "packing.txt")
    network, result = drain_packing(case, packing, threads=0)
    fig = result.plot_phase_slices(slice_pressures(result), network)
    paths += save_figure(fig, out / "figure6_phases")
    plt.close(fig)
    ax = result.plot_pressure_slice(network)
    paths += save_figure(ax.figure, out / "figure7_pressures")
    plt.close(ax.figure)
    if vtk:
        written = result.to_vtk(out / f"run_{first.index:04d}", network)
        paths += [Path(p) for p in (written.values() if isinstance(written, dict) else written)]
    return paths
