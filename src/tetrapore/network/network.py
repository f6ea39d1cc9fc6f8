"""The `PoreNetwork`: pores and throats of the regular triangulation of a packing.

Each finite cell of the regular (weighted Delaunay) triangulation of the
sphere centres, weighted by the squared radii, with the six walls as six
extra vertices, is a pore; each facet between two pores is a throat
(SPEC 4). Volumes are exact (SPEC 4.2); each throat carries the
Mayer-Stowe-Princen entry radius of its cross-section (SPEC 4.3).
"""

from __future__ import annotations

import contextlib
import json
import sys
import time
from pathlib import Path

import numpy as np

from tetrapore import _core
from tetrapore._files import atomic_path
from tetrapore._npz import read_npz, write_npz
from tetrapore._validation import _list, check_threads, contact_angle, positive_number
from tetrapore.network import _periodic
from tetrapore.packing import Packing
from tetrapore.packing.periodic import MAX_IMAGE, axis_names

#: Wall codes used in `pore_vertices` and `throat_vertices` (negative ids).
WALLS = {"xmin": -1, "xmax": -2, "ymin": -3, "ymax": -4, "zmin": -5, "zmax": -6}

#: Interfacial tension of water against air at 20 C (N/m).
SIGMA_WATER_AIR = 0.0728


def wall_bit(wall: str) -> int:
    """Bit of `pore_walls` for a wall name ('xmin' ... 'zmax')."""
    try:
        return 1 << (-WALLS[wall] - 1)
    except KeyError:
        raise ValueError(f"unknown wall {wall!r}; use one of {', '.join(WALLS)}") from None


