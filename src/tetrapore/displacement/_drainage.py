"""Quasi-static primary drainage with trapping (SPEC 5) on a pore network."""

from __future__ import annotations

import math
import numbers
import time

import numpy as np

from tetrapore import _core
from tetrapore._validation import (
    as_float_array,
    check_threads,
    contact_angle,
    positive_number,
)
from tetrapore.displacement._kept_graph import kept_drainage_graph
from tetrapore.displacement.boundary import _NW_RES, BoundaryConditions
from tetrapore.displacement.phases import Phase
from tetrapore.displacement.result import DrainageResult, TrappedClusters, _frozen

#: Default relative tolerance of equal thresholds (see `drainage`, docs/model.md).
TIE_RTOL = 1e-9


def drainage(
    network,
    sigma: float = 0.0728,
    theta: float = 0.0,
    sides: str | None = None,
    pressures=None,
    window=None,
    *,
    continuous: bool | None = None,
    steps: int | None = None,
    axis=None,
    inlet: str | None = None,
    boundary: BoundaryConditions | None = None,
    initial=None,
    pc_start: float = 0.0,
    tie_rtol: float = TIE_RTOL,
    threads: int = 0,
) -> DrainageResult:
    """Drainage of a pore network with trapping: primary, or from any state.

    The non-wetting phase enters from the pores touching the inlet wall (the
    top, z = zmax, by default), the wetting phase leaves through the pores
    touching the opposite (outlet) wall; both sets are reservoir pores whose
    state never changes and whose volume is not counted. Pc = Pn - Pw is
    raised from 0 with Pw fixed. A wetting pore linked to the wetting
    reservoir by wetting pores drains when one of its throats leads to a
    non-wetting pore and has entry pressure <= Pc. Within a Haines jump the
    lowest threshold on the front goes first; entry pressures within
    `tie_rtol` of each other are one threshold, and all the front throats of
    that threshold drain their pores together as one event; trapping applies
    after every event. The answer does not depend on how pores, throats or
    spheres are numbered, nor on the length unit. The cost is O(N log N) in
    the number of pores N.

    From an initial state (secondary drainage, scanning loops): non-wetting
    pores linked to the inlet through non-wetting pores are where the front
    starts; a non-wetting cluster cut off from the inlet keeps its volume and
    waits until the advancing phase drains a neighbouring pore, then joins it
    at once; wetting pores cut off from the outlet are trapped from the start.

    Parameters
    ----------
    network : PoreNetwork or any object with the same attributes
        Needs ``n_pores``, ``n_throats``, ``throat_pores`` (T, 2),
        ``pore_void_volume`` (M,) m^3, ``pore_centroid`` (M, 3) m,
        ``pore_walls`` (M,) uint8 (bit 2*axis + side, side 0 low / 1 high),
        ``mean_diameter`` (m) and ``entry_pressure(sigma, theta)`` -> (T,) Pa.
    sigma : float
        Interfacial tension in N/m (> 0). Default water-air at 20 C.
    theta : float
        Contact angle through the wetting phase, in radians, in [0, pi/2).
    sides : {"open", "closed"}
        Open (the default): side pores are ordinary pores (invaded, counted).
        Closed: pores touching any of the four side walls (and not reservoir
        pores) neither conduct, nor drain, nor count.
    pressures : (K,) array_like of float, optional
        Stepped mode at these capillary pressures (Pa, >= 0, strictly
        increasing).
    window : sequence of 6 floats, optional
        Measurement window (x0, y0, z0, x1, y1, z1) in m. Sw then counts only
        the pores whose centroid lies in the closed box; a pore cut by a face
        counts whole or not at all, by its centroid. The window changes the
        counted pores and nothing else.
    continuous : bool, optional
        Record every Haines jump (the default when neither `pressures` nor
        `steps` is given).
    steps : int, optional
        Stepped mode with `steps` uniform steps from 0 to the Pc of the last
        invasion (steps + 1 equilibria, Pc = 0 included).
    axis : {0, 1, 2, "x", "y", "z"}
        Axis of the flow (default z).
    inlet : {"high", "low"}
        Wall of `axis` where the non-wetting phase enters (default high: from
        the top). A pore touching both inlet and outlet walls is an inlet
        (non-wetting reservoir) pore; the reservoirs then meet from the start
        and the breakthrough pressure is 0.
    initial : (M,) array_like of Phase codes, or a result, optional
        The phase of every pore at the start (default: all interior pores
        wetting, a primary drainage). An array of `tetrapore.displacement.Phase`
        codes (wetting codes: WETTING, TRAPPED_WETTING, W_RESERVOIR;
        non-wetting: NON_WETTING, TRAPPED_NON_WETTING, NW_RESERVOIR), or a
        result whose final ``state`` is the start (its trapped clusters then
        keep their trapping Pc). Only the phase of the pores that take part
        is read: reservoir and excluded pores follow the boundary
        conditions, and which clusters are cut off is found again from the
        connectivity. Clusters already cut off have ``pc_trap`` NaN when an
        array gives the start (their history is not known).
    pc_start : float
        Capillary pressure at the start, Pa (>= 0; default 0). Every
        threshold at or below it is passed at once, at `pc_start` (a
        drainage that starts from a reversal point of a cycle).
    tie_rtol : float
        Relative tolerance of equal thresholds, in [0, 1e-3). The sorted
        entry pressures split into levels wherever two neighbours differ by
        more than ``tie_rtol`` times the larger; a level is one threshold,
        at the pressure of its largest member (so no pore drains below its
        own throat's entry pressure). The default, 1e-9, is far above the
        round-off of the MS-P solution (about 1e-12, more after large
        translations) and far below any physical resolution.
    threads : int
        Threads of the engine (0, the default: all cores): its ranking of the
        thresholds, and independent jobs two at a time (the union-find's
        set-up beside the invasion, say). The result is the same on any
        number of threads.

    Returns
    -------
    DrainageResult

    Notes
    -----
    A throat with infinite entry pressure is closed: it conducts neither
    phase. In a primary drainage, pores of the wetting graph never linked to
    the wetting reservoir (enclosed by closed throats, say) are reported as
    trapped at Pc = 0.
    """
    t0 = time.perf_counter()
    sigma = positive_number(sigma, "sigma (N/m)")
    theta = contact_angle(theta)
    mode, pressures, steps = _check_mode(continuous, pressures, steps)
    tie_rtol = _check_tie_rtol(tie_rtol)
    threads = check_threads(threads)
    m, nt, throats, volume, centroid, dbar = _read_network(network)
    bc = _boundary(network, m, boundary, sides, axis, inlet)
    win = _check_window(window)
    role = bc.roles()
    counted, weight = _counted(bc, volume, centroid, win)
    start = _initial(initial, bc, m, nt)
    pc_start = positive_number(pc_start, "pc_start (Pa)", allow_zero=True)
    entry = _entry_pressures(network, sigma, theta, nt)
    t1 = time.perf_counter()

    nw0 = start.nw if start.nw.any() else None
    out = _core.drainage(
        throats,
        entry,
        role,
        None if nw0 is None else nw0.view(np.uint8),
        None if start.cut is None else start.cut.view(np.uint8),
        pc_start,
        tie_rtol,
        threads=threads,
        kept_graph=kept_drainage_graph(),
    )
    inv_pc, order, cluster, nw_cluster = (
        out[k] for k in ("invasion_pc", "order", "cluster", "nw_cluster")
    )
    breakthrough = out["breakthrough_pc"]
    t2 = time.perf_counter()
    if bc.reservoirs_meet:
        breakthrough = pc_start
    # Only wetting pores drain: the reconnected non-wetting ones weigh nothing.
    drain_weight, nw_volume = weight, 0.0
    if nw0 is not None:
        drain_weight, nw_volume = np.where(start.nw, 0.0, weight), float(weight[start.nw].sum())
    pc, sw, residual = _curve(
        mode, pressures, steps, inv_pc, order, drain_weight, nw_volume, pc_start
    )
    cluster_pc = out["cluster_pc"].copy()
    at_start = out["cluster_at_start"].astype(bool)
    if initial is not None:  # cut off before this drainage: the history decides
        cluster_pc[at_start] = _carried(cluster, at_start, start.pc_trap_w)[at_start]
    trapped = _clusters(cluster, cluster_pc, volume, weight)
    nw_pc = _carried(nw_cluster, np.ones(out["n_nw_clusters"], bool), start.pc_trap_nw)
    trapped_nw = _clusters(nw_cluster, nw_pc, volume, weight)
    cut_off_nw = start.nw & (np.isfinite(inv_pc) | (nw_cluster >= 0))
    state0 = _initial_states(role, start.nw, cluster, at_start, cut_off_nw)
    state = _final_states(state0, order, cluster, nw_cluster)
    initial_cut, reentry = _reentry(throats, entry, start, role, cut_off_nw, inv_pc, pc_start)
    t3 = time.perf_counter()
    return DrainageResult(
        pc=_frozen(pc),
        p_star=_frozen(pc * dbar / sigma),
        sw=_frozen(sw),
        mode=mode,
        breakthrough_pc=float(breakthrough),
        residual_sw=residual,
        invasion_pc=_frozen(inv_pc),
        state=_frozen(state),
        counted=_frozen(counted),
        pore_volume=_frozen(volume),
        trapped=trapped,
        trapped_nw=trapped_nw,
        initial_state=_frozen(state0),
        initial_cut=_frozen(initial_cut),
        reentry_pc=_frozen(reentry),
        **_common_fields(network, bc, win, sigma, theta, pc_start, (t0, t1, t2, t3), dbar),
    )


