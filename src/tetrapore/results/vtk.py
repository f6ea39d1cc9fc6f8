"""ParaView files of a drainage: the spheres and the pores, through meshio.

`write_vtk` writes three files next to each other:

``<stem>_spheres.vtu``
    The sphere centres as a point cloud (one VTK_VERTEX cell per sphere)
    with point arrays ``radius`` (m), ``diameter`` (m) and ``hidden``
    (1 for spheres that are not triangulation vertices; still solid). In
    ParaView apply the Glyph filter with glyph type Sphere, Scale Array
    ``diameter`` and scale factor 1 (the glyph source has radius 0.5), or
    Scale Array ``radius`` with a glyph of radius 1.
``<stem>_pores.vtu``
    One cell per pore: its region (SPEC 4.2), which lies inside the box by
    construction (every centre does and the wall regions end on the walls),
    so the cells tile the box. Interior pores are VTK_TETRA; a pore with one
    wall is the prism from its three centres down to the wall, VTK_WEDGE; a
    pore with two walls (into their edge) or three (into their corner) is a
    hexahedron with planar faces, VTK_HEXAHEDRON. Cell arrays are listed in
    `write_vtk`.
``<stem>.vtm``
    A multiblock file naming both, so that opening it in ParaView loads the
    two blocks at once.

A pore that never drains has ``invasion_pc`` +inf, the value it has in
`DrainageResult.invasion_pc` and in every other output (see docs/model.md),
and ``is_invaded`` 0; a Threshold on ``invasion_pc`` below any finite value
leaves it out. For a colour map of ``invasion_pc``, set a custom range (or
threshold on ``is_invaded`` first): an automatic range would reach inf.
The ``.vtm`` file names the ``phase`` codes in a comment. Each file is
written whole or not at all (temporary name, then renamed).
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from tetrapore._files import atomic_path
from tetrapore.displacement.phases import PHASE_NAMES
from tetrapore.results.slices import region_vertices


def _meshio():
    try:
        import meshio
    except ImportError:
        raise ImportError("writing VTK files needs meshio: pip install meshio") from None
    return meshio


def _stem(path) -> Path:
    path = Path(path)
    if path.suffix.lower() in (".vtu", ".vtm", ".vtk"):
        path = path.with_suffix("")
    if not path.name:
        raise ValueError(f"path {str(path)!r} has no file name: give e.g. 'results/run0'")
    return path


def pore_cells(network):
    """Points and cells of the pores' regions, in meshio's node order.

    Parameters
    ----------
    network : PoreNetwork

    Returns
    -------
    points : (P, 3) float64 ndarray
        Distinct vertices (m): sphere centres and their feet on the walls,
        shared between cells (feet are computed exactly the same way for
        every cell, so equal points merge).
    blocks : list of (cell_type, (K, n) int64 connectivity, (K,) pore ids)
        ``"tetra"``, ``"wedge"`` and ``"hexahedron"`` blocks, each cell
        oriented with positive volume in VTK's convention (meshio's for the
        wedge, which it reorders to VTK's on writing).
    """
    verts, n_walls = region_vertices(network)
    m = len(verts)
    conn = {}
    # Tetrahedra: positive orientation det(v1 - v0, v2 - v0, v3 - v0) > 0.
    tet = np.flatnonzero(n_walls == 0)
    idx = np.tile(np.arange(4), (len(tet), 1))
    v = verts[tet]
    det = np.einsum("ij,ij->i", np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), v[:, 3] - v[:, 0])
    idx[det < 0] = [0, 2, 1, 3]
    conn["tetra"] = (tet, idx)
    # Prisms: meshio (gmsh) orders the wedge with the normal of (0, 1, 2)
    # pointing towards (3, 4, 5); rows 0-2 are the centres, 3-5 their feet.
    pri = np.flatnonzero(n_walls == 1)
    idx = np.tile(np.arange(6), (len(pri), 1))
    v = verts[pri]
    normal = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    down = (v[:, 3] + v[:, 4] + v[:, 5] - v[:, 0] - v[:, 1] - v[:, 2]) / 3.0
    idx[np.einsum("ij,ij->i", normal, down) < 0] = [0, 2, 1, 3, 5, 4]
    conn["wedge"] = (pri, idx)
    # Hexahedra: bottom quad 0-3, top 4-7 above them, the bottom's normal
    # (right-hand rule) pointing to the top.
    hexa = np.flatnonzero(n_walls >= 2)
    v = verts[hexa]
    two = n_walls[hexa] == 2
    # two walls: rows a, b, a1, b1, a2, b2, a12, b12 -> quads (a a1 a12 a2), (b b1 b12 b2)
    # three walls: rows a, a1, a2, a3, a12, a13, a23, a123 -> (a a1 a12 a2), (a3 a13 a123 a23)
    idx = np.where(two[:, None], [0, 2, 6, 4, 1, 3, 7, 5], [0, 1, 4, 2, 3, 5, 7, 6])
    rows = np.arange(len(hexa))[:, None]
    q = v[rows, idx]
    normal = np.cross(q[:, 1] - q[:, 0], q[:, 3] - q[:, 0])
    up = q[:, 4:].mean(axis=1) - q[:, :4].mean(axis=1)
    flip = np.einsum("ij,ij->i", normal, up) < 0
    idx[flip] = idx[flip][:, [0, 3, 2, 1, 4, 7, 6, 5]]
    conn["hexahedron"] = (hexa, idx)

    flat = verts.reshape(-1, 3)
    points, inverse = np.unique(flat, axis=0, return_inverse=True)
    inverse = inverse.reshape(m, 8)
    blocks = []
    for kind, (pores, local) in conn.items():
        if len(pores):
            c = np.take_along_axis(inverse[pores], local, axis=1).astype(np.int64)
            blocks.append((kind, c, pores.astype(np.int64)))
    return points, blocks


def _sphere_arrays(data, n: int) -> dict:
    out = {}
    for name, a in (data or {}).items():
        a = np.asarray(a, dtype=np.float64)
        if a.shape not in ((n,), (n, 3)):
            raise ValueError(
                f"sphere array {name!r} has shape {a.shape} for a packing of {n} spheres: "
                "give (N,) or (N, 3) values in sphere order"
            )
        out[name] = a
    return out


def write_vtk(path, network, pore_data=None, *, sphere_data=None, binary=True) -> dict:
    """Write the spheres and the pores of a network as ParaView files.

    Parameters
    ----------
    path : str or Path
        File stem, e.g. ``results/run0`` (a ``.vtu``/``.vtm`` suffix is
        dropped): writes ``run0_spheres.vtu``, ``run0_pores.vtu`` and
        ``run0.vtm`` (see the module docstring for what each holds).
    network : PoreNetwork
        The network; the pores always get its geometry arrays (``pore_id``,
        ``void_volume``, ``region_volume`` in m^3).
    pore_data : dict of (M,) arrays, optional
        More per-pore arrays, by name, in pore order (e.g.
        `DrainageResult.pore_arrays`: phase, invasion Pc, cluster, pressure).
    sphere_data : dict of (N,) or (N, 3) arrays, optional
        More per-sphere point arrays, by name, in sphere order (e.g. the force
        vectors of `tetrapore.mechanics.CapillaryForces.sphere_arrays`, N).
    binary : bool
        Binary (zlib) or ASCII XML.

    Returns
    -------
    dict
        Paths ``{"spheres": ..., "pores": ..., "multiblock": ...}``.
    """
    meshio = _meshio()
    stem = _stem(path)
    stem.parent.mkdir(parents=True, exist_ok=True)
    packing = network.packing
    centres = np.asarray(packing.centres, dtype=np.float64)
    radii = np.asarray(packing.radii, dtype=np.float64)
    spheres = meshio.Mesh(
        centres,
        [("vertex", np.arange(len(centres), dtype=np.int64)[:, None])],
        point_data={
            "radius": radii,
            "diameter": 2.0 * radii,
            "hidden": np.asarray(network.hidden).astype(np.int32),
            **_sphere_arrays(sphere_data, len(centres)),
        },
    )
    m = int(network.n_pores)
    arrays = {
        "pore_id": np.arange(m, dtype=np.int64),
        "void_volume": np.asarray(network.pore_void_volume, dtype=np.float64),
        "region_volume": np.asarray(network.pore_region_volume, dtype=np.float64),
    }
    for name, a in (pore_data or {}).items():
        a = np.asarray(a)
        if a.shape != (m,):
            raise ValueError(
                f"pore array {name!r} has shape {a.shape} for a network of {m} pores: "
                "pass the network these pores belong to"
            )
        arrays[name] = a.astype(np.int32) if a.dtype in (np.bool_, np.int8) else a
    points, blocks = pore_cells(network)
    pores = meshio.Mesh(
        points,
        [(kind, c) for kind, c, _ in blocks],
        cell_data={name: [a[ids] for _, _, ids in blocks] for name, a in arrays.items()},
    )
    sphere_path = stem.with_name(stem.name + "_spheres.vtu")
    pore_path = stem.with_name(stem.name + "_pores.vtu")
    vtm_path = stem.with_name(stem.name + ".vtm")
    for target, mesh in ((sphere_path, spheres), (pore_path, pores)):
        with atomic_path(target) as tmp:
            meshio.write(tmp, mesh, file_format="vtu", binary=bool(binary))
    codes = ", ".join(f"{k} {v}" for k, v in PHASE_NAMES.items())
    with atomic_path(vtm_path) as tmp:
        tmp.write_text(
            '<?xml version="1.0"?>\n'
            '<VTKFile type="vtkMultiBlockDataSet" version="1.0">\n'
            f"  <!-- pore array 'phase' codes: {codes} -->\n"
            "  <vtkMultiBlockDataSet>\n"
            f'    <DataSet index="0" name="spheres" file={quoteattr(sphere_path.name)}/>\n'
            f'    <DataSet index="1" name="pores" file={quoteattr(pore_path.name)}/>\n'
            "  </vtkMultiBlockDataSet>\n"
            "</VTKFile>\n"
        )
    return {"spheres": sphere_path, "pores": pore_path, "multiblock": vtm_path}
