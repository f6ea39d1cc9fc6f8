"""ParaView output: files read back, arrays, and the written cells tile the box."""

import itertools
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.displacement import EXCLUDED, INVADED, NW_RESERVOIR, TRAPPED, W_RESERVOIR, WETTING

# Outward faces of VTK's linear cells, in VTK's own node order (vtkTetra,
# vtkWedge: the normal of (0, 1, 2) points away from (3, 4, 5), vtkHexahedron).
VTK_FACES = {
    10: [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)],
    13: [(0, 1, 2), (3, 5, 4), (0, 3, 4, 1), (1, 4, 5, 2), (2, 5, 3, 0)],
    12: [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)],
}


def signed_volume(points, faces):
    """Divergence theorem over outward faces (fans of triangles): exact for planar faces."""
    v = 0.0
    for f in faces:
        p0 = points[f[0]]
        for a, b in itertools.pairwise(f[1:]):
            v += np.dot(p0, np.cross(points[a], points[b]))
    return v / 6.0


def read_ascii_vtu(path):
    """Points, connectivity, offsets, types and cell arrays of an ASCII .vtu, by hand."""
    root = ET.parse(path).getroot()
    piece = root.find("UnstructuredGrid/Piece")

    def data(el):
        return np.array(el.text.split(), dtype=np.float64)

    points = data(piece.find("Points/DataArray")).reshape(-1, 3)
    cells = {el.get("Name"): data(el) for el in piece.find("Cells")}
    cell_data = {el.get("Name"): data(el) for el in piece.find("CellData")}
    return (
        points,
        cells["connectivity"].astype(int),
        cells["offsets"].astype(int),
        (cells["types"].astype(int)),
        cell_data,
    )


@pytest.fixture(scope="module")
def drained():
    pk = random_packing(250, np.random.default_rng(7), side=2e-3)
    net = tp.PoreNetwork.from_packing(pk)
    return net, tp.drainage(net, sides="closed")


def test_written_cells_tile_the_box_in_vtk_order(drained, tmp_path):
    net, res = drained
    paths = res.to_vtk(tmp_path / "run", binary=False)
    points, conn, offsets, types, cd = read_ascii_vtu(paths["pores"])
    assert len(types) == net.n_pores
    assert set(types) == {10, 12, 13}  # all three kinds are checked
    starts = np.concatenate(([0], offsets[:-1]))
    vols = np.array(
        [
            signed_volume(points[conn[s:e]], VTK_FACES[t])
            for s, e, t in zip(starts, offsets, types, strict=True)
        ]
    )
    pore = cd["pore_id"].astype(int)
    assert sorted(pore) == list(range(net.n_pores))
    # Orientation right for every cell type (no inverted cell in ParaView).
    big = net.pore_region_volume[pore] > 1e-12 * net.packing.box_volume
    assert (vols[big] > 0).all()
    # ASCII coordinates carry 12 digits: volumes agree to that precision.
    scale = net.packing.box_volume / net.n_pores
    assert np.allclose(vols, net.pore_region_volume[pore], rtol=1e-7, atol=1e-8 * scale)
    assert vols.sum() == pytest.approx(net.packing.box_volume, rel=1e-9)
    # One-wall pores are wedges, two- and three-wall pores hexahedra.
    n_walls = (net.pore_vertices[pore] < 0).sum(axis=1)
    assert np.array_equal(types, np.select([n_walls == 0, n_walls == 1], [10, 13], 12))