def _common_fields(network, bc, win, sigma, theta, pc_start, times, dbar) -> dict:
    """The fields every displacement result has: conditions, sizes, timings
    (`dbar`: the network's mean diameter, m, read once)."""
    t0, t1, t2, t3 = times
    return {
        "pc_start": pc_start,
        "sigma": sigma,
        "theta": theta,
        "mean_diameter": dbar,
        "sides": bc.sides if bc.sides is not None else "custom",
        "window": win,
        "axis": bc.axis,
        "inlet": bc.inlet,
        "n_pores": int(network.n_pores),
        "n_throats": int(network.n_throats),
        "timings": {"prepare_s": t1 - t0, "engine_s": t2 - t1, "finish_s": t3 - t2},
        "network": network,
    }


def _boundary(network, m, boundary, sides, axis, inlet) -> BoundaryConditions:
    if boundary is None:
        return BoundaryConditions.from_walls(
            network,
            axis=2 if axis is None else axis,
            inlet="high" if inlet is None else inlet,
            sides="open" if sides is None else sides,
        )
    if not isinstance(boundary, BoundaryConditions):
        raise TypeError(
            f"boundary must be a tetrapore.BoundaryConditions, got {type(boundary).__name__}"
        )
    given = [k for k, v in (("sides", sides), ("axis", axis), ("inlet", inlet)) if v is not None]
    if given:
        raise ValueError(
            f"give either boundary or {', '.join(given)}: boundary already says which pores "
            "are reservoirs and which are excluded"
        )
    if boundary.n_pores != m:
        raise ValueError(
            f"boundary has masks of {boundary.n_pores} pores for a network of {m} pores"
        )
    return boundary


