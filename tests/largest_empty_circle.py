"""Brute-force largest empty circle of a throat section, independent of the kernel.

The clearance of a point is its distance to the nearest solid (circle: |x - c| - R) or
polygon edge (signed, positive inside); the largest empty circle is its maximum. Found by
a grid over the polygon's bounding box and a Nelder-Mead polish from the best grid points:
the clearance is 1-Lipschitz, so the grid alone is within one grid step of the maximum.
"""

import numpy as np
from scipy.optimize import minimize


def section_polygon(sec):
    """Counter-clockwise polygon of a (3, 6) kernel row [is_line, x, y, r, nx, ny] (m)."""
    pts = []
    for i in range(3):
        a = sec[i]
        if a[0] == 0:
            pts.append(a[1:3])
            continue
        p, n = a[1:3], a[4:6]
        prev, nxt = sec[(i + 2) % 3], sec[(i + 1) % 3]
        if prev[0] == 0:
            pts.append(prev[1:3] - np.dot(n, prev[1:3] - p) * n)
        if nxt[0] == 0:
            pts.append(nxt[1:3] - np.dot(n, nxt[1:3] - p) * n)
        else:
            pts.append(np.linalg.solve(np.array([n, nxt[4:6]]), [n @ p, nxt[4:6] @ nxt[1:3]]))
    pts = np.array(pts)
    twice_area = np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
    return pts if twice_area > 0 else pts[::-1]


def clearance(sec):
    """(polygon, f) with f((k, 2) points) -> (k,) clearance (m)."""
    poly = section_polygon(sec)
    edge = np.roll(poly, -1, axis=0) - poly
    normal = np.stack([-edge[:, 1], edge[:, 0]], 1) / np.linalg.norm(edge, axis=1)[:, None]
    offset = np.einsum("ij,ij->i", normal, poly)
    circles = sec[sec[:, 0] == 0]

    def f(x):
        x = np.atleast_2d(x)
        out = (x @ normal.T - offset).min(axis=1)
        for c in circles:
            out = np.minimum(out, np.linalg.norm(x - c[1:3], axis=1) - c[3])
        return out

    return poly, f


def largest_empty_circle(sec, n=160, polish=4):
    """Radius (m) of the largest circle inside the section polygon overlapping no solid."""
    poly, f = clearance(sec)
    lo, hi = poly.min(0), poly.max(0)
    size = float(np.max(hi - lo))
    axes = [np.linspace(lo[a], hi[a], n) for a in range(2)]
    grid = np.stack(np.meshgrid(*axes), -1).reshape(-1, 2)
    values = f(grid)
    best = max(float(values.max()), 0.0)
    for k in np.argsort(values)[-polish:]:
        res = minimize(
            lambda x: -f(x)[0],
            grid[k],
            method="Nelder-Mead",
            options={"xatol": 1e-14 * size, "fatol": 1e-16 * size, "maxiter": 5000},
        )
        best = max(best, float(-res.fun))
    return best
