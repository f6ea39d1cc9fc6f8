"""Quasi-static imbibition with trapping of the non-wetting phase, on a pore network."""

from __future__ import annotations

import time

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.displacement._drainage import (
    TIE_RTOL,
    _boundary,
    _carried,
    _check_mode,
    _check_tie_rtol,
    _check_window,
    _clusters,
    _common_fields,
    _counted,
    _cut_off_at_start,
    _initial,
    _read_network,
    _role_states,
    _start_cut,
)
from tetrapore.displacement.imbibition_result import ImbibitionResult
from tetrapore.displacement.phases import Phase
from tetrapore.displacement.result import _frozen


def imbibition(
    network,
    initial,
    sigma: float = 0.0728,
    theta: float = 0.0,
    *,
    pc_start: float | None = None,
    criterion: str = "rings",
    films: bool = True,
    snap_off: bool | None = None,
    pressures=None,
    steps: int | None = None,
    continuous: bool | None = None,
    window=None,
    sides: str | None = None,
    axis=None,
    inlet: str | None = None,
    boundary=None,
    tie_rtol: float = TIE_RTOL,
    threads: int = 0,
) -> ImbibitionResult:
    """Imbibition from a drained state: Pc falls and the wetting phase comes back.

    As Pc falls from `pc_start`, a non-wetting pore linked to the inlet fills
    when Pc drops to its filling threshold (`criterion`) and the wetting
    phase reaches it. With `films` (the default, the usual assumption for
    water-wet bead packs) the wetting phase stays connected through the
    corner films and pendular rings that drainage left behind, so it reaches
    every pore, and the non-wetting thread in a throat between two linked
    non-wetting pores snaps off at its snap-off threshold. Without films it
    reaches a pore only through a throat from a pore it fills that is linked
    to the outlet, a wetting cluster cut off at the start keeps its volume
    until a pore next to it fills, and nothing snaps off. A non-wetting
    cluster cut off from the inlet keeps its volume and never fills: the
    residual non-wetting saturation. Thresholds within `tie_rtol` of each
    other are one event (the tie rule of `drainage`, with Pc falling);
    trapping is applied after every event. O(N log N) in the number of pores.

    Parameters
    ----------
    network : PoreNetwork
    initial : DrainageResult, or (M,) array_like of Phase codes
        The state to start from: a result (its final state; its pressure at
        the end is the default `pc_start`; its cut-off non-wetting clusters
        keep their trapping Pc) or phase codes as for `drainage`. Trapped
        wetting clusters rejoin the wetting phase through the films (with
        `films`), or when the advancing wetting phase meets them.
    sigma : float
        Interfacial tension, N/m.
    theta : float
        Contact angle through the wetting phase, radians, in [0, pi/2).
    pc_start : float, optional
        Pc at the start (Pa). Default: the last recorded Pc of `initial`
        when it is a result; required with phase codes.
    criterion : {"rings", "inscribed", "yade"}
        Pore-filling threshold, see `tetrapore.network.pore_filling`.
    films : bool
        Whether the wetting phase reaches every pore along corner films and
        pendular rings (True), or only through the pores it fills (False).
    snap_off : {"rings", "section"} or bool, optional
        Whether and how throats snap off (see `tetrapore.network.snap_off`):
        "rings" (the pendular rings of the throat meet; True means this),
        "section" (corner arcs of the MS-P cross-section), False: never.
        Default: "rings" with films, never without (snap-off needs films:
        the wetting phase swells in the throat's corners).
    pressures : (K,) array_like of float, optional
        Stepped mode at these capillary pressures (Pa, strictly decreasing,
        at most `pc_start`).
    steps : int, optional
        Stepped mode with `steps` uniform steps from `pc_start` down to 0.
    continuous : bool, optional
        Record every event (the default when neither pressures nor steps).
    window, sides, axis, inlet, boundary, tie_rtol, threads
        As in `drainage`.

    Returns
    -------
    ImbibitionResult
    """
    t0 = time.perf_counter()
    sigma = positive_number(sigma, "sigma (N/m)")
    theta = contact_angle(theta)
    tie_rtol = _check_tie_rtol(tie_rtol)
    threads = check_threads(threads)
    snap_off = _check_films(films, snap_off)
    m, nt, throats, volume, centroid, dbar = _read_network(network)
    bc = _boundary(network, m, boundary, sides, axis, inlet)
    win = _check_window(window)
    role = bc.roles()
    counted, weight = _counted(bc, volume, centroid, win)
    start = _initial(initial, bc, m, nt)
    pc_start = _pc_start(pc_start, initial)
    mode, pressures, steps = _check_falling_mode(continuous, pressures, steps, pc_start)
    fill, is_open, snap = _thresholds(network, sigma, theta, criterion, snap_off, threads)
    t1 = time.perf_counter()

    out = _core.imbibition(
        throats,
        is_open,
        snap,
        role,
        fill,
        start.nw.view(np.uint8),
        None if start.cut is None else start.cut.view(np.uint8),
        pc_start,
        tie_rtol,
        films,
        threads=threads,
    )
    t2 = time.perf_counter()
    filling, order, cluster = out["filling_pc"], out["order"], out["cluster"]
    cluster_pc = out["cluster_pc"].copy()
    at_start = out["cluster_at_start"].astype(bool)
    cluster_pc[at_start] = _carried(cluster, at_start, start.pc_trap_nw)[at_start]
    trapped_nw = _clusters(cluster, cluster_pc, volume, weight)
    w_cluster, rejoin_pc = out["w_cluster"], out["w_rejoin_pc"]
    every = np.ones(rejoin_pc.shape[0], bool)
    trapped_w = _clusters(w_cluster, _carried(w_cluster, every, start.pc_trap_w), volume, weight)

    state0 = _role_states(role, start.nw)
    state0[_cut_off_at_start(cluster, at_start)] = Phase.TRAPPED_NON_WETTING
    state0[w_cluster >= 0] = Phase.TRAPPED_WETTING
    state = state0.copy()
    state[order] = Phase.WETTING
    state[cluster >= 0] = Phase.TRAPPED_NON_WETTING
    joined = np.flatnonzero(w_cluster >= 0)
    state[joined[np.isfinite(rejoin_pc[w_cluster[joined]])]] = Phase.WETTING

    pc, sw = _curve(mode, pressures, steps, pc_start, filling, order, weight, start.nw)
    nw_end = np.isin(state, (Phase.NON_WETTING, Phase.TRAPPED_NON_WETTING))
    residual_nw = float(weight[nw_end].sum()) / float(weight.sum())
    t3 = time.perf_counter()
    return ImbibitionResult(
        pc=_frozen(pc),
        p_star=_frozen(pc * dbar / sigma),
        sw=_frozen(sw),
        mode=mode,
        filling_pc=_frozen(filling),
        snap_pc=_frozen(out["snap_pc"]),
        state=_frozen(state),
        initial_state=_frozen(state0),
        initial_cut=_frozen(_start_cut(start, throats, role)),
        trapped=trapped_w,
        rejoin_pc=_frozen(rejoin_pc),
        trapped_nw=trapped_nw,
        residual_nw=residual_nw,
        counted=_frozen(counted),
        pore_volume=_frozen(volume),
        criterion=criterion,
        films=films,
        snap_off=snap_off,
        **_common_fields(network, bc, win, sigma, theta, pc_start, (t0, t1, t2, t3), dbar),
    )


