"""The size study: how the capillary curve and its spread change with the box.

The seed paper leaves the representative elementary volume to "further
publication". `size_study` runs the ensemble of one case at several box
sizes (cubes of L mean diameters), with open or closed side walls or none
(periodic along x and y), each size an ordinary resumable ensemble in its own
folder, and gathers the
breakthrough P*, the residual Sw and the mean Pc-Sw curve with their spread
against L. Sw is counted in the central cube that leaves `margin` mean
diameters along every wall, so that the loose grain layers at the walls stay
out of every size alike. For averages over independent regions the spread
falls as L^(-3/2) (the volume's square root); the figure draws that slope.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tetrapore._files import atomic_path
from tetrapore.case import Case, CaseError

#: The side conditions a size study compares.
SIDES = ("open", "closed", "periodic")

#: Columns of `SizeStudyResult.to_csv`.
COLUMNS = (
    "size_diameters",
    "box_m",
    "sides",
    "runs",
    "spheres_mean",
    "breakthrough_p_star_mean",
    "breakthrough_p_star_std",
    "residual_sw_mean",
    "residual_sw_std",
)


@dataclass(frozen=True, eq=False)
class SizeStudyResult:
    """Result of `size_study`.

    Attributes
    ----------
    rows : list of dict
        One a (size, sides), with the keys of `COLUMNS` (box side in m).
    ensembles : dict
        (size in mean diameters, sides) -> its `EnsembleResult`.
    margin : float
        Mean diameters left out along every wall when Sw is counted.
    out : Path
    """

    rows: list
    ensembles: dict
    margin: float
    out: Path

    def to_csv(self, path) -> None:
        """Write `rows` as CSV with the columns of `COLUMNS` (empty: no breakthrough)."""
        with atomic_path(path) as tmp, open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            for row in self.rows:
                w.writerow(["" if row[c] is None else row[c] for c in COLUMNS])

    def plot(self, axes=None):
        """Three panels: the mean Pc-Sw curves by size (open sides, or the first
        sides studied); breakthrough P* (left axis) and residual Sw (right
        axis), mean and one standard deviation, against size; their relative
        spread (standard deviation over mean) against size on log axes, with
        the slope -3/2 of independent volumes. Returns the three Axes."""
        from tetrapore.results.figures import _new_figure

        if axes is None:
            _, axes = _new_figure(13.5, 4.2, ncols=3)
        curves, means, spread = axes
        studied = sorted({r["sides"] for r in self.rows})
        first = "open" if "open" in studied else studied[0]
        for k, ((size, sides), ens) in enumerate(sorted(self.ensembles.items())):
            if sides != first:
                continue
            grid, mean, std = ens.mean_curve()
            curves.plot(mean, grid, color=f"C{k}", label=f"L = {size:g} Dbar")
            curves.fill_betweenx(grid, mean - std, mean + std, color=f"C{k}", alpha=0.15)
        curves.set(xlabel="Sw", ylabel="P* = Pc Dbar / sigma", xlim=(0, 1))
        curves.set_title(f"mean curves ({first} sides)")
        curves.legend(frameon=False, fontsize="small")
        residual_ax = means.twinx()
        style = {"open": "o-", "closed": "s--", "periodic": "^:"}
        quantities = (
            ("breakthrough_p_star", "breakthrough P*", "C3", means),
            ("residual_sw", "residual Sw", "C0", residual_ax),
        )
        for sides in studied:
            rows = [r for r in self.rows if r["sides"] == sides]
            size = np.array([r["size_diameters"] for r in rows], float)
            for key, name, colour, ax in quantities:
                m = np.array(
                    [np.nan if r[key + "_mean"] is None else r[key + "_mean"] for r in rows]
                )
                sd = np.array(
                    [np.nan if r[key + "_std"] is None else r[key + "_std"] for r in rows]
                )
                label = f"{name}, {sides} sides"
                ax.errorbar(
                    size, m, yerr=sd, fmt=style[sides], color=colour, capsize=3, label=label
                )
                ok = (sd > 0) & (m != 0)
                spread.loglog(
                    size[ok], sd[ok] / np.abs(m[ok]), style[sides], color=colour, label=label
                )
        means.set(xlabel="box side L / Dbar", ylabel="breakthrough P*")
        residual_ax.set_ylabel("residual Sw")
        means.set_title("mean +- one standard deviation")
        handles = [h for ax in (means, residual_ax) for h in ax.get_legend_handles_labels()[0]]
        means.legend(handles=handles, frameon=False, fontsize="small")
        sizes = sorted({r["size_diameters"] for r in self.rows})
        data = [ln.get_ydata() for ln in spread.get_lines() if len(ln.get_ydata())]
        if len(sizes) > 1 and data:
            x = np.array([sizes[0], sizes[-1]], float)
            y0 = float(np.max(np.concatenate(data)))
            spread.loglog(x, y0 * (x / x[0]) ** -1.5, "k:", label="slope -3/2")
        spread.set(xlabel="box side L / Dbar", ylabel="standard deviation / mean")
        spread.set_title("spread against size")
        spread.legend(frameon=False, fontsize="small")
        return axes

    def summary(self) -> str:
        def fmt(m, s):
            return "n/a" if m is None else f"{m:.4g} +- {s:.2g}"

        lines = [
            f"size study: {len(self.rows)} ensembles in {self.out} (margin {self.margin:g} Dbar)"
        ]
        for r in self.rows:
            lines.append(
                f"  L = {r['size_diameters']:g} Dbar ({r['box_m'] * 1e3:.3g} mm), {r['sides']} "
                f"sides, {r['runs']} runs of {r['spheres_mean']:.0f} spheres: breakthrough P* "
                f"{fmt(r['breakthrough_p_star_mean'], r['breakthrough_p_star_std'])}, residual Sw "
                f"{fmt(r['residual_sw_mean'], r['residual_sw_std'])}"
            )
        return "\n".join(lines)


def size_study(
    case,
    sizes,
    sides=("open", "closed"),
    *,
    runs: int | None = None,
    margin: float = 1.0,
    workers: int | None = None,
    scheduler=None,
    out="results/size_study",
    progress: bool = True,
) -> SizeStudyResult:
    """Run the ensemble of `case` at several box sizes and gather the spread.

    Parameters
    ----------
    case : Case, dict or path
        The base case: its grain sizes, porosity, fluids, drainage mode,
        seeds and P* grid are kept; its box, sphere count, side walls and
        window are replaced for every size.
    sizes : sequence of float
        Box sides in mean diameters of the case's distribution (cubes).
    sides : sequence of {"open", "closed", "periodic"}
        Side walls to study at every size: open or closed walls, or none
        (the box periodic along x and y; the drainage runs along z between
        the walls there).
    runs : int, optional
        Packings per size (default: the case's).
    margin : float
        Mean diameters left out along every wall when Sw is counted (>= 0,
        and less than half of the smallest size).
    workers, scheduler, progress
        As in `tetrapore.ensemble`.
    out : path
        Output folder: one ensemble folder ``L<size>_<sides>`` per size and
        sides (finished runs are reused), ``size_study.csv`` and the figure.

    Returns
    -------
    SizeStudyResult
    """
    from tetrapore.ensembles.runner import ensemble

    base = case if isinstance(case, Case) else (
        Case.from_dict(case) if isinstance(case, dict) else Case.from_toml(case)
    )  # fmt: skip
    if base.packing.file is not None:
        raise CaseError("a size study generates its packings: the case must not name a file")
    sizes = [_positive(s, "size (mean diameters)") for s in np.atleast_1d(sizes)]
    if not sizes or len(set(sizes)) != len(sizes):
        raise ValueError(f"sizes must be distinct positive numbers, got {sizes!r}")
    sides = [sides] if isinstance(sides, str) else list(sides)
    if (
        not sides
        or any(s not in SIDES for s in sides)
        or len(set(sides)) != len(sides)
    ):
        raise ValueError(f"sides must be some of {', '.join(map(repr, SIDES))}, got {sides!r}")
    margin = float(margin)
    if not (math.isfinite(margin) and 0 <= margin < min(sizes) / 2):
        raise ValueError(
            f"margin must be >= 0 and below half the smallest size ({min(sizes) / 2:g} mean "
            f"diameters), got {margin!r}"
        )
    psd = base.packing.distribution()
    dbar = psd.mean_diameter
    if "periodic" in sides and min(sizes) * dbar < 4.0 * psd.dmax:
        raise ValueError(
            "periodic sides need boxes of at least four largest diameters "
            f"({4.0 * psd.dmax / dbar:.3g} mean diameters for this distribution); the smallest "
            f"size is {min(sizes):g}"
        )
    out = Path(out)
    rows, ensembles = [], {}
    for size in sorted(sizes):
        for s in sides:
            d = base.to_dict()
            d["name"] = f"{base.name}-L{size:g}-{s}"
            d["packing"] = {k: v for k, v in d["packing"].items() if k not in ("n", "periodic")}
            d["packing"]["box"] = size * dbar
            if s == "periodic":
                d["packing"]["periodic"] = "xy"
            drainage = {
                k: v for k, v in d["drainage"].items() if k not in ("window", "window_side")
            }
            drainage["sides"] = "open" if s == "periodic" else s
            if margin > 0:
                drainage["window_side"] = (size - 2 * margin) * dbar
            d["drainage"] = drainage
            res = ensemble(
                Case.from_dict(d, source=f"size study of {base.name}"),
                runs=runs,
                workers=workers,
                scheduler=scheduler,
                out=out / f"L{size:g}_{s}",
                progress=progress,
            )
            ensembles[(size, s)] = res
            head = res.headline()
            rows.append(
                {
                    "size_diameters": size,
                    "box_m": size * dbar,
                    "sides": s,
                    "runs": head["runs"],
                    "spheres_mean": float(np.mean([r.summary["n_spheres"] for r in res.runs])),
                    **{k: head[k] for k in COLUMNS[5:]},
                }
            )
    result = SizeStudyResult(rows=rows, ensembles=ensembles, margin=margin, out=out)
    result.to_csv(out / "size_study.csv")
    return result


def _positive(value, what) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{what} must be a positive number, got {value!r}")
    return v
