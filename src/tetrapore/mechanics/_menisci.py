"""Menisci in throats between pores at different pressures: contact lines and their tension.

The meniscus of a throat spans its section (SPEC 4.3); its contact line is
placed on the section's boundary: the great-circle arc of each sphere inside
the section polygon and the void part of each wall's line. The pressure
jump across it is carried by the two pores' regions (each pore's pressure on
its own patches), so the meniscus adds only its tension along the contact
line (`meniscus_loads`).
"""

from __future__ import annotations

import numpy as np

_TINY = 1e-300


def outer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(K, 3, 3) outer products of rows."""
    return a[:, :, None] * b[:, None, :]


def scatter(n: int, ids: np.ndarray, values: np.ndarray) -> np.ndarray:
    """(n, ...) sums of the rows of `values` by id (ids in 0..n-1), with bincount."""
    flat = values.reshape(len(values), int(np.prod(values.shape[1:])))
    out = np.stack(
        [np.bincount(ids, weights=flat[:, c], minlength=n) for c in range(flat.shape[1])], axis=1
    )
    return out.reshape((n, *values.shape[1:]))


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(n, _TINY)


def _wall_normal(codes: np.ndarray) -> np.ndarray:
    """(K, 3) outward unit normals of walls by code (-1 xmin ... -6 zmax)."""
    k = -codes - 1
    out = np.zeros((len(codes), 3))
    out[np.arange(len(codes)), k // 2] = np.where(k % 2 == 0, -1.0, 1.0)
    return out


def _wall_depth(c: np.ndarray, codes: np.ndarray, box: np.ndarray) -> np.ndarray:
    """(K,) depth of points c below the walls `codes` (m, >= 0 inside the box)."""
    k = -codes - 1
    axis, side = k // 2, k % 2
    x = c[np.arange(len(c)), axis]
    return np.where(side == 0, x - box[0, axis], box[1, axis] - x)


class Sections:
    """Contact lines of the sections of some throats, up to three solids each.

    Attributes (F throats)
    ----------------------
    solid : (F, 3) int64
        Sphere id (>= 0) or wall code (< 0) of each solid; spheres first.
    length : (F, 3) float64
        Length of the contact line on each solid (m): R gamma for a sphere
        whose arc spans the polygon's angle gamma at its centre, the void
        part of the line for a wall.
    inward : (F, 3, 3) float64
        Integral over that line of the unit in-plane normal pointing away
        from the solid into the void (m).
    gamma, bisector : (F, 3), (F, 3, 3)
        The arc's angle (rad) and the unit in-plane bisector of a sphere's
        arc (0 for walls).
    normal : (F, 3) float64
        Unit normal of the section's plane (sign arbitrary).
    """

    def __init__(self, centres, radii, box, vertices):
        f = len(vertices)
        spheres_first = np.argsort(vertices < 0, axis=1, kind="stable")
        v = np.take_along_axis(vertices, spheres_first, axis=1)
        n_walls = (v < 0).sum(axis=1)
        self.solid = v
        self.length = np.zeros((f, 3))
        self.inward = np.zeros((f, 3, 3))
        self.gamma = np.zeros((f, 3))
        self.bisector = np.zeros((f, 3, 3))
        self.normal = np.zeros((f, 3))
        self._box = np.asarray(box, dtype=np.float64)
        self._triangles(centres, radii, v, n_walls == 0)
        self._one_wall(centres, radii, v, n_walls == 1)
        self._two_walls(centres, radii, v, n_walls == 2)

    def _arc(self, rows, k, e1, e2, radius):
        cosine = np.clip(np.einsum("ij,ij->i", e1, e2), -1.0, 1.0)
        gamma = np.arccos(cosine)
        b = _unit(e1 + e2)
        self.gamma[rows, k] = gamma
        self.bisector[rows, k] = b
        self.length[rows, k] = radius * gamma
        self.inward[rows, k] = (radius * 2.0 * np.sin(0.5 * gamma))[:, None] * b

    def _wall(self, rows, k, length, outward):
        self.length[rows, k] = length
        self.inward[rows, k] = -length[:, None] * outward

    def _triangles(self, c, r, v, rows):
        rows = np.flatnonzero(rows)
        if not len(rows):
            return
        p = c[v[rows]]
        for k in range(3):
            e1 = _unit(p[:, (k + 1) % 3] - p[:, k])
            e2 = _unit(p[:, (k + 2) % 3] - p[:, k])
            self._arc(rows, k, e1, e2, r[v[rows, k]])
        self.normal[rows] = _unit(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))

    def _one_wall(self, c, r, v, rows):
        rows = np.flatnonzero(rows)
        if not len(rows):
            return
        a, b, w = v[rows, 0], v[rows, 1], v[rows, 2]
        out = _wall_normal(w)
        ca, cb = c[a], c[b]
        self._arc(rows, 0, _unit(cb - ca), out, r[a])
        self._arc(rows, 1, _unit(ca - cb), out, r[b])
        ab = cb - ca
        along = np.linalg.norm(ab - np.einsum("ij,ij->i", ab, out)[:, None] * out, axis=1)
        cover = [
            np.sqrt(np.maximum(0.0, r[s] ** 2 - _wall_depth(c[s], w, self._box) ** 2))
            for s in (a, b)
        ]
        self._wall(rows, 2, np.maximum(0.0, along - cover[0] - cover[1]), out)
        self.normal[rows] = _unit(np.cross(ab, out))

    def _two_walls(self, c, r, v, rows):
        rows = np.flatnonzero(rows)
        if not len(rows):
            return
        a, w1, w2 = v[rows, 0], v[rows, 1], v[rows, 2]
        n1, n2 = _wall_normal(w1), _wall_normal(w2)
        self._arc(rows, 0, n1, n2, r[a])
        d1, d2 = _wall_depth(c[a], w1, self._box), _wall_depth(c[a], w2, self._box)
        # Each wall's line runs from the sphere's foot on it to the corner.
        self._wall(rows, 1, np.maximum(0.0, d2 - np.sqrt(np.maximum(0.0, r[a] ** 2 - d1**2))), n1)
        self._wall(rows, 2, np.maximum(0.0, d1 - np.sqrt(np.maximum(0.0, r[a] ** 2 - d2**2))), n2)
        self.normal[rows] = np.cross(n1, n2)


def meniscus_loads(sections, radii, toward, jump, void_area, sigma, theta):
    """Tension of the menisci on their solids.

    Along each contact line the meniscus pulls with the same force per unit
    length along the section's normal, jump A_void / L (its balance with the
    pressure jump, which the two pores' regions carry), and with sigma
    sin(theta) in the section's plane, away from the solid: the interface
    leaves the solid, whose surface there is parallel to the normal, at the
    contact angle.

    Parameters
    ----------
    sections : Sections
        The F throats' contact lines.
    radii : (N,) float64
        Sphere radii (m).
    toward : (F, 3) float64
        Unit normal of each section pointing from the pore at the higher
        (non-wetting) pressure into the other.
    jump : (F,) float64
        Pressure jump across each meniscus (Pa).
    void_area : (F,) float64
        Void area of each section (m^2).
    sigma : float
        Interfacial tension (N/m).
    theta : float
        Contact angle (rad).

    Returns
    -------
    force : (F, 3, 3) float64
        Force on each solid of each section (N).
    moment : (N, 3, 3) float64
        Each sphere's first moment about its centre, the sum of (x - c) (x) f
        over its contact lines (N m).
    cos_alpha : (F,) float64
        Cosine of the rim angle of a spherical cap on the section that holds
        the jump with the contact line's length, sin(alpha) = jump A / (sigma
        L) (at most 1).
    """
    total = sections.length.sum(axis=1)
    pull = jump * void_area / np.maximum(total, _TINY)  # N/m along the normal
    lateral = sigma * np.sin(theta)
    force = (pull[:, None] * sections.length)[..., None] * toward[:, None, :] + (
        lateral * sections.inward
    )
    # A contact line that does not close (gaps between the grains, where the
    # meniscus goes on into the next throat) leaves an in-plane residual: it
    # goes to the solids in proportion to their lines, so that each meniscus
    # is in balance by itself.
    residual = force.sum(axis=1) - (jump * void_area)[:, None] * toward
    share = sections.length / np.maximum(total, _TINY)[:, None]
    force -= share[..., None] * residual[:, None, :]

    moment = np.zeros((len(radii), 3, 3))
    for k in range(3):  # one solid at a time: memory (F, 3, 3), not (F, 3, 3, 3)
        ids = sections.solid[:, k]
        sphere = ids >= 0
        if not sphere.any():
            continue
        g, b, t = sections.gamma[sphere, k], sections.bisector[sphere, k], toward[sphere]
        q = np.cross(t, b)
        wide, narrow = 0.5 * (g + np.sin(g)), 0.5 * (g - np.sin(g))
        inplane = wide[:, None, None] * outer(b, b) + narrow[:, None, None] * outer(q, q)
        across = outer((2.0 * np.sin(0.5 * g))[:, None] * b, t)
        rad2 = (radii[ids[sphere]] ** 2)[:, None, None]
        part = rad2 * (lateral * inplane + pull[sphere, None, None] * across)
        moment += scatter(len(radii), ids[sphere], part)
    sin_a = np.clip(pull / sigma, -1.0, 1.0)
    return force, moment, np.sqrt(1.0 - sin_a**2)