def _counted(bc, volume, centroid, win):
    """Pores counted in Sw (interior pores, inside the window by their centroid)
    and their void volumes as weights (0 for the others)."""
    counted = bc.interior
    if win is not None:
        lo, hi = np.array(win[:3]), np.array(win[3:])
        counted &= np.all((centroid >= lo) & (centroid <= hi), axis=1)
    weight = np.where(counted, volume, 0.0)
    if not counted.any() or not weight.sum() > 0:
        where = "inside the window" if win is not None else "outside the reservoirs"
        raise ValueError(
            f"no pore with void volume > 0 is counted in Sw ({where}, "
            f"{bc.sides or 'custom'} sides): Sw is undefined; "
            "enlarge the window or check the network"
        )
    return counted, weight


def _entry_pressures(network, sigma, theta, nt):
    entry = np.asarray(network.entry_pressure(sigma, theta), dtype=np.float64)
    if entry.shape != (nt,):
        raise ValueError(f"network.entry_pressure returned shape {entry.shape}, expected ({nt},)")
    if not (entry >= 0).all():  # one pass: NaN fails the comparison too
        bad = np.flatnonzero(np.isnan(entry) | (entry < 0))
        raise ValueError(
            f"entry pressures of throats {bad[:8].tolist()} are NaN or negative; "
            "they must be >= 0 Pa (inf for closed throats)"
        )
    return np.ascontiguousarray(entry)