def _thresholds(network, sigma, theta, criterion, snap_off, threads):
    """The pores' filling pressures (Pa), the open throats (uint8) and their snap-off
    pressures (Pa), each kept for the network (`_derived`) under what it depends on:
    the branches of a cycle ask for the same ones, an imbibition without films after
    one with them for the same filling pressures, and at 6e6 pores they cost 0.6 s
    (snap-off) to 1.2 s (filling) a call."""
    from tetrapore.network._derived import derived
    from tetrapore.network.pore_filling import filling_pressure
    from tetrapore.network.snap_off import snap_off_pressure

    def contiguous(f):
        return lambda: np.ascontiguousarray(f())

    fill = derived(
        network,
        ("imbibition filling", sigma, theta, criterion),
        contiguous(lambda: filling_pressure(network, sigma, theta, criterion, threads=threads)),
    )
    is_open = derived(
        network,
        ("imbibition open throats", sigma, theta),
        contiguous(lambda: np.isfinite(network.entry_pressure(sigma, theta)).view(np.uint8)),
    )
    if snap_off == "off":
        return fill, is_open, np.full(len(is_open), -np.inf)
    snap = derived(
        network,
        ("imbibition snap-off", sigma, theta, snap_off),
        contiguous(lambda: snap_off_pressure(network, sigma, theta, snap_off, threads=threads)),
    )
    return fill, is_open, snap