class PoreNetwork:
    """Pores (cells) and throats (facets) of a packing's regular triangulation.

    Build it with `PoreNetwork.from_packing`. All arrays are numpy, lengths
    in metres, areas in m^2, volumes in m^3.

    Attributes
    ----------
    packing : Packing
        The packing it was built from.
    pore_vertices : (M, 4) int64
        Sphere indices of each pore's vertices; walls have negative codes
        (`WALLS`: -1 xmin, -2 xmax, -3 ymin, -4 ymax, -5 zmin, -6 zmax).
    pore_neighbours : (M, 4) int64
        The pore across the facet opposite each vertex, -1 where there is none.
    pore_region_volume, pore_void_volume : (M,) float64
        Volume of the pore's region and of the void in it (m^3).
    pore_centroid : (M, 3) float64
        Centroid of the pore's region (m).
    pore_walls : (M,) uint8
        Bit ``2 * axis + side`` set when the pore touches that wall (bit 4 the
        bottom z-min, bit 5 the top z-max); see `wall_bit`.
    throat_pores : (T, 2) int64
        The two pores of each throat (first < second), listed by the first
        pore in the order of its facets (the columns of `pore_neighbours`).
    throat_vertices : (T, 3) int64
        The facet's vertices (sphere indices or wall codes).
    throat_area : (T,) float64
        Void area of the throat's cross-section (m^2).
    throat_inscribed_radius : (T,) float64
        Radius of the largest empty circle of the section (m): inside its polygon, clear of solid.
    throat_entry_radius : (T,) float64
        MS-P entry radius at the network's contact angle `theta` (m); 0 for a
        section of no area (never entered).
    theta : float
        Contact angle (radians) of `throat_entry_radius`.
    hidden : (N,) bool
        Spheres that are not vertices of the regular triangulation (still solid).
    vertex_sphere, vertex_image : (V,) int64, (V, 3) int64
        Periodic packings only: the vertex ids of `pore_vertices` and
        `throat_vertices` are rows of these, the sphere each vertex is a copy
        of and its shift in periods along x, y, z (see `vertex_centres`).
    throat_shift : (T, 3) int8
        Periodic packings only: the copy of the throat's second pore that
        meets the first lies shifted by this many periods (0 inside the box).
    timings : dict
        Seconds spent in triangulation, pore geometry and throats.
    """

    def __init__(
        self,
        packing: Packing,
        arrays: dict,
        theta: float,
        timings: dict | None = None,
        ghost_margin: float | None = None,
    ):
        self.packing = packing
        self.theta = float(theta)
        self.timings = dict(timings or {})
        periodic = any(packing.periodic)
        for name in _ARRAYS + (_PERIODIC_ARRAYS if periodic else ()):
            value = np.asarray(arrays[name])
            value.setflags(write=False)
            setattr(self, name, value)
        self._ghosts = (
            _periodic.Ghosts(self.vertex_sphere, self.vertex_image, float(ghost_margin))
            if periodic
            else None
        )
        self._vertex_centres = None

    # -- construction -------------------------------------------------------
    @classmethod
    def from_packing(
        cls,
        packing: Packing,
        *,
        theta: float = 0.0,
        degrees: bool = False,
        threads: int = 0,
        progress: bool | None = None,
    ) -> PoreNetwork:
        """Build the network of a packing.

        Parameters
        ----------
        packing : Packing
            The spheres and box (m).
        theta : float, optional
            Contact angle for `throat_entry_radius`, through the wetting
            phase; radians unless ``degrees=True``. Must be in [0, 90) degrees.
        degrees : bool, optional
            Read `theta` in degrees.
        threads : int, optional
            Worker threads for the cells' numbering and the geometry (0: all
            cores). The results do not depend on it.
        progress : bool, optional
            Show the progress of the geometry passes (tqdm if installed, else
            lines on stderr); by default for packings of more than 1e5 spheres.

        Notes
        -----
        Triangulation O(N log N) (CGAL, sequential, spatially sorted), pore
        geometry and throats O(N), memory O(N). The geometry runs in chunks, so
        Ctrl-C stops it within a chunk (one to two seconds); the triangulation
        itself (about 7 s for 1e6 spheres) runs to its end first.
        """
        if not isinstance(packing, Packing):
            raise TypeError(f"from_packing needs a tetrapore.Packing, got {type(packing).__name__}")
        theta = contact_angle(theta, degrees=degrees)
        threads = check_threads(threads)
        box = np.ascontiguousarray(packing.box)
        c, r = packing.centres, packing.radii
        bar = _Stages(packing.n > 100_000 if progress is None else bool(progress))
        t0 = time.perf_counter()
        bar.say(f"triangulating {packing.n} spheres")
        extra, margin = {}, None
        if any(packing.periodic):
            cells, neighbours, shift, hidden, ghosts = _periodic.triangulate(packing, threads)
            c, r, box = ghosts.centres(packing), packing.radii[ghosts.sphere], ghosts.box(packing)
            extra = {
                "vertex_sphere": ghosts.sphere,
                "vertex_image": ghosts.image,
                "throat_shift": _periodic.throat_shift(neighbours, shift),
            }
            margin = ghosts.margin
        else:
            cells, neighbours, hidden = _core.regular_triangulation(c, r, box, threads)
        t1 = time.perf_counter()
        parts = bar.chunks(
            len(cells), "pores", lambda a, b: _core.pore_geometry(c, r, box, cells[a:b], threads)
        )
        region, void, centroid, is_pore = (np.concatenate(x) for x in zip(*parts, strict=True))
        t2 = time.perf_counter()

        # Cells that bound nothing in the box (only walls) are not pores.
        keep = is_pore.astype(bool)
        if not keep.all() and extra:
            raise RuntimeError("a canonical cell of a periodic packing bounds no space (a bug)")
        if not keep.all():
            new_id = np.full(len(cells) + 1, -1, dtype=np.int64)  # last slot maps -1 -> -1
            new_id[np.nonzero(keep)[0]] = np.arange(int(keep.sum()))
            cells, neighbours = cells[keep], new_id[neighbours[keep]]
            region, void, centroid = region[keep], void[keep], centroid[keep]
        throat_pores, throat_vertices, walls = _core.network_topology(
            cells, neighbours, extra.get("vertex_sphere"), threads
        )
        parts = bar.chunks(
            len(throat_vertices),
            "throats",
            lambda a, b: _core.throat_geometry(c, r, box, throat_vertices[a:b], theta, threads),
        )
        area, r_in, r_entry = (np.concatenate(x) for x in zip(*parts, strict=True))
        t3 = time.perf_counter()

        arrays = {
            "pore_vertices": cells,
            "pore_neighbours": neighbours,
            "pore_region_volume": region,
            "pore_void_volume": void,
            "pore_centroid": centroid,
            "pore_walls": walls,
            "throat_pores": throat_pores,
            "throat_vertices": throat_vertices,
            "throat_area": area,
            "throat_inscribed_radius": r_in,
            "throat_entry_radius": r_entry,
            "hidden": hidden.astype(bool),
            **extra,
        }
        timings = {"triangulation_s": t1 - t0, "pores_s": t2 - t1, "throats_s": t3 - t2}
        return cls(packing, arrays, theta, timings, ghost_margin=margin)

    # -- sizes and derived quantities -----------------------------------------
    @property
    def n_pores(self) -> int:
        """Number of pores M."""
        return len(self.pore_vertices)

    @property
    def n_throats(self) -> int:
        """Number of throats T."""
        return len(self.throat_pores)

    @property
    def n_hidden(self) -> int:
        """Number of hidden spheres (not vertices; still solid)."""
        return int(self.hidden.sum())

    @property
    def box(self) -> np.ndarray:
        """(2, 3) box corners (m)."""
        return self.packing.box

    @property
    def periodic(self) -> tuple[bool, bool, bool]:
        """Whether the network wraps along x, y and z (its packing's periodic axes)."""
        return self.packing.periodic

    @property
    def vertex_centres(self) -> np.ndarray:
        """(V, 3) centres (m) of the vertices that `pore_vertices` and `throat_vertices` index.

        The packing's centres, and for a periodic packing their shifted copies after them.
        """
        if self._ghosts is None:
            return self.packing.centres
        if self._vertex_centres is None:
            self._vertex_centres = self._ghosts.centres(self.packing)
            self._vertex_centres.setflags(write=False)
        return self._vertex_centres

    @property
    def vertex_radii(self) -> np.ndarray:
        """(V,) radii (m) of the vertices (see `vertex_centres`)."""
        if self._ghosts is None:
            return self.packing.radii
        return self.packing.radii[self.vertex_sphere]

    @property
    def vertex_box(self) -> np.ndarray:
        """(2, 3) box (m) whose walls the geometry of the vertices sees: the packing's,
        grown beyond the periodic faces for a periodic packing (no walls there)."""
        if self._ghosts is None:
            return self.packing.box
        return self._ghosts.box(self.packing)

    def throat_ends(self, position: np.ndarray, throats=slice(None)):
        """Per-pore points (M, 3) (m) at the two ends of `throats` (a slice, default all):
        the first pore's, and the second's as its copy that meets the first (shifted
        across the periodic faces of a periodic network)."""
        a, b = self.throat_pores[throats, 0], self.throat_pores[throats, 1]
        far = position[b]
        if self._ghosts is not None:
            far = far + self.throat_shift[throats] * (self.box[1] - self.box[0])
        return position[a], far

    def second_pores_apart(self, centroid: np.ndarray, *per_pore):
        """What a throat kernel that reads both pores' centroids needs on a periodic
        network: each throat's second pore as a row of its own after the pores, at the
        centroid of its copy that meets the first.

        Returns ``(throat_pores, centroid, *per_pore)``, the pore arrays with those
        rows appended (the inputs themselves for a network with walls); a pore id
        M + t of the kernel's output is the second pore of throat t.
        """
        if self._ghosts is None:
            return (self.throat_pores, centroid, *per_pore)
        second = self.throat_pores[:, 1]
        _, far = self.throat_ends(centroid)
        pores = np.column_stack([self.throat_pores[:, 0], self.n_pores + np.arange(self.n_throats)])
        return (
            pores,
            np.ascontiguousarray(np.concatenate([centroid, far])),
            *(np.ascontiguousarray(np.concatenate([v, v[second]])) for v in per_pore),
        )

    def pore_of_row(self, rows: np.ndarray) -> np.ndarray:
        """The pores of rows of `second_pores_apart`'s arrays."""
        rows = np.asarray(rows)
        if self._ghosts is None:
            return rows
        extra = rows >= self.n_pores
        return np.where(extra, self.throat_pores[np.where(extra, rows - self.n_pores, 0), 1], rows)

    @property
    def mean_diameter(self) -> float:
        """Mass-weighted mean grain diameter sum(d^4) / sum(d^3) (m): Dbar of P*."""
        d = 2.0 * self.packing.radii
        return float(np.sum(d**4) / np.sum(d**3))

    @property
    def porosity(self) -> float:
        """Void fraction of the pores' regions (equals the box porosity: the regions tile it)."""
        return float(self.pore_void_volume.sum() / self.pore_region_volume.sum())

    def touches(self, wall: str) -> np.ndarray:
        """(M,) bool: pores that have the wall ('xmin' ... 'zmax') as a vertex."""
        return (self.pore_walls & wall_bit(wall)) != 0

    def entry_radius(self, theta: float = 0.0, *, degrees: bool = False, threads: int = 0):
        """(T,) MS-P entry radii (m) at contact angle theta (radians unless degrees)."""
        theta = contact_angle(theta, degrees=degrees)
        if theta == self.theta:
            return self.throat_entry_radius
        return _core.throat_geometry(
            self.vertex_centres,
            np.ascontiguousarray(self.vertex_radii),
            np.ascontiguousarray(self.vertex_box),
            np.ascontiguousarray(self.throat_vertices),
            theta,
            check_threads(threads),
        )[2]

    def entry_pressure(
        self, sigma: float = SIGMA_WATER_AIR, theta: float = 0.0, *, degrees: bool = False
    ) -> np.ndarray:
        """(T,) entry capillary pressure Pe = sigma / r_entry (Pa).

        Parameters
        ----------
        sigma : float
            Interfacial tension (N/m).
        theta : float
            Contact angle through the wetting phase (radians unless ``degrees``).

        Returns
        -------
        (T,) float64 ndarray
            Pa; inf for throats of no area (never entered).
        """
        sigma = positive_number(sigma, "sigma (N/m)")
        r = self.entry_radius(theta, degrees=degrees)
        # sigma / r where r > 0, inf elsewhere (NaN too), in three passes.
        return np.divide(sigma, r, out=np.full(r.shape, np.inf), where=r > 0)

    def to_openpnm(self, **options):
        """This network as an OpenPNM 3 `Network`; see `tetrapore.network.openpnm.to_openpnm`."""
        from tetrapore.network.openpnm import to_openpnm

        return to_openpnm(self, **options)

    # -- output ---------------------------------------------------------------
    def summary(self, sigma: float = SIGMA_WATER_AIR) -> str:
        """Counts, porosities and entry-pressure percentiles (Pa and P*)."""
        pe = self.entry_pressure(sigma, self.theta)
        finite = pe[np.isfinite(pe)]
        q = np.percentile(finite, [5, 25, 50, 75, 95]) if len(finite) else np.full(5, np.nan)
        star = q * self.mean_diameter / sigma
        lines = [
            f"PoreNetwork of {self.packing.n} spheres ({self.n_hidden} hidden)",
            f"  pores {self.n_pores}, throats {self.n_throats}",
            f"  porosity: box {self.packing.porosity:.5f}, network {self.porosity:.5f}",
            f"  mean diameter (mass-weighted) {self.mean_diameter:.6g} m, "
            f"theta {np.degrees(self.theta):.3g} deg, sigma {sigma:g} N/m",
            "  entry pressure percentiles  5%, 25%, 50%, 75%, 95%:",
            "    Pa  " + "  ".join(f"{v:10.5g}" for v in q),
            "    P*  " + "  ".join(f"{v:10.5g}" for v in star),
        ]
        if self._ghosts is not None:
            lines.insert(2, f"  periodic along {axis_names(self.periodic)}: "
                         f"{len(self.vertex_sphere) - self.packing.n} ghost copies "
                         f"within {self._ghosts.margin:.4g} m of the faces")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"<PoreNetwork pores={self.n_pores} throats={self.n_throats} spheres={self.packing.n}>"
        )

    def save(self, path, *, compress: bool = False, progress: bool | None = None) -> Path:
        """Write the network and its packing to an ``.npz`` file; returns the path.

        Every array, the contact angle, the timings and the whole packing
        (centres, radii, box in metres, `wall_tolerance`, metadata as JSON)
        are kept, with the file format version `FORMAT_VERSION`, so that
        `load` gives back an equal network. The file is written under a
        temporary name and renamed, so a failed write leaves no partial file.

        Parameters
        ----------
        path : str or Path
            The file to write (no suffix is added).
        compress : bool
            Deflate the arrays: the file is about half the size (the indices
            shrink, the geometry hardly does), but writing and reading take
            several times longer (1e6 spheres on a 2-core machine: 645 MB
            against 1.43 GB, saved in 37 s against 7 s, loaded in 13 to 20 s
            against 6 s, 13 s when the file is not in the page cache).
            `load` reads either.
        progress : bool, optional
            Show the bytes written (tqdm if installed, else a line on
            stderr); by default for networks of more than 512 MB (about 4e5
            spheres). Ctrl-C stops the write within 64 MB, leaving no file.

        Raises
        ------
        ValueError
            When the packing metadata cannot be written as JSON.
        OSError
            When the file cannot be written (no such folder, full disk), naming
            `path`; nothing is changed.
        """
        path = Path(path)
        fields = {
            "format": np.array(_FORMAT_NAME),
            "format_version": np.array(FORMAT_VERSION, dtype=np.int64),
            "centres": self.packing.centres,
            "radii": self.packing.radii,
            "box": self.packing.box,
            "wall_tolerance": np.array(self.packing.wall_tolerance, dtype=np.float64),
            "periodic": np.array(self.packing.periodic, dtype=np.bool_),
            "packing_metadata": np.array(_to_json(self.packing.metadata, "packing metadata")),
            "theta": np.array(self.theta, dtype=np.float64),
            "timings": np.array(_to_json(self.timings, "timings")),
            **{name: getattr(self, name) for name in _ARRAYS},
        }
        if self._ghosts is not None:
            fields["ghost_margin"] = np.array(self._ghosts.margin, dtype=np.float64)
            fields.update({name: getattr(self, name) for name in _PERIODIC_ARRAYS})
        with atomic_path(path) as tmp, open(tmp, "wb") as f, _byte_bar("saved", progress) as bar:
            write_npz(f, fields, compress=compress, progress=bar)
        return path

    @classmethod
    def load(cls, path, *, progress: bool | None = None) -> PoreNetwork:
        """Read a network written by `save`, checking everything in it.

        Parameters
        ----------
        path : str or Path
            The file written by `save`.
        progress : bool, optional
            Show the bytes read (tqdm if installed, else a line on stderr);
            by default for files of more than 512 MB. Ctrl-C stops the read
            within 64 MB.

        Raises
        ------
        NetworkFileError
            When the file is not a network file, was written by another format
            version, or any array is missing, damaged, of the wrong dtype or
            shape, out of range or inconsistent with the others; the message
            names the file and the array.
        OSError
            When the file cannot be opened (missing, no permission).

        Notes
        -----
        The checks cost O(N + M): dtypes, shapes, finiteness and ranges, the
        regions tiling the box, and the throats rebuilt from the pores and
        their neighbours (`_core.network_topology`) and compared.
        """
        path = Path(path)
        data = _read_npz(path, progress)
        _check_format(path, data)
        packing = _packing_from(path, data)
        theta = _scalar(path, data, "theta")
        try:
            theta = contact_angle(theta)
        except ValueError as exc:
            raise NetworkFileError(f"{path}: array 'theta': {exc}") from None
        timings = _from_json(path, data, "timings")
        arrays = _checked_arrays(path, data, packing)
        margin = _scalar(path, data, "ghost_margin") if any(packing.periodic) else None
        return cls(packing, arrays, theta, timings, ghost_margin=margin)


