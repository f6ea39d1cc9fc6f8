"""Every function of the compiled core checks its arguments (issue 8, section 3).

Bad arrays (wrong shape, length, dtype, non-arrays, NaN, ids out of range)
raise ValueError naming the function and the argument, before the kernel
reads any of them. A scalar of the wrong Python type (a string for theta) is
refused by nanobind itself with a TypeError that shows the expected signature.
"""

import math

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import _core

# Functions without array arguments, checked where they are used.
NOT_HERE = {
    "keep_freed_memory",  # tests/test_memory.py
    "KeptDrainageGraph",  # no arguments; tests/test_displacement_kept_graph.py
}


@pytest.fixture(scope="module")
def net():
    p = tp.fcc_packing(2, radius=0.5e-3)
    c, r, box = p.centres, p.radii, np.ascontiguousarray(p.box)
    cells, nbrs, _ = _core.regular_triangulation(c, r, box)
    pores, facets, walls = _core.network_topology(cells, nbrs)
    centroid = _core.pore_geometry(c, r, box, cells, 1)[2]
    return {"c": c, "r": r, "box": box, "cells": cells, "nbrs": nbrs, "facets": facets,
            "pores": pores, "walls": walls, "centroid": centroid}


def _periodic(n, *, cells=None, nbrs=None, sphere=None, image=None):
    """Arguments of periodic_cells on the fixture's (walled) triangulation."""
    v = len(n["r"])
    return (
        n["cells"] if cells is None else cells,
        n["nbrs"] if nbrs is None else nbrs,
        np.arange(v) if sphere is None else sphere,
        np.zeros((v, 3), np.int64) if image is None else image,
        (True, True, False),
    )


def _with(a, index, value, dtype=None):
    out = np.array(a, dtype=dtype)
    out[index] = value
    return out


def _swap_first_neighbours(nbrs):
    """Neighbours still symmetric but across the wrong facets."""
    out = nbrs.copy()
    row = int(np.nonzero((out[:, 0] >= 0) & (out[:, 1] >= 0))[0][0])
    out[row, [0, 1]] = out[row, [1, 0]]
    return out


def _self_neighbour(nbrs):
    out = nbrs.copy()
    out[0, 0] = 0
    return out


def _asymmetric(nbrs):
    out = nbrs.copy()
    row = int(np.nonzero(out[:, 0] >= 0)[0][0])
    out[row, 0] = (out[row, 0] + 1) % len(out)
    return out


def _edges(n, **changed):
    """Arguments of drained_edges, some of them changed."""
    args = {"cells": n["cells"], "c": n["c"], "r": n["r"],
            "drained": np.ones(len(n["cells"]), np.uint8), "max_gap": math.inf}
    args.update(changed)
    return args["cells"], args["c"], args["r"], args["drained"], args["max_gap"]


def _sections(t=2):
    """Three touching unit circles (m), a valid section."""
    s = np.zeros((t, 3, 6))
    for i, (x, y) in enumerate([(0.0, 0.0), (2.0, 0.0), (1.0, math.sqrt(3.0))]):
        s[:, i, 1:4] = (x, y, 1.0)
    return s


def _films_r(n):
    """A meniscus radius (m) for every facet of the network fixture."""
    return np.full(len(n["facets"]), 1e-5)


def _graph(**change):
    """A chain inlet - pore - pore - outlet: throat_pores, entry_pc, role, initial_nw,
    initial_cut, pc_start, tie_rtol."""
    args = {
        "tp": np.array([[0, 1], [1, 2], [2, 3]], dtype=np.int64),
        "pe": np.array([1.0, 2.0, 3.0]),
        "role": np.array([1, 0, 0, 2], dtype=np.uint8),
        "nw": None,
        "cut": None,
        "pc_start": 0.0,
        "rtol": 1e-9,
    }
    args.update(change)
    return tuple(args.values())


def _imb(**change):
    """The chain drained: throat_pores, throat_open, snap_pc, role, fill_pc, initial_nw,
    initial_cut, pc_start, tie_rtol, films."""
    args = {
        "tp": np.array([[0, 1], [1, 2], [2, 3]], dtype=np.int64),
        "open": np.ones(3, np.uint8),
        "snap": np.array([100.0, 50.0, -np.inf]),
        "role": np.array([1, 0, 0, 2], dtype=np.uint8),
        "fill": np.array([0.0, 200.0, 300.0, 0.0]),
        "nw": np.array([0, 1, 1, 0], dtype=np.uint8),
        "cut": None,
        "pc_start": 500.0,
        "rtol": 1e-9,
        "films": True,
    }
    args.update(change)
    return tuple(args.values())


def _shares(n, **change):
    """Arguments of throat_shares, one of them changed."""
    args = {"c": n["c"], "r": n["r"], "box": n["box"], "centroid": n["centroid"],
            "walls": n["walls"], "pores": n["pores"], "facets": n["facets"], "threads": 1}
    args.update(change)
    return tuple(args.values())


def _loads(n, **change):
    """Arguments of pressure_loads, one of them changed."""
    args = {"c": n["c"], "r": n["r"], "box": n["box"], "cells": n["cells"], "nbrs": n["nbrs"],
            "p": np.ones(len(n["cells"])), "threads": 1}
    args.update(change)
    return tuple(args.values())


def _rings(**change):
    """Arguments of pendular_rings (two touching unit spheres), one of them changed."""
    args = {"ri": np.ones(2), "rj": np.ones(2), "d": np.full(2, 2.0), "k": np.full(2, 10.0),
            "theta": 0.0, "sigma": 0.07, "threads": 1}
    args.update(change)
    return tuple(args.values())


def _sections_of(n):
    """The facets with a sphere (a section) and their pores."""
    keep = (n["facets"] >= 0).any(axis=1)
    return n["facets"][keep], n["pores"][keep]


def _menisci(n, **change):
    """Arguments of meniscus_loads (the throats with a sphere, pore 0 drained), one of them
    changed."""
    facets, pores = _sections_of(n)
    m = len(n["centroid"])
    args = {"c": n["c"], "r": n["r"], "box": n["box"], "facets": facets,
            "pores": pores, "area": np.full(len(facets), 1e-8), "centroid": n["centroid"],
            "nw": _with(np.zeros(m, np.uint8), 0, 1), "p": _with(np.zeros(m), 0, 100.0),
            "sigma": 0.07, "theta": 0.0, "threads": 1}
    args.update(change)
    return tuple(args.values())


def _dem_args(**options):
    return (np.full(8, 1e-4), np.zeros(3), np.full(3, 1e-3), options, None)


