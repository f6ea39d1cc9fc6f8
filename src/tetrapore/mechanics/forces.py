"""Capillary forces on the grains and walls, their stress, Bishop's chi and a_nw.

`capillary_loads` takes a network and any phase state at given pore
pressures (what a coupled DEM loop has at each step); `capillary_forces`
takes a displacement result and a capillary pressure on its path. Both
return a `CapillaryForces`. Units: N, Pa, m, m^2; see docs/model.md,
"Capillary forces, stress and interfacial area (issue 11)".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.displacement.phases import NON_WETTING_PHASES, WETTING_PHASES, Phase
from tetrapore.displacement.result import _frozen
from tetrapore.mechanics._rings import drained_edges, ring_loads

#: Kinds of capillary load, in the order of every per-kind dict.
KINDS = ("pressure", "menisci", "rings")
#: Kinds of non-wetting/wetting interface of `CapillaryForces.interface_area`.
INTERFACES = ("menisci", "contact_rings", "gap_bridges")
#: Wall names in the row order of `wall_force`.
WALL_ORDER = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")


@dataclass(frozen=True, eq=False)
class CapillaryForces:
    """Capillary loads of one phase state on the grains and walls.

    Pressures are gauge pressures in Pa (the wetting reservoir at `pw`),
    forces in N, lengths in m. Arrays are read-only.

    Attributes
    ----------
    pn, pw, pc : float
        Non-wetting and wetting reservoir pressures and Pc = pn - pw (Pa).
    sigma, theta : float
        Interfacial tension (N/m) and contact angle (rad).
    sw : float
        Wetting saturation of the counted pores in this state (NaN if not known).
    sphere_force : (N, 3) ndarray
        Total capillary force on each sphere (N).
    wall_force : (6, 3) ndarray
        Total force on each wall, rows `WALL_ORDER` (N).
    sphere_force_by_kind, wall_force_by_kind : dict of ndarray
        The same split by `KINDS`: ``pressure`` (pore pressures on the grain
        surfaces in their regions and on the contact discs), ``menisci``
        (tension of the throat menisci), ``rings`` (pendular rings).
    sphere_moment : (N, 3, 3) ndarray
        Each grain's sum of (x - c) (x) f over its loads (N m): its share of
        the Love-Weber stress times the volume.
    sphere_volume : (N,) ndarray
        Volume of each grain's cell (m^3): its ball in the box, cut at the
        radical planes of its overlaps (the cells partition the solid).
    stress, stress_by_kind : (3, 3) ndarray, dict
        Capillary stress of the grains over the box, sum of
        `sphere_moment` over the box volume (Pa), tension positive: a uniform
        pressure p gives -p (1 - porosity) I.
    measured : (N,) bool ndarray
        Grains whose pores (as triangulation vertices) are all counted: the
        grains of `effective_pressure` and `chi`.
    effective_pressure : float
        -trace(sum of the measured grains' moments) / (3 their volume) (Pa):
        the uniform pore pressure that would load them the same on average.
    chi : float
        Bishop's parameter (pn - effective_pressure) / (pn - pw): 1 when the
        grains see only the wetting pressure, 0 when they see only pn; NaN
        at pc = 0.
    interface_area : dict of float
        Non-wetting/wetting interface area in the counted pores by kind
        (`INTERFACES`) and ``total`` (m^2).
    a_nw : dict of float
        `interface_area` over `counted_volume` (1/m).
    counted_volume : float
        Volume of the counted pores' regions (m^3; the measurement window
        when there is one).
    meniscus_throat, meniscus_nw_pore, meniscus_w_pore : (F,) int64 ndarray
        Throats holding a meniscus (non-wetting pore on one side, wetting on
        the other), and those pores.
    meniscus_area, meniscus_jump : (F,) float64 ndarray
        Each meniscus's area (m^2) and pressure jump (Pa).
    ring_pairs : (K, 2) int64 ndarray
        Sphere pairs inside drained regions with a pendular ring at this Pc.
    ring_force, ring_area, ring_neck : (K,) float64 ndarray
        Attraction (N), interface area (m^2) and neck radius (m) of each ring.
    trapped_area, trapped_nw_area : (C,), (C',) float64 ndarray
        Meniscus area bounding each trapped wetting and each cut-off
        non-wetting cluster (m^2); empty when built from a bare state.
    """

    pn: float
    pw: float
    pc: float
    sigma: float
    theta: float
    sw: float
    sphere_force: np.ndarray
    wall_force: np.ndarray
    sphere_force_by_kind: dict
    wall_force_by_kind: dict
    sphere_moment: np.ndarray
    sphere_volume: np.ndarray
    stress: np.ndarray
    stress_by_kind: dict
    measured: np.ndarray
    effective_pressure: float
    chi: float
    interface_area: dict
    a_nw: dict
    counted_volume: float
    meniscus_throat: np.ndarray
    meniscus_nw_pore: np.ndarray
    meniscus_w_pore: np.ndarray
    meniscus_area: np.ndarray
    meniscus_jump: np.ndarray
    ring_pairs: np.ndarray
    ring_force: np.ndarray
    ring_area: np.ndarray
    ring_neck: np.ndarray
    trapped_area: np.ndarray = field(default_factory=lambda: np.zeros(0))
    trapped_nw_area: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def net_force(self) -> np.ndarray:
        """(3,) sum of the forces on all grains and walls (N): 0 to round-off."""
        return self.sphere_force.sum(axis=0) + self.wall_force.sum(axis=0)

    def sphere_arrays(self) -> dict:
        """Per-sphere arrays for ParaView (`to_vtk`): force vectors (N) by kind and in all,
        ``force_magnitude`` (N), ``measured`` (1/0), ``cell_volume`` (m^3)."""
        out = {"capillary_force": self.sphere_force}
        out.update({f"{k}_force": v for k, v in self.sphere_force_by_kind.items()})
        out["force_magnitude"] = np.linalg.norm(self.sphere_force, axis=1)
        out["measured"] = self.measured.astype(np.float64)
        out["cell_volume"] = self.sphere_volume
        return out

    def to_vtk(self, path, network, *, binary=True) -> dict:
        """Write the spheres with `sphere_arrays` and the pores (`tetrapore.results.vtk`)."""
        from tetrapore.results.vtk import write_vtk

        return write_vtk(path, network, sphere_data=self.sphere_arrays(), binary=binary)

    def summary(self) -> str:
        """Pressures, saturation, forces, stress, chi and a_nw in a few lines."""
        f = np.linalg.norm(self.sphere_force, axis=1)
        s = self.stress
        lines = [
            f"CapillaryForces at Pc {self.pc:.6g} Pa (Pn {self.pn:.6g}, Pw {self.pw:.6g}), "
            f"Sw {self.sw:.4f}",
            f"  grain force: mean {f.mean() if len(f) else 0:.4g} N, max "
            f"{f.max() if len(f) else 0:.4g} N; net on grains and walls "
            f"{np.linalg.norm(self.net_force):.3g} N",
            f"  menisci {len(self.meniscus_throat)}, rings {len(self.ring_pairs)}",
            "  stress (Pa, tension +): diag "
            + " ".join(f"{v:.5g}" for v in np.diag(s))
            + f", mean {np.trace(s) / 3:.5g}",
            f"  effective pressure {self.effective_pressure:.6g} Pa over "
            f"{int(self.measured.sum())} grains, chi {self.chi:.4f}",
            "  a_nw (1/m): " + ", ".join(f"{k} {self.a_nw[k]:.5g}" for k in (*INTERFACES, "total")),
        ]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"<CapillaryForces pc={self.pc:.6g} Pa sw={self.sw:.4f} chi={self.chi:.4f} "
            f"spheres={len(self.sphere_force)}>"
        )


def outer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(K, 3, 3) outer products of rows."""
    return a[:, :, None] * b[:, None, :]


def scatter(out: np.ndarray, ids: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Adds the sums of the rows of `values` by id (ids index the rows of `out`) to `out`
    and returns it; bincount over the distinct ids only, so a few rows cost little."""
    if len(ids):
        distinct, row = np.unique(ids, return_inverse=True)
        flat = values.reshape(len(values), -1)
        sums = [
            np.bincount(row, weights=flat[:, c], minlength=len(distinct))
            for c in range(flat.shape[1])
        ]
        out[distinct] += np.stack(sums, axis=1).reshape((len(distinct), *values.shape[1:]))
    return out


def _check_state(network, state, pore_pressure):
    m = network.n_pores
    state = np.asarray(state)
    if state.shape != (m,) or not np.issubdtype(state.dtype, np.integer):
        raise ValueError(
            f"state must be an (M,) integer array of Phase codes with M = {m} pores, got "
            f"{state.dtype} of shape {state.shape}; pass result.state_at(pc)"
        )
    if state.size and (state.min() < 0 or state.max() > max(Phase)):
        raise ValueError(
            f"state holds codes outside 0..{int(max(Phase))}: use tetrapore.Phase codes"
        )
    p = np.asarray(pore_pressure, dtype=np.float64)
    if p.shape != (m,):
        raise ValueError(f"pore_pressure must have shape ({m},) (Pa), got {p.shape}")
    bad = np.flatnonzero(~np.isfinite(p))
    if len(bad):
        raise ValueError(
            f"pore_pressure is not finite at pores {bad[:8].tolist()}: give every pore the "
            "pressure of its fluid in Pa (excluded pores: the wetting reservoir's)"
        )
    return state, np.ascontiguousarray(p)


def capillary_loads(
    network,
    state,
    pore_pressure,
    *,
    pn: float,
    pw: float = 0.0,
    sigma: float,
    theta: float | None = None,
    counted=None,
    threads: int = 0,
) -> CapillaryForces:
    """Capillary forces of a phase state at given pore pressures.

    Parameters
    ----------
    network : PoreNetwork
        The pores, throats and spheres (m).
    state : (M,) int ndarray
        `tetrapore.Phase` code of each pore.
    pore_pressure : (M,) float ndarray
        Pressure of the fluid in each pore (Pa), e.g. a result's
        `phase_pressure` (trapped clusters at their own pressures).
    pn, pw : float
        Non-wetting and wetting reservoir pressures (Pa): chi is measured
        between them, and the pendular rings' liquid is at `pw` (linked to
        the wetting reservoir through the films).
    sigma : float
        Interfacial tension (N/m).
    theta : float, optional
        Contact angle through the wetting phase (radians); the network's by
        default.
    counted : (M,) bool ndarray, optional
        Pores counted in Sw and a_nw (default: all that are not reservoir or
        excluded pores).
    threads : int
        Worker threads (0: all cores); results do not depend on it.

    Returns
    -------
    CapillaryForces

    Notes
    -----
    Cost O(M): the pressure loads and the menisci in C++, in parallel; the
    triangulation's edges that can hold a ring (drained all round, near
    enough at the least capillary pressure) bucketed in C++. Nothing is kept
    between calls. Memory O(N + M).
    """
    from tetrapore.network import PoreNetwork

    if not isinstance(network, PoreNetwork):
        raise TypeError(f"network must be a tetrapore.PoreNetwork, got {type(network).__name__}")
    state, p = _check_state(network, state, pore_pressure)
    sigma = positive_number(sigma, "sigma (N/m)")
    theta = network.theta if theta is None else contact_angle(theta)
    threads = check_threads(threads)
    pn, pw = (float(x) for x in (pn, pw))
    if not (math.isfinite(pn) and math.isfinite(pw)):
        raise ValueError(f"pn and pw must be finite pressures in Pa, got {pn!r}, {pw!r}")
    if counted is None:
        counted = ~np.isin(state, (Phase.NW_RESERVOIR, Phase.W_RESERVOIR, Phase.EXCLUDED))
    counted = np.asarray(counted, dtype=bool)
    if counted.shape != state.shape:
        raise ValueError(f"counted must have shape {state.shape}, got {counted.shape}")

    packing = network.packing
    n = packing.n
    # On a periodic network the kernels load the vertices (spheres and their
    # copies); each copy's load, and its moment about its own centre, is its
    # sphere's.
    fold = _to_spheres(network)
    kernel = _core.pressure_loads(
        network.vertex_centres,
        np.ascontiguousarray(network.vertex_radii),
        np.ascontiguousarray(network.vertex_box),
        network.pore_vertices,
        network.pore_neighbours,
        p,
        threads,
    )
    volume_box = float(np.prod(packing.box[1] - packing.box[0]))
    forces = {"pressure": fold(kernel["sphere_force"])}
    walls = {"pressure": kernel["wall_force"]}
    # The grains' moments are summed in place, into the pressure kernel's
    # (N, 3, 3) array: no array of that size more than the kernels' own.
    moment = fold(kernel["sphere_moment"])
    stress_by_kind = {"pressure": moment.sum(axis=0) / volume_box}
    non_wetting = np.isin(state, NON_WETTING_PHASES)

    men = _menisci(network, non_wetting, p, kernel["throat_void_area"], sigma, theta, threads)
    forces["menisci"] = fold(men["sphere_force"])
    walls["menisci"] = men["wall_force"]
    men_moment = fold(men.pop("sphere_moment"))
    stress_by_kind["menisci"] = men_moment.sum(axis=0) / volume_box
    moment += men_moment
    del men_moment

    rings = _rings(network, non_wetting, counted, p, pw, theta, sigma, threads)
    forces["rings"] = fold(rings["force"])
    walls["rings"] = np.zeros((6, 3))
    sphere = network.vertex_sphere if any(network.periodic) else None
    for ids, m in rings["moments"]:
        scatter(moment, ids if sphere is None else sphere[ids], m)
    stress_by_kind["rings"] = rings["moment_sum"] / volume_box

    measured = _measured(network, counted, n)
    solid = fold(kernel["sphere_volume"])
    v_measured = solid[measured].sum()
    # Summed in place (where=), not over a copy of the measured grains' moments.
    measured_moment = moment.sum(axis=0, where=measured[:, None, None])
    effective = -np.trace(measured_moment) / (3.0 * v_measured) if v_measured > 0 else np.nan
    chi = (pn - effective) / (pn - pw) if pn != pw else np.nan

    counted_volume = float(network.pore_region_volume[counted].sum())
    area = _interface_areas(men, rings, counted)
    a_nw = {k: v / counted_volume if counted_volume > 0 else np.nan for k, v in area.items()}
    vol = network.pore_void_volume
    total_void = vol[counted].sum()
    wet = counted & np.isin(state, WETTING_PHASES)
    sw = float(vol[wet].sum() / total_void) if total_void > 0 else np.nan

    is_men = men["is_meniscus"]
    return CapillaryForces(
        pn=pn,
        pw=pw,
        pc=pn - pw,
        sigma=sigma,
        theta=float(theta),
        sw=sw,
        sphere_force=_frozen(sum(forces[k] for k in KINDS)),
        wall_force=_frozen(sum(walls[k] for k in KINDS)),
        sphere_force_by_kind={k: _frozen(forces[k]) for k in KINDS},
        wall_force_by_kind={k: _frozen(walls[k]) for k in KINDS},
        sphere_moment=_frozen(moment),
        sphere_volume=_frozen(solid),
        stress=_frozen(sum(stress_by_kind[k] for k in KINDS)),
        stress_by_kind={k: _frozen(v) for k, v in stress_by_kind.items()},
        measured=_frozen(measured),
        effective_pressure=float(effective),
        chi=float(chi),
        interface_area=area,
        a_nw=a_nw,
        counted_volume=counted_volume,
        meniscus_throat=_frozen(men["throat"][is_men]),
        meniscus_nw_pore=_frozen(men["nw_pore"][is_men]),
        meniscus_w_pore=_frozen(men["w_pore"][is_men]),
        meniscus_area=_frozen(men["area"][is_men]),
        meniscus_jump=_frozen(men["jump"][is_men]),
        ring_pairs=_frozen(rings["pairs"]),
        ring_force=_frozen(rings["ring_force"]),
        ring_area=_frozen(rings["area"]),
        ring_neck=_frozen(rings["neck"]),
    )


def _interface_areas(men, rings, counted) -> dict:
    """Interface area by kind in the counted pores (m^2): a meniscus with its non-wetting
    pore, a ring by the share of its edge's pores that are counted."""
    ring = rings["area"] * rings["counted_share"]
    area = {
        "menisci": float(men["area"][counted[men["nw_pore"]] & men["is_meniscus"]].sum()),
        "contact_rings": float(ring[rings["contact"]].sum()),
        "gap_bridges": float(ring[~rings["contact"]].sum()),
    }
    area["total"] = sum(area[k] for k in INTERFACES)
    return area