class NetworkFileError(ValueError):
    """A network file that cannot be read: the message names the file, the array and why."""


#: Version of the `PoreNetwork.save` file format; `load` reads only this one.
FORMAT_VERSION = 1
_FORMAT_NAME = "tetrapore.PoreNetwork"

# dtype and shape of every array of a network file; N spheres, M pores, T throats.
_SPEC = {
    "centres": (np.float64, ("N", 3)),
    "radii": (np.float64, ("N",)),
    "box": (np.float64, (2, 3)),
    "hidden": (np.bool_, ("N",)),
    "pore_vertices": (np.int64, ("M", 4)),
    "pore_neighbours": (np.int64, ("M", 4)),
    "pore_region_volume": (np.float64, ("M",)),
    "pore_void_volume": (np.float64, ("M",)),
    "pore_centroid": (np.float64, ("M", 3)),
    "pore_walls": (np.uint8, ("M",)),
    "throat_pores": (np.int64, ("T", 2)),
    "throat_vertices": (np.int64, ("T", 3)),
    "throat_area": (np.float64, ("T",)),
    "throat_inscribed_radius": (np.float64, ("T",)),
    "throat_entry_radius": (np.float64, ("T",)),
    "periodic": (np.bool_, (3,)),
    "vertex_sphere": (np.int64, ("V",)),
    "vertex_image": (np.int64, ("V", 3)),
    "throat_shift": (np.int8, ("T", 3)),
}
# The array whose length defines each size.
_SIZE_FROM = {"N": "radii", "M": "pore_vertices", "T": "throat_pores", "V": "vertex_sphere"}
# Quantities that are finite and >= 0 (m, m^2, m^3).
_NON_NEGATIVE = (
    "pore_region_volume",
    "pore_void_volume",
    "throat_area",
    "throat_inscribed_radius",
    "throat_entry_radius",
)
# Every array of a file: the network's, the packing's and the scalars.
_KEYS = {
    *_SPEC,
    "format",
    "format_version",
    "wall_tolerance",
    "packing_metadata",
    "theta",
    "timings",
    "ghost_margin",
}
_REBUILD = "the file is damaged or not from PoreNetwork.save; rebuild it from its packing"


