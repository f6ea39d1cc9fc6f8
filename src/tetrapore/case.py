"""Cases as TOML files: everything one study needs, checked key by key.

A case file (all values SI: metres, pascals, N/m; angles in degrees where the
key says ``_deg``)::

    name = "culligan2004"
    runs = 100              # packings in the ensemble
    seed = 0                # run i uses seed + i

    [packing]
    psd = "culligan2004"    # a built-in name, or [[mass_fraction, dmin, dmax], ...] in m
    porosity = 0.34
    box = 7.0e-3            # cube side (m), or [x0, y0, z0, x1, y1, z1]; or give n instead
    # n = 800
    # friction = 0.3        # friction restored at the end of the DEM (optional)
    # start_friction = 0.5  # friction at the start of the DEM's friction decrease (optional)
    # file = "pack.txt"     # read this packing instead of generating (runs must be 1:
    #                       # drainage is deterministic, so every run would be the same)

    [drainage]
    sides = "open"          # or "closed"
    window_side = 5.0e-3    # central cube of this side (m); or window = [x0, y0, z0, x1, y1, z1]
    sigma = 0.0728          # N/m
    theta_deg = 0.0
    mode = "continuous"     # or "stepped" with steps = N or pressures = [...] (Pa)
    # p_star_end = 30.0     # with [[steps]] only: where the primary drainage ends
    # pc_end = 2500.0       # (or in Pa); see below

    [[steps]]               # optional: the capillary cycle after the primary drainage
    kind = "imbibition"     # Pc falls to the end of the step
    p_star_end = 0.0        # or pc_end (Pa); P* = Pc Dbar / sigma
    # criterion = "rings"   # pore filling: "rings", "inscribed" or "yade"
    # films = true          # the wetting phase reaches every pore along films
    # snap_off = "rings"    # or "section", true (rings) or false
    [[steps]]
    kind = "drainage"       # Pc rises again (secondary drainage)
    p_star_end = 30.0

    [flow]                  # optional: single-phase flow on every packing
    permeability = true     # the permeability k (m^2) of each run's network
    axis = "z"              # between the two walls of this axis
    mu = 1.0e-3             # Pa s (k does not depend on it; the flow rates do)
    # relperm_points = 10   # kr_w and kr_nw at 10 points a branch (about 1.6 s a packing)

    [mechanics]             # optional: capillary forces on the grains
    chi_points = 10         # Bishop's chi and a_nw at 10 points of the primary drainage

    [output]
    p_star_grid = [0.0, 30.0, 301]   # start, stop, number of points of the mean curve

Steps: each ``[[steps]]`` table is one branch of `tetrapore.cycle` after the
primary drainage, imbibition and drainage in turn (the first an imbibition),
each ending at its ``pc_end`` (Pa, negative for forced imbibition) or
``p_star_end`` (dimensionless, with the Dbar of the runs' P*: see
`tetrapore.ensembles.runner.make_packing`). The
primary drainage ends at ``drainage.pc_end`` / ``drainage.p_star_end`` (mode
"continuous" only), else where the drainage of ``[drainage]`` ends: the last
of ``pressures``, or the Pc of the last invasion (``steps = N`` and
continuous mode). Imbibition steps take the options of `tetrapore.imbibition`
(``criterion``, ``films``, ``snap_off``; unset: its defaults), the same on every
imbibition step since `tetrapore.cycle` takes one set. The cycle's branches
are recorded event by event whatever the drainage mode (the mode applies to
the primary drainage curve of figure 5). Without ``[[steps]]`` a case runs
the drainage alone.

Unknown keys and bad values are errors that name the key.
"""

from __future__ import annotations

import itertools
import numbers
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np


class CaseError(ValueError):
    """A case file or dictionary that cannot be run; the message names the key."""


@dataclass(frozen=True)
class PackingSpec:
    """How each run gets its packing (SI units)."""

    psd: str | tuple = "culligan2004"
    porosity: float = 0.34
    n: int | None = None
    box: float | tuple | None = None
    friction: float | None = None
    start_friction: float | None = None
    file: str | None = None
    periodic: str = ""  # axes without walls ("x", "y" or "xy"); the drainage runs along z

    def distribution(self):
        """The `GrainSizeDistribution` of `psd` (a built-in name or classes in m)."""
        from tetrapore.packing.grain_size import NAMED, GrainSizeDistribution

        return NAMED[self.psd] if isinstance(self.psd, str) else GrainSizeDistribution(self.psd)


