"""Geometry derived from a network once and kept while the network lives.

A capillary cycle asks for the same imbibition thresholds at every
imbibition branch; their geometry (ring meeting, snap-off radii) costs more
than the displacement itself. They depend only on the network and the
contact angle, so they are kept here, keyed by the network object (weakly:
nothing outlives the network, and nothing is pickled with it).
"""

from __future__ import annotations

import weakref

import numpy as np

from tetrapore import _core

_store: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

#: Entries kept per network (different contact angles or kinds); oldest go first.
_PER_NETWORK = 8


def derived(network, key: tuple, compute):
    """`compute()` for (`network`, `key`), computed once; arrays come back read-only.

    Objects that cannot be weakly referenced are computed every time.
    """
    try:
        entries = _store.setdefault(network, {})
    except TypeError:
        return compute()
    if key not in entries:
        value = compute()
        for a in value if isinstance(value, tuple) else (value,):
            a.flags.writeable = False
        if len(entries) >= _PER_NETWORK:
            entries.pop(next(iter(entries)))
        entries[key] = value
    return entries[key]


def packing_kernel(network, kernel: str, vertices, *args, threads: int):
    """`_core.<kernel>(centres, radii, box, vertices, *args, threads)` on the network's
    vertices (`PoreNetwork.vertex_centres`), kept by `derived` under (kernel, *args):
    the thread count does not change the result."""
    return derived(
        network,
        (kernel, *args),
        lambda: getattr(_core, kernel)(
            network.vertex_centres,
            np.ascontiguousarray(network.vertex_radii),
            np.ascontiguousarray(network.vertex_box),
            np.ascontiguousarray(vertices),
            *args,
            threads,
        ),
    )
