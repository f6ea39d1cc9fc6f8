"""Relative permeabilities along a displacement: kr_w and kr_nw against Sw."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from tetrapore._files import atomic_path
from tetrapore._validation import check_threads, positive_number
from tetrapore.displacement.curves import write_curve_csv
from tetrapore.displacement.phases import WETTING_PHASES, Phase
from tetrapore.flow._linear import SOLVERS
from tetrapore.flow._permeability import _AXES, _axis, _tol, wall_flow
from tetrapore.flow.conductance import check_network, throat_conductances
from tetrapore.flow.phase_conductance import FilmGeometry, phase_conductances

#: Default number of points of a curve when the result records more.
MAX_POINTS = 40


def _frozen(a) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class RelativePermeabilityResult:
    """Relative permeabilities of both phases at points of a displacement.

    kr of a phase = k_phase / k: its permeability (mu_phase Q_phase L / (A
    delta_p), the phase alone driven across the sample at its own viscosity)
    over the single-phase permeability k of the same pores. Viscosities cancel
    in kr.

    Attributes
    ----------
    pc, sw, kr_w, kr_nw : (K,) float64
        Capillary pressure (Pa), wetting saturation (the displacement's
        counted pores) and the two relative permeabilities of each point.
    branch : (K,) int64
        Branch of each point (0 for a drainage or an imbibition; the index in
        `CycleResult.branches` for a cycle).
    directions : tuple of str
        "drainage" or "imbibition", one a branch.
    q_w, q_nw : (K,) float64
        Flow rates of each phase (m^3/s) under `delta_p` at `mu_w`, `mu_nw`.
    k : float
        Single-phase permeability of the pores that take part (m^2).
    axis : str
        Flow axis.
    mu_w, mu_nw : float
        Viscosities (Pa s).
    delta_p : float
        Pressure drop (Pa).
    iterations : (K, 2) int64
        Multigrid iterations of the wetting and the non-wetting solve of each
        point (0: solved by SuperLU, or nothing to solve).
    seconds : (K,) float64
        Wall time of each point (state, films, both solves).
    capped : (K,) int64
        Throats whose film conductance was capped (`PhaseConductances.capped`).
    timings : dict
        Seconds: geometry (conductances, entry and snap-off radii), films
        (corner films and phase conductances), solves.
    """

    pc: np.ndarray
    sw: np.ndarray
    kr_w: np.ndarray
    kr_nw: np.ndarray
    branch: np.ndarray
    directions: tuple
    q_w: np.ndarray
    q_nw: np.ndarray
    k: float
    axis: str
    mu_w: float
    mu_nw: float
    delta_p: float
    iterations: np.ndarray
    seconds: np.ndarray
    capped: np.ndarray
    timings: dict = field(default_factory=dict)

    def on_sw_grid(self, sw_grid, branch: int = 0):
        """kr_w and kr_nw of one branch interpolated (linearly in Sw) on a grid of Sw.

        For averaging runs: NaN outside the branch's range of Sw. Returns two
        arrays of the grid's shape.
        """
        grid = np.asarray(sw_grid, dtype=float)
        pick = self.branch == int(branch)
        if not pick.any():
            raise ValueError(f"branch {branch} has no points: there are {len(self.directions)}")
        sw = self.sw[pick]
        order = np.argsort(sw, kind="stable")
        out = []
        for kr in (self.kr_w[pick], self.kr_nw[pick]):
            out.append(np.interp(grid, sw[order], kr[order], left=np.nan, right=np.nan))
        return out[0], out[1]

    def to_csv(self, path) -> None:
        """Write the points: columns branch, direction, pc_pa, sw, kr_w, kr_nw.

        Under a temporary name renamed when complete: a failure leaves `path` as it was.
        """
        columns = {
            "branch": self.branch,
            "direction": [self.directions[b] for b in self.branch],
            "pc_pa": self.pc,
            "sw": self.sw,
            "kr_w": self.kr_w,
            "kr_nw": self.kr_nw,
        }
        with atomic_path(path) as tmp:
            write_curve_csv(tmp, columns)

    def plot(self, ax=None, *, log: bool = False):
        """kr_w and kr_nw against Sw, one pair of lines a branch; returns the Axes."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots()
        for b, direction in enumerate(self.directions):
            pick = self.branch == b
            style = "-" if direction == "drainage" else "--"
            ax.plot(self.sw[pick], self.kr_w[pick], style, color="C0", label=f"{b}: kr_w")
            ax.plot(self.sw[pick], self.kr_nw[pick], style, color="C3", label=f"{b}: kr_nw")
        ax.set_xlabel("Sw")
        ax.set_ylabel("relative permeability")
        ax.set_xlim(0, 1)
        if log:
            ax.set_yscale("log")
        ax.legend(frameon=False)
        return ax

    def summary(self) -> str:
        """A short human-readable account of the curves."""
        lines = [
            f"relative permeability along {self.axis}: {len(self.pc)} points, "
            f"{len(self.directions)} branch(es), k = {self.k:.6g} m^2",
            f"  mu_w = {self.mu_w:.4g} Pa s, mu_nw = {self.mu_nw:.4g} Pa s "
            "(kr does not depend on them)",
        ]
        for b, direction in enumerate(self.directions):
            pick = np.flatnonzero(self.branch == b)
            i, j = pick[0], pick[-1]
            lines.append(
                f"  {b}: {direction}, Sw {self.sw[i]:.4g} -> {self.sw[j]:.4g}: "
                f"kr_w {self.kr_w[i]:.4g} -> {self.kr_w[j]:.4g}, "
                f"kr_nw {self.kr_nw[i]:.4g} -> {self.kr_nw[j]:.4g}"
            )
        lines.append(
            f"  solves: {int(self.iterations.sum())} iterations in "
            f"{self.timings.get('solves', 0.0):.3g} s; films {self.timings.get('films', 0.0):.3g} s"
        )
        return "\n".join(lines)