@dataclass(frozen=True)
class DrainageSpec:
    """How each packing is drained (SI units; theta in degrees)."""

    sides: str = "open"
    window: tuple | None = None
    window_side: float | None = None
    sigma: float = 0.0728
    theta_deg: float = 0.0
    mode: str = "continuous"
    steps: int | None = None
    pressures: tuple | None = None
    pc_end: float | None = None
    p_star_end: float | None = None


@dataclass(frozen=True)
class FlowSpec:
    """Flow on each packing's network (SI units): the permeability along `axis`
    with pressure on its two walls, viscosity `mu` in Pa s, and with
    `relperm_points` > 0 the relative permeabilities at that many points a
    branch of the drainage (or of the cycle)."""

    permeability: bool = False
    axis: str = "z"
    mu: float = 1e-3
    relperm_points: int = 0


@dataclass(frozen=True)
class MechanicsSpec:
    """Capillary mechanics on each packing: Bishop's chi and a_nw at `chi_points`
    points of the primary drainage (0: none)."""

    chi_points: int = 0


def _criteria():
    # Imported when a case is checked: the module loads the compiled core.
    from tetrapore.network.pore_filling import CRITERIA

    return CRITERIA


def _snap_off_models():
    from tetrapore.network.snap_off import MODELS

    return MODELS


#: Options of `tetrapore.imbibition` an imbibition step may set: for each, the
#: check of a value (True when valid) and what a valid value is.
IMBIBITION_OPTIONS = {
    "criterion": (
        lambda v: v in _criteria(),
        lambda: "one of " + ", ".join(map(repr, _criteria())),
    ),
    "films": (lambda v: isinstance(v, bool), lambda: "true or false"),
    "snap_off": (
        lambda v: isinstance(v, bool) or v in _snap_off_models(),
        lambda: "true, false or one of " + ", ".join(map(repr, _snap_off_models())),
    ),
}


@dataclass(frozen=True)
class StepSpec:
    """One branch of the capillary cycle after the primary drainage (SI units).

    `kind` is "imbibition" (Pc falls) or "drainage" (Pc rises); the branch
    ends at `pc_end` (Pa) or `p_star_end` (P* = Pc Dbar / sigma). `criterion`,
    `films` and `snap_off` (imbibition only) are passed to `tetrapore.cycle`
    when set.
    """

    kind: str
    pc_end: float | None = None
    p_star_end: float | None = None
    criterion: str | None = None
    films: bool | None = None
    snap_off: bool | str | None = None

    def options(self) -> dict:
        """The imbibition options this step sets, as keywords of `tetrapore.cycle`."""
        return {k: getattr(self, k) for k in IMBIBITION_OPTIONS if getattr(self, k) is not None}


def _end_pa(spec, dbar: float, sigma: float) -> float | None:
    """A spec's end in Pa (from pc_end, or p_star_end with Dbar in m, sigma in N/m)."""
    if spec.pc_end is not None:
        return spec.pc_end
    if spec.p_star_end is not None:
        return spec.p_star_end * sigma / dbar
    return None