def _relax(n, **change):
    """dem_relax's arguments for the fcc spheres of `net`, one of them changed."""
    k = len(n["r"])
    args = {
        "centres": n["c"], "radii": n["r"], "box": n["box"], "sphere_load": np.zeros((k, 3)),
        "wall_load": np.zeros(6), "spring_pairs": np.zeros((0, 2), np.int64),
        "springs": np.zeros((0, 3)), "servo": False, "stress": 0.0,
        "options": {"threads": 1}, "progress": None,
    }
    args.update(change)
    return tuple(args.values())


# name -> list of (id, callable building the call's arguments from `net`, match)
def _amg(**change):
    """A chain 0 - 1 - 2 with node 0 held by g = 1: indptr, indices, data, dirichlet,
    strength, threads."""
    args = {
        "indptr": np.array([0, 2, 5, 7], dtype=np.int64),
        "indices": np.array([0, 1, 0, 1, 2, 1, 2], dtype=np.int64),
        "data": np.array([3.0, -2.0, -2.0, 3.0, -1.0, -1.0, 1.0]),
        "dirichlet": np.array([1.0, 0.0, 0.0]),
        "strength": 0.1,
        "threads": 1,
    }
    args.update(change)
    return tuple(args.values())


def _psys(**change):
    """edges, g, fixed, threads of a chain fixed at both ends."""
    args = {
        "edges": np.array([[0, 1], [1, 2]], dtype=np.int64),
        "g": np.array([1.0, 2.0]),
        "fixed": np.array([1.0, np.nan, 0.0]),
        "threads": 1,
    }
    args.update(change)
    return tuple(args.values())


def _psolver(**change):
    """edges, g, fixed, strength, threads of `_psys`'s chain."""
    edges, g, fixed, _ = _psys()
    args = {"edges": edges, "g": g, "fixed": fixed, "strength": 0.1, "threads": 1}
    args.update(change)
    return tuple(args.values())


def _lengths(**change):
    """position, throat_pores, shift, period, threads of one throat across a face."""
    args = {
        "position": np.array([[0.1, 0.0, 0.0], [0.9, 0.0, 0.0], [0.5, 0.5, 0.5]]),
        "pores": np.array([[0, 1]]),
        "shift": np.array([[-1, 0, 0]], np.int8),
        "period": np.ones(3),
        "threads": 1,
    }
    args.update(change)
    return tuple(args.values())