@dataclass(frozen=True)
class _Branch:
    direction: str
    result: object
    pcs: np.ndarray
    pc_max: float


def relative_permeability(
    network,
    result,
    pressures=None,
    *,
    axis: str | None = None,
    mu_w: float = 1e-3,
    mu_nw: float = 1.8e-5,
    max_points: int = MAX_POINTS,
    delta_p: float = 1.0,
    conductances=None,
    solver: str = "auto",
    tol: float = 1e-8,
    threads: int = 0,
) -> RelativePermeabilityResult:
    """kr_w and kr_nw of a network at points of a drainage, an imbibition or a cycle.

    Each phase alone is driven across the sample between the two walls of
    `axis` through the throats it fills (the wetting phase also along the
    corner films of the throats the non-wetting phase fills; see
    `tetrapore.flow.phase_conductance` and docs/model.md for which throat
    carries which phase), with the other phase held in place.

    Parameters
    ----------
    network : PoreNetwork
        The network displaced (m).
    result : DrainageResult, ImbibitionResult or CycleResult
        The displacement; its sigma (N/m) and theta set the corner films.
    pressures : (K,) array_like of float, optional
        Capillary pressures (Pa, >= 0) of the points, for a drainage or an
        imbibition. Default: the recorded points of the result (of every
        branch of a cycle), at most `max_points` of each branch, spread
        evenly in Sw (first and last kept).
    axis : {"x", "y", "z"}, optional
        Flow axis; default the displacement's axis.
    mu_w, mu_nw : float
        Viscosities of the wetting and non-wetting phases (Pa s) for the flow
        rates; kr does not depend on them. Default water and air at 20 C.
    max_points : int
        See `pressures`.
    delta_p : float
        Pressure drop (Pa) of the flow rates, > 0.
    conductances : Conductances, optional
        Single-phase conductances of the network (`throat_conductances`).
    solver : {"auto", "amg", "pyamg", "direct", "cg"}
        See `permeability`; "auto" (the default) chooses per system between
        SuperLU (tree-like systems: films, thin clusters) and multigrid (see
        `_Solver`).
    tol : float
        Mass balance of every pore relative to the phase's flow (above the
        round-off of its fluxes, which bounds it for small flows).
    threads : int
        Worker threads of the geometry and the multigrid (0: all cores).

    Returns
    -------
    RelativePermeabilityResult

    Raises
    ------
    TypeError
        When `network` is not a PoreNetwork or `result` not a displacement result.
    ValueError
        For a result of another network, bad pressures, an unknown axis or
        solver, non-positive viscosities.
    """
    t0 = time.perf_counter()
    check_network(network)
    branches = _branches(result, pressures, int(max_points))
    first = branches[0].result
    if first.n_pores != network.n_pores or first.n_throats != network.n_throats:
        raise ValueError(
            f"the result has {first.n_pores} pores and {first.n_throats} throats, the network "
            f"{network.n_pores} and {network.n_throats}: pass the network that was displaced"
        )
    if axis is None:
        axis = _AXES[first.axis] if first.axis is not None else "z"
    a = _axis(axis, network)
    mu_w = positive_number(mu_w, "mu_w (Pa s)")
    mu_nw = positive_number(mu_nw, "mu_nw (Pa s)")
    delta_p = positive_number(delta_p, "delta_p (Pa)")
    tol = _tol(tol)
    if solver not in ("auto", *SOLVERS):
        raise ValueError(
            f"solver={solver!r} is not known: use 'auto' or one of {', '.join(SOLVERS)}"
        )
    threads = check_threads(threads)
    if conductances is None:
        conductances = throat_conductances(network, threads=threads)
    geometry = FilmGeometry(network, first.sigma, first.theta, conductances, threads)
    inlet, outlet = network.touches(f"{axis}min"), network.touches(f"{axis}max")
    fixed = inlet | outlet
    tp = network.throat_pores
    t1 = time.perf_counter()

    def flow(g):
        return _phase_flow(tp, g, inlet, outlet, delta_p, solver, tol, threads)

    taking_part = first.state_at(branches[0].pcs[0]) != Phase.EXCLUDED
    single = np.where(taking_part[tp[:, 0]] & taking_part[tp[:, 1]], geometry.bulk, 0.0)
    q_ref, _ = flow(single)
    if not q_ref > 0:
        raise ValueError(
            f"no path of pores joins the {axis}min and {axis}max walls: the network has no "
            "permeability along this axis"
        )
    rows = []
    films = solves = 0.0
    for b, br in enumerate(branches):
        for pc in br.pcs:
            s0 = time.perf_counter()
            state = br.result.state_at(pc)
            # Below Pc = 0 (forced imbibition) the films fill the corners as at 0,
            # as far as the sections let them.
            g = phase_conductances(
                geometry, state, max(pc, 0.0), cut=br.result.cut_at(pc), pc_max=br.pc_max,
                fixed=fixed,
            )  # fmt: skip
            s1 = time.perf_counter()
            q_w, it_w = flow(g.wetting)
            q_nw, it_nw = flow(g.non_wetting)
            s2 = time.perf_counter()
            solves += s2 - s1
            films += s1 - s0
            sw = _saturation(br.result, state)
            rows.append((b, pc, sw, q_w, q_nw, it_w, it_nw, g.capped, s2 - s0))
    data = np.array(rows, dtype=float).reshape(-1, 9)
    box = np.asarray(network.box)
    span = box[1] - box[0]
    area = float(np.prod(np.delete(span, a)))
    return RelativePermeabilityResult(
        pc=_frozen(data[:, 1]),
        sw=_frozen(data[:, 2]),
        kr_w=_frozen(data[:, 3] / q_ref),
        kr_nw=_frozen(data[:, 4] / q_ref),
        branch=_frozen(data[:, 0].astype(np.int64)),
        directions=tuple(br.direction for br in branches),
        q_w=_frozen(data[:, 3] / mu_w),
        q_nw=_frozen(data[:, 4] / mu_nw),
        k=q_ref * float(span[a]) / (area * delta_p),
        axis=axis,
        mu_w=mu_w,
        mu_nw=mu_nw,
        delta_p=delta_p,
        iterations=_frozen(data[:, 5:7].astype(np.int64)),
        seconds=_frozen(data[:, 8]),
        capped=_frozen(data[:, 7].astype(np.int64)),
        timings={"geometry": t1 - t0, "films": films, "solves": solves},
    )


