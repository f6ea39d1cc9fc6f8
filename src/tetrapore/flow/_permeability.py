"""Single-phase permeability of a pore network between two opposite walls."""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads
from tetrapore.flow._linear import (
    SOLVERS,
    SolverInfo,
    flow_system,
    relative_residual,
)
from tetrapore.flow.conductance import Conductances, check_network, throat_conductances

#: One darcy in m^2 (9.869233e-13).
DARCY = 9.869233e-13
_AXES = ("x", "y", "z")


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class PermeabilityResult:
    """Steady Stokes flow through a network between two opposite walls.

    The pores touching the low wall of `axis` (the inlet) are at pressure
    `delta_p`, those touching the high wall (the outlet) at 0; no fluid
    crosses the four other walls.

    Attributes
    ----------
    axis : str
        Flow axis, "x", "y" or "z".
    k : float
        Permeability (m^2): mu Q L / (A delta_p).
    flow_rate : float
        Q, volumetric flow rate from the inlet (m^3/s), the sign of `delta_p`.
    outflow : float
        Flow rate into the outlet (m^3/s); equals `flow_rate` to the solver's tolerance.
    darcy_velocity : float
        Q / A (m/s).
    delta_p : float
        Inlet pressure less outlet pressure (Pa).
    mu : float
        Dynamic viscosity (Pa s).
    length, area : float
        Box length along the axis (m) and cross-section across it (m^2).
    pore_pressure : (M,) float64
        Pa; NaN in pores that no throat of positive conductance joins to a wall
        of fixed pressure (their pressure is not defined; they carry no flow).
    throat_flux : (T,) float64
        m^3/s from ``throat_pores[:, 0]`` to ``throat_pores[:, 1]``; 0 where a
        pore's pressure is NaN.
    conductances : Conductances
        The throat conductances and their terms.
    inlet, outlet : (M,) bool
        Pores at the inlet and outlet pressure.
    solver : SolverInfo
        Solver, unknowns, iterations and final relative residual.
    mass_balance : float
        Largest |net flux| into a pore of unknown pressure over |Q| (0 if Q = 0).
    """

    axis: str
    k: float
    flow_rate: float
    outflow: float
    darcy_velocity: float
    delta_p: float
    mu: float
    length: float
    area: float
    pore_pressure: np.ndarray
    throat_flux: np.ndarray
    conductances: Conductances
    inlet: np.ndarray
    outlet: np.ndarray
    solver: SolverInfo
    mass_balance: float
    network: object = field(repr=False)

    @property
    def k_darcy(self) -> float:
        """Permeability in darcy (1 D = 9.869233e-13 m^2)."""
        return self.k / DARCY

    def pore_arrays(self) -> dict:
        """Per-pore arrays for `tetrapore.results.vtk.write_vtk`: pressure (Pa), the wall
        role (1 inlet, 2 outlet, 0 other) and the total flux through the pore (m^3/s)."""
        tp = self.network.throat_pores
        q = np.abs(self.throat_flux)
        through = 0.5 * (
            np.bincount(tp[:, 0], q, minlength=self.network.n_pores)
            + np.bincount(tp[:, 1], q, minlength=self.network.n_pores)
        )
        role = np.where(self.inlet, 1, np.where(self.outlet, 2, 0)).astype(np.int8)
        return {"pressure": self.pore_pressure, "flow_role": role, "flux_through": through}

    def write_vtk(self, path, *, binary: bool = True) -> dict:
        """ParaView files of the network with the pore pressures (see `pore_arrays`)."""
        from tetrapore.results.vtk import write_vtk

        return write_vtk(path, self.network, self.pore_arrays(), binary=binary)

    def summary(self) -> str:
        """A short human-readable account of the flow."""
        c, s = self.conductances, self.solver
        return "\n".join(
            [
                f"single-phase flow along {self.axis}: {s.unknowns} free pores, "
                f"{int(self.inlet.sum())} inlet, {int(self.outlet.sum())} outlet",
                f"  k = {self.k:.6g} m^2 = {self.k_darcy:.6g} D",
                f"  Q = {self.flow_rate:.6g} m^3/s (outflow {self.outflow:.6g}), "
                f"Darcy velocity {self.darcy_velocity:.6g} m/s",
                f"  delta_p = {self.delta_p:.6g} Pa over {self.length:.6g} m, area "
                f"{self.area:.6g} m^2, mu = {self.mu:.6g} Pa s",
                f"  conductances: length {c.length_rule}, {c.walls} walls",
                f"  solver {s.solver}: {s.iterations} iterations, residual {s.residual:.3g}, "
                f"mass balance {self.mass_balance:.3g}",
            ]
        )


