"""The paper's figures: ensemble Pc-Sw curves (5), phase slices (6), pressure slice (7).

matplotlib is imported only when a figure is drawn. Every function takes an
``ax`` (or ``axes``) to draw into and returns what it drew on; `save_figure`
writes a PNG and a PDF. Sizes and fonts are chosen for print (a 17 cm wide
figure stays legible at 8-9 pt); the colours of the phases follow the issue
(grains brown, wetting phase blue, non-wetting light cyan) and differ in
lightness as well as hue, so they stay apart in grey scale and for
colour-blind readers; pressure maps use the perceptually uniform, colour-blind
safe 'cividis' map.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np

from tetrapore._files import atomic_path
from tetrapore.displacement.phases import Phase
from tetrapore.results import slices

#: Colours of the phase slices (figure 6).
GRAIN = "#8c5a2b"  # brown
WETTING_COLOUR = "#2166ac"  # blue
TRAPPED_COLOUR = "#0b2a5b"  # darker blue: wetting phase cut off from its reservoir
TRAPPED_NW_COLOUR = "#5fb3b3"  # darker cyan: non-wetting phase cut off from its reservoir
NONWETTING_COLOUR = "#b5ecf5"  # light cyan
EXCLUDED_COLOUR = "#d0d0d0"  # light grey: closed-side pores, no part in the flow

#: Colour of each state code in figure 6. Reservoir pores hold their phase:
#: the non-wetting reservoir is non-wetting, the wetting reservoir wetting.
STATE_COLOURS = {
    Phase.WETTING: WETTING_COLOUR,
    Phase.NON_WETTING: NONWETTING_COLOUR,
    Phase.TRAPPED_WETTING: TRAPPED_COLOUR,
    Phase.NW_RESERVOIR: NONWETTING_COLOUR,
    Phase.W_RESERVOIR: WETTING_COLOUR,
    Phase.EXCLUDED: EXCLUDED_COLOUR,
    Phase.TRAPPED_NON_WETTING: TRAPPED_NW_COLOUR,
}

_STYLE = {
    "font.size": 9,
    "axes.labelsize": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.5,
    "savefig.dpi": 200,
}

P_STAR_LABEL = r"$P^* = P_c \bar{D} / \sigma$"
SW_LABEL = r"wetting saturation $S_w$"


def _plt():
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("figures need matplotlib: pip install matplotlib") from None
    return plt


def _new_figure(width, height, ncols=1):
    plt = _plt()
    with plt.rc_context(_STYLE):
        fig, axes = plt.subplots(1, ncols, figsize=(width, height), layout="constrained")
    return fig, axes


def save_figure(fig, path_without_suffix, *, dpi: int = 200) -> tuple[Path, Path]:
    """Save a figure as ``<path>.png`` (at `dpi`) and ``<path>.pdf``; returns both paths.

    A ``.png`` or ``.pdf`` suffix on the path is dropped. Each file is
    written under a temporary name and renamed when complete, so a failed
    write (full disk) raises `OSError` naming the file and leaves no partial
    file. The figure keeps
    its size (no tight bounding box), so the PNG is exactly figsize * dpi
    pixels.
    """
    stem = Path(path_without_suffix)
    if stem.suffix.lower() in (".png", ".pdf"):
        stem = stem.with_suffix("")
    if not stem.name:
        raise ValueError(f"path {str(stem)!r} has no file name: give e.g. 'results/figure5'")
    if isinstance(dpi, bool) or not isinstance(dpi, (int, np.integer)) or dpi < 10:
        raise ValueError(f"dpi must be an integer >= 10, got {dpi!r}")
    stem.parent.mkdir(parents=True, exist_ok=True)
    png, pdf = stem.with_suffix(".png"), stem.with_suffix(".pdf")
    # Each file whole or not at all: a full disk leaves no truncated PDF.
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=int(dpi), format="png")
    with atomic_path(pdf) as tmp:
        fig.savefig(tmp, format="pdf")
    return png, pdf


# -- figure 5: the ensemble ------------------------------------------------------


def _as_curve(c, i):
    if hasattr(c, "sw") and hasattr(c, "p_star"):
        sw, ps = c.sw, c.p_star
    else:
        try:
            sw, ps = c
        except (TypeError, ValueError):
            raise TypeError(
                f"curve {i} must be a DrainageResult or a pair (sw, p_star) of arrays, "
                f"got {type(c).__name__}"
            ) from None
    sw = np.asarray(sw, dtype=np.float64).ravel()
    ps = np.asarray(ps, dtype=np.float64).ravel()
    if sw.shape != ps.shape or sw.size == 0:
        raise ValueError(
            f"curve {i}: sw and p_star must be non-empty and of equal length, "
            f"got {sw.size} and {ps.size}"
        )
    if not (np.isfinite(sw).all() and np.isfinite(ps).all()):
        raise ValueError(f"curve {i} has NaN or infinite values")
    if (np.diff(ps) < 0).any():
        raise ValueError(f"curve {i}: p_star must be non-decreasing (a drainage raises Pc)")
    return sw, ps


def _curves(curves):
    if hasattr(curves, "sw") and hasattr(curves, "p_star"):
        curves = [curves]
    curves = list(curves)
    if not curves:
        raise ValueError("curves is empty: give at least one run")
    return [_as_curve(c, i) for i, c in enumerate(curves)]


def sw_at(sw, p_star, grid) -> np.ndarray:
    """Sw of one run at the P* of `grid`, as a right-continuous step function.

    The recorded point k holds the state after all invasions at p_star[k],
    and Sw stays there until the next point: Sw(P) = sw[k] for the last k
    with p_star[k] <= P, and 1 below the first point (nothing drained).
    """
    sw = np.asarray(sw, dtype=np.float64)
    k = np.searchsorted(np.asarray(p_star, dtype=np.float64), grid, side="right") - 1
    return np.where(k >= 0, sw[np.maximum(k, 0)], 1.0)


def mean_curve(curves, p_star_grid, *, ddof: int = 0):
    """Mean and standard deviation of Sw over runs on a common P* grid.

    Parameters
    ----------
    curves : sequence of DrainageResult or of (sw, p_star) pairs of arrays
        Each run's curve; P* = Pc Dbar / sigma is dimensionless.
    p_star_grid : (G,) array_like of float
        The P* at which to evaluate.
    ddof : int
        Delta degrees of freedom of the standard deviation (0: over the runs
        as a population; 1: the sample estimate).

    Returns
    -------
    (p_star_grid, mean_sw, std_sw) : three (G,) float64 ndarrays

    Notes
    -----
    Each run's Sw(P*) is the right-continuous non-increasing step function
    of `sw_at`.
    """
    runs = _curves(curves)
    grid = np.asarray(p_star_grid, dtype=np.float64).ravel()
    if grid.size == 0 or not np.isfinite(grid).all():
        raise ValueError("p_star_grid must be a non-empty array of finite numbers")
    if len(runs) <= ddof:
        raise ValueError(f"a standard deviation with ddof={ddof} needs more than {ddof} runs")
    s = np.vstack([sw_at(sw, ps, grid) for sw, ps in runs])
    return grid, s.mean(axis=0), s.std(axis=0, ddof=ddof)


def branch_mean_curve(curves, p_star_grid, *, falling: bool = False, ddof: int = 0):
    """Mean and standard deviation of Sw over runs along one branch of a cycle.

    Parameters
    ----------
    curves : sequence of (sw, p_star) pairs of arrays
        The branch in each run, in the order of its events: P* non-decreasing
        along a drainage, non-increasing along an imbibition.
    p_star_grid : (G,) array_like of float
        The P* at which to evaluate; only the points within every run's
        branch (between its start and its reversal) are kept, since outside
        it a run has no state on that branch.
    falling : bool
        True for an imbibition branch: Sw at P is then the state after every
        event at P* >= P (the step function of `sw_at` with P* negated).
    ddof : int
        As in `mean_curve`.

    Returns
    -------
    (p_star, mean_sw, std_sw) : three (K,) float64 ndarrays, K <= G
        K = 0 when no grid point lies within every run's branch.
    """
    sign = -1.0 if falling else 1.0
    runs = _curves([(sw, sign * np.asarray(ps, dtype=np.float64)) for sw, ps in curves])
    grid = np.asarray(p_star_grid, dtype=np.float64).ravel() * sign
    lo = max(ps[0] for _, ps in runs)
    hi = min(ps[-1] for _, ps in runs)
    inside = grid[(grid >= lo) & (grid <= hi)]
    if inside.size == 0:
        return (np.empty(0),) * 3
    g, mean, std = mean_curve(runs, inside, ddof=ddof)
    return sign * g, mean, std


def _norm(name: str) -> str:
    return re.sub(r"[^a-z0-9*]", "", name.strip().lower())


_SW_NAMES = {"sw", "s", "saturation", "wettingsaturation", "swet"}
_PSTAR_NAMES = {"pstar", "p*", "p", "pc*", "dimensionlesspressure"}


def read_experiment_csv(path) -> tuple[np.ndarray, np.ndarray]:
    """Read an experimental curve: columns sw and p_star (dimensionless).

    Accepts a header naming the columns (``sw``, ``p_star``; case, spaces,
    underscores and units in brackets are ignored; other columns are
    skipped) or two unnamed numeric columns in the order sw, p_star. Lines
    starting with ``#`` are comments. Returns (sw, p_star).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"experimental curve {str(path)!r} not found")
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and any(x.strip() for x in r)]
    rows = [r for r in rows if not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{path}: no data rows (expected columns sw, p_star)")

    def numeric(row):
        try:
            [float(x) for x in row]
            return True
        except ValueError:
            return False

    if numeric(rows[0]):
        if len(rows[0]) != 2:
            raise ValueError(
                f"{path}: {len(rows[0])} unnamed columns; give two (sw, p_star) or a header "
                "naming the columns sw and p_star"
            )
        isw, ips, data = 0, 1, rows
    else:
        names = [_norm(re.sub(r"[\[(].*?[\])]", "", n)) for n in rows[0]]
        sw_cols = [i for i, n in enumerate(names) if n in _SW_NAMES]
        ps_cols = [i for i, n in enumerate(names) if n in _PSTAR_NAMES]
        if len(sw_cols) != 1 or len(ps_cols) != 1:
            raise ValueError(
                f"{path}: header {rows[0]} does not name one sw column and one p_star "
                "column; name them 'sw' and 'p_star' (or drop the header and give two "
                "columns in that order)"
            )
        isw, ips, data = sw_cols[0], ps_cols[0], rows[1:]
    try:
        sw = np.array([float(r[isw]) for r in data])
        ps = np.array([float(r[ips]) for r in data])
    except (ValueError, IndexError):
        raise ValueError(f"{path}: a data row is not numeric or lacks a column") from None
    if sw.size == 0:
        raise ValueError(f"{path}: a header but no data rows")
    if not (np.isfinite(sw).all() and np.isfinite(ps).all()):
        raise ValueError(f"{path}: NaN or infinite values")
    if sw.min() < 0 or sw.max() > 1:
        raise ValueError(
            f"{path}: sw must be a fraction in [0, 1], got values in [{sw.min()}, {sw.max()}]"
            " (divide percentages by 100)"
        )
    return sw, ps


def plot_ensemble(curves, mean=None, experiment_csv=None, ax=None, *, experiment_label=None):
    """Figure 5: every run's (Sw, P*) points, the mean curve, an experiment.

    Parameters
    ----------
    curves : sequence of DrainageResult or of (sw, p_star) pairs of arrays
        The runs; every recorded point is drawn, small and translucent.
    mean : (p_star_grid, mean_sw, std_sw), optional
        The mean curve (`mean_curve`), drawn thick with a band of +- one
        standard deviation in Sw.
    experiment_csv : str or Path, optional
        An experimental curve (see `read_experiment_csv`), drawn as a line
        with markers.
    ax : matplotlib Axes, optional
        Where to draw; a new 8.5 x 7 cm figure when None.
    experiment_label : str, optional
        Legend text of the experiment (default "experiment").

    Returns
    -------
    matplotlib Axes
    """
    runs = _curves(curves)
    exp = read_experiment_csv(experiment_csv) if experiment_csv is not None else None
    plt = _plt()
    if ax is None:
        _, ax = _new_figure(3.35, 2.9)
    with plt.rc_context(_STYLE):
        sw = np.concatenate([c[0] for c in runs])
        ps = np.concatenate([c[1] for c in runs])
        alpha = float(np.clip(3.0 / np.sqrt(len(runs)), 0.15, 0.6))
        ax.scatter(
            sw, ps, s=4, color="#7f7f7f", alpha=alpha, linewidths=0,
            label=f"runs ({len(runs)})", rasterized=len(sw) > 5000,
        )  # fmt: skip
        if mean is not None:
            grid, msw, ssw = (np.asarray(a, dtype=np.float64) for a in mean)
            if not grid.shape == msw.shape == ssw.shape:
                raise ValueError("mean must be three arrays of equal length (grid, mean, std)")
            ax.fill_betweenx(
                grid, np.clip(msw - ssw, 0, 1), np.clip(msw + ssw, 0, 1),
                color="#0072b2", alpha=0.2, linewidth=0, label=r"mean $\pm$ 1 s.d.",
            )  # fmt: skip
            ax.plot(msw, grid, color="#0072b2", linewidth=2.2, label="mean")
        if exp is not None:
            ax.plot(
                exp[0], exp[1], color="#d55e00", linewidth=1.5, marker="o", markersize=3,
                label=experiment_label or "experiment",
            )  # fmt: skip
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel(SW_LABEL)
        ax.set_ylabel(P_STAR_LABEL)
        ax.legend(frameon=False, loc="upper right")
    return ax


#: Colours of the branches of a cycle (Okabe-Ito blue and bluish green: apart in
#: hue and lightness), and the tinted greys of the single runs behind them.
BRANCH_COLOURS = {"drainage": "#0072b2", "imbibition": "#009e73"}
RUN_BRANCH_COLOURS = {"drainage": "#8c9fb0", "imbibition": "#8cb0a3"}


def _steps_pre(sw, ps):
    """The vertices of a recorded branch as a path: Sw holds from one point's
    P* to the next one's, then jumps (a vertical, then a horizontal segment)."""
    return np.column_stack([np.repeat(sw, 2)[:-1], np.repeat(ps, 2)[1:]])


def plot_hysteresis(runs, means, experiment_csv=None, ax=None, *, experiment_label=None):
    """The hysteresis loops of an ensemble, P* against Sw.

    Parameters
    ----------
    runs : sequence of sequences of (direction, sw, p_star)
        Each run's branches in order ("drainage" or "imbibition", and its
        curve); drawn thin, in greys tinted by direction.
    means : sequence of (direction, p_star, mean_sw, std_sw)
        The mean of each branch over the runs (`branch_mean_curve`), drawn
        thick in the colour of its direction with a band of +- one standard
        deviation in Sw; a later branch of a direction is dashed.
    experiment_csv : str or Path, optional
        An experimental curve (see `read_experiment_csv`), drawn as a line
        with markers.
    ax : matplotlib Axes, optional
        Where to draw; a new 9 x 7.5 cm figure when None.
    experiment_label : str, optional
        Legend text of the experiment (default "experiment").

    Returns
    -------
    matplotlib Axes
    """
    runs = [list(r) for r in runs]
    if not runs or not all(runs):
        raise ValueError("runs must hold one or more runs, each with one or more branches")
    exp = read_experiment_csv(experiment_csv) if experiment_csv is not None else None
    plt = _plt()
    from matplotlib.collections import LineCollection

    if ax is None:
        _, ax = _new_figure(3.6, 3.0)
    with plt.rc_context(_STYLE):
        alpha = float(np.clip(3.0 / np.sqrt(len(runs)), 0.15, 0.6))
        for direction, colour in RUN_BRANCH_COLOURS.items():
            paths = [_steps_pre(sw, ps) for run in runs for d, sw, ps in run if d == direction]
            if paths:
                vertices = sum(len(p) for p in paths)
                ax.add_collection(
                    LineCollection(
                        paths, colors=colour, linewidths=0.4, alpha=alpha,
                        rasterized=vertices > 5000,  # as figure 5's points: a light PDF
                    )
                )  # fmt: skip
        ax.plot([], [], color="#9a9a9a", linewidth=0.6, label=f"runs ({len(runs)})")
        seen = {"drainage": 0, "imbibition": 0}
        for k, (direction, grid, msw, ssw) in enumerate(means):
            grid, msw, ssw = (np.asarray(a, dtype=np.float64) for a in (grid, msw, ssw))
            if not grid.shape == msw.shape == ssw.shape:
                raise ValueError(f"means[{k}]: p_star, mean and std must be of equal length")
            colour = BRANCH_COLOURS[direction]
            name = "primary drainage" if k == 0 else f"{direction} {k}"
            ax.fill_betweenx(
                grid, np.clip(msw - ssw, 0, 1), np.clip(msw + ssw, 0, 1),
                color=colour, alpha=0.2, linewidth=0,
            )  # fmt: skip
            ax.plot(
                msw, grid, color=colour, linewidth=2.0, linestyle="-" if not seen[direction]
                else "--", label=f"{name}: mean $\\pm$ 1 s.d.",
            )  # fmt: skip
            seen[direction] += 1
        if exp is not None:
            ax.plot(
                exp[0], exp[1], color="#d55e00", linewidth=1.5, marker="o", markersize=3,
                label=experiment_label or "experiment",
            )  # fmt: skip
        ax.autoscale_view()
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
        ax.set_xlabel(SW_LABEL)
        ax.set_ylabel(P_STAR_LABEL)
        ax.legend(frameon=False, loc="upper right")  # above the drainage plateau
    return ax


def plot_chi(runs, mean, ax=None):
    """Bishop's chi of an ensemble against Sw.

    Parameters
    ----------
    runs : sequence of (K, 4) arrays
        Each run's points: pc_pa, sw, chi, a_nw; drawn as small dots.
    mean : (sw, chi mean, chi std, a_nw mean, a_nw std)
        The mean over the runs, drawn thick with a band of +- one standard
        deviation; the line chi = Sw is drawn thin for reference.
    ax : matplotlib Axes, optional
        Where to draw; a new 9 x 7.5 cm figure when None.

    Returns
    -------
    matplotlib Axes
    """
    plt = _plt()
    if ax is None:
        _, ax = _new_figure(3.6, 3.0)
    with plt.rc_context(_STYLE):
        pts = np.vstack([np.asarray(r, dtype=np.float64) for r in runs])
        ax.plot(pts[:, 1], pts[:, 2], ".", color="#9a9a9a", markersize=1.5,
                label=f"runs ({len(runs)})")  # fmt: skip
        sw, m, sd = (np.asarray(a, dtype=np.float64) for a in mean[:3])
        colour = BRANCH_COLOURS["drainage"]
        ax.fill_between(sw, m - sd, m + sd, color=colour, alpha=0.2, linewidth=0)
        ax.plot(sw, m, color=colour, linewidth=2.0, label="primary drainage: mean $\\pm$ 1 s.d.")
        ax.plot([0, 1], [0, 1], ":", color="black", linewidth=0.8, label="$\\chi = S_w$")
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(0.0, 1.05)
        ax.set_xlabel(SW_LABEL)
        ax.set_ylabel("Bishop's $\\chi$")
        ax.legend(frameon=False, loc="upper left")
    return ax


def plot_relperm(runs, means, ax=None):
    """Relative permeabilities of an ensemble against Sw (log axis of kr).

    Parameters
    ----------
    runs : sequence of (K, 5) arrays
        Each run's points: branch, pc_pa, sw, kr_w, kr_nw; drawn as small dots.
    means : sequence of (direction, sw, kr_w mean, kr_w std, kr_nw mean, kr_nw std)
        The mean of each branch over the runs, drawn thick with a band of +-
        one standard deviation: kr_w solid, kr_nw dashed, in the colour of the
        branch's direction (a later branch of a direction lighter).
    ax : matplotlib Axes, optional
        Where to draw; a new 9 x 7.5 cm figure when None.

    Returns
    -------
    matplotlib Axes
    """
    plt = _plt()
    if ax is None:
        _, ax = _new_figure(3.6, 3.0)
    with plt.rc_context(_STYLE):
        pts = np.vstack([np.asarray(r, dtype=np.float64) for r in runs])
        for c in (3, 4):
            ok = pts[:, c] > 0
            ax.plot(pts[ok, 2], pts[ok, c], ".", color="#9a9a9a", markersize=1.5)
        ax.plot([], [], ".", color="#9a9a9a", label=f"runs ({len(runs)})")
        seen = {"drainage": 0, "imbibition": 0}
        for k, (direction, sw, mw, sdw, mn, sdn) in enumerate(means):
            colour = BRANCH_COLOURS[direction]
            alpha = 1.0 if not seen[direction] else 0.5
            name = "primary drainage" if k == 0 else f"{direction} {k}"
            for m, sd, style, phase in ((mw, sdw, "-", "w"), (mn, sdn, "--", "nw")):
                lo = np.clip(m - sd, 1e-12, 1.0)
                ax.fill_between(sw, lo, np.clip(m + sd, 1e-12, 1.0), color=colour,
                                alpha=0.15 * alpha, linewidth=0)  # fmt: skip
                ax.plot(sw, np.clip(m, 1e-12, None), style, color=colour, alpha=alpha,
                        linewidth=1.8, label=f"kr_{phase}, {name}")  # fmt: skip
            seen[direction] += 1
        ax.set_yscale("log")
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(1e-4, 1.5)
        ax.set_xlabel(SW_LABEL)
        ax.set_ylabel("relative permeability $k_r$")
        ax.legend(frameon=False, loc="lower center", fontsize="small")
    return ax


# -- figures 6 and 7: slices -----------------------------------------------------


def _length_unit(extent):
    size = max(extent[1] - extent[0], extent[3] - extent[2])
    if size < 0.5:
        return 1e3, "mm"
    return 1.0, "m"


def _draw_section(ax, sec, facecolors, *, grain_colour, grain_edge, poly_kw=None):
    """Pore polygons filled with `facecolors`, then the grains' discs on top."""
    from matplotlib.collections import PatchCollection, PolyCollection
    from matplotlib.patches import Circle, Rectangle

    f, unit = _length_unit(sec.extent)
    polys = [p * f for p in sec.polygons]
    kw = {"antialiased": False} if poly_kw is None else poly_kw
    # Edges in the face colour hide the hairline seams between touching polygons.
    pc = PolyCollection(polys, linewidths=0.25, **kw)
    if isinstance(facecolors, np.ndarray) and facecolors.dtype.kind == "f" and facecolors.ndim == 1:
        pc.set_array(facecolors)
    else:
        pc.set_facecolor(facecolors)
        pc.set_edgecolor(facecolors)
    ax.add_collection(pc)
    h0, h1, v0, v1 = sec.extent * f
    clip = Rectangle((h0, v0), h1 - h0, v1 - v0, transform=ax.transData)
    discs = PatchCollection(
        [Circle(c * f, r * f) for c, r in zip(sec.disc_centres, sec.disc_radii, strict=True)],
        facecolor=grain_colour, edgecolor=grain_edge, linewidths=0.3,
    )  # fmt: skip
    discs.set_clip_path(clip)
    ax.add_collection(discs)
    ax.add_patch(Rectangle((h0, v0), h1 - h0, v1 - v0, fill=False, linewidth=0.8, color="k"))
    ax.set_xlim(h0, h1)
    ax.set_ylim(v0, v1)
    ax.set_aspect("equal")
    h, v = sec.axes
    ax.set_xlabel(f"{'xyz'[h]} ({unit})")
    ax.set_ylabel(f"{'xyz'[v]} ({unit})")
    return pc


def plot_phase_slices(network, states, titles=None, axis="y", position=None, axes=None):
    """Figure 6: the phases on a slice through the packing, one panel a state.

    Each pore region cut by the plane (its exact convex section, see
    `tetrapore.results.slices`) is filled with its phase, then the spheres'
    discs sqrt(R^2 - d^2) are drawn on top: grains brown, wetting phase blue
    (trapped wetting phase darker blue), non-wetting light cyan (trapped
    non-wetting darker). Reservoir pores hold their reservoir's phase;
    excluded pores (closed sides) are light grey.
    `DrainageResult.plot_phase_slices` draws a result at given pressures.

    Parameters
    ----------
    network : PoreNetwork
    states : sequence of (M,) int arrays
        Phase codes (`tetrapore.displacement.Phase`) of every pore, one
        array a panel.
    titles : sequence of str, optional
        One title a panel.
    axis : {"x", "y", "z"}
        Normal of the plane (default y: a vertical x-z slice).
    position : float, optional
        The plane's coordinate (m), default the box's middle.
    axes : sequence of matplotlib Axes, optional
        One per state; a new figure of one row when None.

    Returns
    -------
    matplotlib Figure
    """
    states = [_pore_array(network, s, "state") for s in states]
    n = len(states)
    if n == 0:
        raise ValueError("states is empty: give one (M,) array of phase codes a panel")
    if titles is not None and len(titles) != n:
        raise ValueError(f"titles has {len(titles)} entries for {n} states: give one a panel")
    sec = slices.section(network, axis, position)
    plt = _plt()
    if axes is None:
        ext = sec.extent
        aspect = (ext[3] - ext[2]) / (ext[1] - ext[0])
        width = min(6.7, 1.9 * n)
        fig, axes = _new_figure(width, 0.9 + (width / n) * aspect, ncols=n)
    axes = list(np.atleast_1d(axes))
    if len(axes) != n:
        raise ValueError(f"axes has {len(axes)} Axes for {n} states: give one a panel")
    fig = axes[0].figure
    from matplotlib.patches import Patch

    with plt.rc_context(_STYLE):
        for k, (ax, state) in enumerate(zip(axes, states, strict=True)):
            colours = [STATE_COLOURS[int(s)] for s in state[sec.pores]]
            _draw_section(ax, sec, colours, grain_colour=GRAIN, grain_edge=GRAIN)
            if titles is not None:
                ax.set_title(titles[k])
        for ax in axes[1:]:
            ax.set_ylabel("")
        shown = set(np.concatenate([s[sec.pores] for s in states]).tolist())
        handles = [
            Patch(color=GRAIN, label="grain"),
            Patch(color=WETTING_COLOUR, label="wetting"),
            Patch(color=TRAPPED_COLOUR, label="trapped wetting"),
            Patch(facecolor=NONWETTING_COLOUR, edgecolor="0.6", label="non-wetting"),
        ]
        if Phase.TRAPPED_NON_WETTING in shown:
            handles.append(Patch(color=TRAPPED_NW_COLOUR, label="trapped non-wetting"))
        if any((s == Phase.EXCLUDED).any() for s in states):
            handles.append(Patch(color=EXCLUDED_COLOUR, label="excluded (closed sides)"))
        fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), frameon=False)
    return fig