@dataclass(frozen=True)
class Case:
    """One study: an ensemble of packings, each drained (and cycled) the same way."""

    name: str = "case"
    runs: int = 1
    seed: int = 0
    packing: PackingSpec = field(default_factory=PackingSpec)
    drainage: DrainageSpec = field(default_factory=DrainageSpec)
    p_star_grid: tuple = (0.0, 30.0, 301)
    steps: tuple = ()
    flow: FlowSpec = field(default_factory=FlowSpec)
    mechanics: MechanicsSpec = field(default_factory=MechanicsSpec)

    def to_dict(self) -> dict:
        """Plain dictionary (JSON- and TOML-friendly), the inverse of `Case.from_dict`."""
        d = asdict(self)
        d["output"] = {"p_star_grid": list(d.pop("p_star_grid"))}
        if not self.steps:
            del d["steps"]  # a case without steps is written as before them
        if self.flow == FlowSpec():
            del d["flow"]  # nor does a case without flow change
        if self.mechanics == MechanicsSpec():
            del d["mechanics"]
        return _drop_none(d)

    def imbibition_options(self) -> dict:
        """Keywords of `tetrapore.cycle` for its imbibition branches (the same on every step)."""
        imb = [s for s in self.steps if s.kind == "imbibition"]
        return imb[0].options() if imb else {}

    def reversals(self, dbar: float, drainage_end: float) -> tuple:
        """The reversal pressures (Pa) of the cycle of a packing of mean diameter `dbar` (m).

        The first ends the primary drainage: ``drainage.pc_end`` or
        ``p_star_end`` when given, else `drainage_end` (Pa), where the
        drainage of the case ended. Raises `CaseError` naming the step that
        does not go the way its kind says.
        """
        if not self.steps:
            raise CaseError("steps: the case has no [[steps]], so no cycle")
        own = _end_pa(self.drainage, dbar, self.drainage.sigma)
        end = float(drainage_end) if own is None else own
        rev = [end, *(_end_pa(s, dbar, self.drainage.sigma) for s in self.steps)]
        _check_reversals(self, rev, dbar, given_end=own is not None)
        return tuple(rev)

    @classmethod
    def from_dict(cls, data: dict, *, source: str = "case") -> Case:
        """Check and build a case from a dictionary laid out like the TOML file."""
        return _parse(data, source)

    @classmethod
    def from_toml(cls, path) -> Case:
        """Read a case file (see the module docstring for its keys)."""
        path = Path(path)
        if path.is_dir():
            raise CaseError(f"{path} is a folder, not a case file: give the .toml file")
        if not path.is_file():
            raise CaseError(f"case file {path} does not exist")
        try:
            # TOML is UTF-8; a byte-order mark, which some editors add, is dropped.
            data = tomllib.loads(path.read_bytes().decode("utf-8-sig"))
        except UnicodeDecodeError as exc:
            raise CaseError(
                f"{path} is not UTF-8 text (TOML files must be): byte {exc.object[exc.start]:#x} "
                f"at offset {exc.start}; save the file as UTF-8"
            ) from None
        except tomllib.TOMLDecodeError as exc:
            raise CaseError(f"{path} is not valid TOML: {exc}") from None
        case = _parse(data, str(path))
        if case.packing.file is not None and not Path(case.packing.file).is_absolute():
            # A packing file is found relative to its case file.
            spec = PackingSpec(
                **{**asdict(case.packing), "file": str(path.parent / case.packing.file)}
            )
            case = Case(**{**_shallow(case), "packing": spec})
        return case

    def window(self, box: np.ndarray):
        """The measurement window (6 floats, m) for a packing's box, or None."""
        d = self.drainage
        if d.window is not None:
            return tuple(d.window)
        if d.window_side is not None:
            mid = box.mean(axis=0)
            h = d.window_side / 2
            return (*(mid - h), *(mid + h))
        return None


def _shallow(case: Case) -> dict:
    return {k: getattr(case, k) for k in case.__dataclass_fields__}


def _drop_none(d):
    if isinstance(d, dict):
        return {k: _drop_none(v) for k, v in d.items() if v is not None}
    if isinstance(d, tuple):
        return [_drop_none(v) for v in d]
    return d


def _end_key(spec, prefix: str) -> str:
    return f"{prefix}.{'pc_end' if spec.pc_end is not None else 'p_star_end'}"


def _check_reversals(case: Case, rev: list, dbar: float, *, given_end: bool) -> None:
    """Raise `CaseError` unless the reversals (Pa; None where not known yet)
    alternate as the steps' kinds say, starting above 0."""

    def both(pc):
        return f"{pc:.6g} Pa (P* {pc * dbar / case.drainage.sigma:.6g})"

    def where(k):
        if k == 0:
            why = "" if given_end else ", where the drainage of [drainage] ends"
            return f"the end of the primary drainage, {both(rev[0])}{why}"
        return f"the end of steps[{k - 1}], {both(rev[k])}"

    if rev[0] is not None and not rev[0] > 0:
        raise CaseError(
            f"drainage: the primary drainage ends at Pc = {rev[0]!r} Pa (it drained nothing), "
            "so no cycle can follow: give drainage.p_star_end > 0 or drop the [[steps]]"
        )
    for k, step in enumerate(case.steps, start=1):
        if rev[k] is None or rev[k - 1] is None:
            continue
        down = step.kind == "imbibition"
        if (rev[k] >= rev[k - 1]) if down else (rev[k] <= rev[k - 1]):
            raise CaseError(
                f"{_end_key(step, f'steps[{k - 1}]')}: {both(rev[k])} must be "
                f"{'below' if down else 'above'} {where(k - 1)}: "
                f"{'an imbibition lowers' if down else 'a drainage raises'} Pc"
            )