CASES = {
    "regular_triangulation": [
        ("radii-too-few", lambda n: (n["c"], n["r"][:3], n["box"]), r"radii has 3 entries"),
        ("threads", lambda n: (n["c"], n["r"], n["box"], -1), "threads = -1"),
        ("centres-float32", lambda n: (n["c"].astype(np.float32), n["r"], n["box"]), "float64"),
        ("centres-int", lambda n: (n["c"].astype(np.int64), n["r"], n["box"]), "float64"),
        ("centres-list", lambda n: (n["c"].tolist(), n["r"], n["box"]), "got list"),
        ("centres-object", lambda n: (n["c"].astype(object), n["r"], n["box"]), "dtype object"),
        ("centres-big-endian", lambda n: (n["c"].astype(">f8"), n["r"], n["box"]), "dtype >f8"),
        ("centres-none", lambda n: (None, n["r"], n["box"]), "centres must be a numpy"),
        ("centres-2-columns", lambda n: (n["c"][:, :2], n["r"], n["box"]), r"shape \(N, 3\)"),
        ("centres-1d", lambda n: (n["c"].ravel(), n["r"], n["box"]), r"shape \(N, 3\)"),
        (
            "centres-nan",
            lambda n: (_with(n["c"], (5, 1), np.nan), n["r"], n["box"]),
            r"centres\[5, 1\] is nan",
        ),
        ("radii-inf", lambda n: (n["c"], _with(n["r"], 2, np.inf), n["box"]), r"radii\[2\]"),
        ("radii-negative", lambda n: (n["c"], _with(n["r"], 0, -1e-3), n["box"]), "> 0"),
        ("radii-zero", lambda n: (n["c"], _with(n["r"], 0, 0.0), n["box"]), "> 0"),
        ("no-spheres", lambda n: (np.zeros((0, 3)), np.zeros(0), n["box"]), "at least 1"),
        ("box-shape", lambda n: (n["c"], n["r"], n["box"].ravel()), r"box must have shape"),
        (
            "box-flat",
            lambda n: (n["c"], n["r"], _with(n["box"], (1, 2), n["box"][0, 2])),
            "min < max",
        ),
        ("box-nan", lambda n: (n["c"], n["r"], _with(n["box"], (0, 0), np.nan)), r"box\[0, 0\]"),
        (
            "centre-outside",
            lambda n: (_with(n["c"], (3, 0), 1.0), n["r"], n["box"]),
            "sphere 3 lies outside the box",
        ),
    ],
    "pore_geometry": [
        ("radii-too-few", lambda n: (n["c"], n["r"][:-1], n["box"], n["cells"]), "one radius"),
        (
            "cells-int32",
            lambda n: (n["c"], n["r"], n["box"], n["cells"].astype(np.int32)),
            "cells must be a numpy int64",
        ),
        (
            "cells-float",
            lambda n: (n["c"], n["r"], n["box"], n["cells"].astype(float)),
            "got dtype float64",
        ),
        (
            "cells-3-columns",
            lambda n: (n["c"], n["r"], n["box"], n["cells"][:, :3]),
            r"shape \(M, 4\)",
        ),
        (
            "cells-id-too-big",
            lambda n: (n["c"], n["r"], n["box"], _with(n["cells"], (7, 2), len(n["r"]))),
            r"cells\[7, 2\] = 63 is out of range",
        ),
        (
            "cells-wall-code",
            lambda n: (n["c"], n["r"], n["box"], _with(n["cells"], (0, 0), -7)),
            "out of range",
        ),
        (
            "cells-repeat",
            lambda n: (n["c"], n["r"], n["box"], _with(n["cells"], (4, 1), n["cells"][4, 0])),
            "row 4 repeats vertex",
        ),
        (
            "centres-nan",
            lambda n: (_with(n["c"], (0, 0), np.nan), n["r"], n["box"], n["cells"]),
            "nan",
        ),
        ("threads", lambda n: (n["c"], n["r"], n["box"], n["cells"], -1), "threads = -1"),
    ],
    "periodic_cells": [
        ("cells-3-columns", lambda n: _periodic(n, cells=n["cells"][:, :3]), r"shape \(M, 4\)"),
        ("neighbours-short", lambda n: _periodic(n, nbrs=n["nbrs"][:-1]), "one row per cell"),
        ("sphere-negative", lambda n: _periodic(n, sphere=-np.ones(len(n["r"]), np.int64)),
         "a sphere id >= 0"),
        ("image-four", lambda n: _periodic(n, image=np.full((len(n["r"]), 3), 4)),
         "an image of -3 to 3"),
        ("sphere-too-few", lambda n: _periodic(n, sphere=np.zeros(2, np.int64)), "one per vertex"),
    ],
    "network_topology": [
        ("vertex-sphere-short", lambda n: (n["cells"], n["nbrs"], np.zeros(2, np.int64)),
         "out of range"),
        ("neighbours-short", lambda n: (n["cells"], n["nbrs"][:-1]), "one row of neighbours"),
        ("neighbours-int32", lambda n: (n["cells"], n["nbrs"].astype(np.int32)), "int64"),
        (
            "neighbours-too-big",
            lambda n: (n["cells"], _with(n["nbrs"], (2, 3), len(n["nbrs"]))),
            r"neighbours\[2, 3\] = \d+ is out of range",
        ),
        (
            "neighbours-negative",
            lambda n: (n["cells"], _with(n["nbrs"], (2, 3), -2)),
            "out of range",
        ),
        ("neighbours-asymmetric", lambda n: (n["cells"], _asymmetric(n["nbrs"])), "symmetric"),
        ("neighbours-self", lambda n: (n["cells"], _self_neighbour(n["nbrs"])), "own neighbour"),
        (
            "neighbours-wrong-facet",
            lambda n: (n["cells"], _swap_first_neighbours(n["nbrs"])),
            "does not hold vertex",
        ),
        ("cells-wall-code", lambda n: (_with(n["cells"], (1, 1), -9), n["nbrs"]), "out of range"),
        (
            "cells-repeat",
            lambda n: (_with(n["cells"], (1, 1), n["cells"][1, 0]), n["nbrs"]),
            "repeats vertex",
        ),
        ("cells-list", lambda n: (n["cells"].tolist(), n["nbrs"]), "got list"),
    ],
    "drained_edges": [
        ("cells-3-columns", lambda n: _edges(n, cells=n["cells"][:, :3]), r"shape \(M, 4\)"),
        ("cells-int32", lambda n: _edges(n, cells=n["cells"].astype(np.int32)), "int64"),
        ("sphere-id-too-big", lambda n: _edges(n, c=n["c"][:2], r=n["r"][:2]), "out of range"),
        ("wall-code-bad", lambda n: _edges(n, cells=_with(n["cells"], (1, 2), -7)), "out of range"),
        (
            "repeated-vertex",
            lambda n: _edges(n, cells=_with(n["cells"], (0, 1), n["cells"][0, 0])),
            "repeats vertex",
        ),
        ("radius-zero", lambda n: _edges(n, r=_with(n["r"], 0, 0.0)), "radii"),
        ("drained-short", lambda n: _edges(n, drained=np.ones(1, np.uint8)), "drained"),
        ("drained-bool", lambda n: _edges(n, drained=np.ones(len(n["cells"]), bool)), "uint8"),
        ("max-gap-nan", lambda n: _edges(n, max_gap=math.nan), "max_gap"),
        ("threads", lambda n: (*_edges(n), -1), "threads = -1"),
    ],
    "throat_geometry": [
        (
            "facets-4-columns",
            lambda n: (n["c"], n["r"], n["box"], n["cells"], 0.0),
            r"shape \(T, 3\)",
        ),
        (
            "facets-int32",
            lambda n: (n["c"], n["r"], n["box"], n["facets"].astype(np.int32), 0.0),
            "int64",
        ),
        (
            "facets-id-too-big",
            lambda n: (n["c"], n["r"], n["box"], _with(n["facets"], (9, 0), 10**9), 0.0),
            r"facets\[9, 0\] = 1000000000 is out of range",
        ),
        (
            "facets-repeat",
            lambda n: (
                n["c"],
                n["r"],
                n["box"],
                _with(n["facets"], (0, 2), n["facets"][0, 1]),
                0.0,
            ),
            "repeats vertex",
        ),
        ("theta-nan", lambda n: (n["c"], n["r"], n["box"], n["facets"], math.nan), "contact angle"),
        (
            "theta-negative",
            lambda n: (n["c"], n["r"], n["box"], n["facets"], -0.1),
            "contact angle",
        ),
        (
            "theta-right-angle",
            lambda n: (n["c"], n["r"], n["box"], n["facets"], math.pi / 2),
            "contact angle",
        ),
        ("threads", lambda n: (n["c"], n["r"], n["box"], n["facets"], 0.0, -2), "threads = -2"),
        (
            "radii-too-many",
            lambda n: (n["c"], np.append(n["r"], 1e-3), n["box"], n["facets"], 0.0),
            "one radius per centre",
        ),
    ],
    "overlapping_pairs": [
        ("radii-too-few", lambda n: (n["c"], n["r"][:3]), "radii has 3 entries"),
        ("centres-2-columns", lambda n: (n["c"][:, :2], n["r"]), r"shape \(N, 3\)"),
        ("centres-nan", lambda n: (_with(n["c"], (1, 2), np.nan), n["r"]), "nan"),
        ("radii-negative", lambda n: (n["c"], _with(n["r"], 1, -1.0)), "> 0"),
        ("radii-float32", lambda n: (n["c"], n["r"].astype(np.float32)), "float64"),
        ("slack-nan", lambda n: (n["c"], n["r"], math.nan), "slack = nan"),
        ("slack-huge", lambda n: (n["c"], n["r"], 1.0), "contact tolerance"),
    ],
    "dem_refd": [
        ("radii-nan", lambda n: (np.array([1e-4, np.nan]), *_dem_args()[1:]), r"radii\[1\]"),
        ("radii-int", lambda n: (np.array([1, 2]), *_dem_args()[1:]), "float64"),
        ("radii-2d", lambda n: (np.full((2, 2), 1e-4), *_dem_args()[1:]), r"shape \(N,\)"),
        (
            "lo-2-entries",
            lambda n: (_dem_args()[0], np.zeros(2), *_dem_args()[2:]),
            r"lo must have shape \(3,\)",
        ),
        (
            "hi-inf",
            lambda n: (*_dem_args()[:2], np.array([1e-3, np.inf, 1e-3]), *_dem_args()[3:]),
            r"hi\[1\]",
        ),
        ("box-flat", lambda n: (*_dem_args()[:2], np.zeros(3), *_dem_args()[3:]), "lo < hi"),
        ("unknown-option", lambda n: _dem_args(youngs=1e8), "unknown option 'youngs'"),
        ("threads-float", lambda n: _dem_args(threads=1.5), r"options\['threads'\]"),
        ("threads-negative", lambda n: _dem_args(threads=-1), r"options\['threads'\]"),
        ("max-steps-negative", lambda n: _dem_args(max_steps=-5), r"options\['max_steps'\]"),
        ("damping-nan", lambda n: _dem_args(damping=math.nan), r"options\['damping'\]"),
        ("porosity-one", lambda n: _dem_args(target_porosity=1.0), "target_porosity"),
        ("seed-negative", lambda n: _dem_args(seed=-1), r"options\['seed'\]"),
        ("young-text", lambda n: _dem_args(young="hard"), r"options\['young'\]"),
        ("progress-not-callable", lambda n: (*_dem_args()[:4], 3), "progress must be"),
    ],
    "dem_fast": [
        ("radii-nan", lambda n: (np.array([1e-4, np.nan]), *_dem_args()[1:]), r"radii\[1\]"),
        ("radii-int", lambda n: (np.array([1, 2]), *_dem_args()[1:]), "float64"),
        ("box-flat", lambda n: (*_dem_args()[:2], np.zeros(3), *_dem_args()[3:]), "lo < hi"),
        ("unknown-option", lambda n: _dem_args(relax=1), "unknown option 'relax'"),
        ("relax-step-one", lambda n: _dem_args(relax_step=1.0), r"options\['relax_step'\]"),
        (
            "relax-overlap-zero",
            lambda n: _dem_args(relax_overlap=0.0),
            r"options\['relax_overlap'\]",
        ),
        (
            "relax-jam-iterations-zero",
            lambda n: _dem_args(relax_jam_iterations=0),
            r"options\['relax_jam_iterations'\]",
        ),
        (
            "relax-max-iterations-text",
            lambda n: _dem_args(relax_max_iterations="many"),
            r"options\['relax_max_iterations'\]",
        ),
        ("fast-steps-zero", lambda n: _dem_args(fast_steps=0), r"options\['fast_steps'\]"),
        ("progress-not-callable", lambda n: (*_dem_args()[:4], 3), "progress must be"),
    ],
    "dem_relax": [
        ("radii-too-few", lambda n: _relax(n, radii=n["r"][:3]), "radii has 3 entries"),
        ("centre-outside", lambda n: _relax(n, centres=n["c"] + 1.0), "outside the box"),
        ("box-flat", lambda n: _relax(n, box=np.zeros((2, 3))), "min < max"),
        ("load-rows", lambda n: _relax(n, sphere_load=np.zeros((2, 3))), "one load"),
        (
            "load-nan",
            lambda n: _relax(n, sphere_load=_with(np.zeros((len(n["r"]), 3)), (0, 1), np.nan)),
            r"sphere_load\[0, 1\]",
        ),
        ("wall-load-shape", lambda n: _relax(n, wall_load=np.zeros((6, 3))), r"\(6,\)"),
        ("wall-load-inf", lambda n: _relax(n, wall_load=_with(np.zeros(6), 2, np.inf)), "wall"),
        (
            "springs-rows",
            lambda n: _relax(n, spring_pairs=np.array([[0, 1]], np.int64)),
            "one spring",
        ),
        (
            "spring-pair-order",
            lambda n: _relax(
                n, spring_pairs=np.array([[1, 0]], np.int64), springs=np.zeros((1, 3))
            ),
            "i < j < N",
        ),
        (
            "spring-pairs-unsorted",
            lambda n: _relax(
                n, spring_pairs=np.array([[0, 2], [0, 1]], np.int64), springs=np.zeros((2, 3))
            ),
            "sorted",
        ),
        ("spring-pair-id", lambda n: _relax(
            n, spring_pairs=np.array([[0, 99]], np.int64), springs=np.zeros((1, 3))), "range"),
        ("servo-no-stress", lambda n: _relax(n, servo=True, stress=0.0), "confining stress"),
        ("unknown-option", lambda n: _relax(n, options={"frict": 0.1}), "unknown option"),
        ("friction-negative", lambda n: _relax(n, options={"relax_friction": -1.0}),
         r"options\['relax_friction'\]"),
        ("stress-tol-zero", lambda n: _relax(n, options={"stress_tol": 0.0}),
         r"options\['stress_tol'\]"),
        ("progress-not-callable", lambda n: _relax(n, progress=3), "progress must be"),
    ],
    "drainage": [
        ("throat-pores-int32", lambda n: _graph(tp=_graph()[0].astype(np.int32)), "int64"),
        ("throat-pores-3-columns", lambda n: _graph(tp=np.zeros((3, 3), np.int64)), r"\(T, 2\)"),
        ("entry-pc-too-few", lambda n: _graph(pe=np.ones(2)), "one entry pressure"),
        ("entry-pc-float32", lambda n: _graph(pe=np.ones(3, np.float32)), "float64"),
        ("entry-pc-nan", lambda n: _graph(pe=np.array([1.0, np.nan, 1.0])), "NaN or negative"),
        ("entry-pc-negative", lambda n: _graph(pe=np.array([1.0, -1.0, 1.0])), "NaN or negative"),
        ("role-int64", lambda n: _graph(role=np.array([1, 0, 0, 2])), "uint8"),
        ("role-code", lambda n: _graph(role=np.array([1, 0, 7, 2], np.uint8)), "role code 7"),
        (
            "id-out-of-range",
            lambda n: _graph(tp=np.array([[0, 1], [1, 2], [2, 4]], np.int64)),
            "outside",
        ),
        ("self-throat", lambda n: _graph(tp=np.array([[0, 1], [1, 1], [2, 3]])), "itself"),
        ("initial-too-few", lambda n: _graph(nw=np.zeros(3, np.uint8)), "3 flags for 4 pores"),
        ("initial-bool", lambda n: _graph(nw=np.zeros(4, bool)), "uint8"),
        ("cut-too-few", lambda n: _graph(cut=np.zeros(2, np.uint8)), "flags for 3 throats"),
        ("cut-flag-3", lambda n: _graph(cut=np.array([0, 3, 0], np.uint8)), "0 or 1"),
        ("initial-flag-2", lambda n: _graph(nw=np.array([0, 2, 0, 0], np.uint8)), "0 or 1"),
        ("tie-rtol-nan", lambda n: _graph(rtol=math.nan), "tie_rtol"),
        ("pc-start-negative", lambda n: _graph(pc_start=-1.0), "pc_start"),
        ("pc-start-inf", lambda n: _graph(pc_start=math.inf), "pc_start"),
        ("tie-rtol-big", lambda n: _graph(rtol=0.5), "tie_rtol"),
        ("role-list", lambda n: _graph(role=[1, 0, 0, 2]), "got list"),
        ("join-trapping-name", lambda n: (*_graph(), "sideways"), "join_trapping"),
    ],
    "imbibition": [
        ("throat-open-bool", lambda n: _imb(open=np.ones(3, bool)), "uint8"),
        ("throat-open-short", lambda n: _imb(open=np.ones(2, np.uint8)), "one entry per throat"),
        ("snap-nan", lambda n: _imb(snap=np.array([1.0, np.nan, 1.0])), r"snap_pc\[1\]"),
        ("snap-plus-inf", lambda n: _imb(snap=np.array([1.0, np.inf, 1.0])), r"\+inf"),
        ("fill-short", lambda n: _imb(fill=np.zeros(3)), "one entry per pore"),
        ("fill-nan", lambda n: _imb(fill=np.array([0.0, np.nan, 0.0, 0.0])), r"fill_pc\[1\]"),
        ("initial-flag-2", lambda n: _imb(nw=np.array([0, 2, 0, 0], np.uint8)), "0 .wetting"),
        ("role-code", lambda n: _imb(role=np.array([1, 0, 9, 2], np.uint8)), "role code 9"),
        ("id-out-of-range", lambda n: _imb(tp=np.array([[0, 1], [1, 2], [2, 7]])), "outside"),
        ("pc-start-nan", lambda n: _imb(pc_start=math.nan), "pc_start"),
        ("tie-rtol-big", lambda n: _imb(rtol=1.0), "tie_rtol"),
        ("fill-float32", lambda n: _imb(fill=np.zeros(4, np.float32)), "float64"),
        ("cut-int64", lambda n: _imb(cut=np.zeros(3, np.int64)), "uint8"),
        ("join-trapping-name", lambda n: (*_imb(), "sideways"), "join_trapping"),
    ],
    "pore_filling": [
        (
            "cells-3-columns",
            lambda n: (n["c"], n["r"], n["box"], n["cells"][:, :3], 0.0),
            r"\(M, 4\)",
        ),
        (
            "cells-id-too-big",
            lambda n: (n["c"], n["r"], n["box"], _with(n["cells"], (1, 1), 10**6), 0.0),
            "out of range",
        ),
        ("theta-nan", lambda n: (n["c"], n["r"], n["box"], n["cells"], math.nan), "contact angle"),
        ("radii-short", lambda n: (n["c"], n["r"][:-1], n["box"], n["cells"], 0.0), "one radius"),
        ("threads", lambda n: (n["c"], n["r"], n["box"], n["cells"], 0.0, True, -1), "threads"),
    ],
    "snap_off_radii": [
        (
            "facets-4-columns",
            lambda n: (n["c"], n["r"], n["box"], n["cells"], 0.0),
            r"shape \(T, 3\)",
        ),
        (
            "facets-id-too-big",
            lambda n: (n["c"], n["r"], n["box"], _with(n["facets"], (2, 1), 10**6), 0.0),
            "out of range",
        ),
        ("theta-negative", lambda n: (n["c"], n["r"], n["box"], n["facets"], -0.5), "contact"),
        ("threads", lambda n: (n["c"], n["r"], n["box"], n["facets"], 0.0, -2), "threads = -2"),
    ],
    "throat_ring_meeting": [
        (
            "facets-4-columns",
            lambda n: (n["c"], n["r"], n["box"], n["cells"], 0.0),
            r"shape \(T, 3\)",
        ),
        (
            "facets-id-too-big",
            lambda n: (n["c"], n["r"], n["box"], _with(n["facets"], (2, 1), 10**6), 0.0),
            "out of range",
        ),
        ("theta-nan", lambda n: (n["c"], n["r"], n["box"], n["facets"], math.nan), "contact"),
        ("radii-short", lambda n: (n["c"], n["r"][:-1], n["box"], n["facets"], 0.0), "one radius"),
        ("threads", lambda n: (n["c"], n["r"], n["box"], n["facets"], 0.0, -2), "threads = -2"),
    ],
    "dual_centres": [
        ("radii-too-few", lambda n: (n["c"], n["r"][:-1], n["box"], n["cells"]), "one radius"),
        ("cells-int32", lambda n: (n["c"], n["r"], n["box"], n["cells"].astype(np.int32)),
         "cells must be a numpy int64"),
        ("cells-out-of-range", lambda n: (n["c"], n["r"], n["box"], _with(n["cells"], (0, 0), 99)),
         "out of range"),
        ("cells-repeat", lambda n: (n["c"], n["r"], n["box"], _with(n["cells"], (0, 1),
                                                                    n["cells"][0, 0])),
         "repeats vertex"),
        ("box-nan", lambda n: (n["c"], n["r"], _with(n["box"], (0, 0), np.nan), n["cells"]),
         r"box\[0, 0\]"),
        ("threads", lambda n: (n["c"], n["r"], n["box"], n["cells"], -1), "threads = -1"),
    ],
    "throat_shares": [
        ("radii-too-few", lambda n: _shares(n, r=n["r"][:-1]), "one radius"),
        ("centroid-nan", lambda n: _shares(n, centroid=_with(n["centroid"], (1, 2), np.nan)),
         r"pore_centroid\[1, 2\] is nan"),
        ("centroid-2-columns", lambda n: _shares(n, centroid=n["centroid"][:, :2]),
         r"shape \(M, 3\)"),
        ("walls-short", lambda n: _shares(n, walls=n["walls"][:-1]), "pore_walls must have"),
        ("walls-int64", lambda n: _shares(n, walls=n["walls"].astype(np.int64)), "uint8"),
        ("walls-bit-6", lambda n: _shares(n, walls=_with(n["walls"], 0, 64)), "wall bits"),
        ("pores-out-of-range", lambda n: _shares(n, pores=_with(n["pores"], (0, 1), 10**6)),
         "a pore id"),
        ("pores-negative", lambda n: _shares(n, pores=_with(n["pores"], (0, 0), -1)),
         "a pore id"),
        ("pores-same", lambda n: _shares(n, pores=_with(n["pores"], (0, 1), n["pores"][0, 0])),
         "repeats vertex"),
        ("facets-too-few", lambda n: _shares(n, facets=n["facets"][:-1]), "one facet per throat"),
        ("facets-float", lambda n: _shares(n, facets=n["facets"].astype(float)), "int64"),
        ("facets-out-of-range", lambda n: _shares(n, facets=_with(n["facets"], (0, 0), -7)),
         "out of range"),
        ("threads", lambda n: _shares(n, threads=-2), "threads = -2"),
    ],
    "corner_films": [
        (
            "r-too-few",
            lambda n: (n["c"], n["r"], n["box"], n["facets"], 0.0, _films_r(n)[:-1]),
            "the rows of facets",
        ),
        (
            "r-zero",
            lambda n: (n["c"], n["r"], n["box"], n["facets"], 0.0, _with(_films_r(n), 1, 0.0)),
            r"r\[1\] is 0",
        ),
        (
            "facets-id-too-big",
            lambda n: (
                n["c"], n["r"], n["box"], _with(n["facets"], (2, 1), 10**6), 0.0, _films_r(n)
            ),
            "out of range",
        ),
        ("theta-big", lambda n: (n["c"], n["r"], n["box"], n["facets"], 2.0, _films_r(n)),
         "contact"),
        (
            "threads",
            lambda n: (n["c"], n["r"], n["box"], n["facets"], 0.0, _films_r(n), -1),
            "threads = -1",
        ),
    ],
    "AmgSolver": [
        ("indptr-short", lambda n: _amg(indptr=np.array([0, 2, 5])), r"indptr must have shape"),
        ("indptr-int32", lambda n: _amg(indptr=np.array([0, 2, 5, 7], np.int32)), "int64"),
        ("indptr-end", lambda n: _amg(indptr=np.array([0, 2, 5, 6])), "indptr must run"),
        ("indptr-decreasing", lambda n: _amg(indptr=np.array([0, 5, 2, 7])), "decreases"),
        ("column-out-of-range", lambda n: _amg(indices=_with(_amg()[1], 6, 3)), "out of range"),
        ("data-short", lambda n: _amg(data=np.ones(6)), r"data must have shape"),
        ("data-nan", lambda n: _amg(data=_with(_amg()[2], 4, np.nan)), r"data\[4\] is nan"),
        ("data-positive-off", lambda n: _amg(data=_with(_amg()[2], 1, 2.0)), "must be >= 0"),
        ("asymmetric", lambda n: _amg(data=_with(_amg()[2], 2, -1.5)), "symmetric"),
        ("diagonal-zero", lambda n: _amg(data=_with(_amg()[2], 0, 0.0)),
         "needs a positive diagonal entry"),
        ("dirichlet-nan", lambda n: _amg(dirichlet=np.array([1.0, np.nan, 0.0])),
         r"dirichlet\[1\] is nan"),
        ("dirichlet-wrong", lambda n: _amg(dirichlet=np.array([0.5, 0.0, 0.0])), "their sum"),
        ("singular", lambda n: _amg(data=_with(_amg()[2], 0, 2.0), dirichlet=np.zeros(3)),
         "singular"),
        ("strength-zero", lambda n: _amg(strength=0.0), "strength = 0"),
        ("threads", lambda n: _amg(threads=-1), "threads = -1"),
    ],
    "pressure_system": [
        ("edges-3-columns", lambda n: _psys(edges=np.zeros((2, 3), np.int64)), r"shape \(T, 2\)"),
        ("edges-out-of-range", lambda n: _psys(edges=np.array([[0, 1], [1, 3]])), "out of range"),
        ("edges-self", lambda n: _psys(edges=np.array([[0, 1], [1, 1]])), "to itself"),
        ("g-short", lambda n: _psys(g=np.ones(1)), "the rows of edges"),
        ("g-negative", lambda n: _psys(g=np.array([1.0, -2.0])), r"g\[1\] is -2"),
        ("g-nan", lambda n: _psys(g=np.array([np.nan, 2.0])), r"g\[0\] is nan"),
        ("fixed-inf", lambda n: _psys(fixed=np.array([np.inf, np.nan, 0.0])), "finite"),
        ("fixed-int", lambda n: _psys(fixed=np.array([1, 0, 0])), "float64"),
        ("threads", lambda n: _psys(threads=-1), "threads = -1"),
    ],
    "pressure_solver": [
        ("edges-self", lambda n: _psolver(edges=np.array([[0, 1], [1, 1]])), "to itself"),
        ("g-nan", lambda n: _psolver(g=np.array([np.nan, 2.0])), r"g\[0\] is nan"),
        ("fixed-inf", lambda n: _psolver(fixed=np.array([np.inf, np.nan, 0.0])), "finite"),
        ("strength-zero", lambda n: _psolver(strength=0.0), "strength = 0"),
        ("threads", lambda n: _psolver(threads=-1), "threads = -1"),
    ],
    "section_corner_films": [
        ("solids-shape", lambda n: (_sections()[:, :, :5], 0.0, np.full(2, 0.05)),
         r"shape \(T, 3, 6\)"),
        ("r-too-few", lambda n: (_sections(), 0.0, np.full(1, 0.05)), "the sections"),
        ("r-nan", lambda n: (_sections(), 0.0, np.array([0.05, np.nan])), r"r\[1\] is nan"),
        ("is-line-half", lambda n: (_with(_sections(), (0, 1, 0), 0.5), 0.0, np.full(2, 0.05)),
         "is_line"),
        ("theta-negative", lambda n: (_sections(), -0.1, np.full(2, 0.05)), "contact"),
    ],
    "throat_lengths": [
        ("pores-out-of-range", lambda n: _lengths(pores=np.array([[0, 3]])), "out of range"),
        ("shift-int64", lambda n: _lengths(shift=np.zeros((1, 3), np.int64)), "int8"),
        ("shift-rows", lambda n: _lengths(shift=np.zeros((2, 3), np.int8)), "one row a throat"),
        ("period-nan", lambda n: _lengths(period=np.array([1.0, np.nan, 1.0])), r"period\[1\]"),
        ("threads", lambda n: _lengths(threads=-1), "threads = -1"),
    ],
    "throat_fluxes": [
        ("pores-out-of-range", lambda n: (np.zeros(3), np.array([[0, 3]]), np.ones(1)),
         "out of range"),
        ("conductance-short", lambda n: (np.zeros(3), np.array([[0, 1], [1, 2]]), np.ones(1)),
         "conductance must have shape"),
        ("pressure-2d", lambda n: (np.zeros((3, 1)), np.array([[0, 1]]), np.ones(1)),
         "pressure must have shape"),
    ],
    "pressure_loads": [
        ("radii-too-few", lambda n: _loads(n, r=n["r"][:-1]), "one radius"),
        ("cells-3-columns", lambda n: _loads(n, cells=n["cells"][:, :3]), r"shape \(M, 4\)"),
        ("cells-out-of-range", lambda n: _loads(n, cells=_with(n["cells"], (0, 0), 99)),
         "out of range"),
        ("neighbours-short", lambda n: _loads(n, nbrs=n["nbrs"][:-1]),
         r"neighbours must have shape"),
        ("neighbour-out-of-range", lambda n: _loads(n, nbrs=_with(n["nbrs"], (1, 2), 10**6)),
         "out of range"),
        ("pressure-short", lambda n: _loads(n, p=np.ones(len(n["cells"]) - 1)),
         r"pore_pressure must have shape"),
        ("pressure-nan", lambda n: _loads(n, p=_with(np.ones(len(n["cells"])), 2, np.nan)),
         r"pore_pressure\[2\] is nan"),
        ("pressure-int", lambda n: _loads(n, p=np.ones(len(n["cells"]), dtype=np.int64)),
         "float64"),
        ("centre-outside", lambda n: _loads(n, c=_with(n["c"], (0, 0), -1.0)), "outside the box"),
        ("threads", lambda n: _loads(n, threads=-1), "threads = -1"),
    ],
    "meniscus_loads": [
        ("threads", lambda n: _menisci(n, threads=-1), "threads = -1"),
        ("radii-too-few", lambda n: _menisci(n, r=n["r"][:-1]), "one radius"),
        ("facets-4-columns", lambda n: _menisci(n, facets=n["cells"]), r"shape \(T, 3\)"),
        ("facets-walls-only",
         lambda n: _menisci(n, facets=_with(_sections_of(n)[0], 1, [-1, -3, -5])),
         "has no sphere"),
        ("facets-out-of-range",
         lambda n: _menisci(n, facets=_with(_sections_of(n)[0], (0, 0), 99)), "out of range"),
        ("pores-short", lambda n: _menisci(n, pores=n["pores"][:1]), r"throat_pores must have"),
        ("pores-out-of-range",
         lambda n: _menisci(n, pores=_with(_sections_of(n)[1], (0, 1), len(n["centroid"]))),
         "out of range"),
        ("centroid-nan", lambda n: _menisci(n, centroid=_with(n["centroid"], (1, 2), np.nan)),
         r"centroid\[1, 2\] is nan"),
        ("non-wetting-short", lambda n: _menisci(n, nw=np.zeros(1, np.uint8)), "non_wetting"),
        ("pressure-nan", lambda n: _menisci(n, p=_with(np.zeros(len(n["centroid"])), 1, np.nan)),
         r"pressure\[1\] is nan"),
        ("area-negative",
         lambda n: _menisci(n, area=_with(np.full(len(_sections_of(n)[0]), 1e-8), 1, -1.0)),
         "void area is >= 0"),
        ("sigma-inf", lambda n: _menisci(n, sigma=math.inf), "sigma = inf"),
        ("theta-negative", lambda n: _menisci(n, theta=-0.1), "contact angle"),
    ],
    "pendular_rings": [
        ("rj-short", lambda n: _rings(rj=np.ones(1)), r"rj must have shape"),
        ("ri-zero", lambda n: _rings(ri=np.array([1.0, 0.0])), r"ri\[1\]"),
        ("distance-inside", lambda n: _rings(d=np.array([2.0, 0.5])), "no centre may lie inside"),
        ("curvature-nan", lambda n: _rings(k=np.array([1.0, np.nan])), r"curvature\[1\] is nan"),
        ("curvature-list", lambda n: _rings(k=[1.0, 2.0]), "got list"),
        ("theta-right-angle", lambda n: _rings(theta=math.pi / 2), "contact angle"),
        ("sigma-zero", lambda n: _rings(sigma=0.0), "sigma = 0"),
        ("threads", lambda n: _rings(threads=-3), "threads = -3"),
    ],
    "entry_radii": [
        ("solids-shape", lambda n: (_sections()[:, :, :5], np.zeros(2)), r"shape \(T, 3, 6\)"),
        ("solids-float32", lambda n: (_sections().astype(np.float32), np.zeros(2)), "float64"),
        ("theta-too-few", lambda n: (_sections(), np.zeros(1)), "one value per section"),
        ("theta-int", lambda n: (_sections(), np.zeros(2, dtype=np.int64)), "float64"),
        (
            "solids-nan",
            lambda n: (_with(_sections(), (1, 2, 3), np.nan), np.zeros(2)),
            r"solids\[1, 2, 3\] is nan",
        ),
        ("theta-nan", lambda n: (_sections(), np.array([0.0, np.nan])), r"theta\[1\]"),
        ("is-line-half", lambda n: (_with(_sections(), (0, 1, 0), 0.5), np.zeros(2)), "is_line"),
        ("threads", lambda n: (_sections(), np.zeros(2), -1), "threads = -1"),
    ],
}