def _curve(mode, pressures, steps, inv_pc, order, weight, nw_volume, pc_start):
    """(Pc, Sw, residual Sw) of the drainage from the engine's invasion order.

    `weight`: counted volume of each pore that is wetting at the start (0 for
    the others); `nw_volume`: the counted volume that is non-wetting at the
    start (m^3).
    """
    # Wetting volume left after each invasion of the order, as tail sums of
    # non-negative terms: monotone and within [0, 1] without any clipping.
    # take and compress: the same arrays as fancy and boolean indexing, faster.
    drained_w = np.take(weight, order)
    never = float(np.compress(~np.isfinite(inv_pc), weight).sum())
    tail = np.zeros(order.shape[0] + 1)
    tail[:-1] = np.cumsum(drained_w[::-1])[::-1]
    remaining = never + tail
    total = remaining[0] + nw_volume
    pcs = np.take(inv_pc, order)
    if mode == "continuous":
        if pcs.shape[0]:
            ends = np.flatnonzero(np.append(pcs[1:] != pcs[:-1], True)) + 1
        else:
            ends = np.zeros(0, dtype=np.int64)
        pc = pcs[ends - 1]
        sw = remaining[ends] / total
        if pc.shape[0] == 0 or pc[0] > pc_start:
            pc = np.concatenate(([pc_start], pc))
            sw = np.concatenate(([remaining[0] / total], sw))
    else:
        if pressures is None:
            end = float(pcs[-1]) if pcs.shape[0] else pc_start
            pressures = np.linspace(pc_start, max(end, pc_start), steps + 1)
        pc = np.asarray(pressures, dtype=np.float64)
        sw = remaining[np.searchsorted(pcs, pc, side="right")] / total
    return pc, sw, float(remaining[-1] / total)


def _initial_states(role, nw, cluster, at_start, cut_off_nw):
    """Phase codes at the start: the roles', the initial phases, and the
    clusters already cut off (found again from the connectivity)."""
    state = _role_states(role, nw)
    state[_cut_off_at_start(cluster, at_start)] = Phase.TRAPPED_WETTING
    state[cut_off_nw] = Phase.TRAPPED_NON_WETTING
    return state


def _role_states(role, nw):
    """Phase codes of the roles (interior pores wetting), then `nw` non-wetting."""
    state = np.take(
        np.array(
            [Phase.WETTING, Phase.NW_RESERVOIR, Phase.W_RESERVOIR, Phase.EXCLUDED], dtype=np.int8
        ),
        role,
    )
    state[nw] = Phase.NON_WETTING
    return state


def _cut_off_at_start(cluster, at_start):
    """Pores of the clusters (ids in `cluster`, -1 none) cut off at the start."""
    member = np.flatnonzero(cluster >= 0)
    return member[at_start[cluster[member]]]


def _final_states(initial, order, cluster, nw_cluster):
    # Only interior pores ever change: drained or reconnected (exactly the
    # pores of `order`), trapped wetting, or still cut off non-wetting.
    state = initial.copy()
    state[order] = Phase.NON_WETTING
    # By index: a boolean assignment of many pores is 4 times slower.
    state[np.flatnonzero(cluster >= 0)] = Phase.TRAPPED_WETTING
    state[nw_cluster >= 0] = Phase.TRAPPED_NON_WETTING
    return state


class _Start:
    """The initial state as the engines need it: nw (M,) bool, interior pores
    non-wetting at the start; pc_trap_w / pc_trap_nw (M,) the trapping Pc (Pa)
    of each pore in a trapped cluster of the previous displacement, NaN else;
    cut (T,) bool or None, throats snapped off between two non-wetting pores."""

    def __init__(self, nw, pc_trap_w, pc_trap_nw, cut=None):
        self.nw, self.pc_trap_w, self.pc_trap_nw, self.cut = nw, pc_trap_w, pc_trap_nw, cut


def _reentry(throats, entry, start, role, cut_off_nw, inv_pc, pc_start):
    """The snapped-off throats at the start (T,) and the Pc (Pa) at which the
    non-wetting phase enters each again (inf: not in this drainage): at its
    entry pressure, once one of its pores holds the linked non-wetting phase."""
    cut = _start_cut(start, throats, role)
    if not cut.any():
        return cut, np.full(throats.shape[0], np.inf)
    linked0 = (start.nw & ~cut_off_nw) | (role == _NW_RES)
    link_pc = np.where(linked0, pc_start, inv_pc)
    a, b = throats[:, 0], throats[:, 1]
    reentry = np.maximum(entry, np.minimum(link_pc[a], link_pc[b]))
    return cut, np.where(cut, reentry, np.inf)


def _start_cut(start, throats, role):
    """(T,) the snapped-off throats at the start that count: between two
    non-wetting pores."""
    if start.cut is None:
        return np.zeros(throats.shape[0], bool)
    nw = start.nw | (role == _NW_RES)
    return start.cut & nw[throats[:, 0]] & nw[throats[:, 1]]