#: Why an ensemble of a packing file is refused.
RUNS_WITH_FILE = (
    "must be 1 when packing.file gives the packing: the drainage is deterministic, so "
    "every run would repeat the same numbers (a spread of 0 that says nothing)"
)

_TOP = {"name", "runs", "seed", "packing", "drainage", "output", "steps", "flow", "mechanics"}
_PACKING = {"psd", "porosity", "n", "box", "friction", "start_friction", "file", "periodic"}
_DRAINAGE = {
    "sides", "window", "window_side", "sigma", "theta_deg", "mode", "steps", "pressures",
    "pc_end", "p_star_end",
}  # fmt: skip
_OUTPUT = {"p_star_grid"}
_FLOW = {"permeability", "axis", "mu", "relperm_points"}
_MECHANICS = {"chi_points"}
_STEP = {"kind", "pc_end", "p_star_end", *IMBIBITION_OPTIONS}


def _parse(data: dict, source: str) -> Case:
    def err(key, text):
        return CaseError(f"{source}: {key}: {text}")

    def table(d, name, allowed):
        if not isinstance(d, dict):
            raise err(name, "must be a table")
        unknown = sorted(set(d) - allowed)
        if unknown:
            raise err(
                f"{name}.{unknown[0]}" if name else unknown[0],
                f"unknown key; allowed keys: {', '.join(sorted(allowed))}",
            )
        return d

    def integer(key, value, low):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low:
            raise err(key, f"must be an integer >= {low}, got {value!r}")
        return int(value)

    def number(key, value, *, low=None, high=None, low_open=False, high_open=False):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value):
            raise err(key, f"must be a finite number, got {value!r}")
        v = float(value)
        if low is not None and (v < low or (low_open and v == low)):
            raise err(key, f"must be {'>' if low_open else '>='} {low}, got {value!r}")
        if high is not None and (v > high or (high_open and v == high)):
            raise err(key, f"must be {'<' if high_open else '<='} {high}, got {value!r}")
        return v

    def numbers_list(key, value, count=None):
        if not isinstance(value, (list, tuple)) or (count is not None and len(value) != count):
            want = f"{count} numbers" if count else "a list of numbers"
            raise err(key, f"must be {want}, got {value!r}")
        return tuple(number(key, v) for v in value)

    table(data, "", _TOP)
    name = data.get("name", "case")
    if not isinstance(name, str) or not name:
        raise err("name", f"must be a non-empty string, got {name!r}")
    runs = integer("runs", data.get("runs", 1), 1)
    seed = integer("seed", data.get("seed", 0), 0)

    p = table(data.get("packing", {}), "packing", _PACKING)
    psd = p.get("psd", "culligan2004")
    if isinstance(psd, list):
        rows = []
        for row in psd:
            rows.append(numbers_list("packing.psd", row, 3))
        psd = tuple(rows)
        from tetrapore.packing.grain_size import GrainSizeDistribution

        try:
            GrainSizeDistribution(psd)
        except (TypeError, ValueError) as exc:
            raise err("packing.psd", str(exc)) from None
    elif not isinstance(psd, str):
        raise err("packing.psd", "must be a built-in name or a list of [fraction, dmin, dmax]")
    else:
        from tetrapore.packing.grain_size import NAMED

        if psd not in NAMED:
            raise err(
                "packing.psd",
                f"unknown distribution {psd!r}; built-in: {', '.join(sorted(NAMED))} "
                "(or give [[mass_fraction, dmin, dmax], ...] in m)",
            )
    file = p.get("file")
    if file is not None:
        if not isinstance(file, str):
            raise err("packing.file", f"must be a path string, got {file!r}")
        if runs != 1:
            raise err("runs", RUNS_WITH_FILE)
        if {"n", "box"} & set(p):
            raise err("packing.file", "cannot be combined with packing.n or packing.box")
    elif ("n" in p) == ("box" in p):
        raise err("packing", "give exactly one of n (spheres) and box (m)")
    n = integer("packing.n", p["n"], 1) if "n" in p else None
    box = p.get("box")
    if box is not None:
        box = (
            number("packing.box", box, low=0, low_open=True)
            if not isinstance(box, list)
            else numbers_list("packing.box", box, 6)
        )
    porosity = number(
        "packing.porosity", p.get("porosity", 0.34), low=0, high=1, low_open=True, high_open=True
    )
    friction = p.get("friction")
    if friction is not None:
        friction = number("packing.friction", friction, low=0)
    start_friction = p.get("start_friction")
    if start_friction is not None:
        start_friction = number("packing.start_friction", start_friction, low=0)
    periodic = p.get("periodic", "")
    if not (isinstance(periodic, str) and periodic in ("", "x", "y", "xy")):
        raise err(
            "packing.periodic",
            "must be 'x', 'y' or 'xy' (the drainage runs along z, between walls), "
            f"got {periodic!r}",
        )
    if periodic and file is not None:
        raise err("packing.periodic", "a packing file says itself which axes are periodic")

    d = table(data.get("drainage", {}), "drainage", _DRAINAGE)
    sides = d.get("sides", "open")
    if sides not in ("open", "closed"):
        raise err("drainage.sides", f"must be 'open' or 'closed', got {sides!r}")
    window = d.get("window")
    if window is not None:
        window = numbers_list("drainage.window", window, 6)
        if not all(window[i] < window[i + 3] for i in range(3)):
            raise err("drainage.window", "needs x0 < x1, y0 < y1, z0 < z1")
    window_side = d.get("window_side")
    if window_side is not None:
        if window is not None:
            raise err("drainage.window_side", "give window or window_side, not both")
        window_side = number("drainage.window_side", window_side, low=0, low_open=True)
    sigma = number("drainage.sigma", d.get("sigma", 0.0728), low=0, low_open=True)
    theta = number("drainage.theta_deg", d.get("theta_deg", 0.0), low=0, high=90, high_open=True)
    mode = d.get("mode", "continuous")
    if mode not in ("continuous", "stepped"):
        raise err("drainage.mode", f"must be 'continuous' or 'stepped', got {mode!r}")
    steps = d.get("steps")
    pressures = d.get("pressures")
    if mode == "continuous" and (steps is not None or pressures is not None):
        raise err("drainage.mode", "steps and pressures go with mode = 'stepped'")
    if mode == "stepped":
        if (steps is None) == (pressures is None):
            raise err("drainage", "mode = 'stepped' needs exactly one of steps and pressures")
        if steps is not None:
            steps = integer("drainage.steps", steps, 1)
        else:
            pressures = numbers_list("drainage.pressures", pressures)
            if any(b <= a for a, b in itertools.pairwise(pressures)) or min(pressures) < 0:
                raise err("drainage.pressures", "must be >= 0 and strictly increasing (Pa)")

    cycle_steps = _parse_steps(data.get("steps", []), err, table, number)
    ends = {k: d[k] for k in ("pc_end", "p_star_end") if k in d}
    if ends and not cycle_steps:
        raise err(
            f"drainage.{next(iter(ends))}",
            "ends the primary drainage of a cycle: it goes with [[steps]] (add them or drop it)",
        )
    if len(ends) > 1:
        raise err("drainage.pc_end", "give pc_end (Pa) or p_star_end, not both")
    if ends and mode != "continuous":
        raise err(
            f"drainage.{next(iter(ends))}",
            "goes with mode = 'continuous' (a stepped drainage ends at its last pressure)",
        )
    ends = {k: number(f"drainage.{k}", v, low=0, low_open=True) for k, v in ends.items()}

    f = table(data.get("flow", {}), "flow", _FLOW)
    flow = FlowSpec(
        permeability=f.get("permeability", False),
        axis=f.get("axis", "z"),
        mu=number("flow.mu", f.get("mu", 1e-3), low=0, low_open=True),
        relperm_points=integer("flow.relperm_points", f.get("relperm_points", 0), 0),
    )
    if not isinstance(flow.permeability, bool):
        raise err("flow.permeability", f"must be true or false, got {flow.permeability!r}")
    if flow.axis not in ("x", "y", "z"):
        raise err("flow.axis", f"must be 'x', 'y' or 'z', got {flow.axis!r}")

    mech = table(data.get("mechanics", {}), "mechanics", _MECHANICS)
    mechanics = MechanicsSpec(
        chi_points=integer("mechanics.chi_points", mech.get("chi_points", 0), 0)
    )

    o = table(data.get("output", {}), "output", _OUTPUT)
    grid = numbers_list("output.p_star_grid", o.get("p_star_grid", [0.0, 30.0, 301]), 3)
    if not (grid[1] > grid[0] and grid[2] >= 2 and grid[2] == int(grid[2])):
        raise err("output.p_star_grid", "must be [start, stop > start, number >= 2]")

    case = Case(
        name=name,
        runs=runs,
        seed=seed,
        packing=PackingSpec(
            psd=psd,
            porosity=porosity,
            n=n,
            box=box,
            friction=friction,
            start_friction=start_friction,
            file=file,
            periodic=periodic,
        ),
        drainage=DrainageSpec(
            sides=sides,
            window=window,
            window_side=window_side,
            sigma=sigma,
            theta_deg=theta,
            mode=mode,
            steps=steps,
            pressures=pressures,
            pc_end=ends.get("pc_end"),
            p_star_end=ends.get("p_star_end"),
        ),
        p_star_grid=(grid[0], grid[1], int(grid[2])),
        steps=cycle_steps,
        flow=flow,
        mechanics=mechanics,
    )
    if cycle_steps and file is None:
        # What can be checked now is: generated packings have the distribution's Dbar;
        # the end of a drainage without its own end is known only once it has run.
        dbar = case.packing.distribution().mean_diameter
        own = _end_pa(case.drainage, dbar, sigma)
        first = own if own is not None else (pressures[-1] if pressures else None)
        rev = [first, *(_end_pa(st, dbar, sigma) for st in cycle_steps)]
        try:
            _check_reversals(case, rev, dbar, given_end=own is not None)
        except CaseError as exc:
            raise CaseError(f"{source}: {exc}") from None
    return case