def test_every_core_function_is_covered():
    public = {name for name in dir(_core) if not name.startswith("_")}
    assert public - NOT_HERE == set(CASES), (
        "a _core function without argument-check cases here: add them to CASES"
    )


@pytest.mark.parametrize(
    "name, args, match",
    [
        pytest.param(name, args, match, id=f"{name}-{case}")
        for name, cases in CASES.items()
        for case, args, match in cases
    ],
)
def test_bad_arguments_raise_value_error(net, name, args, match):
    with pytest.raises(ValueError, match=match) as err:
        getattr(_core, name)(*args(net))
    assert str(err.value).startswith(f"{name}: ")


def test_the_cases_are_valid_without_their_fault(net):
    """The arguments the cases spoil are themselves accepted (a case tests one fault)."""
    c, r, box = net["c"], net["r"], net["box"]
    _core.regular_triangulation(c, r, box)
    _core.pore_geometry(c, r, box, net["cells"], 1)
    _core.network_topology(net["cells"], net["nbrs"])
    _core.drained_edges(*_edges(net))
    _core.throat_geometry(c, r, box, net["facets"], 0.3, 1)
    _core.dual_centres(c, r, box, net["cells"], 1)
    _core.throat_shares(*_shares(net))
    _core.overlapping_pairs(c, r, 0.0)
    _core.entry_radii(_sections(), np.zeros(2), 1, True)
    _core.corner_films(c, r, box, net["facets"], 0.3, _films_r(net), 1)
    _core.section_corner_films(_sections(), 0.3, np.full(2, 0.05))
    x, _, _ = _core.AmgSolver(*_amg()).solve(np.array([1.0, 0.0, 0.0]), 1e-12)
    np.testing.assert_allclose(x, np.ones(3), rtol=1e-12)  # 1 m^3/s into g = 1 at 0 Pa
    _, _, data, b, free, dirichlet = _core.pressure_system(*_psys())
    # One free node between g = 1 to 1 Pa and g = 2 to 0 Pa.
    assert (list(data), list(b), list(free), list(dirichlet)) == ([3.0], [1.0], [1], [3.0])
    assert _core.throat_lengths(*_lengths()) == pytest.approx([0.2], rel=1e-15)  # across x
    solver, b, free, dirichlet = _core.pressure_solver(*_psolver())
    x, _, _ = solver.solve(b, 1e-12)
    np.testing.assert_allclose(x, [1.0 / 3.0], rtol=1e-12)  # 1 Pa through g = 1, then g = 2
    np.testing.assert_allclose(solver.residual(b, x), [0.0], atol=1e-15)
    out = _core.dem_refd(*_dem_args(max_steps=0, threads=1))
    assert out["steps"] == 0
    out = _core.dem_fast(*_dem_args(max_steps=0, relax_max_iterations=0, threads=1))
    assert out["steps"] == 0 and out["relax_iterations"] == 0
    out = _core.dem_relax(*_relax(net))
    assert out["status"] == 0 and out["centres"].shape == net["c"].shape
    out = _core.drainage(*_graph())
    assert out["breakthrough_pc"] == 3.0
    _core.pore_filling(c, r, box, net["cells"], 0.3, True, 1)
    _core.snap_off_radii(c, r, box, net["facets"], 0.3, 1)
    _core.throat_ring_meeting(c, r, box, net["facets"], 0.3, 1)
    out = _core.imbibition(*_imb())
    np.testing.assert_array_equal(out["filling_pc"], [-np.inf, 200.0, 300.0, -np.inf])
    _core.drainage(*_graph(nw=np.array([0, 0, 1, 0], np.uint8)))
    # 2 Pa over g = 0.5 from pore 0 to 1, nothing through the NaN pore 2.
    flux, into = _core.throat_fluxes(np.array([2.0, 0.0, np.nan]), np.array([[0, 1], [1, 2]]),
                                     np.array([0.5, 1.0]))
    assert flux.tolist() == [1.0, 0.0] and into.tolist() == [-1.0, 1.0, 0.0]
    loads = _core.pressure_loads(*_loads(net))
    assert np.abs(loads["sphere_force"]).max() < 1e-12  # a uniform pressure of 1 Pa
    assert np.all(_core.pendular_rings(*_rings())["force"] > 0)
    _core.meniscus_loads(*_menisci(net))
    # One throat, its first pore drained at 100 Pa: one meniscus, which balances its
    # jump, 100 Pa on 1e-8 m^2 along the facet's normal.
    facets, pores = _sections_of(net)
    first = pores[:1]
    one = _core.meniscus_loads(*_menisci(net, facets=facets[:1], pores=first,
                                         area=np.full(1, 1e-8),
                                         nw=_with(np.zeros(len(net["centroid"]), np.uint8),
                                                  first[0, 0], 1),
                                         p=_with(np.zeros(len(net["centroid"])), first[0, 0],
                                                 100.0)))
    assert one["throat"].tolist() == [0] and one["jump"].tolist() == [100.0]
    assert (one["high"][0], one["low"][0]) == tuple(first[0])
    total = one["sphere_force"].sum(0) + one["wall_force"].sum(0)
    assert np.linalg.norm(total) == pytest.approx(1e-6, rel=1e-12)