_NW_CODES = np.array([Phase.NON_WETTING, Phase.TRAPPED_NON_WETTING, Phase.NW_RESERVOIR])
_W_CODES = np.array([Phase.WETTING, Phase.TRAPPED_WETTING, Phase.W_RESERVOIR])


def _initial(initial, bc, m, nt) -> _Start:
    nan = np.full(m, np.nan)
    if initial is None:
        return _Start(np.zeros(m, bool), nan, nan)
    pc_w, pc_nw = nan.copy(), nan.copy()
    if hasattr(initial, "state"):  # a result of a displacement
        codes = np.asarray(initial.state)
        previous = (
            (getattr(initial, "trapped", None), pc_w),
            (getattr(initial, "trapped_nw", None), pc_nw),
        )
        for clusters, out in previous:
            if clusters is not None and len(clusters):
                cl = np.asarray(clusters.pore_cluster)
                out[cl >= 0] = np.asarray(clusters.pc_trap)[cl[cl >= 0]]
    else:
        codes = np.asarray(initial)
    if codes.shape != (m,) or codes.dtype.kind not in "iu":
        raise ValueError(
            f"initial must be (M,) integer phase codes for the network's {m} pores "
            f"(or a result), got dtype {codes.dtype} and shape {codes.shape}"
        )
    interior = bc.interior
    nw_code = _is_code(codes, _NW_CODES)
    known = nw_code | _is_code(codes, _W_CODES)
    bad = np.flatnonzero(interior & ~known)
    if bad.size:
        raise ValueError(
            f"initial gives pores {bad[:8].tolist()} codes {codes[bad[:8]].tolist()}, which are no "
            "phase (EXCLUDED, or unknown), while the boundary conditions make them take part: "
            "give each such pore a wetting or a non-wetting code"
        )
    cut = getattr(initial, "cut", None)
    if cut is not None:
        cut = np.asarray(cut)
        if cut.shape != (nt,) or cut.dtype != np.bool_:
            raise ValueError(
                f"the initial state's cut throats must be ({nt},) bool, got {cut.dtype} {cut.shape}"
            )
    return _Start(interior & nw_code, pc_w, pc_nw, cut)


def _is_code(codes, members):
    """(M,) bool: codes among `members` (non-negative); by a table for int8
    codes, the dtype of every result's state (np.isin sorts)."""
    if codes.dtype != np.int8:
        return np.isin(codes, members)
    table = np.zeros(256, dtype=bool)
    table[members] = True
    return table[codes.view(np.uint8)]


def _carried(cluster, which, pc_trap):
    """Per cluster (C,): the trapping Pc its pores had before, where all of them
    had the same one; NaN otherwise, or for clusters not in `which`."""
    nc = which.shape[0]
    out = np.full(nc, np.nan)
    if nc == 0:
        return out
    member = cluster >= 0
    cl, v = cluster[member], pc_trap[member]
    lo = np.full(nc, np.inf)
    hi = np.full(nc, -np.inf)
    np.minimum.at(lo, cl, np.where(np.isnan(v), -np.inf, v))
    np.maximum.at(hi, cl, np.where(np.isnan(v), np.inf, v))
    same = which & (lo == hi) & np.isfinite(lo)
    out[same] = lo[same]
    return out


def _clusters(cluster, cluster_pc, volume, weight):
    # Over the member pores only, in ascending order: each cluster's sums add
    # its pores in the same order as a bincount over all pores would. No
    # cluster (often the non-wetting ones): no pass over the pores.
    nc = cluster_pc.shape[0]
    if nc == 0:
        sums, n_in = (np.zeros(0), np.zeros(0)), np.zeros(0, dtype=np.int64)
    else:
        member = np.flatnonzero(cluster >= 0)
        bins = np.take(cluster, member)
        sums = tuple(
            np.bincount(bins, weights=np.take(w, member), minlength=nc) for w in (volume, weight)
        )
        n_in = np.bincount(bins, minlength=nc).astype(np.int64)
    in_volume, in_counted = sums
    return TrappedClusters(
        pore_cluster=_frozen(cluster),
        pc_trap=_frozen(cluster_pc),
        volume=_frozen(in_volume),
        counted_volume=_frozen(in_counted),
        n_pores=_frozen(n_in),
    )


def _check_tie_rtol(value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"tie_rtol must be a number in [0, 1e-3), got {value!r}") from None
    if not 0.0 <= v < 1e-3:
        raise ValueError(
            f"tie_rtol must be in [0, 1e-3) (relative difference of equal thresholds), got {v!r}"
        )
    return v


