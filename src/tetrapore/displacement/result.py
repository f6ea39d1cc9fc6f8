"""Typed results of a primary drainage: the curve, per-pore data, trapped clusters."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tetrapore.displacement.curves import curve_axes, write_curve_csv
from tetrapore.displacement.phases import PHASE_NAMES, WETTING_PHASES, Phase

# The state codes of `DrainageResult.state` (int8), as plain names.
WETTING = Phase.WETTING
INVADED = Phase.NON_WETTING  #: drained
TRAPPED = Phase.TRAPPED_WETTING
NW_RESERVOIR = Phase.NW_RESERVOIR
W_RESERVOIR = Phase.W_RESERVOIR
EXCLUDED = Phase.EXCLUDED
TRAPPED_NW = Phase.TRAPPED_NON_WETTING

STATE_NAMES = PHASE_NAMES


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class TrappedClusters:
    """Clusters of one phase cut off from that phase's reservoir.

    `DrainageResult.trapped` holds the wetting clusters, numbered in the
    order they were trapped: first those never linked to the wetting
    reservoir (``pc_trap`` 0 in a primary drainage, their earlier trapping
    Pc, or NaN if unknown, in a drainage from a given state), then by
    increasing Pc (clusters cut off by the same event in a deterministic
    order). `DrainageResult.trapped_nw` holds the non-wetting clusters still
    cut off at the end, numbered by their lowest pore id.

    Attributes
    ----------
    pore_cluster : (M,) int64 ndarray
        Cluster index of each pore, -1 for pores not trapped.
    pc_trap : (C,) float64 ndarray
        Capillary pressure in Pa at which each cluster was cut off (NaN when
        not known). The phases are incompressible, so the cluster's Pc stays
        at this value.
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
        Wetting clusters cut off from the wetting reservoir.
    trapped_nw : TrappedClusters
        Non-wetting clusters still cut off from the non-wetting reservoir at
        the end (there are none in a primary drainage); each keeps its
        volume, and its pressure Pw + Pc_trap.
    initial_state : (M,) int8 ndarray
        State of each pore at the start (`Phase` codes; the clusters already
        cut off found from the connectivity).
    initial_cut : (T,) bool ndarray
        Throats snapped off between two non-wetting pores at the start (by an
        imbibition): the non-wetting phase on their two sides is joined only
        once it enters them again.
    reentry_pc : (T,) float64 ndarray
        Pc in Pa at which the non-wetting phase enters each such throat again
        (at its entry pressure, once one of its pores holds the linked
        non-wetting phase); inf if it does not, or for other throats.
    pc_start : float
        Capillary pressure at the start, Pa.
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
        no other argument); None for a result built without one or loaded
        from a file.
    provenance : dict
        Where the result came from (JSON-friendly); `save` adds the
        tetrapore version and the packing's metadata.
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
    trapped_nw: TrappedClusters
    initial_state: np.ndarray
    initial_cut: np.ndarray
    reentry_pc: np.ndarray
    pc_start: float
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
    provenance: dict = field(default_factory=dict)

    #: The displacement raises Pc: the non-wetting phase advances.
    direction = "drainage"
    rising = True

    def cut_at(self, pc: float) -> np.ndarray:
        """(T,) bool: throats still snapped off at capillary pressure `pc` (Pa)."""
        return self.initial_cut & (self.reentry_pc > float(pc))

    @property
    def cut(self) -> np.ndarray:
        """(T,) bool: throats still snapped off at the end."""
        return self.initial_cut & np.isinf(self.reentry_pc)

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
        s = self.initial_state.copy()
        s[np.isfinite(self.invasion_pc) & (self.invasion_pc <= pc)] = INVADED
        cl = self.trapped.pore_cluster
        has = cl >= 0
        idx = np.flatnonzero(has)
        s[idx[self.trapped.pc_trap[cl[idx]] <= pc]] = TRAPPED
        return s

    def to_csv(self, path) -> None:
        """Write the curve as CSV with columns pc_pa, p_star, sw."""
        write_curve_csv(path, {"pc_pa": self.pc, "p_star": self.p_star, "sw": self.sw})

    def pore_table(self) -> dict:
        """The per-pore arrays by name, as every per-pore output writes them.

        ``pore_id``; ``state`` (codes of `STATE_NAMES`); ``invasion_pc`` (Pa,
        +inf for a pore that never drains); ``counted``; ``pore_volume``
        (m^3); ``cluster`` (trapped wetting cluster index, -1 for none);
        ``nw_cluster`` (cut-off non-wetting cluster, -1 for none);
        ``initial_state`` (codes at the start).
        """
        return {
            "pore_id": np.arange(self.n_pores, dtype=np.int64),
            "state": self.state,
            "invasion_pc": self.invasion_pc,
            "counted": self.counted,
            "pore_volume": self.pore_volume,
            "cluster": self.trapped.pore_cluster,
            "nw_cluster": self.trapped_nw.pore_cluster,
            "initial_state": self.initial_state,
        }

    def to_dataframe(self, *, pores: bool = False):
        """The curve (columns pc_pa, p_star, sw) as a pandas DataFrame, or with
        `pores` the per-pore table of `pore_table` (one row a pore)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError(
                "to_dataframe needs pandas: pip install pandas (or use to_csv)"
            ) from None
        if pores:
            return pd.DataFrame(self.pore_table())
        return pd.DataFrame({"pc_pa": self.pc, "p_star": self.p_star, "sw": self.sw})

    def save(self, path) -> Path:
        """Write everything but the network to one ``.npz`` file; returns its path.

        The curve, the per-pore arrays, the trapped clusters, the parameters
        and the provenance (tetrapore version, packing metadata), with a
        format version that `DrainageResult.load` checks. The file is written
        whole or not at all.
        """
        from tetrapore import __version__
        from tetrapore._files import atomic_path

        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        provenance = {"tetrapore_version": __version__, **self.provenance}
        packing = getattr(self.network, "packing", None)
        if packing is not None and "packing" not in provenance:
            provenance["packing"] = dict(packing.metadata)
        meta = {
            "format": _FORMAT,
            "version": _VERSION,
            "mode": self.mode,
            "sides": self.sides,
            "inlet": self.inlet,
            "axis": None if self.axis is None else int(self.axis),
            "window": None if self.window is None else [float(v) for v in self.window],
            "n_pores": int(self.n_pores),
            "n_throats": int(self.n_throats),
            "timings": {k: float(v) for k, v in self.timings.items()},
            "provenance": provenance,
            "phase_codes": {str(k): v for k, v in STATE_NAMES.items()},
        }
        t, tn = self.trapped, self.trapped_nw
        arrays = {
            "pc": self.pc,
            "p_star": self.p_star,
            "sw": self.sw,
            "invasion_pc": self.invasion_pc,
            "state": self.state,
            "counted": self.counted,
            "pore_volume": self.pore_volume,
            "pore_cluster": t.pore_cluster,
            "cluster_pc_trap": t.pc_trap,
            "cluster_volume": t.volume,
            "cluster_counted_volume": t.counted_volume,
            "cluster_n_pores": t.n_pores,
            "initial_state": self.initial_state,
            "initial_cut": self.initial_cut,
            "reentry_pc": self.reentry_pc,
            "nw_pore_cluster": tn.pore_cluster,
            "nw_cluster_pc_trap": tn.pc_trap,
            "nw_cluster_volume": tn.volume,
            "nw_cluster_counted_volume": tn.counted_volume,
            "nw_cluster_n_pores": tn.n_pores,
            "scalars": np.array(
                [
                    self.breakthrough_pc,
                    self.residual_sw,
                    self.sigma,
                    self.theta,
                    self.mean_diameter,
                    self.pc_start,
                ]
            ),
        }
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as f:
                np.savez_compressed(f, meta=np.array(json.dumps(meta)), **arrays)
        return path

    @classmethod
    def load(cls, path) -> DrainageResult:
        """Read a result written by `DrainageResult.save`, checking everything.

        Raises
        ------
        ValueError
            Not such a file, another format version, or any array missing,
            of the wrong dtype or length, or out of range (the message names
            the file and the array). The loaded result has no network: pass
            one (`PoreNetwork.load`) to `to_vtk` and the slice plots.
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"drainage result {path} does not exist")
        try:
            with open(path, "rb") as f:
                z = np.load(f, allow_pickle=False)
                if not isinstance(z, np.lib.npyio.NpzFile):
                    raise ValueError("a single array, not an .npz archive")
                with z:
                    data = {k: z[k] for k in z.files}
        except Exception as exc:
            # Only bytes are parsed here, so any failure (zipfile's BadZipFile or
            # NotImplementedError, zlib's error, numpy's header SyntaxError...) means
            # a damaged or foreign file, never a fault of the caller.
            raise ValueError(
                f"{path} is not a readable DrainageResult file (.npz): {exc}"
            ) from None
        return _from_arrays(data, path)

    def plot(self, ax=None, dimensionless: bool = True):
        """Plot Pc (or P* when `dimensionless`) against Sw; returns the Axes."""
        ax = curve_axes(ax, dimensionless)
        y = self.p_star if dimensionless else self.pc
        ax.plot(self.sw, y, marker=".", label=f"{self.mode}, {self.sides} sides")
        return ax

    def _network_or(self, network):
        network = self.network if network is None else network
        if network is None:
            raise ValueError("this result holds no network: pass the PoreNetwork it was drained on")
        return network

    def default_pn(self) -> float:
        """The last recorded capillary pressure (Pa): the end of the path."""
        return float(self.pc[-1]) if len(self.pc) else 0.0

    def _pn(self, pn) -> float:
        pn = self.default_pn() if pn is None else float(pn)
        if not np.isfinite(pn) or pn < 0:
            raise ValueError(f"pn must be a finite pressure >= 0 Pa, got {pn!r}")
        return pn

    def phase_pressure(self, pn=None, state=None) -> np.ndarray:
        """(M,) pressure in Pa of the fluid filling each pore at Pn (gauge: W reservoir 0).

        Non-wetting pores (drained and non-wetting reservoir) are at Pn;
        wetting pores linked to the wetting reservoir (and the reservoir) at
        0; a trapped wetting cluster at its own Pw = Pn - Pc_trap; a cut-off
        non-wetting cluster at its Pc_trap (NaN if unknown); excluded pores NaN
        (they take no part in the displacement). `pn` defaults to the last
        recorded Pc; `state`, the state at `pn`, is computed when not given.
        """
        pn = self._pn(pn)
        state = self.state_at(pn) if state is None else state
        p = np.full(state.shape, np.nan)
        p[(state == INVADED) | (state == NW_RESERVOIR)] = pn
        p[(state == WETTING) | (state == W_RESERVOIR)] = 0.0
        tr = np.flatnonzero(state == TRAPPED)
        p[tr] = self.trapped.pw(pn)[self.trapped.pore_cluster[tr]]
        # A cut-off non-wetting cluster sits at Pc_trap above the linked
        # wetting phase (0), whatever Pn is.
        tn = np.flatnonzero(state == TRAPPED_NW)
        p[tn] = self.trapped_nw.pc_trap[self.trapped_nw.pore_cluster[tn]]
        return p

    def pore_arrays(self, pn=None) -> dict:
        """Per-pore arrays at Pn, in pore order, as the ParaView file holds them.

        Returns
        -------
        dict of (M,) arrays
            ``phase`` (state code at Pn, see `tetrapore.displacement.Phase`);
            ``invasion_pc`` (Pa, +inf for a pore that never drains);
            ``is_invaded`` (1 when drained at Pn); ``cluster`` (trapped-cluster
            id at Pn, -1 if none); ``pw`` (Pa: the pressure of the fluid
            filling the pore, see `phase_pressure`); ``counted`` (1 when the
            pore counts in Sw). `pn` (Pa) defaults to the last recorded Pc.
        """
        pn = self._pn(pn)
        state = self.state_at(pn)
        return {
            "phase": state.astype(np.int32),
            "invasion_pc": np.asarray(self.invasion_pc, dtype=np.float64),
            "is_invaded": (state == INVADED).astype(np.int32),
            "cluster": np.where(state == TRAPPED, self.trapped.pore_cluster, -1).astype(np.int64),
            "pw": self.phase_pressure(pn, state),
            "counted": np.asarray(self.counted).astype(np.int32),
        }

    def to_vtk(self, path, network=None, *, pn=None, binary=True) -> dict:
        """Write the spheres and the pores as ParaView files (see `tetrapore.results.vtk`).

        Writes ``<path>_spheres.vtu``, ``<path>_pores.vtu`` and ``<path>.vtm``
        and returns their paths; `pn` (Pa) is the non-wetting pressure of
        the phase and pressure arrays (`pore_arrays`), default the last
        recorded Pc.
        """
        from tetrapore.results.vtk import write_vtk

        network = self._network_or(network)
        return write_vtk(path, network, self.pore_arrays(pn), binary=binary)

    def plot_phase_slices(self, pcs, network=None, **kwargs):
        """Figure 6: phases on a slice at capillary pressures `pcs` (Pa).

        Keywords go to `tetrapore.results.figures.plot_phase_slices`; returns the Figure.
        """
        from tetrapore.results.figures import plot_phase_slices

        pcs = np.atleast_1d(np.asarray(pcs, dtype=np.float64))
        if pcs.ndim != 1 or pcs.size == 0 or not (np.isfinite(pcs).all() and (pcs >= 0).all()):
            raise ValueError(
                f"pcs must be one or more finite capillary pressures >= 0 Pa, got {pcs}"
            )
        states = [self.state_at(float(pc)) for pc in pcs]
        weight = np.where(self.counted, self.pore_volume, 0.0)
        titles = []
        for pc, state in zip(pcs, states, strict=True):
            pstar = pc * self.mean_diameter / self.sigma
            sw = weight[np.isin(state, WETTING_PHASES)].sum() / weight.sum()
            titles.append(f"$P_c$ = {pc:.4g} Pa\n$P^*$ = {pstar:.3g}, $S_w$ = {sw:.2f}")
        return plot_phase_slices(self._network_or(network), states, titles, **kwargs)

    def plot_pressure_slice(self, network=None, *, pn=None, **kwargs):
        """Figure 7: phase pressure (Pa) on a slice at Pn (default the end of the path).

        Keywords go to `tetrapore.results.figures.plot_pressure_slice`; returns the Axes.
        """
        from tetrapore.results.figures import plot_pressure_slice

        pn = self._pn(pn)
        title = f"$P_n$ = {pn:.4g} Pa, {len(self.trapped)} trapped clusters"
        return plot_pressure_slice(
            self._network_or(network), self.phase_pressure(pn), pn, title=title, **kwargs
        )

    def summary(self) -> str:
        """A short human-readable account of the drainage."""
        n_counted = int(self.counted.sum())
        win = "none" if self.window is None else " ".join(f"{v:.6g}" for v in self.window)
        bt = self.breakthrough_pc
        primary = not np.isin(self.initial_state, (INVADED, TRAPPED_NW)).any()
        inlet = "custom boundary" if self.axis is None else f"inlet {'xyz'[self.axis]}-{self.inlet}"
        lines = [
            f"{'primary' if primary else 'secondary'} drainage ({self.mode}) from "
            f"Pc = {self.pc_start:.6g} Pa, {self.sides} sides, {inlet}",
            f"  network: {self.n_pores} pores, {self.n_throats} throats, "
            f"{n_counted} counted (window: {win} m)",
            f"  sigma = {self.sigma:.6g} N/m, theta = {math.degrees(self.theta):.6g} deg, "
            f"Dbar = {self.mean_diameter:.6g} m",
            f"  breakthrough: Pc = {bt:.6g} Pa (P* = {self.breakthrough_p_star:.6g})",
            f"  residual Sw = {self.residual_sw:.6g}, {len(self.trapped)} trapped wetting "
            f"clusters, {len(self.trapped_nw)} cut-off non-wetting clusters",
            f"  curve: {self.pc.shape[0]} points",
        ]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"DrainageResult(mode={self.mode!r}, n_pores={self.n_pores}, "
            f"points={self.pc.shape[0]}, breakthrough_pc={self.breakthrough_pc:.6g}, "
            f"residual_sw={self.residual_sw:.6g}, trapped_clusters={len(self.trapped)})"
        )


