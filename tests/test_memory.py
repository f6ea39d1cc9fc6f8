"""Freed memory kept for reuse during displacements (tetrapore._memory)."""

import numpy as np
import pytest

import tetrapore as tp
from test_displacement_bruteforce import initial_state, random_network, roles
from tetrapore import _core
from tetrapore._memory import freed_memory_kept


def _stretches():
    """Stretches under way, read by opening and closing one more."""
    depth = _core.keep_freed_memory(True) - 1
    _core.keep_freed_memory(False)
    return depth


def test_stretches_nest_and_end():
    assert _stretches() == 0
    with freed_memory_kept():
        assert _stretches() == 1
        with freed_memory_kept():
            assert _stretches() == 2
        assert _stretches() == 1
    assert _stretches() == 0
    with pytest.raises(RuntimeError, match="without a stretch"):
        _core.keep_freed_memory(False)


def test_a_failing_cycle_ends_its_stretch():
    net = random_network(5)
    with pytest.raises(ValueError, match="sigma"):
        tp.cycle(net, [1e3, 0.0], sigma=-1.0)
    assert _stretches() == 0


def test_kept_memory_changes_no_result():
    # The same drainage from a state with cut-off clusters outside and inside
    # a stretch, after earlier calls in it freed their arrays for reuse: the
    # same bits. Fresh pages from the system are zeros and reused ones are
    # not, so an engine that read memory it had not written would differ.
    net = random_network(11, m=4000)
    role = roles(net, "open").astype(np.uint8)
    nw0 = initial_state(net, 3, role).astype(np.uint8)
    args = (net.throat_pores, net.pe, role, nw0, None, 0.0, 1e-9)
    outside = _core.drainage(*args)
    with freed_memory_kept():
        for _ in range(2):
            inside = _core.drainage(*args)
            del inside["order"]  # freed within the stretch, reused by the next call
        inside = _core.drainage(*args)
    assert inside.keys() == outside.keys()
    for k in outside:
        np.testing.assert_array_equal(inside[k], outside[k], err_msg=k)