def _check_mode(continuous, pressures, steps):
    if continuous not in (None, True, False):
        raise TypeError(f"continuous must be True, False or None, got {continuous!r}")
    if pressures is not None and steps is not None:
        raise ValueError("give either pressures or steps, not both")
    stepped = pressures is not None or steps is not None
    if continuous and stepped:
        raise ValueError(
            "continuous=True records every Haines jump: do not also give pressures or steps"
        )
    if continuous is False and not stepped:
        raise ValueError("continuous=False needs pressures (Pa) or steps (a number of steps)")
    if not stepped:
        return "continuous", None, None
    if steps is not None:
        if isinstance(steps, bool) or not isinstance(steps, numbers.Integral) or steps < 1:
            raise ValueError(f"steps must be a positive integer, got {steps!r}")
        return "stepped", None, int(steps)
    p = as_float_array(pressures, "pressures (Pa)", ndim=1)
    if p.shape[0] == 0:
        raise ValueError("pressures is empty: give at least one capillary pressure in Pa")
    if (p < 0).any():
        raise ValueError(
            f"pressures must be >= 0 Pa; negative at index {np.flatnonzero(p < 0)[:8].tolist()}"
        )
    if (np.diff(p) <= 0).any():
        i = int(np.flatnonzero(np.diff(p) <= 0)[0])
        raise ValueError(
            f"pressures must increase strictly (a drainage raises Pc); "
            f"pressures[{i + 1}] = {p[i + 1]!r} <= pressures[{i}] = {p[i]!r}"
        )
    return "stepped", p, None


def _check_window(window):
    if window is None:
        return None
    try:
        w = [float(v) for v in window]
    except (TypeError, ValueError):
        raise ValueError(
            f"window must be 6 numbers (x0, y0, z0, x1, y1, z1) in m, got {window!r}"
        ) from None
    if len(w) != 6:
        raise ValueError(
            f"window must be 6 numbers (x0, y0, z0, x1, y1, z1) in m, got {len(w)} numbers"
        )
    if not all(math.isfinite(v) for v in w):
        raise ValueError(f"window has NaN or infinite values: {w}")
    for a in range(3):
        if not w[a] < w[a + 3]:
            raise ValueError(
                f"window must have {'xyz'[a]}0 < {'xyz'[a]}1, got {w[a]!r} and {w[a + 3]!r}"
            )
    return tuple(w)


def _read_network(network):
    """Checks the network's arrays and returns them as the engine wants them, with
    the mean diameter (m, read once: it is computed on each access)."""
    # The mean diameter is computed on each access (a pass over the spheres):
    # read once, here, not also by hasattr.
    dbar = getattr(network, "mean_diameter", None)
    missing = [
        a
        for a in (
            "n_pores",
            "n_throats",
            "throat_pores",
            "pore_void_volume",
            "pore_centroid",
            "pore_walls",
            "mean_diameter",
            "entry_pressure",
        )
        if (dbar is None if a == "mean_diameter" else not hasattr(network, a))
    ]
    if missing:
        raise TypeError(
            f"network lacks {', '.join(missing)}: pass a tetrapore.PoreNetwork "
            "(PoreNetwork.from_packing(packing))"
        )
    m, nt = int(network.n_pores), int(network.n_throats)
    throats = np.ascontiguousarray(np.asarray(network.throat_pores, dtype=np.int64))
    if throats.shape != (nt, 2):
        raise ValueError(f"throat_pores must have shape ({nt}, 2), got {throats.shape}")
    if nt and (throats.min() < 0 or throats.max() >= m):
        raise ValueError(f"throat_pores has pore ids outside [0, {m})")
    volume = as_float_array(network.pore_void_volume, "pore_void_volume (m^3)", ndim=1)
    if volume.shape != (m,):
        raise ValueError(f"pore_void_volume must have shape ({m},), got {volume.shape}")
    if (volume < 0).any():
        raise ValueError("pore_void_volume has negative volumes")
    centroid = as_float_array(network.pore_centroid, "pore_centroid (m)", ndim=2, width=3)
    if centroid.shape[0] != m:
        raise ValueError(f"pore_centroid must have shape ({m}, 3), got {centroid.shape}")
    walls = np.asarray(network.pore_walls)
    if walls.shape != (m,):
        raise ValueError(f"pore_walls must have shape ({m},), got {walls.shape}")
    dbar = positive_number(float(dbar), "network.mean_diameter (m)")
    return m, nt, throats, volume, centroid, dbar