_FORMAT = "tetrapore.DrainageResult"
_VERSION = 2  # 2: initial state, cut-off non-wetting clusters, snapped-off throats, pc_start
_FLOAT, _INT, _BOOL, _CODE = "f", "i", "b", "state"

# Array name -> (kind, length key): "M" per pore, "T" per throat, "K" per curve
# point, "C" per wetting cluster, "N" per non-wetting cluster.
_ARRAYS = {
    "pc": (_FLOAT, "K"),
    "p_star": (_FLOAT, "K"),
    "sw": (_FLOAT, "K"),
    "invasion_pc": (_FLOAT, "M"),
    "state": (_CODE, "M"),
    "counted": (_BOOL, "M"),
    "pore_volume": (_FLOAT, "M"),
    "pore_cluster": (_INT, "M"),
    "cluster_pc_trap": (_FLOAT, "C"),
    "cluster_volume": (_FLOAT, "C"),
    "cluster_counted_volume": (_FLOAT, "C"),
    "cluster_n_pores": (_INT, "C"),
    "initial_state": (_CODE, "M"),
    "initial_cut": (_BOOL, "T"),
    "reentry_pc": (_FLOAT, "T"),
    "nw_pore_cluster": (_INT, "M"),
    "nw_cluster_pc_trap": (_FLOAT, "N"),
    "nw_cluster_volume": (_FLOAT, "N"),
    "nw_cluster_counted_volume": (_FLOAT, "N"),
    "nw_cluster_n_pores": (_INT, "N"),
}


