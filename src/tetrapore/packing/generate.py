"""Dense random packings by DEM (SPEC 3): REFD, or a force-biased start and a short DEM.

Which porosity the target is
----------------------------
The target is the porosity of the whole box (SPEC 3: "the porosity that is
reported is the one measured in the box"), since that is what the radii and
the box fix exactly: the spheres grow to the sampled diameters, so the box
porosity is ``1 - solid volume / box volume``. The porosity of an inner window
(the box shrunk by one mean diameter Dbar on every side, like the paper's 5 mm
window in a 7 mm box) is reported too: it is close to the bulk value, while
the box porosity is raised by the loose layers along the six walls (for
culligan2004, 800 spheres: about 0.405 in the box with 0.351 in the window
when jammed without friction; the rise shrinks like Dbar / L for a cube of
side L). So in a small box a bulk-like target (0.34 for
culligan2004 in a 7 mm box) is below what any random packing reaches; the
generator then stops with `UnreachablePorosityError`, giving the box and
window porosities it did reach with zero friction. Bigger boxes come closer
to the bulk value.

Protocol (REFD)
---------------
Loose random placement without overlap at a solid fraction of 0.25 (radii
reduced by a common factor s); all radii grown by s with the six walls fixed,
fast while loose and stopping when the summed overlap per sphere (a measure
of the confining stress) nears 1e-3 of the smallest diameter; whenever the
assembly is jammed there (static, unbalanced force ratio < 1e-2, or stuck for
3000 steps) above the target porosity, the interparticle friction is lowered
(x 0.6, then x 0.9 within 0.01 of the target; below 2e-3 it is set to 0) and
the assembly rearranges and grows again. When the box porosity crosses the
target, the friction goes back to the start friction (which jammed a looser
assembly and so holds this one) and the radii creep until the assembly is
jammed and static (ratio < 1e-3); a static confined state within 0.002 above
the target also ends the run. Then the user's friction, if asked, is set and
the assembly settled again with the radii fixed. Since the growth
stops at the target, s ends within a few 1e-3 of 1: given n, positions and box
are scaled by 1/s so that the radii are exactly the sampled ones (the box side
follows); given the box, the box is kept and the radii carry the factor s
(``metadata["dem"]["growth"]``).

Protocol (fast, the default)
----------------------------
REFD spends most of its steps lowering the friction in jammed states until the
assembly is dense enough. The fast method reaches the density geometrically
instead, by a force-biased collective rearrangement (after Moscinski et al.
1989 and Bezrukov, Bargiel and Stoyan 2002), chosen over Lubachevsky-Stillinger
compression because it needs no event queue (the same cell list and contact
loops as the DEM, O(N) an iteration, parallel and deterministic the same way)
and because its stall is the frictionless jamming point, which is what REFD
reports as unreachable. The same loose placement; then every iteration pushes
each overlapping pair apart along its line of centres (each sphere by a quarter
of the overlap; a wall pushes by half of it) with FIRE's inertia (Bitzek et al.
2006: the velocity turns towards the push, the step lengthens while the
motion goes downhill, and stops dead when it goes uphill), and grows all radii
while the summed overlap per sphere is below REFD's set point (1e-3 of the
smallest diameter), up to a box porosity of target + 0.001, where it relaxes
until no overlap exceeds 3e-4 of the smallest diameter. If the radii stop
growing (less than 5e-5 over 2000 iterations) below that size, the spheres
are jammed without friction above the target: the DEM then settles that
state without friction and the run ends as REFD's does there ("too dense",
with the porosity of that jam). Otherwise the DEM of REFD takes over from
rest at the start friction, as in REFD's last stage: the radii creep until
the assembly is confined and static by the same criteria (unbalanced force
ratio < 1e-3, summed overlap near its set point, box porosity at most 0.002
above the target), and the same report is made (``relax_iterations`` counts
the geometric iterations). A geometric packing has no frictional contact
network: near the loosest static packings the start friction may not hold
it, and the spheres creep below the target (or are not static after 5000 DEM
steps times max(1, (N / 1000)^(1/3)), where a held packing needs a few
hundred to a few thousand); the run is then redone by REFD
(``metadata["dem"]["method"]`` is "refd"). Measured against REFD on the
paper's case (``benchmarks/results/packing.md``): the same box porosity and
coordination, a slightly denser inner window, half the largest overlap.

The masses are density-scaled (m_i proportional to R_i R_max^2), so that one
time step suits every sphere; the static end state does not depend on them.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, positive_number
from tetrapore.packing.grain_size import NAMED, GrainSizeDistribution
from tetrapore.packing.packing import Packing, lens_volume
from tetrapore.packing.periodic import ghost_copies, periodic_axes

#: No static packing of spheres confined by walls is looser than this (the
#: random loose packing of frictional spheres is about 0.45 in bulk, Onoda and
#: Liniger 1990; the walls of small boxes add a few hundredths).
LOOSEST = 0.60

_STATUS = {0: "reached", 1: "too dense", 2: "too loose", 3: "interrupted", 4: "step limit"}


#: The C++ generator of each method.
_KERNELS = {"fast": _core.dem_fast, "refd": _core.dem_refd}
_GENERATOR = {"fast": "force-biased packing + DEM", "refd": "REFD DEM"}


class UnreachablePorosityError(ValueError):
    """The target porosity cannot be reached with this distribution and box.

    Attributes
    ----------
    reachable : float or None
        The box porosity that could be reached (None when not run).
    """

    def __init__(self, message, reachable=None, report=None):
        super().__init__(message)
        self.reachable = reachable
        self.report = report


def random_close_porosity(radii) -> float:
    """Bulk porosity of frictionless random close packing for these radii (estimate).

    Desmond and Weeks, Phys. Rev. E 90, 022204 (2014), eq. 4:
    phi_rcp = 0.634 + 0.0658 delta + 0.0857 S delta^2, with delta the
    polydispersity (std / mean of the radius, by number) and S the skewness.
    """
    r = np.asarray(radii, dtype=np.float64)
    mean = r.mean()
    sd = r.std()
    delta = sd / mean
    skew = float(np.mean(((r - mean) / sd) ** 3)) if sd > 0 else 0.0
    return float(1.0 - (0.634 + 0.0658 * delta + 0.0857 * skew * delta**2))


def window_porosity(centres, radii, lo, hi, *, box=None, periodic=False) -> float:
    """Porosity of the window [lo, hi] (m): exact sphere parts, by quadrature.

    Spheres wholly inside count fully; spheres cut by the window faces by a
    64 x 64 midpoint rule over (z, x) with the chord along y exact (relative
    error about 1e-4 a cut sphere). Lenses of overlapping pairs whose contact
    point lies in the window are subtracted. In a `box` (m) `periodic` along
    some axes, the spheres' copies across its faces count too.
    """
    c = np.asarray(centres, float)
    r = np.asarray(radii, float)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    periodic = periodic_axes(periodic)
    if any(periodic):
        c, r, _, _ = ghost_copies(c, r, np.asarray(box, float), periodic, float(r.max()))
    vol_window = float(np.prod(hi - lo))
    full = np.all((c - r[:, None] >= lo) & (c + r[:, None] <= hi), axis=1)
    touching = np.all((c + r[:, None] > lo) & (c - r[:, None] < hi), axis=1)
    solid = float(np.sum(4.0 / 3.0 * np.pi * r[full] ** 3))
    cut = np.nonzero(touching & ~full)[0]
    m = 64
    t = (np.arange(m) + 0.5) / m * 2.0 - 1.0  # midpoints on [-1, 1]
    # Chunks of 256 cut spheres keep the (k, m, m) work arrays at a few MiB.
    for start in range(0, len(cut), 256):
        sel = cut[start : start + 256]
        cc, rc = c[sel], r[sel]
        z = cc[:, 2, None] + rc[:, None] * t  # (k, m)
        dz = 2.0 * rc / m
        inz = (z >= lo[2]) & (z <= hi[2])
        rho = np.sqrt(np.clip(rc[:, None] ** 2 - (z - cc[:, 2, None]) ** 2, 0.0, None))
        x = cc[:, 0, None, None] + rho[:, :, None] * t[None, None, :]  # (k, m, m)
        dx = 2.0 * rho / m
        s = np.sqrt(np.clip(rho[:, :, None] ** 2 - (x - cc[:, 0, None, None]) ** 2, 0.0, None))
        y0 = np.maximum(lo[1], cc[:, 1, None, None] - s)
        y1 = np.minimum(hi[1], cc[:, 1, None, None] + s)
        chord = np.clip(y1 - y0, 0.0, None) * ((x >= lo[0]) & (x <= hi[0]))
        area = chord.sum(axis=2) * dx
        solid += float(np.sum(area * inz * dz[:, None]))
    pairs = _core.overlapping_pairs(np.ascontiguousarray(c), np.ascontiguousarray(r), 0.0)
    if len(pairs):
        i, j = pairs[:, 0], pairs[:, 1]
        d = np.linalg.norm(c[j] - c[i], axis=1)
        mid = c[i] + (c[j] - c[i]) * (r[i] / (r[i] + r[j]))[:, None]
        inside = np.all((mid >= lo) & (mid <= hi), axis=1)
        solid -= float(np.sum(lens_volume(r[i], r[j], d)[inside]))
    return 1.0 - solid / vol_window


def _as_psd(psd) -> GrainSizeDistribution:
    if isinstance(psd, GrainSizeDistribution):
        return psd
    if isinstance(psd, str):
        if psd in NAMED:
            return NAMED[psd]
        raise ValueError(f"unknown distribution {psd!r}; known: {', '.join(sorted(NAMED))}")
    raise TypeError("psd must be a GrainSizeDistribution or the name of a built-in one")


def _as_box(box) -> np.ndarray:
    b = np.asarray(box, dtype=np.float64)
    if b.ndim == 0:
        side = positive_number(float(b), "box")
        return np.array([[0.0, 0.0, 0.0], [side, side, side]])
    b = b.reshape(-1)
    if b.size != 6 or not np.all(np.isfinite(b)):
        raise ValueError("box must be a side L (m) or (xmin, ymin, zmin, xmax, ymax, zmax) (m)")
    b = b.reshape(2, 3)
    if np.any(b[1] <= b[0]):
        raise ValueError(f"box needs min < max on every axis, got {b.tolist()}")
    return b


class _Progress:
    """tqdm bar if installed, else a line on stderr; driven by the C++ callback."""

    def __init__(self, enabled: bool, method: str = "refd"):
        self.enabled = enabled
        self.label = "REFD" if method == "refd" else "fast"
        self.bar = None
        self.t0 = time.monotonic()
        if enabled:
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=1000, desc=self.label, unit="‰", leave=False, file=sys.stderr)
            except ImportError:
                self.bar = None

    def __call__(self, step, growth, friction, unbalanced, overlap, porosity):
        if not self.enabled:
            return
        text = f"step {step} porosity={porosity:.4f} mu={friction:.3g} unbalanced={unbalanced:.1e}"
        if self.bar is not None:
            self.bar.n = max(0, min(1000, int(1000 * growth**3)))
            self.bar.set_postfix_str(text, refresh=True)
        else:
            print(f"{self.label} {time.monotonic() - self.t0:6.1f} s  {text}", file=sys.stderr)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _run_kernel(method, radii, box, options, progress):
    """Runs the method's kernel (the fast one falling back to REFD when too loose)."""
    kernels = ["fast", "refd"] if method == "fast" else ["refd"]
    for used in kernels:
        bar = _Progress(progress, used)
        try:
            out = _KERNELS[used](
                np.ascontiguousarray(radii), box[0].copy(), box[1].copy(), options, bar
            )
        finally:
            bar.close()
        if _STATUS[int(out["status"])] != "too loose":
            break
    return out, used


