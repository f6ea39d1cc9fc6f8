"""The `PoreNetwork`: pores and throats of the regular triangulation of a packing.

Each finite cell of the regular (weighted Delaunay) triangulation of the
sphere centres, weighted by the squared radii, with the six walls as six
extra vertices, is a pore; each facet between two pores is a throat
(SPEC 4). Volumes are exact (SPEC 4.2); each throat carries the
Mayer-Stowe-Princen entry radius of its cross-section (SPEC 4.3).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.packing import Packing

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
        The two pores of each throat (first < second).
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
    timings : dict
        Seconds spent in triangulation, pore geometry and throats.
    """

    def __init__(self, packing: Packing, arrays: dict, theta: float, timings: dict | None = None):
        self.packing = packing
        self.theta = float(theta)
        self.timings = dict(timings or {})
        for name in _ARRAYS:
            value = np.asarray(arrays[name])
            value.setflags(write=False)
            setattr(self, name, value)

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
            Worker threads for the geometry (0: all cores). The results do not
            depend on it.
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
        cells, neighbours, hidden = _core.regular_triangulation(c, r, box)
        t1 = time.perf_counter()
        parts = bar.chunks(
            len(cells), "pores", lambda a, b: _core.pore_geometry(c, r, box, cells[a:b], threads)
        )
        region, void, centroid, is_pore = (np.concatenate(x) for x in zip(*parts, strict=True))
        t2 = time.perf_counter()

        # Cells that bound nothing in the box (only walls) are not pores.
        keep = is_pore.astype(bool)
        if not keep.all():
            new_id = np.full(len(cells) + 1, -1, dtype=np.int64)  # last slot maps -1 -> -1
            new_id[np.nonzero(keep)[0]] = np.arange(int(keep.sum()))
            cells, neighbours = cells[keep], new_id[neighbours[keep]]
            region, void, centroid = region[keep], void[keep], centroid[keep]
        throat_pores, throat_vertices, walls = _core.network_topology(cells, neighbours)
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
        }
        timings = {"triangulation_s": t1 - t0, "pores_s": t2 - t1, "throats_s": t3 - t2}
        return cls(packing, arrays, theta, timings)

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
            self.packing.centres,
            self.packing.radii,
            np.ascontiguousarray(self.packing.box),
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
        with np.errstate(divide="ignore"):
            return np.where(r > 0, sigma / np.where(r > 0, r, 1.0), np.inf)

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
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"<PoreNetwork pores={self.n_pores} throats={self.n_throats} spheres={self.packing.n}>"
        )

    def save(self, path) -> Path:
        """Write every array (and the packing) to a compressed ``.npz`` file."""
        path = Path(path)
        np.savez_compressed(
            path,
            centres=self.packing.centres,
            radii=self.packing.radii,
            box=self.packing.box,
            theta=self.theta,
            **{name: getattr(self, name) for name in _ARRAYS},
        )
        return path

    @classmethod
    def load(cls, path) -> PoreNetwork:
        """Read a network written by `save`."""
        with np.load(Path(path)) as data:
            packing = Packing(data["centres"], data["radii"], data["box"])
            return cls(packing, {name: data[name] for name in _ARRAYS}, float(data["theta"]))


class _Stages:
    """Progress of the network build: a bar per geometry pass, run in chunks
    so that Ctrl-C (KeyboardInterrupt) gets through between them."""

    CHUNK = 4_000_000  # items a call: one to two seconds of work (each call rebuilds a grid)

    def __init__(self, enabled: bool):
        self.enabled, self.bar = enabled, None

    def say(self, text: str) -> None:
        if self.enabled:
            print(f"network: {text}", file=sys.stderr, flush=True)

    def chunks(self, n: int, what: str, work) -> list:
        bar = None
        if self.enabled:
            try:
                from tqdm import tqdm

                bar = tqdm(total=n, desc=f"network {what}", unit=what[:-1], unit_scale=True)
            except ImportError:
                self.say(f"{what}: {n}")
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