def _to_json(value: dict, what: str) -> str:
    try:
        return json.dumps(value, sort_keys=True)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"{what} cannot be saved: {exc}; keep it to JSON types (dict, list, str, numbers)"
        ) from None


def _read_npz(path: Path, progress: bool | None) -> dict:
    """Every array of the file, read in full (so that damage shows here)."""
    if path.is_dir():
        raise NetworkFileError(f"{path}: is a folder; give the network file (.npz) in it")
    with open(path, "rb") as f:  # a missing or unreadable file: Python's own OSError
        if f.read(4) not in (b"PK\x03\x04", b"PK\x05\x06"):
            raise NetworkFileError(f"{path}: not a network file (.npz, a zip archive); {_REBUILD}")
        f.seek(0)
        try:
            with _byte_bar("loaded", progress) as bar:
                data = read_npz(f, progress=bar)
        # Damaged zip and .npy headers fail in many ways (BadZipFile, zlib.error,
        # NotImplementedError for an unknown compression, RuntimeError for a flag
        # read as encryption, struct.error, MemoryError for an absurd shape...):
        # each means the same to the user, and nothing has been done with the data.
        except Exception as exc:
            raise NetworkFileError(
                f"{path}: cannot be read as a network file (.npz): {type(exc).__name__}: {exc}; "
                f"{_REBUILD}"
            ) from None
    for name, value in data.items():
        if not isinstance(value, np.ndarray):  # a zip member that is no .npy array
            raise NetworkFileError(f"{path}: {name!r} is not an array; {_REBUILD}")
        if name not in _KEYS:
            raise NetworkFileError(
                f"{path}: unexpected array {name!r} (not in format {FORMAT_VERSION}); {_REBUILD}"
            )
    return data


