"""Capillary loads of displacement results: at one Pc, and along the path (chi(Sw), a_nw(Sw))."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from tetrapore.displacement.curves import write_curve_csv
from tetrapore.displacement.phases import Phase
from tetrapore.mechanics.forces import INTERFACES, CapillaryForces, capillary_loads


def _network_of(network, result):
    from tetrapore.displacement import DrainageResult, ImbibitionResult

    if not isinstance(result, (DrainageResult, ImbibitionResult)):
        raise TypeError(
            "result must be a tetrapore DrainageResult or ImbibitionResult, got "
            f"{type(result).__name__}"
        )
    network = result.network if network is None else network
    if network is None:
        raise ValueError("this result holds no network: pass the PoreNetwork it was computed on")
    if network.n_pores != result.n_pores:
        raise ValueError(
            f"the network has {network.n_pores} pores but the result {result.n_pores}: pass the "
            "network the result was computed on"
        )
    return network


def _pore_pressures(result, pc: float, state: np.ndarray) -> np.ndarray:
    """The result's phase pressures at pc, with a value for the pores it leaves NaN:
    excluded pores hold the wetting phase they started with, at the wetting
    reservoir's pressure 0; a cut-off cluster of unknown trapping Pc is taken
    at the current Pc (trapped at this very moment)."""
    p = np.array(result.phase_pressure(pc, state), dtype=np.float64)
    unknown = np.isnan(p)
    p[unknown & (state == Phase.TRAPPED_NON_WETTING)] = pc
    p[unknown & (state != Phase.TRAPPED_NON_WETTING)] = 0.0
    return p


def capillary_forces(network, result, pc=None, *, threads: int = 0) -> CapillaryForces:
    """Capillary forces on the grains and walls in a displacement result's state at `pc`.

    Parameters
    ----------
    network : PoreNetwork or None
        The network of the result (None: the one it holds).
    result : DrainageResult or ImbibitionResult
        The displacement; its `state_at(pc)` and `phase_pressure` give the
        phases and the pore pressures (trapped clusters at their own), with
        the wetting reservoir at 0 Pa and the non-wetting one at Pc.
    pc : float, optional
        Capillary pressure (Pa) on the result's path; default its end.
    threads : int
        Worker threads (0: all cores).

    Returns
    -------
    CapillaryForces
        With `trapped_area` (per trapped wetting cluster of `result.trapped`)
        and `trapped_nw_area` (per cluster of `result.trapped_nw`), m^2.
    """
    network = _network_of(network, result)
    pc = result.default_pn() if pc is None else float(pc)
    if not np.isfinite(pc) or pc < 0:
        raise ValueError(f"pc must be a finite capillary pressure >= 0 Pa, got {pc!r}")
    state = result.state_at(pc)
    loads = capillary_loads(
        network,
        state,
        _pore_pressures(result, pc, state),
        pn=pc,
        pw=0.0,
        sigma=result.sigma,
        theta=result.theta,
        counted=result.counted,
        threads=threads,
    )
    return dataclasses.replace(
        loads,
        trapped_area=_cluster_area(
            result.trapped, loads.meniscus_w_pore, state, Phase.TRAPPED_WETTING, loads
        ),
        trapped_nw_area=_cluster_area(
            result.trapped_nw, loads.meniscus_nw_pore, state, Phase.TRAPPED_NON_WETTING, loads
        ),
    )


def _cluster_area(clusters, pores, state, code, loads) -> np.ndarray:
    """(C,) meniscus area bounding each cluster (m^2): menisci whose pore on the
    cluster's side belongs to it in this state."""
    mine = state[pores] == code
    ids = clusters.pore_cluster[pores[mine]]
    area = np.bincount(ids, weights=loads.meniscus_area[mine], minlength=len(clusters))
    area.setflags(write=False)
    return area


@dataclass(frozen=True, eq=False)
class CapillaryPath:
    """Chi, stress and a_nw along a displacement path (one row a capillary pressure).

    Attributes
    ----------
    pc, sw : (K,) ndarray
        Capillary pressure (Pa) and wetting saturation of the counted pores.
    chi, effective_pressure : (K,) ndarray
        Bishop's parameter and the grains' effective pore pressure (Pa) of
        `CapillaryForces` (chi NaN at pc = 0).
    stress : (K, 3, 3) ndarray
        Capillary stress of the grains over the box (Pa, tension positive).
    a_nw : dict of (K,) ndarray
        Specific interfacial area by kind and ``total`` (1/m, per volume of
        the counted pores' regions).
    direction : {"drainage", "imbibition"}
    """

    pc: np.ndarray
    sw: np.ndarray
    chi: np.ndarray
    effective_pressure: np.ndarray
    stress: np.ndarray
    a_nw: dict
    direction: str

    def to_csv(self, path) -> None:
        """Write pc_pa, sw, chi, effective_pressure_pa, mean_stress_pa and a_nw_<kind>_per_m."""
        columns = {
            "pc_pa": self.pc,
            "sw": self.sw,
            "chi": self.chi,
            "effective_pressure_pa": self.effective_pressure,
            "mean_stress_pa": np.trace(self.stress, axis1=1, axis2=2) / 3.0,
        }
        columns.update({f"a_nw_{k}_per_m": v for k, v in self.a_nw.items()})
        write_curve_csv(path, columns)


def capillary_path(network, result, pcs=None, *, threads: int = 0) -> CapillaryPath:
    """`capillary_forces` at every capillary pressure of a path.

    Parameters
    ----------
    network : PoreNetwork or None
        The network of the result (None: the one it holds).
    result : DrainageResult or ImbibitionResult
        The displacement.
    pcs : sequence of float, optional
        Capillary pressures (Pa); default the result's recorded curve `pc`.
    threads : int
        Worker threads (0: all cores).

    Returns
    -------
    CapillaryPath
    """
    network = _network_of(network, result)
    pcs = np.asarray(result.pc if pcs is None else pcs, dtype=np.float64).ravel()
    rows = [capillary_forces(network, result, float(pc), threads=threads) for pc in pcs]
    return CapillaryPath(
        pc=pcs,
        sw=np.array([f.sw for f in rows]),
        chi=np.array([f.chi for f in rows]),
        effective_pressure=np.array([f.effective_pressure for f in rows]),
        stress=np.array([f.stress for f in rows]).reshape(-1, 3, 3),
        a_nw={k: np.array([f.a_nw[k] for f in rows]) for k in (*INTERFACES, "total")},
        direction=result.direction,
    )