#: "auto": systems with fewer independent cycles than this per unknown go to SuperLU.
AUTO_DIRECT_CYCLES = 0.5
#: "auto": largest system that goes to SuperLU when multigrid does not converge.
AUTO_DIRECT_FALLBACK = 200_000


class _Solver:
    """The linear solver of one phase's systems along a curve.

    "auto" picks by the shape of each system: its independent cycles per
    unknown, (throats - unknowns) / unknowns, about 1 for the whole network.
    Below `AUTO_DIRECT_CYCLES` the graph is close to a tree (the wetting phase
    in films between trapped clusters, a thin percolating non-wetting
    cluster): its conductances spread over 15 to 20 orders, multigrid stalls,
    and SuperLU's factor fills little. Above, multigrid (the factor of a 3D
    graph fills a lot: 11 GiB at 5e5 unknowns); SuperLU takes over from a
    multigrid that does not converge only up to `AUTO_DIRECT_FALLBACK`
    unknowns. Measured in benchmarks/results/flow.md and docs/model.md.
    """

    def __init__(self, solver: str, threads: int):
        self.solver = solver
        self.threads = threads

    def wall_flow(self, tp, g, inlet, outlet, delta_p, tol, cycles: float, unknowns: int):
        def flow(solver):
            return wall_flow(
                tp, g, inlet, outlet, delta_p, solver, tol, roundoff=True, threads=self.threads
            )

        if self.solver != "auto":
            return flow(self.solver)
        if cycles < AUTO_DIRECT_CYCLES:
            return flow("direct")
        try:
            return flow("amg")
        except RuntimeError:
            if unknowns > AUTO_DIRECT_FALLBACK:
                raise
        return flow("direct")