def _array(path: Path, data: dict, name: str) -> np.ndarray:
    if name not in data:
        raise NetworkFileError(f"{path}: array {name!r} is missing; {_REBUILD}")
    return data[name]


def _scalar(path: Path, data: dict, name: str):
    value = _array(path, data, name)
    if value.shape != ():
        raise NetworkFileError(f"{path}: array {name!r} must be a scalar, got shape {value.shape}")
    return value.item()


def _check_format(path: Path, data: dict) -> None:
    kind = _scalar(path, data, "format") if "format" in data else None
    if kind != _FORMAT_NAME:
        raise NetworkFileError(
            f"{path}: not a tetrapore network file (no format {_FORMAT_NAME!r}); networks "
            "saved before format versions existed must be rebuilt from their packing"
        )
    version = _scalar(path, data, "format_version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise NetworkFileError(
            f"{path}: array 'format_version' must be an integer, got {version!r}; {_REBUILD}"
        )
    if version != FORMAT_VERSION:
        raise NetworkFileError(
            f"{path}: format version {version} (array 'format_version'), but this tetrapore "
            f"reads version {FORMAT_VERSION}; use the tetrapore that wrote it, or rebuild the "
            "network from its packing"
        )


def _from_json(path: Path, data: dict, name: str) -> dict:
    text = _scalar(path, data, name)
    try:
        value = json.loads(text) if isinstance(text, str) else None
    except ValueError:
        value = None
    if not isinstance(value, dict):
        raise NetworkFileError(f"{path}: array {name!r} must hold a JSON object; {_REBUILD}")
    return value