def generate_packing(
    psd,
    porosity: float,
    n: int | None = None,
    box=None,
    seed: int = 0,
    *,
    friction: float | None = None,
    start_friction: float = 0.5,
    threads: int = 0,
    progress: bool = True,
    window_margin: float | None = None,
    max_steps: int = 5_000_000,
    method: str = "fast",
    periodic=False,
) -> Packing:
    """A dense random packing of the distribution at a target box porosity (DEM end state).

    Parameters
    ----------
    psd : GrainSizeDistribution or str
        Grain sizes by mass (m), or a built-in name such as ``"culligan2004"``.
    porosity : float
        Target porosity of the box (dimensionless; see the module notes on
        the box and the inner window).
    n : int, optional
        Number of spheres; the cubic box side follows from the porosity.
    box : float or (6,) or (2, 3) array_like, optional
        A cube side L (box [0, L]^3) or the corners (m); n follows. Give
        exactly one of n and box.
    seed : int
        Seed of the sampling and of the placement; the result depends only on
        the inputs and the seed (not on `threads`).
    friction : float, optional
        Interparticle friction to restore at the end (None keeps the one reached).
    start_friction : float
        Friction at the start of REFD; the loosest reachable packings need a high one.
    threads : int
        Worker threads (0: all cores); results are identical for any count.
    progress : bool
        Show a progress bar (tqdm, or lines on stderr) about every 0.2 s.
    window_margin : float, optional
        Margin (m) of the inner window whose porosity is reported; default Dbar.
    max_steps : int
        Cap on DEM steps.
    method : {"fast", "refd"}
        ``"refd"``: the DEM all the way (radius expansion, friction decrease).
        ``"fast"``: a force-biased geometric packing at the target, then the
        DEM at the start friction to the same static end state (see the
        module notes); when the start friction cannot hold the spheres at the
        target from there (targets near the loosest static packings), the run
        is redone by REFD (``metadata["dem"]["method"]`` says which made it).
    periodic : bool, str or three bools
        Axes along which the box is periodic (no walls; see `Packing`): the
        placement, the geometric stage and the DEM pair spheres at their
        nearest images there, and the inner window keeps the whole period.
        Each periodic side must be at least four largest diameters.

    Returns
    -------
    Packing
        With ``metadata["dem"]``, the report: ``porosity_box``,
        ``porosity_window``, ``window`` (m), ``unbalanced_force_ratio``,
        ``max_overlap`` (m), ``max_overlap_over_dmin``, ``coordination``
        (mean sphere-sphere contacts a sphere), ``steps``, ``friction``,
        ``friction_reached``, ``time_step`` (s). Top-level metadata records
        the psd, the target, the seed, n and the tetrapore version. The
        report also has ``method`` and ``relax_iterations`` (iterations of
        the geometric stage, 0 for REFD).

    Raises
    ------
    UnreachablePorosityError
        At once when the target is below the random close packing of the
        sampled sizes (Desmond and Weeks 2014 estimate minus 0.01) or above
        LOOSEST; after the run when the walls keep the box looser than the
        target even without friction (its ``reachable`` says what was reached),
        or the start friction does not jam the spheres at the target.
    ValueError
        Bad n, box, seed or options.
    KeyboardInterrupt
        On Ctrl-C; the C++ loop stops cleanly.
    """
    from tetrapore import __version__

    psd = _as_psd(psd)
    periodic = periodic_axes(periodic)
    phi = positive_number(porosity, "porosity")
    if phi >= 1:
        raise ValueError(f"porosity must be < 1, got {porosity!r}")
    threads = check_threads(threads)
    if method not in _KERNELS:
        raise ValueError(f"method must be one of {', '.join(map(repr, _KERNELS))}, got {method!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    if (n is None) == (box is None):
        raise ValueError("give exactly one of n (the box follows) and box (n follows)")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    if friction is not None:
        friction = positive_number(friction, "friction", allow_zero=True)
    start_friction = positive_number(start_friction, "start_friction", allow_zero=True)
    if friction is not None and friction > start_friction:
        start_friction = friction
    if phi > LOOSEST:
        raise UnreachablePorosityError(
            f"porosity {phi:g} is above any static random packing (loosest about {LOOSEST:g} "
            "with walls); ask for a lower porosity"
        )
    rng = np.random.default_rng(int(seed))
    if box is not None:
        box = _as_box(box)
        vol = float(np.prod(box[1] - box[0]))
        n_est = round(vol * (1.0 - phi) / psd.mean_grain_volume)
        if n_est < 1:
            raise ValueError(
                f"a box of {vol:.3g} m^3 at porosity {phi:g} holds no grain of this "
                "distribution; enlarge the box"
            )
        d = psd.sample(n_est, rng)
    else:
        d = psd.sample(n, rng)
        vs = float(np.sum(np.pi / 6.0 * d**3))
        side = (vs / (1.0 - phi)) ** (1.0 / 3.0)
        box = np.array([[0.0, 0.0, 0.0], [side, side, side]])
    radii = 0.5 * d
    rcp = random_close_porosity(radii)
    if phi < rcp - 0.01:
        raise UnreachablePorosityError(
            f"porosity {phi:g} is below the random close packing of these sizes (about "
            f"{rcp:.3f} in bulk, Desmond and Weeks 2014; walls only raise it); no random "
            "packing reaches it: ask for a higher porosity or a wider distribution",
            reachable=rcp,
        )
    if np.any(box[1] - box[0] <= d.max()):
        raise ValueError("the box is narrower than the largest grain; enlarge it")
    short = np.array(periodic) & (box[1] - box[0] < 4.0 * d.max())
    if short.any():
        raise ValueError(
            f"the periodic box side along {''.join('xyz'[a] for a in np.flatnonzero(short))} "
            f"is shorter than four largest diameters ({4.0 * d.max():.4g} m): use more "
            "spheres or a larger box"
        )

    options = {
        "seed": int(rng.integers(0, 2**63 - 1)),
        "threads": threads,
        "start_friction": start_friction,
        "final_friction": -1.0 if friction is None else friction,
        "initial_fraction": min(0.25, 0.8 * (1.0 - phi)),
        "target_porosity": phi,
        "max_steps": int(max_steps),
        "periodic": sum(1 << a for a in range(3) if periodic[a]),
    }
    out, used = _run_kernel(method, radii, box, options, progress)
    status = _STATUS[int(out["status"])]
    margin = (
        psd.mean_diameter
        if window_margin is None
        else positive_number(window_margin, "window_margin")
    )
    # The window keeps the whole period along periodic axes: no wall layers there.
    inset = np.where(periodic, 0.0, margin)
    win = np.array([box[0] + inset, box[1] - inset])
    centres, r_out = out["centres"], out["radii"]
    report = {
        "status": status,
        "unbalanced_force_ratio": float(out["unbalanced"]),
        "max_overlap": float(out["max_overlap"]),
        "max_overlap_over_dmin": float(out["max_overlap"] / d.min()),
        "coordination": float(out["coordination"]),
        "steps": int(out["steps"]),
        "friction": float(out["friction"]),
        "friction_reached": float(out["friction_reached"]),
        "friction_steps": int(out["friction_steps"]),
        "growth": float(out["growth"]),
        "time_step": float(out["time_step"]),
        "method": used,
        "relax_iterations": int(out["relax_iterations"]),
        "window": win.tolist() if np.all(win[1] > win[0]) else None,
    }
    s_final = float(out["growth"])
    if n is not None and status == "reached":
        # Undo the common factor so that the radii are the sampled diameters / 2.
        centres = box[0] + (centres - box[0]) / s_final
        box = np.array([box[0], box[0] + (box[1] - box[0]) / s_final])
        r_out = radii.copy()
        win = np.array([box[0] + inset, box[1] - inset])
        report["window"] = win.tolist() if np.all(win[1] > win[0]) else None
        report["max_overlap"] /= s_final
        report["max_overlap_over_dmin"] /= s_final
    packing = Packing(centres, r_out, box, periodic=periodic)
    report["porosity_box"] = packing.porosity
    report["porosity_window"] = (
        window_porosity(centres, r_out, win[0], win[1], box=box, periodic=periodic)
        if report["window"]
        else None
    )
    window_text = f" (inner window {report['porosity_window']:.4f})" if report["window"] else ""
    if status == "too dense":
        raise UnreachablePorosityError(
            f"porosity {phi:g} of the box is not reachable with {len(d)} spheres: even without "
            f"friction they jam at box porosity {report['porosity_box']:.4f}{window_text}; "
            "the loose layers along the walls raise the box porosity of small boxes: ask "
            "for at least that, or use more spheres",
            reachable=report["porosity_box"],
            report=report,
        )
    if status == "too loose":
        raise UnreachablePorosityError(
            f"porosity {phi:g} is looser than the spheres jam with the start friction "
            f"{start_friction:g}: they reach the final sizes without forming a static "
            "packing; ask for a lower porosity or a higher start_friction",
            reachable=None,
            report=report,
        )
    if status == "step limit":
        raise RuntimeError(
            f"{used} did not finish in {max_steps} steps (unbalanced force ratio "
            f"{report['unbalanced_force_ratio']:.2e}); raise max_steps"
        )
    packing.metadata = {
        "generator": f"tetrapore.generate_packing ({_GENERATOR[used]})",
        "version": __version__,
        "psd": psd.to_dict(),
        "porosity_target": phi,
        "porosity_reached": report["porosity_box"],
        "n": len(d),
        "seed": int(seed),
        "dem": report,
    }
    return packing