def _phase_flow(tp, g, inlet, outlet, delta_p, solver, tol, threads=0):
    """(Q in m^3/s for unit viscosity, iterations) of one phase's conductances g.

    Only the connected parts of the phase that touch both walls carry flow;
    the rest (dead ends joined to one wall, clusters of neither) are dropped
    first, which also leaves no system to solve when no part spans.
    """
    import scipy.sparse
    import scipy.sparse.csgraph

    n = len(inlet)
    live = g > 0
    e = tp[live]
    graph = scipy.sparse.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, label = scipy.sparse.csgraph.connected_components(graph, directed=False)
    spans = np.zeros(label.max() + 1, bool)
    spans[np.intersect1d(label[inlet], label[outlet])] = True
    keep = live & spans[label[tp[:, 0]]]
    if not keep.any():
        return 0.0, 0
    g = np.where(keep, g, 0.0)
    touched = np.zeros(n, bool)
    touched[tp[keep].ravel()] = True
    unknowns = int(np.count_nonzero(touched & ~inlet & ~outlet))
    cycles = (np.count_nonzero(keep) - unknowns) / max(unknowns, 1)
    _, _, q_in, _, _, info = _Solver(solver, threads).wall_flow(
        tp, g, inlet, outlet, delta_p, tol, cycles, unknowns
    )
    return q_in, info.iterations


def _saturation(result, state) -> float:
    """Sw of a state: wetting void volume of the counted pores over theirs."""
    w = np.where(result.counted, result.pore_volume, 0.0)
    # Two sums in different orders: keep their round-off inside [0, 1].
    return min(1.0, float(w[np.isin(state, WETTING_PHASES)].sum() / w.sum()))


def _branches(result, pressures, max_points: int) -> list:
    from tetrapore.displacement import CycleResult, DrainageResult, ImbibitionResult

    if max_points < 2:
        raise ValueError(f"max_points must be at least 2, got {max_points}")
    if isinstance(result, CycleResult):
        if pressures is not None:
            raise ValueError(
                "pressures= applies to a drainage or an imbibition; for a cycle the points are "
                "those of its branches (or pass one branch's result with its pressures)"
            )
        out, pc_max = [], 0.0
        for br in result.branches:
            pc_max = max(pc_max, br.pc_start)
            pcs = np.array([br.result_pc(pc) for pc in _thin(br.pc, br.sw, max_points)])
            out.append(_Branch(br.direction, br.result, pcs, pc_max))
            pc_max = max(pc_max, br.pc_end)
        return out
    if not isinstance(result, (DrainageResult, ImbibitionResult)):
        raise TypeError(
            f"result must be a DrainageResult, ImbibitionResult or CycleResult, got "
            f"{type(result).__name__}"
        )
    if pressures is None:
        pcs = _thin(result.pc, result.sw, max_points)
    else:
        pcs = np.atleast_1d(np.asarray(pressures, dtype=float))
        if pcs.ndim != 1 or not len(pcs) or not (np.isfinite(pcs) & (pcs >= 0)).all():
            raise ValueError(
                "pressures must be a non-empty list of finite capillary pressures >= 0 (Pa), "
                f"got {pressures!r}"
            )
    return [_Branch(result.direction, result, pcs, float(result.pc_start))]


def _thin(pc, sw, n: int) -> np.ndarray:
    """At most n of the points (pc, sw), spread evenly along the path in Sw, ends kept."""
    pc, sw = np.asarray(pc, float), np.asarray(sw, float)
    if len(pc) <= n:
        return pc
    travel = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(sw)))])
    targets = np.linspace(0.0, travel[-1], n)
    idx = np.unique(np.concatenate([[0, len(pc) - 1], np.searchsorted(travel, targets)]))
    return pc[np.minimum(idx, len(pc) - 1)]
