"""The capillary cycle: drainage and imbibition branches between reversal pressures."""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

import numpy as np

from tetrapore._memory import freed_memory_kept
from tetrapore.displacement._drainage import drainage
from tetrapore.displacement._imbibition import imbibition
from tetrapore.displacement._kept_graph import drainage_graph_kept
from tetrapore.displacement.curves import curve_axes, write_curve_csv


@dataclass(frozen=True)
class _Snapshot:
    """A result seen at one pressure of its path: the start of the next branch."""

    state: np.ndarray
    trapped: object = None
    trapped_nw: object = None
    cut: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Branch:
    """One branch of a cycle: a displacement from one reversal to the next.

    Attributes
    ----------
    direction : {"drainage", "imbibition"}
    pc_start, pc_end : float
        Capillary pressures (Pa) at its start and at its reversal.
    pc, p_star, sw : (K,) float64 ndarray
        Its part of the curve, from the start to the reversal (the last point
        is the state at `pc_end`).
    result : DrainageResult or ImbibitionResult
        The whole displacement from the branch's start (beyond the reversal
        too); `result.state_at(pc)` for any pc of the branch.
    """

    direction: str
    pc_start: float
    pc_end: float
    pc: np.ndarray
    p_star: np.ndarray
    sw: np.ndarray
    result: object

    def result_pc(self, pc: float) -> float:
        """Where to read `result` for the branch's state at `pc` (Pa): clamped to the
        branch's ends, and for a drainage to >= 0 (its result starts at Pc = 0: below
        it nothing drains, the state is the branch's start)."""
        lo, hi = sorted((self.pc_start, self.pc_end))
        pc = min(max(float(pc), lo), hi)
        return max(pc, 0.0) if self.direction == "drainage" else pc

    def state_at(self, pc: float) -> np.ndarray:
        """(M,) `Phase` codes at `pc` (Pa) on this branch (clamped to its ends)."""
        return self.result.state_at(self.result_pc(pc))

    def to_vtk(self, path, network=None, *, binary: bool = True) -> dict:
        """Write the state at the branch's reversal as ParaView files (`tetrapore.results.vtk`)."""
        from tetrapore.results.vtk import write_vtk

        network = self.result.network if network is None else network
        arrays = self.result.pore_arrays(self.result_pc(self.pc_end))
        return write_vtk(path, network, arrays, binary=binary)


@dataclass(frozen=True, eq=False)
class CycleResult:
    """Result of `tetrapore.cycle`: the branches of a capillary cycle in order.

    Attributes
    ----------
    branches : list of Branch
        Primary drainage, then imbibition and drainage in turn.
    reversals : tuple of float
        The reversal pressures (Pa).
    residual_sw : float
        Wetting saturation at the end of the first (primary) drainage branch:
        trapped wetting phase and what the non-wetting phase never reached.
    residual_nw : float or None
        Non-wetting saturation at the end of the first imbibition branch
        (None without one): cut-off non-wetting phase left by imbibition.
    """

    branches: list = field(default_factory=list)
    reversals: tuple = ()
    residual_sw: float = float("nan")
    residual_nw: float | None = None

    def to_csv(self, path) -> None:
        """Write every branch's curve: columns branch, direction, pc_pa, p_star, sw."""
        index = [k for k, b in enumerate(self.branches) for _ in b.pc]
        write_curve_csv(
            path,
            {
                "branch": index,
                "direction": [self.branches[k].direction for k in index],
                "pc_pa": np.concatenate([b.pc for b in self.branches]),
                "p_star": np.concatenate([b.p_star for b in self.branches]),
                "sw": np.concatenate([b.sw for b in self.branches]),
            },
        )

    def plot(self, ax=None, dimensionless: bool = True):
        """The hysteresis loops, P* (or Pc) against Sw, one line a branch; returns the Axes."""
        ax = curve_axes(ax, dimensionless)
        colours = {"drainage": "C3", "imbibition": "C0"}
        for k, b in enumerate(self.branches):
            y = b.p_star if dimensionless else b.pc
            # Each jump of Sw happens at its point's Pc: up (or down) to it, then across.
            ax.step(b.sw, y, where="pre", color=colours[b.direction], label=f"{k}: {b.direction}")
        ax.legend(frameon=False)
        return ax

    def summary(self) -> str:
        lines = [f"capillary cycle: {len(self.branches)} branches"]
        for k, b in enumerate(self.branches):
            lines.append(
                f"  {k}: {b.direction} {b.pc_start:.6g} -> {b.pc_end:.6g} Pa, "
                f"Sw {b.sw[0]:.4g} -> {b.sw[-1]:.4g}"
            )
        lines.append(f"  residual Sw (primary drainage) = {self.residual_sw:.6g}")
        if self.residual_nw is not None:
            lines.append(f"  residual non-wetting saturation (imbibition) = {self.residual_nw:.6g}")
        return "\n".join(lines)


