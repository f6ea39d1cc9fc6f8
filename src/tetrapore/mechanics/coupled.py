"""Drainage coupled with the DEM (issue 11 part 3): the packing deforms under its capillary loads.

A staggered quasi-static loop over increasing capillary pressures Pc_k:

1. drain the network of the current grain positions from the state carried
   over from the previous step, starting at Pc_{k-1} (every threshold the
   moved grains brought below it is passed at once) up to Pc_k;
2. the capillary loads of that state (`capillary_loads`: pore pressures,
   menisci, pendular rings) on the grains and walls;
3. relax the packing with those loads as external forces until static
   (`_core.dem_relax`: the generator's contact law and its unbalanced force
   criterion; walls fixed, or the high walls servo-controlled to a confining
   stress);
4. rebuild the network of the moved grains and carry the phase state over by
   position (`tetrapore.mechanics._carry`).

Before the loop the packing is relaxed once without loads (the reference
state: the tangential springs of a read packing are not known, and the
stiffness or the walls may differ from the generator's); strains are measured
from it. A relaxation that finds the packing static under its loads makes no
step at all, so grains too stiff to move leave the network bit-identical and
the loop gives the uncoupled drainage exactly.
Units: m, Pa, N, N/m. See docs/model.md, "Drainage coupled with the DEM".
"""

from __future__ import annotations

import itertools
import math
import numbers
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tetrapore import _core
from tetrapore._validation import as_float_array, check_threads, contact_angle, positive_number
from tetrapore.displacement.curves import write_curve_csv
from tetrapore.displacement.phases import NON_WETTING_PHASES, Phase
from tetrapore.displacement.result import TrappedClusters, _frozen
from tetrapore.mechanics._carry import carry_source
from tetrapore.mechanics.forces import WALL_ORDER, capillary_loads
from tetrapore.mechanics.path import _pore_pressures

#: The generator's contact modulus (Pa): `DemParams::young`.
GENERATOR_STIFFNESS = 1e8
#: The generator's static criterion: unbalanced force ratio below this.
UNBALANCED_TOL = 1e-3
#: Outward sign of each wall's normal, rows `WALL_ORDER`.
_OUTWARD = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0])


