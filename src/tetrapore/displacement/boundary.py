"""Boundary conditions of a displacement: the reservoirs and the pores that take no part."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Pore roles of the compiled engine (cpp/displacement/pore_roles.h).
_INTERIOR, _NW_RES, _W_RES, _EXCLUDED = 0, 1, 2, 3

_AXES = {0: 0, 1: 1, 2: 2, "x": 0, "y": 1, "z": 2}


def check_axis(axis) -> int:
    """Axis index 0, 1 or 2 of ``axis`` (0, 1, 2 or "x", "y", "z")."""
    if isinstance(axis, str):
        axis = axis.lower()
    if isinstance(axis, bool) or axis not in _AXES:
        raise ValueError(f"axis must be 0, 1, 2 or 'x', 'y', 'z', got {axis!r}")
    return _AXES[axis]


def check_choice(value, name, choices):
    """``value`` if it is one of ``choices``, else a ValueError naming them."""
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")
    return value


@dataclass(frozen=True, eq=False)
class BoundaryConditions:
    """Which pores hold the reservoirs of a displacement, and which take no part.

    Reservoir pores keep their phase throughout and are not counted in the
    saturation; excluded pores neither conduct, nor are invaded, nor count.

    Attributes
    ----------
    nw_reservoir : (M,) bool ndarray
        Pores linked to the non-wetting reservoir (the inlet).
    w_reservoir : (M,) bool ndarray
        Pores linked to the wetting reservoir (the outlet); disjoint from
        `nw_reservoir`.
    excluded : (M,) bool ndarray
        Pores that take no part (closed side walls); disjoint from both.
    reservoirs_meet : bool
        The two reservoirs share a pore (a pore touching both walls, counted
        as an inlet pore): the non-wetting phase breaks through at Pc = 0.
    axis : int or None
        Axis of the flow (0, 1, 2) when built from the walls.
    inlet : {"high", "low"} or None
        Wall of `axis` where the non-wetting phase enters, when built from the walls.
    sides : {"open", "closed"} or None
        Side walls, when built from the walls.
    """

    nw_reservoir: np.ndarray
    w_reservoir: np.ndarray
    excluded: np.ndarray
    reservoirs_meet: bool = False
    axis: int | None = None
    inlet: str | None = None
    sides: str | None = None

    def __post_init__(self):
        masks = {}
        for name in ("nw_reservoir", "w_reservoir", "excluded"):
            a = np.asarray(getattr(self, name))
            if a.ndim != 1 or a.dtype != np.bool_:
                raise ValueError(
                    f"{name} must be a 1-D boolean array (one flag a pore), "
                    f"got dtype {a.dtype} and shape {a.shape}"
                )
            a = np.array(a, copy=True)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
            masks[name] = a
        m = masks["nw_reservoir"].shape[0]
        if any(a.shape[0] != m for a in masks.values()):
            shapes = ", ".join(f"{k} {v.shape[0]}" for k, v in masks.items())
            raise ValueError(f"the masks must have one flag a pore, got lengths {shapes}")
        for a, b in (("nw_reservoir", "w_reservoir"), ("nw_reservoir", "excluded"),
                     ("w_reservoir", "excluded")):
            both = np.flatnonzero(masks[a] & masks[b])
            if both.size:
                raise ValueError(
                    f"pores {both[:8].tolist()} are both {a} and {b}; a pore has one role"
                )
        if not masks["nw_reservoir"].any():
            raise ValueError("no pore is in the non-wetting reservoir (the inlet is empty)")
        if not masks["w_reservoir"].any():
            raise ValueError("no pore is in the wetting reservoir (the outlet is empty)")

    @classmethod
    def from_walls(cls, network, axis="z", inlet: str = "high", sides: str = "open"):
        """The reservoirs at two opposite walls of the box, the side walls open or closed.

        Parameters
        ----------
        network : PoreNetwork or any object with ``pore_walls`` (M,) uint8
            (bit 2*axis + side, side 0 low / 1 high).
        axis : {0, 1, 2, "x", "y", "z"}
            Axis of the flow (default z).
        inlet : {"high", "low"}
            Wall of `axis` where the non-wetting phase enters (default high:
            from the top). The pores touching it hold the non-wetting
            reservoir, those touching the opposite wall the wetting one; a
            pore touching both is an inlet pore and the reservoirs meet.
        sides : {"open", "closed"}
            Open: pores touching the four side walls are ordinary pores.
            Closed: those that are not reservoir pores are excluded. Periodic
            axes have no side walls: their faces are neither.
        """
        axis = check_axis(axis)
        inlet = check_choice(inlet, "inlet", ("high", "low"))
        sides = check_choice(sides, "sides", ("open", "closed"))
        if getattr(network, "periodic", (False,) * 3)[axis]:
            raise ValueError(
                f"the network is periodic along {'xyz'[axis]}, so it has no inlet and outlet "
                "walls there; choose a walled axis for the displacement"
            )
        walls = np.asarray(network.pore_walls).astype(np.uint8)
        hi_bit, lo_bit = 1 << (2 * axis + 1), 1 << (2 * axis)
        in_bit, out_bit = (hi_bit, lo_bit) if inlet == "high" else (lo_bit, hi_bit)
        side_mask = 0x3F & ~(hi_bit | lo_bit)
        at_in = (walls & in_bit) != 0
        at_out = (walls & out_bit) != 0
        name = f"{'xyz'[axis]}-{inlet}"
        if not at_in.any():
            raise ValueError(
                f"no pore touches the inlet wall ({name}): the network has no non-wetting "
                "reservoir; check pore_walls or choose another axis/inlet"
            )
        w_res = at_out & ~at_in  # the inlet wins for a pore touching both
        if not w_res.any():
            raise ValueError(
                "no pore touches the outlet wall (opposite the inlet) without also touching "
                "the inlet: the network has no wetting reservoir; check pore_walls"
            )
        excluded = np.zeros(walls.shape[0], dtype=bool)
        if sides == "closed":
            excluded = ((walls & side_mask) != 0) & ~at_in & ~at_out
        return cls(
            at_in,
            w_res,
            excluded,
            reservoirs_meet=bool((at_in & at_out).any()),
            axis=axis,
            inlet=inlet,
            sides=sides,
        )

    @property
    def n_pores(self) -> int:
        return int(self.nw_reservoir.shape[0])

    @property
    def interior(self) -> np.ndarray:
        """(M,) bool: pores that can change phase and are counted."""
        return ~(self.nw_reservoir | self.w_reservoir | self.excluded)

    def roles(self) -> np.ndarray:
        """(M,) uint8 role codes of the compiled engine."""
        role = np.full(self.n_pores, _INTERIOR, dtype=np.uint8)
        role[self.w_reservoir] = _W_RES
        role[self.nw_reservoir] = _NW_RES
        role[self.excluded] = _EXCLUDED
        return role