def _from_arrays(data: dict, path) -> DrainageResult:
    """Check the arrays of a saved result and build it; errors name `path`."""

    def bad(what):
        return ValueError(f"{path}: {what}; the file is damaged or not a DrainageResult")

    meta = _read_meta(data, path, bad)
    missing = sorted((set(_ARRAYS) | {"scalars"}) - set(data))
    if missing:
        raise bad(f"arrays {', '.join(missing)} are missing")
    lengths = {
        "M": meta["n_pores"],
        "T": meta["n_throats"],
        "K": len(data["pc"]),
        "C": len(data["cluster_pc_trap"]),
        "N": len(data["nw_cluster_pc_trap"]),
    }
    out = {}
    for name, (kind, length) in _ARRAYS.items():
        a = data[name]
        if a.ndim != 1 or len(a) != lengths[length]:
            raise bad(f"array {name} has shape {a.shape}, expected ({lengths[length]},)")
        if kind == _FLOAT and a.dtype != np.float64:
            raise bad(f"array {name} has dtype {a.dtype}, expected float64")
        if kind == _INT and a.dtype != np.int64:
            raise bad(f"array {name} has dtype {a.dtype}, expected int64")
        if kind == _BOOL and a.dtype != np.bool_:
            raise bad(f"array {name} has dtype {a.dtype}, expected bool")
        if kind == _CODE and (
            a.dtype != np.int8 or a.min(initial=0) < 0 or a.max(initial=0) >= len(STATE_NAMES)
        ):
            raise bad(f"array {name} must hold int8 codes 0..{len(STATE_NAMES) - 1}")
        out[name] = _frozen(a)
    for name, key in (("pore_cluster", "C"), ("nw_pore_cluster", "N")):
        n, cl = lengths[key], out[name]
        if cl.min(initial=0) < -1 or cl.max(initial=-1) >= n:
            raise bad(f"{name} has ids outside [-1, {n})")
    cl = out["pore_cluster"]
    if np.isnan(out["invasion_pc"]).any() or (out["invasion_pc"] < 0).any():
        raise bad("invasion_pc has NaN or negative values")
    sw = out["sw"]
    if len(sw) == 0 or not (np.isfinite(sw).all() and sw.min() >= 0 and sw.max() <= 1):
        raise bad("the curve's sw is empty or outside [0, 1]")
    scalars = data["scalars"]
    if scalars.shape != (6,) or scalars.dtype != np.float64:
        raise bad(f"array scalars has shape {scalars.shape}, expected (6,) float64")
    breakthrough, residual, sigma, theta, dbar, pc_start = (float(v) for v in scalars)
    if not (
        sigma > 0 and dbar > 0 and 0 <= residual <= 1 and breakthrough >= 0 and pc_start >= 0
    ):
        raise bad("sigma, mean diameter, residual Sw, breakthrough or pc_start out of range")
    trapped = TrappedClusters(
        pore_cluster=cl,
        pc_trap=out["cluster_pc_trap"],
        volume=out["cluster_volume"],
        counted_volume=out["cluster_counted_volume"],
        n_pores=out["cluster_n_pores"],
    )
    trapped_nw = TrappedClusters(
        pore_cluster=out["nw_pore_cluster"],
        pc_trap=out["nw_cluster_pc_trap"],
        volume=out["nw_cluster_volume"],
        counted_volume=out["nw_cluster_counted_volume"],
        n_pores=out["nw_cluster_n_pores"],
    )
    window = meta["window"]
    return DrainageResult(
        pc=out["pc"],
        p_star=out["p_star"],
        sw=sw,
        mode=meta["mode"],
        breakthrough_pc=breakthrough,
        residual_sw=residual,
        invasion_pc=out["invasion_pc"],
        state=out["state"],
        counted=out["counted"],
        pore_volume=out["pore_volume"],
        trapped=trapped,
        trapped_nw=trapped_nw,
        initial_state=out["initial_state"],
        initial_cut=out["initial_cut"],
        reentry_pc=out["reentry_pc"],
        pc_start=pc_start,
        sigma=sigma,
        theta=theta,
        mean_diameter=dbar,
        sides=meta["sides"],
        window=None if window is None else tuple(float(v) for v in window),
        axis=meta["axis"],
        inlet=meta["inlet"],
        n_pores=meta["n_pores"],
        n_throats=meta["n_throats"],
        timings=dict(meta["timings"]),
        provenance=dict(meta["provenance"]),
    )