def test_three_radii_for_2000_centres(rng):
    """The report of issue 8: it used to read out of bounds and return varying cells."""
    c = rng.uniform(0, 1, (2000, 3))
    with pytest.raises(ValueError, match="radii has 3 entries but centres has 2000 rows"):
        _core.regular_triangulation(c, np.full(3, 0.01), np.array([[0, 0, 0], [1, 1, 1.0]]))


def test_strided_and_read_only_arrays_give_the_same_results(net):
    """Any strides are accepted (copied); the result equals that of the contiguous input."""
    c, r, box = net["c"], net["r"], net["box"]
    wide = np.zeros((len(c), 6))
    wide[:, ::2] = c
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    ro = r.copy()
    ro.setflags(write=False)
    for a, b in zip(
        _core.regular_triangulation(strided, ro, box),
        _core.regular_triangulation(c, r, box),
        strict=True,
    ):
        np.testing.assert_array_equal(a, b)
    cells_f = np.asfortranarray(net["cells"])
    for a, b in zip(
        _core.pore_geometry(c, r, box, cells_f, 1),
        _core.pore_geometry(c, r, box, net["cells"], 1),
        strict=True,
    ):
        np.testing.assert_array_equal(a, b)
    rev = net["facets"][::-1]
    got = _core.throat_geometry(c, r, box, rev, 0.2, 1)[2]
    want = _core.throat_geometry(c, r, box, net["facets"], 0.2, 1)[2]
    np.testing.assert_array_equal(got, want[::-1])


