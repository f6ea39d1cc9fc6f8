"""The result of an imbibition: the falling branch of the capillary cycle."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tetrapore.displacement.curves import curve_axes, write_curve_csv
from tetrapore.displacement.phases import WETTING_PHASES, Phase
from tetrapore.displacement.result import TrappedClusters


@dataclass(frozen=True, eq=False)
class ImbibitionResult:
    """Result of `tetrapore.imbibition`: Pc falls, the wetting phase comes back.

    Pressures are capillary pressures Pc = Pn - Pw in Pa; P* = Pc Dbar /
    sigma; volumes in m^3. Arrays are read-only.

    Attributes
    ----------
    pc, p_star, sw : (K,) float64 ndarray
        The Pc-Sw curve, Pc falling: the start, then one point after every
        event (continuous) or one a pressure (stepped).
    mode : {"continuous", "stepped"}
    filling_pc : (M,) float64 ndarray
        Pc in Pa at which each pore filled with the wetting phase; -inf if it
        never did (it was wetting at the start, is a reservoir or excluded
        pore, or its non-wetting phase was cut off).
    snap_pc : (T,) float64 ndarray
        Pc in Pa at which the non-wetting thread in each throat snapped off;
        -inf if it never did.
    state, initial_state : (M,) int8 ndarray
        `Phase` codes at the end (Pc = the last recorded) and at the start.
    initial_cut : (T,) bool ndarray
        Throats already snapped off at the start.
    trapped : TrappedClusters
        Wetting clusters cut off from the outlet at the start (without films
        only: films link every wetting pore), numbered by lowest pore id, with
        their trapping Pc (NaN when not known): each keeps its volume at
        Pw = Pn - Pc_trap until the advancing wetting phase meets it.
    rejoin_pc : (W,) float64 ndarray
        Pc in Pa at which each of those clusters joined the linked wetting
        phase; -inf if it never did.
    trapped_nw : TrappedClusters
        Non-wetting clusters cut off from the non-wetting reservoir: those
        already cut off at the start and those cut off on the way, with the
        Pc at which they were (NaN when not known). Each keeps its volume and
        sits at Pn = Pw + Pc_trap.
    residual_nw : float
        Non-wetting saturation (counted volume) at the end: 1 - Sw.
    counted, pore_volume
        As in `DrainageResult`.
    criterion : str
        The pore-filling criterion (`tetrapore.network.pore_filling`).
    films : bool
        Whether the wetting phase reached every pore along films.
    snap_off : {"rings", "section", "off"}
        The snap-off model (`tetrapore.network.snap_off`), or "off".
    pc_start, sigma, theta, mean_diameter, sides, window, axis, inlet,
    n_pores, n_throats, timings, network
        As in `DrainageResult`.
    """

    pc: np.ndarray
    p_star: np.ndarray
    sw: np.ndarray
    mode: str
    filling_pc: np.ndarray
    snap_pc: np.ndarray
    state: np.ndarray
    initial_state: np.ndarray
    initial_cut: np.ndarray
    trapped: TrappedClusters
    rejoin_pc: np.ndarray
    trapped_nw: TrappedClusters
    residual_nw: float
    counted: np.ndarray
    pore_volume: np.ndarray
    criterion: str
    films: bool
    snap_off: str
    pc_start: float
    sigma: float
    theta: float
    mean_diameter: float
    sides: str
    window: tuple | None
    axis: int | None
    inlet: str | None
    n_pores: int
    n_throats: int
    timings: dict = field(default_factory=dict)
    network: object = field(default=None, repr=False)

    #: The displacement lowers Pc: the wetting phase advances.
    direction = "imbibition"
    rising = False

    def state_at(self, pc: float) -> np.ndarray:
        """State of every pore in equilibrium at capillary pressure `pc` (Pa) on the way down.

        Above `pc_start` the start; below it, pores whose filling Pc is at or
        above `pc` are wetting, non-wetting clusters cut off at or above `pc`
        are trapped, and wetting clusters cut off at the start have rejoined
        if they did so at or above `pc`. Returns an (M,) int8 array of
        `Phase` codes.
        """
        if isinstance(pc, bool) or not isinstance(pc, (int, float, np.floating, np.integer)):
            raise TypeError(f"pc must be a real number in Pa, got {pc!r}")
        pc = float(pc)
        if math.isnan(pc):
            raise ValueError("pc must be a number (Pa), got nan")
        s = self.initial_state.copy()
        s[self.filling_pc >= pc] = Phase.WETTING
        cl = self.trapped_nw.pore_cluster
        idx = np.flatnonzero(cl >= 0)
        cut = self.trapped_nw.pc_trap[cl[idx]]
        s[idx[~(cut < pc)]] = Phase.TRAPPED_NON_WETTING  # cut off at or above pc (or before)
        wl = self.trapped.pore_cluster
        joined = np.flatnonzero(wl >= 0)
        s[joined[self.rejoin_pc[wl[joined]] >= pc]] = Phase.WETTING
        return s

    def cut_at(self, pc: float) -> np.ndarray:
        """(T,) bool: throats snapped off at capillary pressure `pc` (Pa) on the way down."""
        return self.initial_cut | (self.snap_pc >= float(pc))

    @property
    def cut(self) -> np.ndarray:
        """(T,) bool: throats snapped off at the end."""
        return self.initial_cut | np.isfinite(self.snap_pc)

    def default_pn(self) -> float:
        """The last recorded capillary pressure (Pa): the end of the branch."""
        return float(self.pc[-1]) if len(self.pc) else self.pc_start

    def phase_pressure(self, pc=None, state=None) -> np.ndarray:
        """(M,) pressure in Pa of the fluid in each pore at capillary pressure `pc`.

        Gauge pressures with the wetting reservoir at 0: wetting pores at 0,
        non-wetting pores linked to the inlet at Pc, a cut-off non-wetting
        cluster at its Pc_trap and a cut-off wetting one at Pc - Pc_trap (NaN
        if unknown), excluded pores NaN. `pc` defaults to the end of the
        branch.
        """
        pc = self.default_pn() if pc is None else float(pc)
        state = self.state_at(pc) if state is None else state
        p = np.full(state.shape, np.nan)
        p[np.isin(state, WETTING_PHASES)] = 0.0
        p[(state == Phase.NON_WETTING) | (state == Phase.NW_RESERVOIR)] = pc
        tw = np.flatnonzero(state == Phase.TRAPPED_WETTING)
        p[tw] = self.trapped.pw(pc)[self.trapped.pore_cluster[tw]]
        tn = np.flatnonzero(state == Phase.TRAPPED_NON_WETTING)
        p[tn] = self.trapped_nw.pc_trap[self.trapped_nw.pore_cluster[tn]]
        return p

    def pore_arrays(self, pc=None) -> dict:
        """Per-pore arrays at `pc` (Pa, default the end), as the ParaView file holds them:
        ``phase``, ``filling_pc`` (Pa, -inf never), ``cluster`` (cut-off
        wetting cluster, -1 none), ``nw_cluster`` (cut-off non-wetting
        cluster, -1 none), ``pressure`` (Pa), ``counted``."""
        pc = self.default_pn() if pc is None else float(pc)
        state = self.state_at(pc)
        cl = self.trapped_nw.pore_cluster
        return {
            "phase": state.astype(np.int32),
            "filling_pc": np.asarray(self.filling_pc, dtype=np.float64),
            "cluster": np.where(
                state == Phase.TRAPPED_WETTING, self.trapped.pore_cluster, -1
            ).astype(np.int64),
            "nw_cluster": np.where(state == Phase.TRAPPED_NON_WETTING, cl, -1).astype(np.int64),
            "pressure": self.phase_pressure(pc, state),
            "counted": np.asarray(self.counted).astype(np.int32),
        }

    def to_vtk(self, path, network=None, *, pc=None, binary=True) -> dict:
        """Write the spheres and the pores (`pore_arrays` at `pc`) as ParaView files."""
        from tetrapore.results.vtk import write_vtk

        network = self.network if network is None else network
        if network is None:
            raise ValueError("this result holds no network: pass the PoreNetwork it ran on")
        return write_vtk(path, network, self.pore_arrays(pc), binary=binary)

    def to_csv(self, path) -> None:
        """Write the curve as CSV with columns pc_pa, p_star, sw."""
        write_curve_csv(path, {"pc_pa": self.pc, "p_star": self.p_star, "sw": self.sw})

    def plot(self, ax=None, dimensionless: bool = True):
        """Plot Pc (or P*) against Sw; returns the Axes."""
        ax = curve_axes(ax, dimensionless)
        y = self.p_star if dimensionless else self.pc
        ax.plot(self.sw, y, marker=".", label=f"imbibition ({self.criterion})")
        return ax

    def summary(self) -> str:
        """A short human-readable account of the imbibition."""
        n_snap = int(np.isfinite(self.snap_pc).sum())
        inlet = "custom boundary" if self.axis is None else f"inlet {'xyz'[self.axis]}-{self.inlet}"
        return "\n".join(
            [
                f"imbibition ({self.mode}, {self.criterion} filling, films "
                f"{'on' if self.films else 'off'}, snap-off {self.snap_off}) "
                f"from Pc = {self.pc_start:.6g} Pa, "
                f"{self.sides} sides, {inlet}",
                f"  network: {self.n_pores} pores, {self.n_throats} throats, "
                f"{int(self.counted.sum())} counted",
                f"  filled pores: {int(np.isfinite(self.filling_pc).sum())}, "
                f"snapped throats: {n_snap}",
                f"  residual non-wetting saturation = {self.residual_nw:.6g}, "
                f"{len(self.trapped_nw)} cut-off non-wetting clusters",
                f"  curve: {self.pc.shape[0]} points, Sw {self.sw[0]:.4g} -> {self.sw[-1]:.4g}",
            ]
        )

    def __repr__(self) -> str:
        return (
            f"ImbibitionResult(mode={self.mode!r}, n_pores={self.n_pores}, "
            f"points={self.pc.shape[0]}, residual_nw={self.residual_nw:.6g}, "
            f"trapped_nw_clusters={len(self.trapped_nw)})"
        )