def _packing_from(path: Path, data: dict) -> Packing:
    arrays = {name: _typed(path, data, name) for name in ("centres", "radii", "box")}
    tolerance = _scalar(path, data, "wall_tolerance")
    metadata = _from_json(path, data, "packing_metadata")
    periodic = tuple(_typed(path, data, "periodic")) if "periodic" in data else False
    try:
        return Packing(**arrays, metadata=metadata, wall_tolerance=tolerance, periodic=periodic)
    except (TypeError, ValueError) as exc:
        raise NetworkFileError(
            f"{path}: the packing (arrays centres, radii, box, wall_tolerance) is invalid: {exc}"
        ) from None


def _typed(path: Path, data: dict, name: str, sizes: dict | None = None) -> np.ndarray:
    """The array `name`, checked against its dtype and shape in `_SPEC`."""
    value = _array(path, data, name)
    dtype, shape = _SPEC[name]
    want = tuple((sizes or {}).get(d, d) for d in shape)
    fits = value.ndim == len(want) and all(
        isinstance(w, str) or s == w for s, w in zip(value.shape, want, strict=True)
    )
    if value.dtype != dtype or not fits:
        dims = ", ".join(str(d) for d in shape) + ("," if len(shape) == 1 else "")
        known = ", ".join(
            f"{k} = {v} (the length of {_SIZE_FROM[k]!r})"
            for k, v in (sizes or {}).items()
            if k in shape
        )
        raise NetworkFileError(
            f"{path}: array {name!r} must be {np.dtype(dtype).name} of shape ({dims})"
            f"{f' with {known}' if known else ''}, got {value.dtype} of shape {value.shape}; "
            f"{_REBUILD}"
        )
    if value.dtype == np.float64 and not np.isfinite(value).all():
        raise NetworkFileError(f"{path}: array {name!r} has NaN or infinite values; {_REBUILD}")
    return np.ascontiguousarray(value)


