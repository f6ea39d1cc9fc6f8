"""Reading packing files: tetrapore's text format, plain four-column files and
YADE's ``SpherePack.save()`` files (a fifth column, the clump id)."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np

from tetrapore.packing.packing import Packing, PackingError, PackingWarning


def read_packing(path, **kwargs) -> Packing:
    """Read a packing from a text file (lengths in metres).

    The format (SPEC 2): comment lines begin with ``#``; one line
    ``# box xmin ymin zmin xmax ymax zmax`` gives the box (and ``# wall_tolerance
    t`` the packing's wall tolerance, ``# periodic xy`` the periodic axes, unless
    the caller gives them); every other line
    is one sphere, ``x y z r`` (whitespace or commas). A file without a box
    line (as YADE exports) is read with the box taken as the spheres'
    bounding box, with a `PackingWarning`.

    YADE's ``SpherePack.save()`` files are read too: their lines may carry a
    fifth column, the clump id (an integer, -1 for a sphere in no clump).
    A ``#format x_y_z_r_...`` line (``yade.export.text``/``textExt``) names
    the columns: those after r are dropped.
    A clump's spheres are still spheres for the pore space, so the id is
    checked and then dropped; ``metadata["yade_clumps"]`` counts the clumps.
    A periodic ``SpherePack`` (``##PERIODIC:: Lx Ly Lz`` line) is read as a
    packing periodic on every axis in the box ``[0, L]``, its centres wrapped
    into it.

    The file is UTF-8, with or without a byte-order mark; bytes that are
    not UTF-8 are accepted in comments (a Latin-1 author name, say) and are
    an error, naming the line, anywhere else.

    Parameters
    ----------
    path : str or Path
        The file.
    **kwargs
        Passed to `Packing` (e.g. ``wall_tolerance``).

    Raises
    ------
    PackingError
        Missing, empty or malformed file (the message gives the line number),
        or an invalid packing (the message gives the 0-based sphere index and
        the file line of the spheres at fault).
    """
    path = Path(path)
    kwargs = dict(kwargs)
    text = _read_text(path)
    box, box_line, metadata, rows, lines, clumps = None, None, {}, [], [], set()
    periodic_cell = None  # the period of a YADE periodic cell, whose centres wrap
    extra = None  # names of the columns after r, when a '#format' line gives them
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            words = stripped[1:].split(None, 1)
            key = words[0] if words else ""
            if key == "box":
                if box_line is not None:
                    raise PackingError(
                        f"{path}:{number}: a second box line (the first is line {box_line}); "
                        "keep one '# box xmin ymin zmin xmax ymax zmax' line"
                    )
                box = _numbers(words[1] if len(words) > 1 else "", 6, path, number, "box line")
                box, box_line = box.reshape(2, 3), number
            elif key == "periodic":
                kwargs.setdefault("periodic", words[1].strip() if len(words) > 1 else "")
            elif key == "wall_tolerance":
                text_tol = words[1] if len(words) > 1 else ""
                tol = _numbers(text_tol, 1, path, number, "wall_tolerance")
                kwargs.setdefault("wall_tolerance", float(tol[0]))  # the caller's choice wins
            elif key == "meta" and len(words) > 1:
                try:
                    metadata = json.loads(words[1])
                except json.JSONDecodeError as exc:
                    raise PackingError(
                        f"{path}:{number}: meta line is not valid JSON ({exc})"
                    ) from None
            elif key == "format" and len(words) > 1 and words[1].startswith("x_y_z_r"):
                # yade.export.textExt: '#format x_y_z_r_matId' and the like; the
                # columns after r are named, so the fifth is no clump id.
                extra = words[1].split()[0].split("_")[4:]
            elif key.startswith("#PERIODIC"):
                # yade.export.text of a periodic cell: '##PERIODIC:: Lx Ly Lz', the
                # cell [0, L] on every axis, centres unwrapped.
                cell = _numbers(stripped.split("::", 1)[-1], 3, path, number, "periodic cell")
                box, box_line = np.array([np.zeros(3), cell]), number
                periodic_cell = cell
                kwargs.setdefault("periodic", True)
            continue
        fields = stripped.replace(",", " ").split()
        if extra is not None:
            if len(fields) != 4 + len(extra):
                raise PackingError(
                    f"{path}:{number}: the '#format' line names {4 + len(extra)} columns "
                    f"(x y z r {' '.join(extra)}), this line has {len(fields)}: {stripped!r}"
                )
            fields = fields[:4]
        elif len(fields) == 5:
            clumps.add(_clump_id(fields[4], path, number, stripped))
            fields = fields[:4]
        rows.append(_numbers(" ".join(fields), 4, path, number, "sphere line 'x y z r'", stripped))
        lines.append(number)
    if not rows:
        raise PackingError(f"{path} holds no spheres: expected lines 'x y z r' (metres)")
    data = np.array(rows)
    bad = np.flatnonzero(~np.isfinite(data).all(axis=1))
    if len(bad):
        raise PackingError(
            f"{path}: NaN or infinite numbers on {_where(bad, lines)}; correct those lines"
        )
    centres, radii = data[:, :3], data[:, 3]
    if periodic_cell is not None:
        centres = np.mod(centres, periodic_cell)
    bad = np.flatnonzero(radii <= 0)
    if len(bad):
        # Checked here, before a box is taken from the radii.
        raise PackingError(f"{path}: radii must be > 0 (metres) on {_where(bad, lines)}")
    clumps.discard(-1)
    if clumps:
        metadata = {**metadata, "yade_clumps": len(clumps)}
    if box is None:
        box = np.array([(centres - radii[:, None]).min(0), (centres + radii[:, None]).max(0)])
        warnings.warn(
            f"{path} has no '# box xmin ymin zmin xmax ymax zmax' line; using the spheres' "
            "bounding box. Add the box line to set the walls exactly.",
            PackingWarning,
            stacklevel=2,
        )
    try:
        return Packing(centres, radii, box, metadata=metadata, **kwargs)
    except PackingError as exc:
        if exc.spheres is None:
            raise PackingError(f"{path}: {exc}") from None
        raise PackingError(f"{path}: {exc} [{_where(exc.spheres, lines)}]") from None


def _read_text(path: Path) -> str:
    if path.is_dir():
        raise PackingError(f"{path} is a folder, not a packing file: give the file inside it")
    if not path.is_file():
        raise PackingError(f"packing file {path} does not exist")
    data = path.read_bytes()
    if b"\0" in data:
        raise PackingError(f"{path} is not a text file; tetrapore reads 'x y z r' text lines")
    # Undecodable bytes become U+FFFD: harmless in a comment, not a number elsewhere.
    return data.decode("utf-8-sig", errors="replace")


def _where(indices, lines, limit: int = 5) -> str:
    """'sphere 3 (line 7), ...': 0-based indices and the file lines they came from."""
    shown = ", ".join(f"sphere {i} (line {lines[i]})" for i in indices[:limit])
    more = f" and {len(indices) - limit} more" if len(indices) > limit else ""
    return shown + more


def _clump_id(field: str, path, number: int, text: str) -> int:
    try:
        value = float(field)
    except ValueError:
        value = None
    if value is None or not value.is_integer() or value < -1:
        raise PackingError(
            f"{path}:{number}: the fifth column (YADE clump id) must be an integer >= -1, "
            f"got {field!r}: {text!r}"
        )
    return int(value)


def _numbers(text: str, count: int, path, number: int, what: str, shown=None) -> np.ndarray:
    shown = text if shown is None else shown
    fields = text.replace(",", " ").split()
    if len(fields) != count:
        raise PackingError(
            f"{path}:{number}: {what} needs {count} numbers, found {len(fields)}: {shown!r}"
        )
    try:
        return np.array([float(f) for f in fields])
    except ValueError:
        raise PackingError(
            f"{path}:{number}: {what} has a field that is not a number: {shown!r}"
        ) from None
