"""The drainage graph kept while a capillary cycle runs.

Every drainage of a cycle ranks the same entry pressures of the same network
under the same boundary conditions: the same graph (the throats sorted by
threshold, their levels, the pores' adjacency), a quarter of a primary
drainage's time to build. Inside `drainage_graph_kept` the first drainage
keeps it and the later ones reuse it; the engine fingerprints its inputs, so
a drainage with other entry pressures or excluded pores builds its own
graph and keeps that instead. It changes no result. The graph holds about
34 bytes a throat (410 MB for the 1.2e7 throats of a 1e6-sphere network)
until the context ends, through the imbibitions in between; `tetrapore.cycle`
opens it only when a drainage follows the first.
"""

from __future__ import annotations

import contextlib
import contextvars

from tetrapore import _core

_KEPT = contextvars.ContextVar("tetrapore_kept_drainage_graph", default=None)


@contextlib.contextmanager
def drainage_graph_kept(keep: bool = True):
    """Context within which drainages keep and reuse their graph (if `keep`)."""
    if not keep:
        yield
        return
    token = _KEPT.set(_core.KeptDrainageGraph())
    try:
        yield
    finally:
        _KEPT.reset(token)


def kept_drainage_graph():
    """The graph kept by the innermost `drainage_graph_kept` of this thread, or None."""
    return _KEPT.get()