def _axis(axis, network=None) -> int:
    """Index of the flow axis; ValueError when unknown, or periodic in `network`
    (flow runs between the two walls of its axis)."""
    if axis not in _AXES:
        raise ValueError(f"axis={axis!r} is not known: use 'x', 'y' or 'z'")
    a = _AXES.index(axis)
    if network is not None and network.periodic[a]:
        raise ValueError(
            f"the network is periodic along {axis}, so it has no inlet and outlet walls "
            "there; choose a walled axis for the flow"
        )
    return a


def _delta_p(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"delta_p (Pa) must be a real number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v != 0.0):
        raise ValueError(f"delta_p (Pa) must be finite and nonzero, got {value!r}")
    return v


def _tol(value) -> float:
    v = float(value)
    if not (1e-15 <= v < 1.0):
        raise ValueError(f"tol must be in [1e-15, 1), got {value!r}")
    return v


def permeability(
    network,
    axis: str = "z",
    mu: float = 1e-3,
    *,
    delta_p: float = 1.0,
    length: str = "dual",
    walls: str = "no-slip",
    solver: str = "amg",
    tol: float = 1e-10,
    conductances: Conductances | None = None,
    threads: int = 0,
) -> PermeabilityResult:
    """Permeability of a network along one axis, from steady Stokes flow between two walls.

    Parameters
    ----------
    network : PoreNetwork
        The network (m).
    axis : {"x", "y", "z"}
        Flow axis: inlet the low wall, outlet the high wall.
    mu : float
        Dynamic viscosity (Pa s); 1e-3 is water at 20 C. k does not depend on it.
    delta_p : float
        Inlet pressure less outlet pressure (Pa), nonzero; k does not depend on it.
    length : {"dual", "centroid"}
        Throat length rule of the conductances (`throat_lengths`).
    walls : {"no-slip", "free-slip"}
        Whether the walls count as solid surface in the hydraulic radii.
    solver : {"amg", "pyamg", "direct", "cg"}
        Aggregation multigrid as the preconditioner of CG, compiled and run
        on `threads` (the default, fastest measured; docs/model.md),
        classical (Ruge-Stueben) multigrid and CG from pyamg, SciPy's sparse
        LU (SuperLU), or Jacobi-preconditioned CG.
    tol : float
        Largest net flux into a pore of unknown pressure, relative to the
        total flow |Q| (mass balance), to reach.
    conductances : Conductances, optional
        Throat conductances to reuse (from `throat_conductances` of this
        network); then `mu`, `length` and `walls` are theirs.
    threads : int
        Worker threads of the geometry and of solver "amg" (0: all cores); the
        result does not depend on it.

    Returns
    -------
    PermeabilityResult

    Raises
    ------
    TypeError
        When `network` is not a PoreNetwork.
    ValueError
        For an unknown axis, length rule, wall condition or solver; a
        non-positive mu; a zero delta_p; conductances of another network.
    RuntimeError
        When the solver does not reach tol.
    """
    check_network(network)
    a = _axis(axis, network)
    dp = _delta_p(delta_p)
    tol = _tol(tol)
    if solver not in SOLVERS:
        raise ValueError(f"solver={solver!r} is not known: use one of {', '.join(SOLVERS)}")
    if conductances is None:
        conductances = throat_conductances(
            network, mu, length=length, walls=walls, threads=check_threads(threads)
        )
    elif len(conductances.conductance) != network.n_throats:
        raise ValueError(
            f"conductances has {len(conductances.conductance)} throats, the network "
            f"{network.n_throats}: pass the conductances of this network"
        )
    inlet, outlet = network.touches(f"{axis}min"), network.touches(f"{axis}max")
    pressure, flux, q_in, q_out, balance, info = wall_flow(
        network.throat_pores, conductances.conductance, inlet, outlet, dp, solver, tol,
        threads=check_threads(threads),
    )
    box = np.asarray(network.box)
    span = box[1] - box[0]
    area = float(np.prod(np.delete(span, a)))
    mu_used = conductances.mu
    return PermeabilityResult(
        axis=axis,
        k=mu_used * q_in * float(span[a]) / (area * dp),
        flow_rate=q_in,
        outflow=q_out,
        darcy_velocity=q_in / area,
        delta_p=dp,
        mu=mu_used,
        length=float(span[a]),
        area=area,
        pore_pressure=_frozen(pressure),
        throat_flux=_frozen(flux),
        conductances=conductances,
        inlet=_frozen(inlet),
        outlet=_frozen(outlet),
        solver=info,
        mass_balance=balance,
        network=network,
    )


def wall_flow(tp, g, inlet, outlet, delta_p, solver, tol, *, roundoff=False, threads=0):
    """Steady flow through conductances g between pores at delta_p (inlet) and 0 (outlet).

    Parameters
    ----------
    tp : (T, 2) int64
        Throat pores.
    g : (T,) float64
        Conductances (m^3 / (Pa s)), >= 0.
    inlet, outlet : (M,) bool
        Pores at delta_p and at 0 Pa.
    delta_p : float
        Pa.
    solver, tol
        As in `permeability`.
    roundoff : bool
        Accept a mass balance at the round-off limit of the fluxes when it is
        above tol (see `_solve`), rather than raising.
    threads : int
        Worker threads of the assembly and of solver "amg" (0: all cores).

    Returns
    -------
    pressure (M,) Pa, flux (T,) m^3/s, q_in, q_out (m^3/s), balance, SolverInfo
    """
    start = time.perf_counter()
    fixed = np.full(len(inlet), np.nan)
    fixed[inlet], fixed[outlet] = delta_p, 0.0
    solve, residual, b, free = flow_system(len(inlet), tp, g, fixed, solver, threads=threads)
    setup = time.perf_counter()
    *out, info = _solve(
        solve, residual, b, free, fixed, tp, g, inlet, outlet, solver, tol, roundoff
    )
    seconds = {"setup_seconds": setup - start, "solve_seconds": time.perf_counter() - setup}
    return (*out, dataclasses.replace(info, **seconds))


def _solve(solve, residual, b, free, fixed, tp, g, inlet, outlet, solver, tol, roundoff):
    """Pressures and fluxes with every free pore balanced to tol |Q|.

    A residual relative to ||b|| is not enough: b holds the large flows into
    the pores next to the inlet, which nearly cancel, so ||b|| can exceed Q
    by orders of magnitude. The solution is refined by solving for its
    correction from its residual (iterative refinement) until the balance holds.
    Each flux g (p_i - p_j) carries a round-off of about eps g max|p|; with
    `roundoff`, a balance within 64 times that of the flow is accepted too
    (a phase of small Q next to large conductances at the inlet pressure).
    `solve` and `residual`: those of the system (`flow_system`).
    """
    x, iterations = solve(b, tol)
    pressure = fixed.copy()
    for _ in range(_REFINEMENTS + 1):
        pressure[free] = x
        # g (p_i - p_j), 0 where a pressure is NaN (undefined: it carries nothing).
        flux, into = _core.throat_fluxes(pressure, tp, g)
        q_in, q_out = float(-into[inlet].sum()), float(into[outlet].sum())
        worst = float(np.abs(into[free]).max()) if len(free) else 0.0
        balance = worst / abs(q_in) if q_in else 0.0
        if balance <= tol or (roundoff and balance <= _roundoff(g, pressure, tp, q_in)):
            break
        r = residual(x)
        dx, more = solve(r, _correction_rtol(r, tol, q_in))
        x, iterations = x + dx, iterations + more
    else:
        raise RuntimeError(
            f"solver {solver!r} balances the pores only to {balance:.3g} of the flow, not "
            f"tol = {tol:g}: round-off in the fluxes through the largest conductances "
            "(dual lengths near 0) limits it; loosen tol or use length='centroid'"
        )
    info = SolverInfo(solver, len(b), iterations, relative_residual(residual, b, x))
    return pressure, flux, q_in, q_out, balance, info


_REFINEMENTS = 4
_CORRECTION_RTOL = 0.1


def _correction_rtol(r, tol, q) -> float:
    """Relative residual of a correction: as far as the balance needs and no further.

    The residual r is the net inflow into each free pore, so ||r|| <= tol |Q| / 2
    meets the balance with a margin; a correction solved only that far restarts
    CG the fewest times (at most `_CORRECTION_RTOL`, at least 1e-12).
    """
    norm = float(np.linalg.norm(r))
    if not (norm and q):
        return _CORRECTION_RTOL
    return min(_CORRECTION_RTOL, max(0.5 * tol * abs(q) / norm, 1e-12))


def _roundoff(g, pressure, tp, q) -> float:
    """64 eps max |g p| over the throats, relative to |q|: the round-off floor of the balance."""
    p = np.nan_to_num(np.abs(pressure), nan=0.0)
    worst = float((g * np.maximum(p[tp[:, 0]], p[tp[:, 1]])).max()) if len(g) else 0.0
    return 64.0 * np.finfo(float).eps * worst / abs(q) if q else 0.0


def kozeny_carman(packing) -> float:
    """Kozeny-Carman permeability of a packing, eps^3 d^2 / (180 (1 - eps)^2), in m^2.

    eps is the packing's (box) porosity and d its Sauter mean diameter
    sum(d^3) / sum(d^2) (m): the reference that `permeability` is compared
    with (docs/model.md records the ratios).
    """
    d = 2.0 * np.asarray(packing.radii, dtype=np.float64)
    sauter = float(np.sum(d**3) / np.sum(d**2))
    eps = float(packing.porosity)
    return eps**3 * sauter**2 / (180.0 * (1.0 - eps) ** 2)