def plot_pressure_slice(network, pressure, pn, title=None, axis="y", position=None, ax=None):
    """Figure 7: a slice coloured by the pressure of the fluid filling each pore.

    `DrainageResult.plot_pressure_slice` draws a result: non-wetting pores
    at Pn, each trapped cluster at its own Pw = Pn - Pc_trap, wetting pores
    linked to the wetting reservoir at 0 (gauge); grains white; pores of
    NaN pressure (excluded, closed sides) grey.

    Parameters
    ----------
    network : PoreNetwork
    pressure : (M,) array_like of float
        Phase pressure of every pore in Pa (gauge), NaN where none.
    pn : float
        Non-wetting pressure in Pa, the top of the colour scale.
    title : str, optional
    axis, position
        The plane, as in `plot_phase_slices`.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
        The colour bar is attached to it.
    """
    pressure = _pore_array(network, pressure, "pressure").astype(np.float64)
    pn = float(pn)
    if not np.isfinite(pn) or pn < 0:
        raise ValueError(f"pn must be a finite pressure >= 0 Pa, got {pn!r}")
    sec = slices.section(network, axis, position)
    plt = _plt()
    if ax is None:
        ext = sec.extent
        aspect = (ext[3] - ext[2]) / (ext[1] - ext[0])
        _, ax = _new_figure(3.6, 0.8 + 2.6 * aspect)
    with plt.rc_context(_STYLE):
        cmap = plt.get_cmap("cividis").with_extremes(bad=EXCLUDED_COLOUR)
        pc = _draw_section(
            ax, sec, pressure[sec.pores],
            grain_colour="white", grain_edge="0.55", poly_kw={"antialiased": False, "cmap": cmap},
        )  # fmt: skip
        pc.set_clim(0.0, max(pn, 1e-12))
        pc.set_edgecolor("face")
        cb = ax.figure.colorbar(pc, ax=ax, shrink=0.9)
        cb.set_label("phase pressure (Pa, gauge)")
        if title is not None:
            ax.set_title(title)
    return ax


def _pore_array(network, a, name):
    a = np.asarray(a)
    if a.shape != (int(network.n_pores),):
        raise ValueError(
            f"{name} has shape {a.shape} for a network of {network.n_pores} pores: "
            "pass the network these pores belong to"
        )
    return a
