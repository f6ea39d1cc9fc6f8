"""Writing files whole or not at all, and checking output places before the work.

A file is written to a temporary name in its own folder and renamed over the
final name only once complete: a full disk, a kill or an error leaves the
previous file (or none), never a truncated one.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside `path`; rename it to `path` if the block succeeds.

    On any exception the temporary file is removed and `path` is untouched.
    An `OSError` (full disk, say) is raised again naming `path`.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        reason = exc.strerror or str(exc)
        raise OSError(exc.errno, f"could not write {path}: {reason}; nothing was changed") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def writable_folder(folder, what: str = "output folder", *, missing_ok: bool = False) -> Path:
    """Check (before any work) that files can be written into `folder`.

    With `missing_ok`, a folder that does not exist yet is fine if its
    nearest existing parent is a writable folder (the folder is made later,
    when there is something to write); otherwise its absence is an error.
    Creates nothing. Raises `OSError` naming the folder and the fix.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise NotADirectoryError(f"{what} {folder} is a file, not a folder")
    if not folder.exists():
        if not missing_ok:
            raise FileNotFoundError(f"{what} {folder} does not exist: create it first")
        parent = folder.absolute().parent
        while not parent.exists():
            parent = parent.parent
        if not parent.is_dir():
            raise NotADirectoryError(f"{what} {folder} cannot be made: {parent} is a file")
        folder = parent
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(f"{what} {folder} is not writable")
    return Path(folder)


def sha256(path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