def _menisci(network, non_wetting, p, void, sigma, theta, threads) -> dict:
    """Interfaces in the throats whose two pores differ in phase or pressure (the kernel
    finds them), the high side the non-wetting pore, or for one phase the higher pressure."""
    # The kernel orients each section by its pores' centroids: on a periodic
    # network, the second pore's copy that meets the first.
    pores, centroid, nw, pressure = network.second_pores_apart(
        network.pore_centroid, non_wetting.view(np.uint8), p
    )
    kernel = _core.meniscus_loads(
        network.vertex_centres,
        np.ascontiguousarray(network.vertex_radii),
        np.ascontiguousarray(network.vertex_box),
        network.throat_vertices,
        pores,
        void,
        centroid,
        nw,
        pressure,
        sigma,
        theta,
        threads,
    )
    t = kernel["throat"]
    high, low = network.pore_of_row(kernel["high"]), network.pore_of_row(kernel["low"])
    return {
        "throat": t,
        "nw_pore": high,
        "w_pore": low,
        "jump": kernel["jump"],
        "is_meniscus": non_wetting[high] & ~non_wetting[low],
        # A spherical cap on the section at the rim angle alpha: 2 A / (1 + cos alpha).
        "area": 2.0 * void[t] / (1.0 + kernel["cos_rim"]),
        **{k: kernel[k] for k in ("sphere_force", "sphere_moment", "wall_force", "cos_rim")},
    }