def _read_meta(data: dict, path, bad) -> dict:
    if "meta" not in data or data["meta"].shape != () or data["meta"].dtype.kind != "U":
        raise bad("no meta record")
    try:
        meta = json.loads(str(data["meta"]))
    except json.JSONDecodeError as exc:
        raise bad(f"the meta record is not valid JSON ({exc})") from None
    if not isinstance(meta, dict) or meta.get("format") != _FORMAT:
        raise bad(f"the meta record does not name the format {_FORMAT!r}")
    if meta.get("version") != _VERSION:
        raise ValueError(
            f"{path}: DrainageResult format version {meta.get('version')!r}; this tetrapore "
            f"reads version {_VERSION}: load it with the tetrapore that wrote it"
        )
    checks = {
        "mode": lambda v: v in ("continuous", "stepped"),
        "sides": lambda v: v in ("open", "closed", "custom"),
        "inlet": lambda v: v in ("high", "low", None),
        "axis": lambda v: v is None or (v in (0, 1, 2) and not isinstance(v, bool)),
        "n_pores": lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0,
        "n_throats": lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0,
        "window": lambda v: (
            v is None
            or (
                isinstance(v, list)
                and len(v) == 6
                and all(isinstance(x, (int, float)) and math.isfinite(x) for x in v)
            )
        ),
        "timings": lambda v: isinstance(v, dict),
        "provenance": lambda v: isinstance(v, dict),
    }
    for key, ok in checks.items():
        if key not in meta or not ok(meta[key]):
            raise bad(f"meta entry {key!r} is missing or invalid: {meta.get(key)!r}")
    return meta