def _check_geometry(path: Path, arrays: dict, box: np.ndarray, reach: np.ndarray) -> None:
    """Invariants of the pore regions: they tile the box, their centroids lie in it
    (or within `reach` (m) beyond the periodic faces) and each holds at most its own
    volume of void (to round-off, 1e-9 of the box)."""
    region, void = arrays["pore_region_volume"], arrays["pore_void_volume"]
    box_volume = float(np.prod(box[1] - box[0]))
    if abs(region.sum() - box_volume) > 1e-9 * box_volume:
        raise NetworkFileError(
            f"{path}: array 'pore_region_volume' sums to {region.sum():.12g} m^3, but the "
            f"regions tile the box of {box_volume:.12g} m^3; {_REBUILD}"
        )
    if (void > region + 1e-9 * box_volume / max(len(region), 1)).any():
        raise NetworkFileError(
            f"{path}: array 'pore_void_volume' exceeds 'pore_region_volume'; {_REBUILD}"
        )
    margin = 1e-9 * (box[1] - box[0]) + reach
    centroid = arrays["pore_centroid"]
    if ((centroid < box[0] - margin) | (centroid > box[1] + margin)).any():
        raise NetworkFileError(f"{path}: array 'pore_centroid' lies outside the box; {_REBUILD}")


def _checked_arrays(path: Path, data: dict, packing: Packing) -> dict:
    """The network's arrays, each checked, and checked against each other."""
    n, box = packing.n, packing.box
    periodic = any(packing.periodic)
    names = _ARRAYS + (_PERIODIC_ARRAYS if periodic else ())
    sizes = {"N": n}
    sizes["M"] = len(_array(path, data, "pore_vertices"))
    sizes["T"] = len(_array(path, data, "throat_pores"))
    sizes["V"] = len(_array(path, data, "vertex_sphere")) if periodic else n
    arrays = {name: _typed(path, data, name, sizes) for name in names}
    for name in _NON_NEGATIVE:
        if (arrays[name] < 0).any():
            raise NetworkFileError(f"{path}: array {name!r} has negative values; {_REBUILD}")
    sphere = np.arange(n)
    reach = np.zeros(3)
    if periodic:
        sphere, image = arrays["vertex_sphere"], arrays["vertex_image"]
        _in_range(path, "vertex_sphere", sphere, 0, n - 1)
        _in_range(path, "vertex_image", image, -MAX_IMAGE, MAX_IMAGE)
        _in_range(path, "throat_shift", arrays["throat_shift"], -MAX_IMAGE, MAX_IMAGE)
        if not (np.array_equal(sphere[:n], np.arange(n)) and not image[:n].any()):
            raise NetworkFileError(
                f"{path}: arrays 'vertex_sphere' and 'vertex_image' do not start with the "
                f"spheres themselves; {_REBUILD}"
            )
        reach = np.where(packing.periodic, 0.5 * (box[1] - box[0]), 0.0)
    _check_geometry(path, arrays, box, reach)
    cells, neighbours = arrays["pore_vertices"], arrays["pore_neighbours"]
    _in_range(path, "pore_vertices", cells, -6, len(sphere) - 1)
    try:
        # Checks the ids and the neighbour relation, and rebuilds the throats.
        derived = list(_core.network_topology(cells, neighbours, sphere if periodic else None))
    except ValueError as exc:
        raise NetworkFileError(
            f"{path}: arrays 'pore_vertices' and 'pore_neighbours' do not form a "
            f"triangulation: {exc}; {_REBUILD}"
        ) from None
    # Each rebuilt array freed once compared, and the vertices marked a column
    # at a time: at 1e7 spheres the rebuilt throats are 4.9 GB and an (M, 4)
    # gather 1.9 GB on top of the network's 14 GB.
    for k, name in enumerate(("throat_pores", "throat_vertices", "pore_walls")):
        same = np.array_equal(arrays[name], derived[k])
        derived[k] = None
        if not same:
            raise NetworkFileError(
                f"{path}: array {name!r} does not match 'pore_vertices' and 'pore_neighbours'; "
                f"{_REBUILD}"
            )
    vertex = np.zeros(n, dtype=bool)
    for column in cells.T:
        vertex[sphere[column[column >= 0]]] = True
    if (arrays["hidden"] & vertex).any():
        raise NetworkFileError(
            f"{path}: array 'hidden' marks spheres that are pore vertices; {_REBUILD}"
        )
    return arrays


