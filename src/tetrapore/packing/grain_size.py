"""Grain-size distributions given by mass, as sands and beads are (SPEC 2).

A distribution is a list of classes (mass fraction, dmin, dmax); within a
class the diameters are uniform by number on [dmin, dmax] (a class with
dmin == dmax is one size). All diameters in metres.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from tetrapore._validation import positive_number


class GrainSizeDistribution:
    """Classes of (mass fraction, dmin, dmax), diameters uniform by number in a class.

    Parameters
    ----------
    classes : sequence of (float, float, float)
        ``(mass_fraction, dmin, dmax)`` per class; diameters in metres,
        ``0 < dmin <= dmax``; the mass fractions are >= 0 and sum to 1
        (to within 1e-6).
    name : str, optional
        A label kept in the provenance of packings made from it.

    Raises
    ------
    ValueError
        Fractions not summing to 1, negative or zero sizes, dmin > dmax, no class.

    Examples
    --------
    >>> from tetrapore.packing.grain_size import culligan2004
    >>> round(culligan2004.mean_diameter * 1e3, 4)
    0.8675
    """

    def __init__(self, classes, *, name: str | None = None):
        rows = [tuple(c) for c in classes]
        if not rows:
            raise ValueError("a grain-size distribution needs at least one (fraction, dmin, dmax)")
        for k, row in enumerate(rows):
            if len(row) != 3:
                raise ValueError(
                    f"class {k} is {row!r}; give each class as (mass_fraction, dmin, dmax)"
                )
        arr = np.array(rows, dtype=np.float64)
        if not np.all(np.isfinite(arr)):
            raise ValueError("grain-size classes must be finite numbers")
        w, dmin, dmax = arr.T
        if np.any(w < 0):
            raise ValueError(f"mass fractions must be >= 0, got {w.tolist()}")
        if abs(w.sum() - 1.0) > 1e-6:
            raise ValueError(
                f"mass fractions must sum to 1, they sum to {w.sum():.6g}; "
                "give fractions (0.3, not 30 %) and check the table"
            )
        bad = np.nonzero((dmin <= 0) | (dmax <= 0))[0]
        if len(bad):
            raise ValueError(
                f"diameters must be > 0 (metres); classes {bad.tolist()} have "
                f"dmin/dmax {arr[bad, 1:].tolist()}"
            )
        bad = np.nonzero(dmin > dmax)[0]
        if len(bad):
            raise ValueError(
                f"dmin > dmax in classes {bad.tolist()} ({arr[bad, 1:].tolist()}); swap them"
            )
        keep = w > 0
        self._w = w[keep] / w[keep].sum()
        self._dmin, self._dmax = dmin[keep], dmax[keep]
        self.name = name

    # -- constructors -------------------------------------------------------
    @classmethod
    def monodisperse(cls, diameter: float) -> GrainSizeDistribution:
        """All grains of one diameter (m)."""
        d = positive_number(diameter, "diameter")
        return cls([(1.0, d, d)], name=f"monodisperse {d:g} m")

    @classmethod
    def from_cumulative(cls, diameters, passing, *, name=None) -> GrainSizeDistribution:
        """From a sieve curve: cumulative mass fraction passing each diameter.

        Parameters
        ----------
        diameters : (K,) array_like
            Increasing sieve diameters (m).
        passing : (K,) array_like
            Mass fraction finer than each diameter, non-decreasing from 0 (at the
            first diameter) to 1 (at the last).

        Each pair of neighbouring sieves makes one class with the mass between them.
        """
        d = np.asarray(diameters, dtype=np.float64)
        p = np.asarray(passing, dtype=np.float64)
        if d.ndim != 1 or p.shape != d.shape or len(d) < 2:
            raise ValueError("diameters and passing must be 1-D of the same length >= 2")
        if np.any(np.diff(d) <= 0):
            raise ValueError("sieve diameters must be strictly increasing")
        if np.any(np.diff(p) < 0):
            raise ValueError("cumulative passing fractions must be non-decreasing")
        if abs(p[0]) > 1e-6 or abs(p[-1] - 1.0) > 1e-6:
            raise ValueError(
                f"the cumulative curve must run from 0 to 1, got {p[0]:g} to {p[-1]:g}; "
                "add the sieves where 0 % and 100 % pass"
            )
        classes = [(p[k + 1] - p[k], d[k], d[k + 1]) for k in range(len(d) - 1)]
        return cls(classes, name=name or "tabulated")

    @classmethod
    def lognormal(
        cls, d50: float, sigma: float, *, classes: int = 12, tail: float = 1e-3
    ) -> GrainSizeDistribution:
        """Log-normal by mass: fraction finer than d is Phi(ln(d / d50) / sigma).

        Parameters
        ----------
        d50 : float
            Median diameter by mass (m).
        sigma : float
            Standard deviation of ln(d) (dimensionless), > 0.
        classes : int
            Number of classes, log-spaced between the `tail` and ``1 - tail``
            quantiles (the tails beyond are dropped and the rest renormalised).
        """
        d50 = positive_number(d50, "d50")
        sigma = positive_number(sigma, "sigma")
        if not isinstance(classes, numbers.Integral) or classes < 1:
            raise ValueError(f"classes must be a positive integer, got {classes!r}")
        z = math.sqrt(2.0) * _erfinv(1.0 - 2.0 * tail)
        edges = d50 * np.exp(np.linspace(-z * sigma, z * sigma, classes + 1))
        cdf = np.array(
            [0.5 * (1.0 + math.erf(math.log(e / d50) / (sigma * math.sqrt(2)))) for e in edges]
        )
        w = np.diff(cdf)
        w = w / w.sum()
        return cls(
            [(w[k], edges[k], edges[k + 1]) for k in range(classes)],
            name=f"lognormal d50={d50:g} m sigma={sigma:g}",
        )

    # -- properties ---------------------------------------------------------
    @property
    def classes(self) -> np.ndarray:
        """(K, 3) float64: ``(mass_fraction, dmin, dmax)`` per class (m)."""
        return np.column_stack([self._w, self._dmin, self._dmax])

    @property
    def mean_diameter(self) -> float:
        """Mass-weighted mean diameter Dbar (m): sum of fraction * (dmin + dmax) / 2.

        This is the definition that gives the paper's 0.8675 mm for culligan2004
        (0.30 * 1.2 + 0.35 * 0.85 + 0.35 * 0.60 mm), i.e. each class counted at
        its middle diameter, weighted by its mass.
        """
        return float(np.sum(self._w * 0.5 * (self._dmin + self._dmax)))

    @property
    def dmin(self) -> float:
        """Smallest diameter (m)."""
        return float(self._dmin.min())

    @property
    def dmax(self) -> float:
        """Largest diameter (m)."""
        return float(self._dmax.max())

    def _mean_cube(self) -> np.ndarray:
        # E[d^3] of a uniform-by-number diameter on [a, b]: (b^4 - a^4) / (4 (b - a)).
        a, b = self._dmin, self._dmax
        wide = b - a > 1e-12 * b
        out = a**3
        return np.where(wide, (b**4 - a**4) / (4 * np.where(wide, b - a, 1.0)), out)

    @property
    def number_fractions(self) -> np.ndarray:
        """(K,) fraction of the grains by number in each class."""
        c = self._w / self._mean_cube()
        return c / c.sum()

    @property
    def mean_grain_volume(self) -> float:
        """Mean volume of one grain, by number (m^3)."""
        return float(np.pi / 6.0 * np.sum(self.number_fractions * self._mean_cube()))

    def sample(self, n: int, rng=None) -> np.ndarray:
        """Diameters (m) of `n` grains whose class masses follow the mass fractions.

        Stratified: class counts come from the number fractions by largest
        remainder, diameters inside a class from stratified uniform draws
        (one a sub-interval), then all are shuffled. Deterministic for a given
        numpy Generator (or seed).

        Parameters
        ----------
        n : int
            Number of grains, >= 1.
        rng : numpy.random.Generator or int, optional

        Returns
        -------
        (n,) ndarray of float64
        """
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
            raise ValueError(f"n must be an integer >= 1, got {n!r}")
        n = int(n)
        rng = np.random.default_rng(rng)
        target = n * self.number_fractions
        counts = np.floor(target).astype(np.int64)
        rest = n - counts.sum()
        if rest:
            # Largest remainder; ties go to the earlier class (stable sort).
            order = np.argsort(-(target - counts), kind="stable")
            counts[order[:rest]] += 1
        parts = []
        for k, m in enumerate(counts):
            if m == 0:
                continue
            u = (np.arange(m) + rng.random(m)) / m
            parts.append(self._dmin[k] + u * (self._dmax[k] - self._dmin[k]))
        d = np.concatenate(parts)
        return d[rng.permutation(n)]

    def mass_fractions_of(self, diameters) -> np.ndarray:
        """(K,) mass fraction of `diameters` (m) falling in each class (first match)."""
        d = np.asarray(diameters, dtype=np.float64)
        out = np.zeros(len(self._w))
        tol = 1e-12 * self.dmax
        taken = np.zeros(d.shape, bool)
        for k in range(len(self._w)):
            sel = ~taken & (d >= self._dmin[k] - tol) & (d <= self._dmax[k] + tol)
            out[k] = np.sum(d[sel] ** 3)
            taken |= sel
        return out / np.sum(d**3)

    def to_dict(self) -> dict:
        """Plain description for provenance metadata (diameters in m)."""
        return {"name": self.name, "classes": self.classes.tolist()}

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        return (
            f"<GrainSizeDistribution{label} {len(self._w)} classes, "
            f"Dbar={self.mean_diameter:.4g} m>"
        )


def _erfinv(y: float) -> float:
    """Inverse error function by Newton iteration on math.erf (|y| < 1)."""
    x = 0.0
    for _ in range(60):
        err = math.erf(x) - y
        x -= err / (2.0 / math.sqrt(math.pi) * math.exp(-x * x))
        if abs(err) < 1e-15:
            break
    return x


#: The paper's glass beads (Culligan et al. 2004): 30 % 1.0-1.4 mm, 35 % 0.85 mm, 35 % 0.60 mm.
culligan2004 = GrainSizeDistribution(
    [(0.30, 1.0e-3, 1.4e-3), (0.35, 0.85e-3, 0.85e-3), (0.35, 0.60e-3, 0.60e-3)],
    name="culligan2004",
)

#: Distributions known by name (for the CLI and metadata).
NAMED = {"culligan2004": culligan2004}