def _parse_steps(steps, err, table, number) -> tuple:
    """The [[steps]] of a case, each checked key by key (see the module docstring)."""
    if not isinstance(steps, list):
        raise err("steps", "must be a list of tables ([[steps]] in TOML)")
    out, options, previous = [], None, 0.0
    for k, st in enumerate(steps):
        key = f"steps[{k}]"
        table(st, key, _STEP)
        want = "imbibition" if k % 2 == 0 else "drainage"
        kind = st.get("kind")
        if kind not in ("imbibition", "drainage"):
            raise err(f"{key}.kind", f"must be 'imbibition' or 'drainage', got {kind!r}")
        if kind != want:
            raise err(
                f"{key}.kind",
                f"must be {want!r}: the steps alternate imbibition and drainage, starting "
                "with an imbibition after the primary drainage",
            )
        ends = [e for e in ("pc_end", "p_star_end") if e in st]
        if len(ends) != 1:
            raise err(key, "give exactly one of pc_end (Pa) and p_star_end (P* = Pc Dbar / sigma)")
        end = number(f"{key}.{ends[0]}", st[ends[0]])
        if kind == "drainage" and previous < 0:
            raise err(
                f"{key}.kind",
                f"a drainage cannot start from the forced imbibition of steps[{k - 1}] "
                "(Pc < 0): end that imbibition at 0 or above",
            )
        given = {}
        for name, (valid, what) in IMBIBITION_OPTIONS.items():
            if name not in st:
                continue
            if kind != "imbibition":
                raise err(f"{key}.{name}", "is an option of imbibition steps only")
            if not valid(st[name]):
                raise err(f"{key}.{name}", f"must be {what()}, got {st[name]!r}")
            given[name] = st[name]
        if kind == "imbibition":
            if options is not None and given != options:
                raise err(
                    key,
                    f"imbibition options {given} differ from those of steps[0] {options}: "
                    "every imbibition step of a cycle takes the same (give the same keys)",
                )
            options = given
        out.append(StepSpec(kind=kind, **{ends[0]: end}, **given))
        previous = end  # its sign, which the unit does not change
    return tuple(out)
