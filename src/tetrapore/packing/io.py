"""Reading packing files: tetrapore's text format and plain four-column files."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np

from tetrapore.packing.packing import Packing, PackingError, PackingWarning


def read_packing(path, **kwargs) -> Packing:
    """Read a packing from a text file (lengths in metres).

    The format (SPEC 2): comment lines begin with ``#``; a line
    ``# box xmin ymin zmin xmax ymax zmax`` gives the box; every other line
    is one sphere, ``x y z r`` (whitespace or commas). A file without a box
    line (as YADE exports) is read with the box taken as the spheres'
    bounding box, with a `PackingWarning`.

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
        or an invalid packing.
    """
    path = Path(path)
    if not path.is_file():
        raise PackingError(f"packing file {path} does not exist")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise PackingError(
            f"{path} is not a text file; tetrapore reads 'x y z r' text lines"
        ) from None
    box, metadata, rows = None, {}, []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            words = stripped[1:].split(None, 1)
            if words and words[0] == "box":
                box = _numbers(words[1] if len(words) > 1 else "", 6, path, number, "box line")
                box = box.reshape(2, 3)
            elif words and words[0] == "meta" and len(words) > 1:
                try:
                    metadata = json.loads(words[1])
                except json.JSONDecodeError as exc:
                    raise PackingError(
                        f"{path}:{number}: meta line is not valid JSON ({exc})"
                    ) from None
            continue
        rows.append(_numbers(stripped, 4, path, number, "sphere line 'x y z r'"))
    if not rows:
        raise PackingError(f"{path} holds no spheres: expected lines 'x y z r' (metres)")
    data = np.array(rows)
    centres, radii = data[:, :3], data[:, 3]
    if box is None:
        if np.all(np.isfinite(data)) and np.all(radii > 0):
            box = np.array([(centres - radii[:, None]).min(0), (centres + radii[:, None]).max(0)])
        else:
            box = np.array([[-np.inf] * 3, [np.inf] * 3])
        warnings.warn(
            f"{path} has no '# box xmin ymin zmin xmax ymax zmax' line; using the spheres' "
            "bounding box. Add the box line to set the walls exactly.",
            PackingWarning,
            stacklevel=2,
        )
    return Packing(centres, radii, box, metadata=metadata, **kwargs)


def _numbers(text: str, count: int, path, number: int, what: str) -> np.ndarray:
    fields = text.replace(",", " ").split()
    if len(fields) != count:
        raise PackingError(
            f"{path}:{number}: {what} needs {count} numbers, found {len(fields)}: {text!r}"
        )
    try:
        return np.array([float(f) for f in fields])
    except ValueError:
        raise PackingError(
            f"{path}:{number}: {what} has a field that is not a number: {text!r}"
        ) from None