def _check_films(films, snap_off) -> str:
    """The snap-off model ("rings", "section" or "off"; default "rings" with
    films, "off" without), checked against `films`."""
    from tetrapore.network.snap_off import MODELS

    if not isinstance(films, bool):
        raise TypeError(f"films must be True or False, got {films!r}")
    if snap_off is None:
        return "rings" if films else "off"
    if snap_off is False:
        return "off"
    model = "rings" if snap_off is True else snap_off
    if model not in MODELS:
        raise ValueError(
            f"snap_off must be True, False, None or one of {', '.join(map(repr, MODELS))}, "
            f"got {snap_off!r}"
        )
    if not films:
        raise ValueError(
            f"snap_off={snap_off!r} needs films=True: snap-off is the swelling of the wetting "
            "phase in a throat's corners, which only films supply; drop snap_off or set films=True"
        )
    return model


def _pc_start(pc_start, initial) -> float:
    if pc_start is None:
        if not hasattr(initial, "pc"):
            raise ValueError(
                "pc_start (Pa) is needed when the initial state is given as phase codes: "
                "the capillary pressure the imbibition starts from"
            )
        pc_start = float(initial.pc[-1]) if len(initial.pc) else 0.0
    v = float(pc_start)
    if not np.isfinite(v):
        raise ValueError(f"pc_start must be a finite capillary pressure in Pa, got {pc_start!r}")
    return v


def _check_falling_mode(continuous, pressures, steps, pc_start):
    """Like drainage's, with the pressures falling from pc_start."""
    if pressures is None:
        return _check_mode(continuous, None, steps)
    if steps is not None:
        raise ValueError("give either pressures or steps, not both")
    if continuous:
        raise ValueError(
            "continuous=True records every event: do not also give pressures or steps"
        )
    p = np.asarray(pressures, dtype=np.float64)
    if p.ndim != 1 or p.shape[0] == 0 or not np.isfinite(p).all():
        raise ValueError("pressures must be one or more finite capillary pressures in Pa")
    if (np.diff(p) >= 0).any():
        raise ValueError("pressures must decrease strictly (an imbibition lowers Pc)")
    if p[0] > pc_start:
        raise ValueError(f"pressures must start at or below pc_start = {pc_start!r} Pa")
    return "stepped", p, None


def _curve(mode, pressures, steps, pc_start, filling, order, weight, nw0):
    """(Pc, Sw) of the imbibition, Pc falling, from the engine's filling order."""
    total = float(weight.sum())
    gained = np.cumsum(weight[order])
    sw0 = float(weight[~nw0].sum())
    pcs = filling[order]
    if mode == "continuous":
        if pcs.shape[0]:
            ends = np.flatnonzero(np.append(pcs[1:] != pcs[:-1], True))
            pc = np.concatenate(([pc_start], pcs[ends]))
            sw = np.concatenate(([sw0], sw0 + gained[ends])) / total
            if pc[1] == pc_start:  # the first event happens at the start
                pc, sw = pc[1:], sw[1:]
        else:
            pc, sw = np.array([pc_start]), np.array([sw0 / total])
        return pc, sw
    if pressures is None:
        pressures = np.linspace(pc_start, 0.0, steps + 1)
    pc = np.asarray(pressures, dtype=np.float64)
    # Pores filled at Pc >= p: filling_pc is falling along the order.
    k = np.searchsorted(-pcs, -pc, side="right")
    sw = (sw0 + np.concatenate(([0.0], gained))[k]) / total
    return pc, sw