def _in_range(path: Path, name: str, ids: np.ndarray, lo: int, hi: int) -> None:
    bad = np.unique(np.nonzero((ids < lo) | (ids > hi))[0])
    if len(bad):
        raise NetworkFileError(
            f"{path}: array {name!r} has ids out of range {lo}..{hi} in rows {_list(bad)}; "
            f"{_REBUILD}"
        )


class _Stages:
    """Progress of the network build: a bar per geometry pass, run in chunks
    so that Ctrl-C (KeyboardInterrupt) gets through between them."""

    CHUNK = 4_000_000  # items a call: one to two seconds of work (each call rebuilds a grid)

    def __init__(self, enabled: bool):
        self.enabled, self.bar = enabled, None

    def say(self, text: str) -> None:
        if self.enabled:
            print(f"network: {text}", file=sys.stderr, flush=True)

    def _bar(self, total: int, what: str, unit: str):
        """A tqdm bar, or None (disabled, or no tqdm: then one line instead)."""
        if not self.enabled:
            return None
        try:
            from tqdm import tqdm
        except ImportError:
            self.say(f"{what}: {total} {unit}")
            return None
        return tqdm(total=total, desc=f"network {what}", unit=unit, unit_scale=True)

    def chunks(self, n: int, what: str, work) -> list:
        bar = self._bar(n, what, what[:-1])
        out = []
        try:
            for a in range(0, max(n, 1), self.CHUNK):
                b = min(n, a + self.CHUNK)
                out.append(work(a, b))
                if bar is not None:
                    bar.update(b - a)
        finally:
            if bar is not None:
                bar.close()
        return out


# Files (and networks) above this many bytes show their progress by default.
_BIG_FILE = 1 << 29


@contextlib.contextmanager
def _byte_bar(what: str, progress: bool | None):
    """A `progress(n, total)` for the file passes: a bar of bytes, made at the first
    call, shown if `progress` (None: for more than `_BIG_FILE` bytes in all)."""
    bars = []  # the bar once made (None inside when there is none to show)

    def tell(n: int, total: int) -> None:
        if not bars:
            show = total > _BIG_FILE if progress is None else bool(progress)
            bars.append(_Stages(show)._bar(total, what, "B"))
        if bars[0] is not None:
            bars[0].update(n)

    try:
        yield tell
    finally:
        if bars and bars[0] is not None:
            bars[0].close()


_ARRAYS = (
    "pore_vertices",
    "pore_neighbours",
    "pore_region_volume",
    "pore_void_volume",
    "pore_centroid",
    "pore_walls",
    "throat_pores",
    "throat_vertices",
    "throat_area",
    "throat_inscribed_radius",
    "throat_entry_radius",
    "hidden",
)
# The arrays of a periodic network only, and the keys of its files only.
_PERIODIC_ARRAYS = ("vertex_sphere", "vertex_image", "throat_shift")
_PERIODIC_KEYS = {*_PERIODIC_ARRAYS, "ghost_margin"}
# Keys a file may lack: files written before periodic boxes hold no "periodic" (walls).
_OPTIONAL_KEYS = {"periodic"}
