"""Typed results of a primary drainage: the curve, per-pore data, trapped clusters."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field

import numpy as np

#: State codes of `DrainageResult.state` and `DrainageResult.state_at` (int8).
WETTING = 0  #: wetting phase, linked to the wetting reservoir
INVADED = 1  #: non-wetting phase (drained)
TRAPPED = 2  #: wetting phase cut off from the wetting reservoir: never drains
NW_RESERVOIR = 3  #: pore of the non-wetting reservoir (inlet wall): fixed, not counted
W_RESERVOIR = 4  #: pore of the wetting reservoir (outlet wall): fixed, not counted
EXCLUDED = 5  #: side pore with closed sides: takes no part, not counted

STATE_NAMES = {
    WETTING: "wetting",
    INVADED: "invaded",
    TRAPPED: "trapped",
    NW_RESERVOIR: "nw_reservoir",
    W_RESERVOIR: "w_reservoir",
    EXCLUDED: "excluded",
}


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class TrappedClusters:
    """Clusters of wetting phase cut off from the wetting reservoir.

    Clusters are numbered in the order they were trapped: first those never
    linked to the wetting reservoir (``pc_trap`` 0), then by increasing Pc
    (clusters cut off by the same invasion in a deterministic order).

    Attributes
    ----------
    pore_cluster : (M,) int64 ndarray
        Cluster index of each pore, -1 for pores not trapped.
    pc_trap : (C,) float64 ndarray
        Capillary pressure in Pa at which each cluster was cut off. The
        wetting phase is incompressible, so the cluster's Pc stays at this value.
    volume : (C,) float64 ndarray
        Void volume of each cluster in m^3 (all its pores).
    counted_volume : (C,) float64 ndarray
        Part of `volume` counted in Sw (inside the measurement window), m^3.
    n_pores : (C,) int64 ndarray
        Number of pores in each cluster.
    """

    pore_cluster: np.ndarray
    pc_trap: np.ndarray
    volume: np.ndarray
    counted_volume: np.ndarray
    n_pores: np.ndarray

    def __len__(self) -> int:
        return int(self.pc_trap.shape[0])

    def pores(self, i: int) -> np.ndarray:
        """Pore ids of cluster `i`, ascending.

        The first call builds an index of all clusters (O(M log M)); each call
        then costs O(size of the cluster).
        """
        n = len(self)
        if not -n <= int(i) < n:
            raise IndexError(f"cluster index {i} out of range: there are {n} trapped clusters")
        i = int(i) % n
        index = self.__dict__.get("_index")
        if index is None:
            # Pores grouped by cluster by a stable sort, so ascending within each.
            cl = self.pore_cluster
            members = np.flatnonzero(cl >= 0)
            members = members[np.argsort(cl[members], kind="stable")]
            start = np.zeros(n + 1, dtype=np.int64)
            np.cumsum(np.bincount(cl[members], minlength=n), out=start[1:])
            index = (members, start)
            object.__setattr__(self, "_index", index)
        members, start = index
        return members[start[i] : start[i + 1]].copy()

    def pw(self, pn: float) -> np.ndarray:
        """Wetting pressure of each cluster, Pw = Pn - Pc_trap, in Pa.

        Parameters
        ----------
        pn : float
            Non-wetting phase pressure in Pa, on the same gauge as the
            wetting reservoir pressure (Pn = Pw_reservoir + Pc).
        """
        return float(pn) - self.pc_trap


@dataclass(frozen=True, eq=False)
class DrainageResult:
    """Result of `tetrapore.drainage`: a primary drainage with trapping.

    All pressures are capillary pressures Pc = Pn - Pw in Pa; P* = Pc Dbar /
    sigma is dimensionless; volumes in m^3. Arrays are read-only.

    Attributes
    ----------
    pc, p_star, sw : (K,) float64 ndarray
        The Pc-Sw curve: every recorded equilibrium. In continuous mode one
        point for Pc = 0 and one after every Haines jump (a jump is the set
        of invasions at one equilibrium Pc); in stepped mode one a pressure.
    mode : {"continuous", "stepped"}
    breakthrough_pc : float
        First Pc (Pa) at which the non-wetting phase enters a pore of the
        wetting reservoir: the minimum over throats (u, w), w a
        wetting-reservoir pore and u non-wetting, of max(Pc at which u became
        non-wetting, entry pressure of the throat). 0 when a pore touches both
        the inlet and the outlet walls; +inf if it never happens.
    residual_sw : float
        Sw at the end of the drainage (Pc -> inf): trapped wetting phase plus
        wetting pores the non-wetting phase can never reach.
    invasion_pc : (M,) float64 ndarray
        Pc in Pa at which each pore drains; +inf if it never does (reservoir,
        excluded, trapped or unreachable pores).
    state : (M,) int8 ndarray
        Final state of each pore (Pc -> inf), codes WETTING, INVADED,
        TRAPPED, NW_RESERVOIR, W_RESERVOIR, EXCLUDED of this module.
    counted : (M,) bool ndarray
        Pores whose void volume counts in Sw.
    pore_volume : (M,) float64 ndarray
        Void volume of each pore, m^3.
    trapped : TrappedClusters
    sigma : float
        Interfacial tension, N/m.
    theta : float
        Contact angle through the wetting phase, radians.
    mean_diameter : float
        Dbar of P*, m.
    sides, window, axis, inlet
        The boundary conditions used (window in m, or None).
    n_pores, n_throats : int
    timings : dict
        Wall times in seconds of the stages.
    network : PoreNetwork or None
        The network drained (kept so that `to_vtk` and the slice plots need
        no other argument); None for a result built without one.
    """

    pc: np.ndarray
    p_star: np.ndarray
    sw: np.ndarray
    mode: str
    breakthrough_pc: float
    residual_sw: float
    invasion_pc: np.ndarray
    state: np.ndarray
    counted: np.ndarray
    pore_volume: np.ndarray
    trapped: TrappedClusters
    sigma: float
    theta: float
    mean_diameter: float
    sides: str
    window: tuple | None
    axis: int
    inlet: str
    n_pores: int
    n_throats: int
    timings: dict = field(default_factory=dict)
    network: object = field(default=None, repr=False)

    @property
    def breakthrough_p_star(self) -> float:
        """Dimensionless breakthrough pressure, Pc Dbar / sigma."""
        return self.breakthrough_pc * self.mean_diameter / self.sigma

    def state_at(self, pc: float) -> np.ndarray:
        """State of every pore in equilibrium at capillary pressure `pc` (Pa).

        Equal to the state a stepped drainage reaches at `pc` with any steps
        below it that do not skip an invasion threshold (the continuous
        limit). Returns an (M,) int8 array of the module's state codes.
        """
        if isinstance(pc, bool) or not isinstance(pc, (int, float, np.floating, np.integer)):
            raise TypeError(f"pc must be a real number in Pa, got {pc!r}")
        pc = float(pc)
        if math.isnan(pc) or pc < 0:
            raise ValueError(f"pc must be >= 0 Pa (or inf), got {pc!r}")
        s = self.state.copy()
        interior = (s == WETTING) | (s == INVADED) | (s == TRAPPED)
        s[interior] = WETTING
        s[np.isfinite(self.invasion_pc) & (self.invasion_pc <= pc)] = INVADED
        cl = self.trapped.pore_cluster
        has = cl >= 0
        idx = np.flatnonzero(has)
        s[idx[self.trapped.pc_trap[cl[idx]] <= pc]] = TRAPPED
        return s

    def to_csv(self, path) -> None:
        """Write the curve as CSV with columns pc_pa, p_star, sw."""
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["pc_pa", "p_star", "sw"])
            for row in zip(self.pc, self.p_star, self.sw, strict=True):
                w.writerow([repr(float(v)) for v in row])

    def to_dataframe(self):
        """The curve as a pandas DataFrame (columns pc_pa, p_star, sw)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError(
                "to_dataframe needs pandas: pip install pandas (or use to_csv)"
            ) from None
        return pd.DataFrame({"pc_pa": self.pc, "p_star": self.p_star, "sw": self.sw})

    def plot(self, ax=None, dimensionless: bool = True):
        """Plot Pc (or P* when `dimensionless`) against Sw; returns the Axes."""
        try:
            import matplotlib.pyplot as plt
        except ImportError:
            raise ImportError("plot needs matplotlib: pip install matplotlib") from None
        if ax is None:
            _, ax = plt.subplots()
        y = self.p_star if dimensionless else self.pc
        ax.plot(self.sw, y, marker=".", label=f"{self.mode}, {self.sides} sides")
        ax.set_xlabel("wetting saturation $S_w$")
        ax.set_ylabel(r"$P^* = P_c \bar{D} / \sigma$" if dimensionless else "$P_c$ (Pa)")
        ax.set_xlim(0.0, 1.0)
        return ax

    def _network_or(self, network):
        network = self.network if network is None else network
        if network is None:
            raise ValueError("this result holds no network: pass the PoreNetwork it was drained on")
        return network

    def to_vtk(self, path, network=None, *, pn=None, binary=True) -> dict:
        """Write the spheres and the pores as ParaView files (see `tetrapore.results.vtk`).

        Writes ``<path>_spheres.vtu``, ``<path>_pores.vtu`` and ``<path>.vtm``
        and returns their paths; `pn` (Pa) is the non-wetting pressure of
        the phase and pressure arrays, default the last recorded Pc.
        """
        from tetrapore.results.vtk import write_vtk

        return write_vtk(path, self._network_or(network), self, pn=pn, binary=binary)

    def plot_phase_slices(self, pcs, network=None, **kwargs):
        """Figure 6: phases on a vertical slice at capillary pressures `pcs` (Pa).

        See `tetrapore.results.figures.plot_phase_slices`; returns the Figure.
        """
        from tetrapore.results.figures import plot_phase_slices

        return plot_phase_slices(self._network_or(network), self, pcs, **kwargs)

    def plot_pressure_slice(self, network=None, **kwargs):
        """Figure 7: phase pressure (Pa) on a vertical slice at the end of drainage.

        See `tetrapore.results.figures.plot_pressure_slice`; returns the Axes.
        """
        from tetrapore.results.figures import plot_pressure_slice

        return plot_pressure_slice(self._network_or(network), self, **kwargs)

    def summary(self) -> str:
        """A short human-readable account of the drainage."""
        n_counted = int(self.counted.sum())
        win = "none" if self.window is None else " ".join(f"{v:.6g}" for v in self.window)
        bt = self.breakthrough_pc
        lines = [
            f"primary drainage ({self.mode}), {self.sides} sides, "
            f"inlet {'xyz'[self.axis]}-{self.inlet}",
            f"  network: {self.n_pores} pores, {self.n_throats} throats, "
            f"{n_counted} counted (window: {win} m)",
            f"  sigma = {self.sigma:.6g} N/m, theta = {math.degrees(self.theta):.6g} deg, "
            f"Dbar = {self.mean_diameter:.6g} m",
            f"  breakthrough: Pc = {bt:.6g} Pa (P* = {self.breakthrough_p_star:.6g})",
            f"  residual Sw = {self.residual_sw:.6g}, {len(self.trapped)} trapped clusters",
            f"  curve: {self.pc.shape[0]} points",
        ]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"DrainageResult(mode={self.mode!r}, n_pores={self.n_pores}, "
            f"points={self.pc.shape[0]}, breakthrough_pc={self.breakthrough_pc:.6g}, "
            f"residual_sw={self.residual_sw:.6g}, trapped_clusters={len(self.trapped)})"
        )
