"""Periodic boxes: which axes wrap, and the ghost copies of the spheres near their faces.

A periodic axis has no walls: the box side is the period, and a sphere near
one face also lies, shifted by the period, beyond the opposite face. The
ghost copies stand for those images wherever a computation needs the spheres
around the box (pairs in contact, the triangulation of the pores).
"""

from __future__ import annotations

import itertools

import numpy as np

_NAMES = "xyz"

#: Most periods a ghost copy is shifted by (cpp/network/periodic_cells.h, kMaxImage).
MAX_IMAGE = 3


def periodic_axes(value) -> tuple[bool, bool, bool]:
    """The three flags of ``value``: a bool (all axes), axis names ("xy"), or three bools.

    Raises
    ------
    ValueError
        For anything else, naming the accepted forms.
    """
    if isinstance(value, (bool, np.bool_)):
        return (bool(value),) * 3
    if isinstance(value, str):
        names = value.lower()
        if set(names) <= set(_NAMES) and len(set(names)) == len(names):
            return tuple(a in names for a in _NAMES)
    else:
        try:
            flags = tuple(value)
        except TypeError:
            flags = ()
        if len(flags) == 3 and all(isinstance(f, (bool, np.bool_)) for f in flags):
            return tuple(bool(f) for f in flags)
    raise ValueError(
        f"periodic must be True/False, axis names such as 'xy', or three booleans, got {value!r}"
    )


def axis_names(periodic) -> str:
    """The names of the periodic axes, e.g. "xy" ("" for none)."""
    return "".join(a for a, p in zip(_NAMES, periodic, strict=True) if p)


def ghost_copies(centres, radii, box, periodic, margin: float):
    """The spheres and their copies shifted by one period that reach within `margin` of the box.

    Parameters
    ----------
    centres : (N, 3) float ndarray
        Sphere centres inside the box (m).
    radii : (N,) float ndarray
        Radii (m).
    box : (2, 3) float ndarray
        Box corners (m); its sides along the periodic axes are the periods.
    periodic : three bools
        The axes that wrap.
    margin : float
        How far beyond the faces of the periodic axes copies are kept (m),
        measured to their centres (copies up to `MAX_IMAGE` periods out).

    Returns
    -------
    centres : (V, 3) float64
        The spheres first (V >= N, rows 0..N-1 are `centres`), then the copies.
    radii : (V,) float64
    sphere : (V,) int64
        The sphere each row is a copy of.
    image : (V, 3) int64
        The shift of each row in periods along each axis.

    Notes
    -----
    O(N (2 m + 1)^k) for k periodic axes and copies m periods out (m = 1
    whenever the margin is below a period). The copies are listed by image,
    then by sphere, so the output depends on nothing but the input order.
    """
    centres = np.asarray(centres, dtype=np.float64)
    radii = np.asarray(radii, dtype=np.float64)
    lo, hi = np.asarray(box[0], float), np.asarray(box[1], float)
    length = hi - lo
    n = len(radii)
    reach = [min(MAX_IMAGE, int(np.ceil(margin / length[a]))) for a in range(3)]
    choices = [range(-reach[a], reach[a] + 1) if periodic[a] else (0,) for a in range(3)]
    out_c, out_r, out_s, out_i = [centres], [radii], [np.arange(n)], [np.zeros((n, 3), np.int64)]
    for shift in itertools.product(*choices):
        if not any(shift):
            continue
        s = np.array(shift, dtype=np.int64)
        moved = centres + s * length
        near = np.ones(n, dtype=bool)
        for a in range(3):
            if s[a] < 0:
                near &= moved[:, a] >= lo[a] - margin
            elif s[a] > 0:
                near &= moved[:, a] <= hi[a] + margin
        idx = np.flatnonzero(near)
        out_c.append(moved[idx])
        out_r.append(radii[idx])
        out_s.append(idx)
        out_i.append(np.broadcast_to(s, (len(idx), 3)))
    return (
        np.ascontiguousarray(np.concatenate(out_c)),
        np.ascontiguousarray(np.concatenate(out_r)),
        np.concatenate(out_s).astype(np.int64),
        np.ascontiguousarray(np.concatenate(out_i)).astype(np.int64),
    )


def grown_box(box, periodic, margin: float) -> np.ndarray:
    """The box grown by `margin` (m) beyond both faces of each periodic axis."""
    grow = np.where(np.asarray(periodic, bool), float(margin), 0.0)
    return np.array([box[0] - grow, box[1] + grow])