@freed_memory_kept()
def cycle(
    network,
    reversals,
    sigma: float = 0.0728,
    theta: float = 0.0,
    *,
    criterion: str = "rings",
    films: bool = True,
    snap_off: bool | str | None = None,
    window=None,
    sides: str | None = None,
    axis=None,
    inlet: str | None = None,
    boundary=None,
    steps: int | None = None,
    threads: int = 0,
) -> CycleResult:
    """A capillary cycle from full wetting saturation through the given reversals.

    Primary drainage from Pc = 0 up to ``reversals[0]``, then imbibition down
    to ``reversals[1]``, drainage up to ``reversals[2]`` and so on: main
    imbibition is a reversal at 0 (or below: forced imbibition), secondary
    drainage one back up, and any reversal in between starts a scanning
    loop. Each branch starts from the state the previous one reached at its
    reversal (cut-off clusters of both phases carried over with their
    trapping pressures); see `drainage` and `imbibition` for the physics.

    Parameters
    ----------
    network : PoreNetwork
    reversals : sequence of float
        Capillary pressures in Pa, alternately above and below the one
        before (the first > 0).
    sigma, theta
        Interfacial tension (N/m) and contact angle (radians).
    criterion, films, snap_off
        As in `imbibition`.
    window, sides, axis, inlet, boundary
        As in `drainage`.
    steps : int, optional
        Stepped mode: every branch in `steps` uniform pressure steps from
        its start to its reversal (steps + 1 equilibria). Nothing drains
        below Pc = 0, so a drainage branch from below 0 starts its steps at
        0. Default: continuous, every event.
    threads : int
        Threads of the engines' rankings (0, the default: all cores); the
        result is the same on any number.

    Returns
    -------
    CycleResult
    """
    rev = [float(v) for v in np.atleast_1d(np.asarray(reversals, dtype=np.float64))]
    if not rev or not all(np.isfinite(rev)):
        raise ValueError(
            f"reversals must be one or more finite pressures in Pa, got {reversals!r}"
        )
    if rev[0] <= 0:
        raise ValueError(
            f"the first reversal ends the primary drainage: it must be > 0 Pa, got {rev[0]!r}"
        )
    for k in range(1, len(rev)):
        up = k % 2 == 0  # even branches drain (Pc rises), odd ones imbibe
        if (rev[k] <= rev[k - 1]) if up else (rev[k] >= rev[k - 1]):
            raise ValueError(
                f"reversal {k} ({rev[k]!r} Pa) must be {'above' if up else 'below'} "
                f"reversal {k - 1} ({rev[k - 1]!r} Pa): branches alternate drainage and imbibition"
            )
    if steps is not None and (
        isinstance(steps, bool) or not isinstance(steps, numbers.Integral) or steps < 1
    ):
        raise ValueError(f"steps must be a positive integer (steps per branch), got {steps!r}")
    common = {
        "window": window,
        "sides": sides,
        "axis": axis,
        "inlet": inlet,
        "boundary": boundary,
        "threads": threads,
    }
    branches = []
    # Only a later drainage uses the primary drainage's graph: without one,
    # keeping it would hold its memory through the imbibition for nothing.
    with drainage_graph_kept(len(rev) > 2):
        start, pc0 = None, 0.0
        for k, pc1 in enumerate(rev):
            if k % 2 == 0:
                # Below Pc = 0 nothing drains (theta < 90 degrees): a drainage from
                # a forced imbibition starts at 0 (its steps too), and one that
                # stays below 0 is its start and its end.
                from_pc = max(pc0, 0.0)
                pressures = None
                if steps is not None and pc1 > 0:
                    pressures = np.linspace(from_pc, pc1, steps + 1)
                res = drainage(
                    network, sigma, theta, initial=start, pc_start=from_pc, pressures=pressures,
                    **common,
                )  # fmt: skip
                direction = "drainage"
            else:
                pressures = None if steps is None else np.linspace(pc0, pc1, steps + 1)
                res = imbibition(
                    network, start, sigma, theta, pc_start=pc0, criterion=criterion,
                    films=films, snap_off=snap_off, pressures=pressures, **common,
                )  # fmt: skip
                direction = "imbibition"
            branch = _branch(direction, res, pc0, pc1)
            branches.append(branch)
            start = _Snapshot(
                branch.state_at(pc1),
                getattr(res, "trapped", None),
                getattr(res, "trapped_nw", None),
                res.cut_at(branch.result_pc(pc1)),
            )
            pc0 = pc1
    imb = [b for b in branches if b.direction == "imbibition"]
    return CycleResult(
        branches=branches,
        reversals=tuple(rev),
        residual_sw=float(branches[0].sw[-1]),
        residual_nw=None if not imb else float(1.0 - imb[0].sw[-1]),
    )


def _branch(direction, res, pc0, pc1) -> Branch:
    """The part of a displacement's curve between its start and the reversal pc1."""
    pc, sw = np.asarray(res.pc), np.asarray(res.sw)
    keep = pc <= pc1 if direction == "drainage" else pc >= pc1
    # Nothing happens between the last point kept and the reversal: the state
    # there is the one at pc1 (the continuous curve starts at the branch's start;
    # a stepped one ends at pc1 already). A drainage from below 0 starts its
    # curve at 0: the branch starts at its reversal all the same, unchanged.
    pc_b, sw_b = pc[keep], sw[keep]
    if not len(pc_b) or pc_b[0] != pc0:
        pc_b, sw_b = np.insert(pc_b, 0, pc0), np.insert(sw_b, 0, sw[0])
    if pc_b[-1] != pc1:
        pc_b, sw_b = np.append(pc_b, pc1), np.append(sw_b, sw_b[-1])
    scale = res.mean_diameter / res.sigma
    return Branch(direction, float(pc0), float(pc1), pc_b, pc_b * scale, sw_b, res)