def test_files_read_back_with_meshio(drained, tmp_path):
    net, res = drained
    pn = float(res.pc[len(res.pc) // 2])
    paths = tp.results.vtk.write_vtk(tmp_path / "sub" / "run.vtu", net, res.pore_arrays(pn))
    assert {p.name for p in paths.values()} == {"run_spheres.vtu", "run_pores.vtu", "run.vtm"}
    # Written under temporary names and renamed: nothing else is left in the folder.
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == sorted(
        p.name for p in paths.values()
    )
    sph = meshio.read(paths["spheres"])
    assert len(sph.points) == net.packing.n
    assert np.array_equal(sph.points, net.packing.centres)
    assert np.array_equal(sph.point_data["radius"], net.packing.radii)
    assert sum(len(c.data) for c in sph.cells) == net.packing.n

    m = meshio.read(paths["pores"])
    assert sum(len(c.data) for c in m.cells) == net.n_pores
    # Exact geometry from the binary file, in meshio's order (its wedge is
    # VTK's with the triangles reversed): each cell is its pore's region.
    vtk_type = {"tetra": 10, "wedge": 13, "hexahedron": 12}
    meshio_wedge = [0, 2, 1, 3, 5, 4]
    vols = []
    for block, ids in zip(m.cells, m.cell_data["pore_id"], strict=True):
        for cell, p in zip(block.data, ids, strict=True):
            if block.type == "wedge":
                cell = cell[meshio_wedge]
            vols.append((p, signed_volume(m.points[cell], VTK_FACES[vtk_type[block.type]])))
    p, v = np.array(vols).T
    assert np.allclose(v, net.pore_region_volume[p.astype(int)], rtol=1e-9, atol=1e-25)
    assert v.sum() == pytest.approx(net.packing.box_volume, rel=1e-12)
    names = {"phase", "invasion_pc", "is_invaded", "cluster", "pw", "void_volume"}
    assert names | {"region_volume", "pore_id", "counted"} <= set(m.cell_data)
    a = {k: np.concatenate(v) for k, v in m.cell_data.items()}
    order = np.argsort(a["pore_id"])
    a = {k: v[order] for k, v in a.items()}
    assert np.array_equal(a["pore_id"], np.arange(net.n_pores))
    state = res.state_at(pn)
    assert np.array_equal(a["phase"], state)
    assert np.array_equal(a["void_volume"], net.pore_void_volume)
    # Never-drained pores: +inf invasion Pc, as in the result itself, and is_invaded 0.
    never = ~np.isfinite(res.invasion_pc)
    assert never.any() and np.isposinf(a["invasion_pc"][never]).all()
    assert np.array_equal(a["invasion_pc"], res.invasion_pc)
    assert np.array_equal(a["is_invaded"], (state == INVADED).astype(int))
    # Phase pressures: Pn in the non-wetting phase, 0 in the reservoir-linked
    # wetting phase, Pn - Pc_trap in each trapped cluster, NaN when excluded.
    nw = (state == INVADED) | (state == NW_RESERVOIR)
    assert np.all(a["pw"][nw] == pn)
    assert np.all(a["pw"][(state == WETTING) | (state == W_RESERVOIR)] == 0.0)
    tr = state == TRAPPED
    cl = res.trapped.pore_cluster[tr]
    assert np.allclose(a["pw"][tr], pn - res.trapped.pc_trap[cl], rtol=0, atol=1e-12)
    assert np.array_equal(a["cluster"][tr], cl) and np.all(a["cluster"][~tr] == -1)
    assert np.isnan(a["pw"][state == EXCLUDED]).all() and (state == EXCLUDED).any()
    vtm = paths["multiblock"].read_text()
    assert "run_spheres.vtu" in vtm and "run_pores.vtu" in vtm
    assert "0 wetting, 1 non_wetting, 2 trapped_wetting" in vtm  # the phase codes are named


def test_network_only_and_errors(drained, tmp_path):
    net, res = drained
    paths = tp.results.vtk.write_vtk(tmp_path / "geom", net)
    m = meshio.read(paths["pores"])
    assert set(m.cell_data) == {"pore_id", "void_volume", "region_volume"}
    import dataclasses

    bare = dataclasses.replace(res, network=None)
    with pytest.raises(ValueError, match="holds no network"):
        bare.to_vtk(tmp_path / "x")
    other = tp.PoreNetwork.from_packing(tp.fcc_packing(cells=2, radius=1.0))
    with pytest.raises(ValueError, match="for a network of"):
        bare.to_vtk(tmp_path / "x", other)
    with pytest.raises(ValueError, match="pn must be"):
        res.to_vtk(tmp_path / "x", pn=-1.0)