@dataclass(frozen=True, eq=False)
class CoupledDrainageResult:
    """The steps of `coupled_drainage`: one row a capillary pressure.

    Step k drains at ``pc[k]`` in the geometry left by step k - 1 (step 0:
    the reference), then relaxes the packing under the loads of that state;
    ``centres[k]`` and ``box[k]`` are the relaxed geometry. Pressures and
    stresses in Pa (stresses tension positive, wall stresses compression
    positive), forces in N, lengths in m. Arrays are read-only.

    Attributes
    ----------
    pc, sw : (K,) ndarray
        Capillary pressure (Pa) and wetting saturation of the counted pores
        of the drained state (on the network it drained in).
    chi, effective_pressure : (K,) ndarray
        Bishop's chi and the grains' effective pore pressure (Pa) of the
        step's loads (`CapillaryForces`; chi NaN at Pc = 0).
    stress : (K, 3, 3) ndarray
        Capillary (Love-Weber) stress of the grains over the box (Pa).
    wall_stress : (K, 6) ndarray
        The grains' contact force on each wall over its area after the
        relaxation (Pa, compression positive; rows `WALL_ORDER`).
    wall_fluid_stress : (K, 6) ndarray
        The fluids' outward normal load on each wall over its area (Pa).
    centres : (K, N, 3) ndarray
        Sphere centres after each step's relaxation (m).
    box : (K, 2, 3) ndarray
        The box after each step (m); it moves only with servo walls.
    reference_centres, reference_box : ndarray
        The packing relaxed without loads, before step 0 (m).
    radii : (N,) ndarray
        Sphere radii (m).
    sphere_force : (K, N, 3) ndarray
        The capillary load on each sphere at each step (N).
    states : tuple of (M_k,) int8 ndarray
        The drained phase state of each step (`tetrapore.Phase` codes), on
        the network of the geometry it drained in, its spheres numbered in
        `sphere_order` (`network_at`).
    sphere_order : (N,) int64 ndarray
        The order the loop ran the spheres in (sorted by z, y, x, radius):
        its sphere i is the caller's sphere ``sphere_order[i]``.
    porosity, unbalanced : (K,) ndarray
        Box porosity and unbalanced force ratio after each relaxation.
    dem_steps : (K,) int64 ndarray
        DEM steps of each relaxation (0: static under its loads already).
    trapped_volume : (K,) ndarray
        Void volume of the trapped wetting pores of each drained state (m^3).
    settings : dict
        The options of the run (stiffness, friction, walls, fluids, boundary).
    interrupted : bool
        True when Ctrl-C stopped the loop: the steps here are the finished ones.
    timings : dict
        Seconds spent per stage.
    """

    pc: np.ndarray
    sw: np.ndarray
    chi: np.ndarray
    effective_pressure: np.ndarray
    stress: np.ndarray
    wall_stress: np.ndarray
    wall_fluid_stress: np.ndarray
    centres: np.ndarray
    box: np.ndarray
    reference_centres: np.ndarray
    reference_box: np.ndarray
    radii: np.ndarray
    sphere_force: np.ndarray
    states: tuple
    porosity: np.ndarray
    unbalanced: np.ndarray
    dem_steps: np.ndarray
    trapped_volume: np.ndarray
    sphere_order: np.ndarray
    settings: dict
    interrupted: bool = False
    timings: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.pc.shape[0])

    @property
    def box_strain(self) -> np.ndarray:
        """(K,) volumetric strain of the box, V / V_reference - 1 (0 with fixed walls)."""
        v = np.prod(self.box[:, 1] - self.box[:, 0], axis=1)
        v0 = np.prod(self.reference_box[1] - self.reference_box[0])
        return v / v0 - 1.0

    @property
    def fit_strain(self) -> np.ndarray:
        """(K,) volumetric strain of the grains: the trace of the displacement gradient
        fitted by least squares to all sphere displacements from the reference
        (negative: compaction). Defined with fixed walls too."""
        x0 = self.reference_centres - self.reference_centres.mean(axis=0)
        gram = x0.T @ x0
        out = np.empty(len(self))
        for k in range(len(self)):
            u = self.centres[k] - self.reference_centres
            out[k] = np.trace(np.linalg.solve(gram, x0.T @ (u - u.mean(axis=0))))
        return out

    @property
    def volumetric_strain(self) -> np.ndarray:
        """(K,) the box strain with servo walls, the fitted grain strain with fixed walls."""
        return self.box_strain if self.settings["walls"] == "servo" else self.fit_strain

    def packing_at(self, k: int):
        """The relaxed packing after step `k` (`Packing`, m); k = -1 the last."""
        from tetrapore.packing import Packing

        k = self._index(k)
        return Packing(self.centres[k], self.radii, self.box[k])

    @property
    def reference(self):
        """The packing relaxed without loads, before step 0 (`Packing`)."""
        from tetrapore.packing import Packing

        return Packing(self.reference_centres, self.radii, self.reference_box)

    def drained_geometry(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Centres (N, 3) and box (2, 3) in which step `k` drained (m): the relaxed
        geometry of step k - 1, the reference for step 0."""
        k = self._index(k)
        if k == 0:
            return self.reference_centres, self.reference_box
        return self.centres[k - 1], self.box[k - 1]

    def network_at(self, k: int):
        """The pore network step `k` drained in (`PoreNetwork`), spheres in
        `sphere_order`: the pores of ``states[k]``."""
        from tetrapore.network import PoreNetwork
        from tetrapore.packing import Packing

        centres, box = self.drained_geometry(k)
        o = self.sphere_order
        return PoreNetwork.from_packing(
            Packing(centres[o], self.radii[o], box), theta=self.settings["theta"], progress=False
        )

    def _index(self, k) -> int:
        n = len(self)
        if isinstance(k, bool) or not isinstance(k, numbers.Integral) or not -n <= k < n:
            raise IndexError(f"step {k!r} out of range: the result has {n} steps")
        return int(k) % n

    def curves(self) -> dict:
        """The per-step columns of `to_csv`, by name."""
        s = self.stress
        cols = {
            "pc_pa": self.pc,
            "sw": self.sw,
            "volumetric_strain_box": self.box_strain,
            "volumetric_strain_fit": self.fit_strain,
            "mean_capillary_stress_pa": np.trace(s, axis1=1, axis2=2) / 3.0,
        }
        for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)):
            cols[f"capillary_stress_{'xyz'[i]}{'xyz'[j]}_pa"] = s[:, i, j]
        cols["chi"] = self.chi
        cols["effective_pressure_pa"] = self.effective_pressure
        for w, name in enumerate(WALL_ORDER):
            cols[f"wall_stress_{name}_pa"] = self.wall_stress[:, w]
        cols["porosity"] = self.porosity
        cols["unbalanced"] = self.unbalanced
        cols["dem_steps"] = self.dem_steps
        cols["trapped_volume_m3"] = self.trapped_volume
        return cols

    def to_csv(self, path) -> None:
        """Write `curves` as CSV (one row a step; units in the column names)."""
        write_curve_csv(path, {k: [_plain(v) for v in c] for k, c in self.curves().items()})

    def summary_dict(self) -> dict:
        """Headline numbers and settings (JSON-ready)."""
        strain = self.volumetric_strain
        return {
            "steps": len(self),
            "interrupted": self.interrupted,
            "pc_max_pa": float(self.pc[-1]) if len(self) else None,
            "sw_end": float(self.sw[-1]) if len(self) else None,
            "volumetric_strain_end": float(strain[-1]) if len(self) else None,
            "volumetric_strain_measure": "box" if self.settings["walls"] == "servo" else "fit",
            "dem_steps_total": int(self.dem_steps.sum()),
            "max_unbalanced": float(self.unbalanced.max()) if len(self) else None,
            "settings": self.settings,
            "timings": self.timings,
        }

    def summary(self) -> str:
        """A few lines: settings, the end of the curve, strains, the cost."""
        st = self.settings
        walls = (
            "fixed walls"
            if st["walls"] == "fixed"
            else f"servo walls at net stress {st['confining_stress']:.6g} Pa"
        )
        lines = [
            f"coupled drainage: {len(self)} steps{' (interrupted)' if self.interrupted else ''}, "
            f"{len(self.radii)} spheres, E = {st['stiffness']:.4g} Pa, friction "
            f"{st['friction']:.3g}, {walls}",
        ]
        if len(self):
            lines += [
                f"  Pc {self.pc[0]:.6g} -> {self.pc[-1]:.6g} Pa, Sw {self.sw[0]:.4f} -> "
                f"{self.sw[-1]:.4f}",
                f"  volumetric strain at the end: box {self.box_strain[-1]:.4e}, fit "
                f"{self.fit_strain[-1]:.4e}; mean capillary stress "
                f"{np.trace(self.stress[-1]) / 3:.5g} Pa, chi {self.chi[-1]:.4f}",
                f"  DEM: {int(self.dem_steps.sum())} steps in all, "
                f"{int((self.dem_steps > 0).sum())} relaxations moved the grains, largest "
                f"unbalanced force ratio {self.unbalanced.max():.2e}",
            ]
        if self.timings:
            lines.append(
                "  time: " + ", ".join(f"{k} {v:.2f} s" for k, v in self.timings.items())
            )
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"<CoupledDrainageResult steps={len(self)} spheres={len(self.radii)}>"

    def to_vtk(self, directory, *, binary: bool = True) -> Path:
        """Write the steps as a ParaView series; returns the path of the ``.pvd``.

        ``DIR/step_KKKK_spheres.vtu``, ``_pores.vtu`` and ``.vtm`` per step
        (`tetrapore.results.vtk.write_vtk`), in the geometry the step drained
        in (`network_at`, spheres in `sphere_order`): the pores with their
        ``phase``, the spheres with ``sphere_id`` (the caller's index),
        ``capillary_force`` (N), ``force_magnitude`` (N), ``displacement``
        (the move of the step's relaxation, m) and ``total_displacement``
        (from the reference to the drained geometry, m); and
        ``DIR/coupled.pvd`` with Pc (Pa) as the time of each step.
        """
        from tetrapore.results.vtk import write_vtk

        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        entries, net, geometry = [], None, None
        o = self.sphere_order
        for k in range(len(self)):
            centres, box = self.drained_geometry(k)
            if net is None or not _same_geometry(geometry, (centres, box)):
                net = self.network_at(k)
                geometry = (centres, box)
            force = self.sphere_force[k][o]
            paths = write_vtk(
                directory / f"step_{k:04d}",
                net,
                {"phase": self.states[k]},
                sphere_data={
                    "sphere_id": o.astype(np.float64),
                    "capillary_force": force,
                    "force_magnitude": np.linalg.norm(force, axis=1),
                    "displacement": (self.centres[k] - centres)[o],
                    "total_displacement": (centres - self.reference_centres)[o],
                },
                binary=binary,
            )
            entries.append((float(self.pc[k]), Path(paths["multiblock"]).name))
        pvd = directory / "coupled.pvd"
        rows = "\n".join(
            f'    <DataSet timestep="{pc!r}" group="" part="0" file="{name}"/>'
            for pc, name in entries
        )
        pvd.write_text(
            '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
            f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n"
        )
        return pvd


def _plain(v):
    """A CSV cell: Python float or int."""
    return int(v) if isinstance(v, (np.integer, int)) else float(v)


def _same_geometry(a, b) -> bool:
    return a is not None and np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def coupled_drainage(
    packing,
    pc_steps=100,
    *,
    stiffness: float = GENERATOR_STIFFNESS,
    friction: float | None = None,
    confining_stress: float | None = None,
    sigma: float = 0.0728,
    theta: float = 0.0,
    sides: str | None = None,
    window=None,
    axis=None,
    inlet: str | None = None,
    unbalanced_tol: float = UNBALANCED_TOL,
    max_dem_steps: int = 1_000_000,
    threads: int = 0,
    progress: bool = True,
) -> CoupledDrainageResult:
    """Primary drainage of a packing that deforms under its capillary loads.

    Parameters
    ----------
    packing : Packing
        The spheres and box (m); relaxed once without loads first (the reference).
    pc_steps : int, (K,) array_like of float, or "events"
        The capillary pressures (Pa, >= 0, strictly increasing; Pc = 0 is
        not added), or a number K of uniform steps: K + 1 pressures from 0
        to the last invasion of the uncoupled drainage of the reference
        packing (as ``drainage(steps=K)``), or ``"events"``: from Pc = 0,
        one Haines jump a step (the next threshold on the current front;
        an invasion that the moved grains bring below the current Pc is a
        step at that same Pc) until nothing drains any more.
    stiffness : float
        Contact modulus E of the DEM (Pa): normal stiffness 2 E ri rj / (ri + rj)
        (N/m), 2 E r against a wall; default the generator's 1e8.
    friction : float, optional
        Interparticle friction; default the packing's generator's
        (``metadata["dem"]["friction"]``), else 0.5.
    confining_stress : float, optional
        None: the six walls are fixed. A value (Pa, > 0): the high walls
        (xmax, ymax, zmax) are servo-controlled to this net stress over the
        non-wetting pressure (sigma - Pn, as in unsaturated soil mechanics):
        the grains' contacts plus the fluids' load on each such wall balance
        (confining_stress + Pc) times its area; the low walls stay.
    sigma : float
        Interfacial tension (N/m).
    theta : float
        Contact angle through the wetting phase (radians, [0, pi/2)).
    sides, window, axis, inlet
        Boundary conditions and measurement window (m) as for
        `tetrapore.drainage`.
    unbalanced_tol : float
        Static when the unbalanced force ratio (loads included) is below
        this, in (0, 1); default the generator's 1e-3.
    max_dem_steps : int
        Most DEM steps of one relaxation; a relaxation not static by then
        raises RuntimeError.
    threads : int
        Worker threads (0: all cores); the results do not depend on it.
    progress : bool
        Show the progress over the steps (tqdm if installed, else lines on stderr).

    Returns
    -------
    CoupledDrainageResult
        Ctrl-C drops the step in progress and ends the loop: the result
        then holds the finished steps (``interrupted`` True).

    Raises
    ------
    ValueError
        Bad options.
    RuntimeError
        A relaxation not static within `max_dem_steps`.

    Notes
    -----
    Each step costs a network build (O(N log N)), a drainage, the loads and
    a relaxation (O(N) a DEM step); memory O(K N) for the recorded steps.
    """
    from tetrapore.displacement import drainage
    from tetrapore.packing import Packing

    if not isinstance(packing, Packing):
        raise TypeError(f"packing must be a tetrapore.Packing, got {type(packing).__name__}")
    if any(packing.periodic):
        raise ValueError(
            "coupled_drainage is not available for periodic packings yet (the relaxation "
            "under the capillary loads has walls on every axis); use a packing with walls"
        )
    opts = _settings(
        packing, stiffness, friction, confining_stress, sigma, theta, unbalanced_tol,
        max_dem_steps, threads,
    )
    steps_given = _check_pc_steps(pc_steps)
    drain_kw = {
        "sigma": opts["sigma"],
        "theta": opts["theta"],
        "sides": sides,
        "window": window,
        "axis": axis,
        "inlet": inlet,
    }
    opts.update(sides=sides, window=None if window is None else list(window), axis=axis,
                inlet=inlet)
    # The loop runs on the spheres sorted by position, so that the DEM's sums
    # (and with them its chaotic trajectories) do not depend on their numbering.
    order = np.lexsort((packing.radii, *packing.centres.T))
    radii = packing.radii[order]
    relaxer = _Relaxer(radii, opts)
    timings = {"relax_s": 0.0, "network_s": 0.0, "drainage_s": 0.0, "loads_s": 0.0}
    t = time.perf_counter()
    centres, box = relaxer.relax(packing.centres[order], packing.box, np.zeros((packing.n, 3)),
                                 np.zeros(6), 0.0)[:2]
    ref_centres, ref_box = centres, box
    timings["relax_s"] += time.perf_counter() - t
    net = _network(centres, radii, box, opts["theta"], timings)
    events = isinstance(steps_given, str)
    if events:
        pcs = None
    elif isinstance(steps_given, int):  # the uncoupled drainage's own uniform steps
        pcs = np.array(drainage(net, **drain_kw, steps=steps_given).pc)
    else:
        pcs = steps_given

    rows, carried, pc = [], None, 0.0
    bar = _Bar(progress, None if events else len(pcs))
    interrupted = False
    try:
        for k in itertools.count():
            t = time.perf_counter()
            step = _drain_step(drainage, net, drain_kw, carried, pc, k, pcs)
            timings["drainage_s"] += time.perf_counter() - t
            if step is None:
                break
            result, pc = step
            state = result.state_at(pc)
            row = _load_and_relax(net, result, state, pc, centres, box, relaxer, opts, timings)
            if not _same_geometry((centres, box), (row["centres"], row["box"])):
                centres, box = row["centres"], row["box"]
                new_net = _network(centres, radii, box, opts["theta"], timings)
                carried = _carry(net, new_net, result, state)
                net = new_net
            else:
                carried = _carry(net, net, result, state)
            rows.append(row)
            bar.update(row)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    back = np.argsort(order)
    return _result(rows, ref_centres, ref_box, radii, back, opts, interrupted, timings)


def _load_and_relax(net, result, state, pc, centres, box, relaxer, opts, timings) -> dict:
    """The loads of the drained `state` at `pc` (Pa) and the relaxation under them:
    the step's record (the relaxed geometry under ``centres`` and ``box``)."""
    t = time.perf_counter()
    loads = capillary_loads(
        net, state, _pore_pressures(result, pc, state), pn=pc, pw=0.0, sigma=opts["sigma"],
        theta=opts["theta"], counted=result.counted, threads=opts["threads"],
    )
    timings["loads_s"] += time.perf_counter() - t
    wall_load = _OUTWARD * loads.wall_force[np.arange(6), np.arange(6) // 2]
    t = time.perf_counter()
    new_centres, new_box, out = relaxer.relax(centres, box, loads.sphere_force, wall_load, pc)
    timings["relax_s"] += time.perf_counter() - t
    return {
        "pc": pc,
        "sw": loads.sw,
        "chi": loads.chi,
        "effective_pressure": loads.effective_pressure,
        "stress": np.array(loads.stress),
        "wall_stress": np.asarray(out["wall_force"]) / _wall_areas(new_box),
        "wall_fluid_stress": wall_load / _wall_areas(box),
        "centres": new_centres,
        "box": new_box,
        "sphere_force": np.array(loads.sphere_force),
        "state": _frozen(np.asarray(state, dtype=np.int8)),
        "porosity": float(out["porosity"]),
        "unbalanced": float(out["unbalanced"]),
        "dem_steps": int(out["steps"]),
        "trapped_volume": float(net.pore_void_volume[state == Phase.TRAPPED_WETTING].sum()),
    }


def _drain_step(drainage, net, drain_kw, carried, pc_prev, k, pcs):
    """Step k's drainage from the carried state at `pc_prev` (Pa) and its Pc: the
    next of `pcs`, or with `pcs` None the next Haines jump (its Pc may equal
    pc_prev: an invasion the moved grains caused). None when there is no more."""
    if k == 0:
        pc = 0.0 if pcs is None else float(pcs[0])
        return drainage(net, **drain_kw, pressures=[pc]), pc
    if pcs is not None:
        if k == len(pcs):
            return None
        pc = float(pcs[k])
        return drainage(net, **drain_kw, pressures=[pc], initial=carried, pc_start=pc_prev), pc
    result = drainage(net, **drain_kw, initial=carried, pc_start=pc_prev)
    new = np.isfinite(result.invasion_pc) & ~np.isin(result.initial_state, NON_WETTING_PHASES)
    return (result, float(result.invasion_pc[new].min())) if new.any() else None


def _check_pc_steps(pc_steps):
    """An int K >= 1, "events", or the pressures (Pa) as a float array."""
    if isinstance(pc_steps, str) and pc_steps == "events":
        return pc_steps
    if isinstance(pc_steps, numbers.Integral) and not isinstance(pc_steps, bool):
        if pc_steps < 1:
            raise ValueError(f"pc_steps must be a number of steps >= 1, got {pc_steps!r}")
        return int(pc_steps)
    if isinstance(pc_steps, (bool, str)) or pc_steps is None:
        raise ValueError(
            "pc_steps must be a number of steps, capillary pressures in Pa or \"events\", got "
            f"{pc_steps!r}"
        )
    p = as_float_array(pc_steps, "pc_steps (Pa)", ndim=1)
    if p.size == 0:
        raise ValueError("pc_steps is empty: give at least one capillary pressure in Pa")
    if (p < 0).any() or (np.diff(p) <= 0).any():
        raise ValueError(
            "pc_steps must be capillary pressures >= 0 Pa in strictly increasing order "
            f"(a drainage raises Pc), got {p[:8].tolist()}"
        )
    return p


def _settings(packing, stiffness, friction, confining_stress, sigma, theta, unbalanced_tol,
              max_dem_steps, threads) -> dict:
    if friction is None:
        friction = (packing.metadata or {}).get("dem", {}).get("friction", 0.5)
    tol = positive_number(unbalanced_tol, "unbalanced_tol")
    if tol >= 1:
        raise ValueError(f"unbalanced_tol must be in (0, 1), got {unbalanced_tol!r}")
    if (
        isinstance(max_dem_steps, bool)
        or not isinstance(max_dem_steps, numbers.Integral)
        or max_dem_steps < 1
    ):
        raise ValueError(f"max_dem_steps must be a positive integer, got {max_dem_steps!r}")
    servo = confining_stress is not None
    stiffness = positive_number(stiffness, "stiffness (Pa)")
    if servo:
        _check_servo_resolution(packing, stiffness,
                                positive_number(confining_stress, "confining_stress (Pa)"))
    return {
        "stiffness": stiffness,
        "friction": positive_number(friction, "friction", allow_zero=True),
        "walls": "servo" if servo else "fixed",
        "confining_stress": (
            positive_number(confining_stress, "confining_stress (Pa)") if servo else None
        ),
        "sigma": positive_number(sigma, "sigma (N/m)"),
        "theta": contact_angle(theta),
        "unbalanced_tol": tol,
        "max_dem_steps": int(max_dem_steps),
        "threads": check_threads(threads),
    }


def _check_servo_resolution(packing, stiffness, stress) -> None:
    """Servo walls balance the stress by the overlaps of their contacts, about
    pi sigma r / (2 E) for a wall tiled by grains of radius r: overlaps within
    1e-12 of the box are lost in the round-off of the wall positions."""
    r = float(np.mean(packing.radii))
    overlap = math.pi * stress * r / (2.0 * stiffness)
    size = float(np.max(packing.box[1] - packing.box[0]))
    if overlap < 1e-12 * size:
        raise ValueError(
            f"servo walls at {stress:g} Pa on grains of stiffness {stiffness:g} Pa would hold "
            f"the walls by overlaps of about {overlap:.1e} m, lost in the round-off of wall "
            f"positions in a {size:.3g} m box: lower the stiffness, raise the confining "
            "stress, or fix the walls (confining_stress=None)"
        )


class _Relaxer:
    """`_core.dem_relax` with the run's options, carrying the tangential springs."""

    def __init__(self, radii, opts):
        self.radii = np.ascontiguousarray(radii, dtype=np.float64)
        self.servo = opts["walls"] == "servo"
        self.stress = opts["confining_stress"] or 0.0
        self.max_steps = opts["max_dem_steps"]
        self.options = {
            "young": opts["stiffness"],
            "relax_friction": opts["friction"],
            "unbalanced_tol": opts["unbalanced_tol"],
            "max_steps": opts["max_dem_steps"],
            "threads": opts["threads"],
        }
        self.pairs = np.zeros((0, 2), dtype=np.int64)
        self.springs = np.zeros((0, 3))

    def relax(self, centres, box, sphere_load, wall_load, pn):
        """Centres, box (m) and the kernel's report after relaxing under the loads (N);
        servo walls at the net confining stress over `pn` (Pa)."""
        out = _core.dem_relax(
            np.ascontiguousarray(centres), self.radii, np.ascontiguousarray(box),
            np.ascontiguousarray(sphere_load, dtype=np.float64),
            np.ascontiguousarray(wall_load, dtype=np.float64), self.pairs, self.springs,
            self.servo, self.stress + pn, self.options, None,
        )
        # Ctrl-C comes back as KeyboardInterrupt from the kernel itself.
        if int(out["status"]) != 0:
            raise RuntimeError(
                f"the DEM relaxation was not static after {self.max_steps} steps (unbalanced "
                f"force ratio {out['unbalanced']:.2e}); raise max_dem_steps"
            )
        self.pairs, self.springs = out["spring_pairs"], out["springs"]
        # An untouched packing keeps its very arrays: the network need not be rebuilt.
        same = np.array_equal(out["centres"], centres) and np.array_equal(out["box"], box)
        return (centres, box, out) if same else (out["centres"], out["box"], out)


def _network(centres, radii, box, theta, timings):
    from tetrapore.network import PoreNetwork
    from tetrapore.packing import Packing

    t = time.perf_counter()
    net = PoreNetwork.from_packing(Packing(centres, radii, box), theta=theta, progress=False)
    timings["network_s"] += time.perf_counter() - t
    return net


def _wall_areas(box) -> np.ndarray:
    """(6,) area of each wall (m^2), rows `WALL_ORDER`."""
    side = box[1] - box[0]
    faces = np.array([side[1] * side[2], side[0] * side[2], side[0] * side[1]])
    return np.repeat(faces, 2)


@dataclass(frozen=True, eq=False)
class _CarriedState:
    """A start for `drainage(initial=...)`: the state and each pore's trapping Pc,
    as a displacement result offers them (each trapped pore its own cluster
    here; drainage regroups them by connectivity)."""

    state: np.ndarray
    trapped: TrappedClusters
    trapped_nw: TrappedClusters


def _carry(old, new, result, state) -> _CarriedState:
    """The drained state of `old` carried onto `new` by position (`carry_source`)."""
    if new is old:
        source = np.arange(old.n_pores)
    else:
        source = carry_source(old, new)
    codes = np.asarray(state)
    # Reservoir and excluded pores follow the boundary conditions of the new
    # network; a pore that inherits one of them keeps only its fluid.
    fluid = np.where(np.isin(codes, NON_WETTING_PHASES), Phase.NON_WETTING, Phase.WETTING)
    fluid = np.where(np.isin(codes, (Phase.TRAPPED_WETTING, Phase.TRAPPED_NON_WETTING)),
                     codes, fluid)
    found = source >= 0
    carried = np.where(found, fluid[np.maximum(source, 0)], Phase.WETTING).astype(np.int8)
    return _CarriedState(
        state=carried,
        trapped=_per_pore(result.trapped, source, found, new),
        trapped_nw=_per_pore(result.trapped_nw, source, found, new),
    )


def _per_pore(clusters, source, found, new) -> TrappedClusters:
    """Each carried pore of a cluster as its own cluster with the cluster's Pc_trap."""
    pc = np.full(len(clusters.pore_cluster), np.nan)
    member = clusters.pore_cluster >= 0
    pc[member] = clusters.pc_trap[clusters.pore_cluster[member]]
    mine = np.zeros(len(source), dtype=bool)
    mine[found] = member[source[found]]
    ids = np.flatnonzero(mine)
    cluster = np.full(len(source), -1, dtype=np.int64)
    cluster[ids] = np.arange(len(ids))
    vol = np.asarray(new.pore_void_volume)[ids]
    return TrappedClusters(
        pore_cluster=cluster,
        pc_trap=pc[source[ids]],
        volume=vol,
        counted_volume=vol,
        n_pores=np.ones(len(ids), dtype=np.int64),
    )


def _result(rows, ref_centres, ref_box, radii, back, opts, interrupted, timings):
    """The result, spheres back in the caller's order (`back` the inverse of the sort)."""

    def stack(key, shape, spheres=False):
        a = np.array([r[key] for r in rows]).reshape((len(rows), *shape))
        return _frozen(a[:, back] if spheres else a)

    n = len(radii)
    return CoupledDrainageResult(
        pc=stack("pc", ()),
        sw=stack("sw", ()),
        chi=stack("chi", ()),
        effective_pressure=stack("effective_pressure", ()),
        stress=stack("stress", (3, 3)),
        wall_stress=stack("wall_stress", (6,)),
        wall_fluid_stress=stack("wall_fluid_stress", (6,)),
        centres=stack("centres", (n, 3), spheres=True),
        box=stack("box", (2, 3)),
        reference_centres=_frozen(np.array(ref_centres)[back]),
        reference_box=_frozen(np.array(ref_box)),
        radii=_frozen(np.array(radii)[back]),
        sphere_force=stack("sphere_force", (n, 3), spheres=True),
        states=tuple(r["state"] for r in rows),
        porosity=stack("porosity", ()),
        unbalanced=stack("unbalanced", ()),
        dem_steps=_frozen(np.array([r["dem_steps"] for r in rows], dtype=np.int64)),
        trapped_volume=stack("trapped_volume", ()),
        sphere_order=_frozen(np.argsort(back)),
        settings=opts,
        interrupted=interrupted,
        timings=dict(timings),
    )


class _Bar:
    """Progress over the steps: tqdm if installed, else a line on stderr about every second."""

    def __init__(self, enabled: bool, total: int):
        self.enabled, self.bar, self.last = bool(enabled), None, 0.0
        if self.enabled:
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=total, desc="coupled", unit="step", leave=False,
                                file=sys.stderr)
            except ImportError:
                self.bar = None
        self.total, self.done = total, 0

    def update(self, row):
        self.done += 1
        if not self.enabled:
            return
        text = f"Pc={row['pc']:.5g} Pa Sw={row['sw']:.4f} DEM steps={row['dem_steps']}"
        if self.bar is not None:
            self.bar.set_postfix_str(text, refresh=False)
            self.bar.update(1)
        elif time.monotonic() - self.last >= 1.0 or self.done == self.total:
            self.last = time.monotonic()
            of = f"/{self.total}" if self.total else ""
            print(f"coupled step {self.done}{of} {text}", file=sys.stderr)

    def close(self):
        if self.bar is not None:
            self.bar.close()