def _rings(network, non_wetting, counted, p, pw, theta, sigma, threads) -> dict:
    """Pendular rings at the sphere pairs all of whose pores are drained (their
    vertices: on a periodic network, a copy may stand for a sphere)."""
    c, r = network.vertex_centres, network.vertex_radii
    n = len(r)
    pairs, pn_low, edge_of, pore_of = drained_edges(network, non_wetting, p, pw, sigma, threads)
    g = ring_loads(c, r, pairs, pn_low - pw, theta, sigma, threads)
    # Most drained edges hold no ring at this pressure: the sums run over those that do.
    exists = np.flatnonzero(g["force"] > 0)
    k = len(exists)
    # A ring's area counts by the share of its edge's pores that are counted.
    row = np.full(len(pairs), -1, dtype=np.int64)
    row[exists] = np.arange(k)
    mine = row[edge_of] >= 0
    share = np.bincount(row[edge_of[mine]], weights=counted[pore_of[mine]], minlength=k) / (
        np.maximum(np.bincount(row[edge_of[mine]], minlength=k), 1)
    )
    pairs = pairs[exists]
    axis, force_k, d = g["axis"][exists], g["force"][exists], g["distance"][exists]
    f = force_k[:, None] * axis
    force = scatter(scatter(np.zeros((n, 3)), pairs[:, 0], f), pairs[:, 1], -f)
    # Love-Weber: the pair's two forces act at the radical plane, x0 from the
    # first centre; their moments add up to D F u (x) u.
    ri, rj = r[pairs[:, 0]], r[pairs[:, 1]]
    x0 = (d**2 + ri**2 - rj**2) / (2.0 * d) if k else np.zeros(0)
    uu = outer(axis, axis) * force_k[:, None, None]
    return {
        "pairs": pairs,
        "ring_force": force_k,
        "area": g["area"][exists],
        "neck": g["neck"][exists],
        # Touching within 1e-9 counts as contact (round-off in lattices), as for packings.
        "contact": d <= (ri + rj) * (1 + 1e-9),
        "counted_share": share,
        "force": force,
        # Each ring's moment on its two vertices, (ids, (K, 3, 3)) pairs, and their sum.
        "moments": (
            (pairs[:, 0], x0[:, None, None] * uu),
            (pairs[:, 1], (d - x0)[:, None, None] * uu),
        ),
        "moment_sum": (d[:, None, None] * uu).sum(axis=0),
    }


def _to_spheres(network):
    """Sums of per-vertex arrays over the copies of each sphere (a periodic network's
    vertices), or the arrays themselves (a network with walls)."""
    if not any(network.periodic):
        return lambda values: values
    n, sphere = network.packing.n, network.vertex_sphere
    return lambda values: scatter(np.zeros((n, *values.shape[1:])), sphere, values)


def _measured(network, counted, n) -> np.ndarray:
    """Spheres all of whose pores (as vertices) are counted."""
    cells = network.pore_vertices
    if any(network.periodic):
        cells = np.where(cells >= 0, network.vertex_sphere[np.maximum(cells, 0)], cells)
    # Six slots past the spheres, where the wall codes -1 .. -6 index from the end:
    # the cells index the flags as they are, with no copy of their sphere ids.
    bad = np.zeros(n + 6, dtype=bool)
    bad[cells[~counted]] = True
    seen = np.zeros(n + 6, dtype=bool)
    seen[cells] = True
    return seen[:n] & ~bad[:n]
