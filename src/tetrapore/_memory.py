"""Freed memory kept for reuse while a capillary cycle runs.

Each displacement of a large network allocates and frees arrays of tens to
hundreds of MB. The C library gives each such array fresh pages from the
system, which the kernel faults in and zeroes one by one: on this project's
benchmark machine that was a third of a 1e6-sphere cycle's time. Inside
`freed_memory_kept` the process keeps what it frees, and the displacements
of a cycle reuse what the ones before freed; when the outermost one ends,
the usual policy returns and the free memory goes back to the system. A
single displacement gains nothing (it has nothing to reuse, and the return
costs), so only `tetrapore.cycle` uses it. It changes no result, only where
memory comes from (glibc only; elsewhere it does nothing).
"""

from __future__ import annotations

import contextlib

from tetrapore import _core


@contextlib.contextmanager
def freed_memory_kept():
    """Context (and decorator) within which freed memory stays with the process."""
    _core.keep_freed_memory(True)
    try:
        yield
    finally:
        _core.keep_freed_memory(False)
