"""The network as an OpenPNM 3 network (`PoreNetwork.to_openpnm`) and back (`from_openpnm`).

The way back gives what OpenPNM's arrays hold: a graph with pore volumes,
centroids, wall labels and throat entry pressures, enough for
`tetrapore.drainage`. It is not a `PoreNetwork`: that is the regular
triangulation of a sphere packing, and OpenPNM's arrays hold no spheres, so
the cross-sections behind imbibition (pore filling, snap-off), the corner
films and the flow conductances cannot be rebuilt from them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tetrapore._validation import contact_angle, positive_number
from tetrapore.network.network import SIGMA_WATER_AIR, WALLS, wall_bit


def _openpnm():
    try:
        import openpnm
    except ImportError:
        raise ImportError("to_openpnm needs OpenPNM 3: pip install openpnm") from None
    return openpnm


def to_openpnm(
    network,
    *,
    axis: str = "z",
    mu: float = 1e-3,
    sigma: float = SIGMA_WATER_AIR,
    conductances=None,
):
    """An OpenPNM 3 `Network` with the pores, throats and arrays of a network.

    Parameters
    ----------
    network : PoreNetwork
        The network (m).
    axis : {"x", "y", "z"}
        Axis of the ``pore.inlet`` (its low wall) and ``pore.outlet`` (its high wall) labels.
    mu : float
        Dynamic viscosity (Pa s) of ``throat.hydraulic_conductance``.
    sigma : float
        Interfacial tension (N/m) of ``throat.entry_pressure`` (at the network's contact angle).
    conductances : tetrapore.flow.Conductances, optional
        Throat conductances to export (then `mu` is theirs); computed with the defaults of
        `tetrapore.throat_conductances` otherwise.

    Returns
    -------
    openpnm.network.Network
        ``pore.coords`` (the region centroids, m), ``throat.conns`` (`throat_pores`),
        ``pore.volume`` (void, m^3), ``pore.region_volume`` (m^3), ``throat.area`` (void area
        of the section, m^2), ``throat.entry_pressure`` (Pa, inf where never entered),
        ``throat.hydraulic_conductance`` (m^3 / (Pa s)), ``throat.length`` (m), labels
        ``pore.xmin`` ... ``pore.zmax`` (pores touching each wall), ``pore.inlet`` and
        ``pore.outlet``; ``params`` ``tetrapore.sigma`` (N/m), ``tetrapore.theta`` (radians)
        and ``tetrapore.mean_diameter`` (m), which `from_openpnm` reads back.
    """
    from tetrapore.flow import throat_conductances
    from tetrapore.flow.conductance import check_network

    check_network(network)
    if axis not in ("x", "y", "z"):
        raise ValueError(f"axis={axis!r} is not known: use 'x', 'y' or 'z'")
    if conductances is None:
        conductances = throat_conductances(network, mu)
    elif len(conductances.conductance) != network.n_throats:
        raise ValueError("conductances are not those of this network: pass its own")
    op = _openpnm()
    pn = op.network.Network(
        coords=np.array(network.pore_centroid), conns=np.array(network.throat_pores)
    )
    pn["pore.volume"] = np.array(network.pore_void_volume)
    pn["pore.region_volume"] = np.array(network.pore_region_volume)
    pn["throat.area"] = np.array(network.throat_area)
    pn["throat.entry_pressure"] = network.entry_pressure(sigma, network.theta)
    pn["throat.hydraulic_conductance"] = np.array(conductances.conductance)
    pn["throat.length"] = np.array(conductances.length)
    for wall in WALLS:
        pn[f"pore.{wall}"] = np.array(network.touches(wall))
    pn["pore.inlet"] = np.array(network.touches(f"{axis}min"))
    pn["pore.outlet"] = np.array(network.touches(f"{axis}max"))
    pn.params["tetrapore.sigma"] = float(sigma)
    pn.params["tetrapore.theta"] = float(network.theta)
    pn.params["tetrapore.mean_diameter"] = float(network.mean_diameter)
    return pn


@dataclass(frozen=True, eq=False)
class OpenPNMNetwork:
    """A pore network read from OpenPNM arrays (`from_openpnm`): what drainage needs.

    Attributes
    ----------
    throat_pores : (T, 2) int64
    pore_void_volume : (M,) float64
        m^3.
    pore_centroid : (M, 3) float64
        m.
    pore_walls : (M,) uint8
        Wall bits as in `PoreNetwork.pore_walls`.
    mean_diameter : float
        Dbar of P* (m).
    throat_entry_pressure : (T,) float64
        Pa at `sigma` and `theta`; inf where never entered.
    sigma, theta : float
        N/m and radians of the entry pressures.
    """

    throat_pores: np.ndarray
    pore_void_volume: np.ndarray
    pore_centroid: np.ndarray
    pore_walls: np.ndarray
    mean_diameter: float
    throat_entry_pressure: np.ndarray
    sigma: float
    theta: float

    @property
    def n_pores(self) -> int:
        return len(self.pore_void_volume)

    @property
    def n_throats(self) -> int:
        return len(self.throat_pores)

    def touches(self, wall: str) -> np.ndarray:
        """(M,) bool: pores labelled with the wall ('xmin' ... 'zmax')."""
        return (self.pore_walls & wall_bit(wall)) != 0

    def entry_pressure(self, sigma: float = SIGMA_WATER_AIR, theta: float = 0.0) -> np.ndarray:
        """(T,) entry pressures (Pa) at sigma (N/m): the MS-P radius depends on theta only,
        so they scale with sigma; another theta needs the sections, which are not here."""
        sigma = positive_number(sigma, "sigma (N/m)")
        if contact_angle(theta) != self.theta:
            raise ValueError(
                f"these entry pressures are at theta = {self.theta:g} rad; a network read from "
                "OpenPNM has no cross-sections to compute them at another contact angle"
            )
        return self.throat_entry_pressure * (sigma / self.sigma)


def from_openpnm(pn, *, sigma=None, theta=None, mean_diameter=None) -> OpenPNMNetwork:
    """A network from an OpenPNM 3 `Network`'s arrays, for `tetrapore.drainage`.

    Parameters
    ----------
    pn : openpnm.network.Network
        Needs ``throat.conns``, ``pore.coords`` (m), ``pore.volume`` (m^3),
        ``throat.entry_pressure`` (Pa) and the wall labels ``pore.xmin`` ...
        ``pore.zmax`` (as `to_openpnm` writes them; a missing label is a wall no
        pore touches).
    sigma, theta, mean_diameter : float, optional
        Interfacial tension (N/m) and contact angle (radians) of the entry
        pressures and the Dbar of P* (m); default the ``tetrapore.*`` params
        that `to_openpnm` writes (required otherwise).

    Returns
    -------
    OpenPNMNetwork

    Raises
    ------
    ValueError
        For a missing array, wrong shapes, ids out of range, negative or
        non-finite volumes, NaN or negative entry pressures, or a missing
        parameter.
    """
    params = getattr(pn, "params", {})

    def param(value, key, check):
        if value is None:
            if key not in params:
                raise ValueError(f"{key} is not in the network's params: pass it as an argument")
            value = params[key]
        return check(value)

    sigma = param(sigma, "tetrapore.sigma", lambda v: positive_number(v, "sigma (N/m)"))
    theta = param(theta, "tetrapore.theta", contact_angle)
    dbar = param(
        mean_diameter, "tetrapore.mean_diameter", lambda v: positive_number(v, "mean_diameter (m)")
    )
    keys = set(pn.keys())
    for key in ("throat.conns", "pore.coords", "pore.volume", "throat.entry_pressure"):
        if key not in keys:
            raise ValueError(f"the OpenPNM network has no {key!r} array")
    conns = np.ascontiguousarray(pn["throat.conns"], dtype=np.int64)
    coords = np.ascontiguousarray(pn["pore.coords"], dtype=np.float64)
    volume = np.ascontiguousarray(pn["pore.volume"], dtype=np.float64)
    entry = np.ascontiguousarray(pn["throat.entry_pressure"], dtype=np.float64)
    m = len(volume)
    if coords.shape != (m, 3) or conns.ndim != 2 or conns.shape[1] != 2 or entry.shape != (
        len(conns),
    ):
        raise ValueError(
            f"shapes do not match: pore.coords {coords.shape}, pore.volume {volume.shape}, "
            f"throat.conns {conns.shape}, throat.entry_pressure {entry.shape}"
        )
    if len(conns) and not ((conns >= 0).all() and (conns < m).all()):
        raise ValueError(f"throat.conns holds pore ids outside 0..{m - 1}")
    if not (np.isfinite(volume).all() and (volume >= 0).all() and np.isfinite(coords).all()):
        raise ValueError("pore.volume must be finite and >= 0 and pore.coords finite")
    if not (entry >= 0).all():
        raise ValueError("throat.entry_pressure must be >= 0 Pa (inf where never entered)")
    walls = np.zeros(m, np.uint8)
    for wall in WALLS:
        key = f"pore.{wall}"
        if key in keys:
            walls |= np.where(np.asarray(pn[key], bool), wall_bit(wall), 0).astype(np.uint8)
    return OpenPNMNetwork(
        throat_pores=conns,
        pore_void_volume=volume,
        pore_centroid=coords,
        pore_walls=walls,
        mean_diameter=dbar,
        throat_entry_pressure=entry,
        sigma=sigma,
        theta=theta,
    )