def test_empty_inputs_are_valid(net):
    c, r, box = net["c"], net["r"], net["box"]
    geometry = _core.pore_geometry(c, r, box, np.zeros((0, 4), np.int64))
    assert [a.shape for a in geometry] == [(0,), (0,), (0, 3), (0,)]
    assert _core.throat_geometry(c, r, box, np.zeros((0, 3), np.int64), 0.0)[0].shape == (0,)
    pores, vertices, walls = _core.network_topology(
        np.zeros((0, 4), np.int64), np.zeros((0, 4), np.int64)
    )
    assert pores.shape == (0, 2) and vertices.shape == (0, 3) and walls.shape == (0,)
    assert _core.overlapping_pairs(np.zeros((0, 3)), np.zeros(0)).shape == (0, 2)
    assert _core.entry_radii(np.zeros((0, 3, 6)), np.zeros(0))["r_entry"].shape == (0,)
    assert _core.dual_centres(c, r, box, np.zeros((0, 4), np.int64)).shape == (0, 3)
    none = np.zeros((0, 2), np.int64), np.zeros((0, 3), np.int64)
    shares = _core.throat_shares(c, r, box, net["centroid"], net["walls"], *none)
    assert [a.shape for a in shares] == [(0,), (0,), (0,)]
    none = np.zeros((0, 4), np.int64)
    loads = _core.pressure_loads(c, r, box, none, none, np.zeros(0))
    assert loads["throat_void_area"].shape == (0,) and not loads["sphere_force"].any()
    assert _core.pendular_rings(*[np.zeros(0)] * 4, 0.0, 0.07)["force"].shape == (0,)
    empty = _core.meniscus_loads(c, r, box, np.zeros((0, 3), np.int64),
                                 np.zeros((0, 2), np.int64), np.zeros(0), np.zeros((0, 3)),
                                 np.zeros(0, np.uint8), np.zeros(0), 0.07, 0.0)
    assert empty["cos_rim"].shape == (0,) and not empty["sphere_force"].any()
    system = _core.pressure_system(np.zeros((0, 2), np.int64), np.zeros(0), np.zeros(0))
    assert [a.shape for a in system] == [(1,), (0,), (0,), (0,), (0,), (0,)]
    zero = np.zeros(0)
    solver = _core.AmgSolver(np.zeros(1, np.int64), np.zeros(0, np.int64), zero, zero)
    assert solver.solve(zero, 1e-10)[0].shape == (0,)


def test_scalar_of_wrong_type_is_a_type_error_naming_the_parameter(net):
    with pytest.raises(TypeError, match="theta: float"):
        _core.throat_geometry(net["c"], net["r"], net["box"], net["facets"], "0.1")


def test_random_in_range_cells_never_crash(net, rng):
    """Ids in range but cells that are no triangulation's: numbers or a ValueError, no crash."""
    c, r, box = net["c"], net["r"], net["box"]
    ids = np.arange(-6, len(r))
    for _ in range(200):
        cells = np.array([rng.choice(ids, 4, replace=False) for _ in range(8)])
        region, void, centroid, _ = _core.pore_geometry(c, r, box, cells, 1)
        assert np.all(void >= 0) and np.all(np.isfinite(centroid)) and np.all(np.isfinite(region))
        try:
            _core.throat_geometry(c, r, box, np.ascontiguousarray(cells[:, :3]), 0.3, 1)
        except ValueError:
            pass  # a section with no tangent circle (the kernel's own check)
