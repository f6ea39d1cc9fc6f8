"""Writing and drawing Pc-Sw curves: shared by every displacement result."""

from __future__ import annotations

import csv


def write_curve_csv(path, columns: dict) -> None:
    """Write columns of equal length (by name, in order) as CSV; floats with repr."""
    names = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*columns.values(), strict=True):
            w.writerow([repr(float(v)) if isinstance(v, float) else v for v in row])


def curve_axes(ax, dimensionless: bool):
    """An Axes for P* (or Pc in Pa) against Sw: a new figure's when `ax` is None."""
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("plot needs matplotlib: pip install matplotlib") from None
    if ax is None:
        _, ax = plt.subplots()
    ax.set_xlabel("wetting saturation $S_w$")
    ax.set_ylabel(r"$P^* = P_c \bar{D} / \sigma$" if dimensionless else "$P_c$ (Pa)")
    ax.set_xlim(0.0, 1.0)
    return ax
