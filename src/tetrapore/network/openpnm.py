"""The network as an OpenPNM 3 network (`PoreNetwork.to_openpnm`)."""

from __future__ import annotations

import numpy as np

from tetrapore.network.network import SIGMA_WATER_AIR, WALLS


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
        ``pore.outlet``.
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
    return pn
